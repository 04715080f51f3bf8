//! Bitwise determinism: the same bits of every position after many steps for 1, 2 and 3 rayon
//! threads (different block counts), and for a neighbour skin of 0 (rebuild every step) and 1 mm.

use vibrodyn_dem::{
    settle, BedConfig, DemBed, FillAmount, LatticeFill, MassModel, RadiusDistribution,
    SettleOptions, WallFrame,
};

fn settled_bed(skin_m: f64) -> DemBed {
    let mut config = BedConfig::peer_workload();
    config.skin_m = skin_m;
    config.periodic_x_m = Some(0.5);
    let fill = LatticeFill {
        amount: FillAmount::Count(2000),
        radii: RadiusDistribution::Uniform {
            min_m: 0.0045,
            max_m: 0.0055,
            seed: 1,
        },
        mass_model: MassModel::Sphere {
            density_kg_per_m3: 1600.0,
        },
        x_min_m: 0.0,
        x_max_m: 0.5,
        y_min_m: 0.0,
        gap_fraction: 0.0,
        jitter_fraction: 0.3,
        speed_m_s: 0.05,
        seed: 2,
    }
    .generate()
    .unwrap();
    let mut bed = DemBed::new(config, fill.particles, fill.q, fill.v).unwrap();
    settle(
        &mut bed,
        WallFrame::fixed(),
        SettleOptions {
            max_steps: 3000,
            drag_kg_s: 0.005,
            kinetic_energy_per_mass_j_per_kg: 0.0,
            check_every: 1000,
        },
    )
    .unwrap();
    bed
}

fn run_bits(mut bed: DemBed, threads: usize) -> Vec<u64> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        bed.run(2000, &|t| WallFrame::vertical_vibration(0.0024, 106.0, t))
            .unwrap();
    });
    bed.positions()
        .iter()
        .chain(bed.velocities())
        .map(|x| x.to_bits())
        .collect()
}

#[test]
fn one_and_two_threads_give_identical_bits() {
    let bed = settled_bed(0.001);
    let one = run_bits(bed.clone(), 1);
    // 1 thread cuts the bed into 2 blocks, 2 and 3 threads into 7.
    for threads in [2, 3] {
        let other = run_bits(bed.clone(), threads);
        let differing = one.iter().zip(&other).filter(|(a, b)| a != b).count();
        assert_eq!(
            differing,
            0,
            "{threads} threads: {differing} of {} values differ",
            one.len()
        );
    }
    // The run did something: positions moved.
    let start: Vec<u64> = bed.positions().iter().map(|x| x.to_bits()).collect();
    assert!(start.iter().zip(&one).filter(|(a, b)| a != b).count() > 1000);
}

#[test]
fn skin_does_not_change_the_bits() {
    let a = run_bits(settled_bed(0.001), 2);
    let b = run_bits(settled_bed(0.0), 2);
    let differing = a.iter().zip(&b).filter(|(x, y)| x != y).count();
    assert_eq!(differing, 0, "{differing} of {} values differ", a.len());
}
