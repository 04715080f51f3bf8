//! The vibrated-bed peer workload (N = 500, settled) run through the LAMMPS C library with
//! the floor pose set every 4 steps, compared statistically with the native `vibrodyn-dem`
//! bed on the same floor motion. Needs the `lammps` feature (and liblammps).
#![cfg(feature = "lammps")]

use std::path::Path;

use vibrodyn_dem::{BedConfig, DemBed, LammpsData, WallFrame};
use vibrodyn_lammps::{BedParticle, LammpsBed, LammpsBedConfig};

const AMPLITUDE_M: f64 = 0.0024;
const OMEGA_RAD_S: f64 = 106.0;
const STEPS: u64 = 20_000;
const INTERVAL: u64 = 4;
const SAMPLE_EVERY: u64 = 1000;
/// Samples (and force averages) after this step are the last 80 % of the run.
const FIRST_KEPT: u64 = STEPS / 5;

fn frame(t: f64) -> WallFrame {
    WallFrame::vertical_vibration(AMPLITUDE_M, OMEGA_RAD_S, t)
}

fn settled() -> LammpsData {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../benches/peers/lammps-bed/settled/settled_N500.data");
    LammpsData::read(&path).expect("settled_N500.data")
}

/// Statistics of one run: KE and COM height at every sample, and the per-step vertical force
/// on the floor.
#[derive(Debug, Default)]
struct Run {
    ke_j: Vec<f64>,
    com_y_m: Vec<f64>,
    /// Vertical force on the floor of each step (for LAMMPS: the interval mean, repeated).
    fy_n: Vec<f64>,
    mass_kg: f64,
    /// Vertical COM velocity at the first kept step and at the end.
    vcm_y_m_s: [f64; 2],
}

impl Run {
    fn mean_kept(v: &[f64]) -> f64 {
        let kept = &v[(FIRST_KEPT / SAMPLE_EVERY) as usize..];
        kept.iter().sum::<f64>() / kept.len() as f64
    }
    fn ke(&self) -> f64 {
        Self::mean_kept(&self.ke_j)
    }
    fn com(&self) -> f64 {
        Self::mean_kept(&self.com_y_m)
    }
    /// Mean vertical floor force over the last 80 % of the steps.
    fn fy(&self) -> f64 {
        let kept = &self.fy_n[FIRST_KEPT as usize..];
        kept.iter().sum::<f64>() / kept.len() as f64
    }
    /// What the floor must carry on average over the last 80 %: the weight plus the rate of
    /// change of the bed's momentum, `m g + m Δv_y / Δt`.
    fn fy_expected(&self) -> f64 {
        let dt_s = (STEPS - FIRST_KEPT) as f64 * 1e-5;
        self.mass_kg * 9.81 + self.mass_kg * (self.vcm_y_m_s[1] - self.vcm_y_m_s[0]) / dt_s
    }
}

fn lammps_run() -> Run {
    let data = settled();
    let particles = BedParticle::from_lammps_data(&data);
    let config = LammpsBedConfig {
        x_min_m: data.x_bounds_m[0],
        period_x_m: data.x_bounds_m[1] - data.x_bounds_m[0],
        ..LammpsBedConfig::peer_workload()
    };
    let dt = config.time_step_s;
    let mut bed = LammpsBed::new(config, &particles, &frame(0.0)).expect("LammpsBed::new");
    assert_eq!(bed.len(), 500);
    let mut run = Run {
        mass_kg: bed.total_mass_kg(),
        ..Run::default()
    };
    let mut done = 0;
    while done < STEPS {
        let load = bed
            .advance((done + INTERVAL) as f64 * dt, &frame(done as f64 * dt))
            .expect("advance");
        assert_eq!(load.steps, INTERVAL);
        done += INTERVAL;
        assert_eq!(bed.steps(), done);
        run.fy_n
            .extend(std::iter::repeat_n(load.mean.force_n[1], INTERVAL as usize));
        if done == FIRST_KEPT {
            run.vcm_y_m_s[0] = bed.centre_of_mass_velocity_m_s().expect("vcm")[1];
        }
        if done.is_multiple_of(SAMPLE_EVERY) {
            run.ke_j.push(bed.kinetic_energy_j().expect("ke").0);
            run.com_y_m.push(bed.centre_of_mass_m().expect("com")[1]);
        }
    }
    run.vcm_y_m_s[1] = bed.centre_of_mass_velocity_m_s().expect("vcm")[1];
    assert!((bed.time_s() - STEPS as f64 * dt).abs() < 1e-12);
    run
}

fn native_run() -> Run {
    let data = settled();
    let particles = data.particles().expect("particles");
    let mut config = BedConfig::peer_workload();
    config.skin_m = 0.001;
    config.periodic_x_m = Some(1.0);
    let mass_kg = particles.total_mass_kg();
    let mut bed =
        DemBed::new(config, particles, data.q.clone(), data.v.clone()).expect("DemBed::new");
    let mut run = Run {
        mass_kg,
        ..Run::default()
    };
    for k in 1..=STEPS {
        let load = bed.step(&frame).expect("step");
        run.fy_n.push(load.force_n[1]);
        if k == FIRST_KEPT || k == STEPS {
            let m = bed.particles().mass_kg.clone();
            let p: f64 = m
                .iter()
                .enumerate()
                .map(|(i, mi)| mi * bed.velocities()[3 * i + 1])
                .sum();
            run.vcm_y_m_s[usize::from(k == STEPS)] = p / mass_kg;
        }
        if k.is_multiple_of(SAMPLE_EVERY) {
            run.ke_j.push(bed.kinetic_energy_j().0);
            run.com_y_m.push(bed.centre_of_mass_m()[1]);
        }
    }
    run
}

#[test]
fn lammps_bed_matches_native_bed_statistically() {
    let lmp = lammps_run();
    let nat = native_run();
    let weight = lmp.mass_kg * 9.81;
    for (name, r) in [("LAMMPS", &lmp), ("native", &nat)] {
        println!(
            "{name}: KE {:.6e} J, COM_y {:.6e} m, mean F_y {:.5} N, m g + m dv/dt = {:.5} N",
            r.ke(),
            r.com(),
            r.fy(),
            r.fy_expected()
        );
    }
    println!("bed weight m g = {weight:.5} N");
    assert!((lmp.mass_kg - nat.mass_kg).abs() < 1e-12 * nat.mass_kg);
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(
        rel(lmp.ke(), nat.ke()) < 0.05,
        "translational KE differs by more than 5 %"
    );
    assert!(
        (lmp.com() - nat.com()).abs() < 1e-3,
        "COM height differs by more than 1 mm"
    );
    assert!(
        rel(lmp.fy(), nat.fy()) < 0.05,
        "mean floor force differs by more than 5 %"
    );
    // In the mean the floor carries the weight (plus the momentum change over the window);
    // the load is on the floor, so it points down.
    assert!(
        rel(-lmp.fy(), lmp.fy_expected()) < 0.01,
        "LAMMPS floor force is not m g + m dv/dt"
    );
    assert!(
        rel(-nat.fy(), nat.fy_expected()) < 0.01,
        "native floor force is not m g + m dv/dt"
    );
    assert!(
        rel(-lmp.fy(), weight) < 0.15,
        "LAMMPS mean floor force far from m g"
    );
}
