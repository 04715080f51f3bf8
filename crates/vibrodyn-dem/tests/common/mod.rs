//! Helpers shared by the integration tests.
#![allow(dead_code)]

use vibrodyn_dem::{
    AreaLaw, BedConfig, ContactModel, DemBed, LammpsGranular, MassModel, ParticleBedFeed,
    ParticleBedSpec, Particles, RadiusDistribution, Trough, TroughEnds, Wall, WallFrame,
};

/// Sphere density of the peer workload \[kg/m³\].
pub const RHO: f64 = 1600.0;

/// A frame at rest.
pub fn fixed(_t: f64) -> WallFrame {
    WallFrame::fixed()
}

/// Configuration with the LAMMPS law, no gravity, open boundaries, the given walls.
pub fn lammps_config(walls: Vec<Wall>) -> BedConfig {
    let law = ContactModel::Lammps(LammpsGranular::peer_workload());
    BedConfig {
        pair_law: law,
        wall_law: law,
        walls,
        gravity_m_per_s2: [0.0, 0.0],
        drag_kg_s: 0.0,
        time_step_s: 1.0e-5,
        skin_m: 0.001,
        periodic_x_m: None,
    }
}

/// `collision.in`: returns (restitution, steps in contact) for a pair or a wall impact at
/// `v_imp` \[m/s\], integrating exactly as the LAMMPS input does.
pub fn lammps_collision(pair: bool, v_imp: f64) -> (f64, u64) {
    let d = 0.010;
    let dt = 1.0e-5;
    let r = 0.5 * d;
    let (walls, radii, q, v) = if pair {
        (
            vec![],
            vec![r, r],
            vec![0.044, 0.05, 0.0, 0.056, 0.05, 0.0],
            vec![0.5 * v_imp, 0.0, 0.0, -0.5 * v_imp, 0.0, 0.0],
        )
    } else {
        (
            vec![Wall::floor()],
            vec![r],
            vec![0.05, r + 0.001, 0.0],
            vec![0.0, -v_imp, 0.0],
        )
    };
    let particles = Particles::from_radii(
        radii,
        MassModel::Sphere {
            density_kg_per_m3: RHO,
        },
    )
    .unwrap();
    let mut bed = DemBed::new(lammps_config(walls), particles, q, v).unwrap();
    let nrun = (0.003 / v_imp / dt).ceil() as u64 + 2000;
    let mut contact_steps = 0;
    for _ in 0..nrun {
        bed.step(&fixed).unwrap();
        let q = bed.positions();
        let gap = if pair { q[3] - q[0] - d } else { q[1] - r };
        if gap < 0.0 {
            contact_steps += 1;
        }
    }
    let v = bed.velocities();
    let e = if pair {
        (v[3] - v[0]) / v_imp
    } else {
        v[1] / v_imp
    };
    (e, contact_steps)
}

/// A settled bed of `mass_kg` on a 0.2 m periodic trough (surface at 0.02 m), radii 4.5-5.5 mm,
/// density 1600 kg/m³: discs with the LAMMPS law, or hexagons 1 cm thick with the area law.
pub fn periodic_trough_bed(mass_kg: f64, hexagons: bool) -> (ParticleBedFeed, Trough) {
    let trough = Trough {
        x_min_m: -0.1,
        x_max_m: 0.1,
        surface_y_m: 0.02,
        ends: TroughEnds::Periodic,
    };
    let spec = ParticleBedSpec::new(
        trough,
        mass_kg,
        RadiusDistribution::Uniform {
            min_m: 0.0045,
            max_m: 0.0055,
            seed: 5,
        },
        if hexagons {
            MassModel::Polygon {
                sides: 6,
                density_kg_per_m3: RHO,
                thickness_m: 0.01,
            }
        } else {
            MassModel::Sphere {
                density_kg_per_m3: RHO,
            }
        },
        if hexagons {
            ContactModel::Area(AreaLaw {
                area_stiffness_n_per_m3: 1e9,
                restitution: 0.5,
                friction_coefficient: 0.4,
                tangential_stiffness_ratio: 0.5,
            })
        } else {
            ContactModel::Lammps(LammpsGranular::peer_workload())
        },
    );
    (ParticleBedFeed::fill("bed", &spec, 2).unwrap(), trough)
}
