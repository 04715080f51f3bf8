//! Bad input gives an error naming the parameter and the rule, never a panic or a LAMMPS
//! abort. Without the `lammps` feature, good input gives the "built without" error.

use vibrodyn_dem::WallFrame;
use vibrodyn_lammps::{BedParticle, LammpsBed, LammpsBedConfig, LammpsError};

/// A small bed: a row of 20 spheres of 5 mm radius resting just above the floor.
fn row() -> Vec<BedParticle> {
    (0..20)
        .map(|i| BedParticle {
            radius_m: 0.005,
            density_kg_per_m3: 1600.0,
            position_m: [0.0125 * i as f64 + 0.006, 0.005],
            velocity_m_s: [0.0, 0.0],
            angular_velocity_rad_s: 0.0,
        })
        .collect()
}

fn config() -> LammpsBedConfig {
    LammpsBedConfig {
        period_x_m: 0.25,
        y_max_m: 0.2,
        ..LammpsBedConfig::peer_workload()
    }
}

fn invalid(r: Result<LammpsBed, LammpsError>, parameter: &str) -> String {
    match r {
        Err(LammpsError::Invalid { parameter: p, rule }) => {
            assert_eq!(p, parameter, "rule: {rule}");
            rule
        }
        other => panic!("expected an invalid `{parameter}`, got {other:?}"),
    }
}

#[test]
fn zero_radius_is_an_error() {
    let mut p = row();
    p[3].radius_m = 0.0;
    let rule = invalid(
        LammpsBed::new(config(), &p, &WallFrame::fixed()),
        "particles[3].radius_m",
    );
    assert!(rule.contains("> 0"), "{rule}");
}

#[test]
fn non_finite_position_is_an_error() {
    let mut p = row();
    p[7].position_m[1] = f64::NAN;
    invalid(
        LammpsBed::new(config(), &p, &WallFrame::fixed()),
        "particles[7].position_m[1]",
    );
    let mut p = row();
    p[0].position_m[0] = f64::INFINITY;
    invalid(
        LammpsBed::new(config(), &p, &WallFrame::fixed()),
        "particles[0].position_m[0]",
    );
}

#[test]
fn non_positive_time_step_is_an_error() {
    for dt in [0.0, -1e-5, f64::NAN] {
        let c = LammpsBedConfig {
            time_step_s: dt,
            ..config()
        };
        invalid(
            LammpsBed::new(c, &row(), &WallFrame::fixed()),
            "time_step_s",
        );
    }
}

#[test]
fn other_bad_configuration_is_an_error() {
    let c = LammpsBedConfig {
        y_max_m: -1.0,
        ..config()
    };
    invalid(LammpsBed::new(c, &row(), &WallFrame::fixed()), "y_max_m");
    let mut c = config();
    c.law.restitution = 1.5;
    invalid(
        LammpsBed::new(c, &row(), &WallFrame::fixed()),
        "law.restitution",
    );
    let c = LammpsBedConfig {
        period_x_m: 0.02,
        ..config()
    };
    invalid(LammpsBed::new(c, &row(), &WallFrame::fixed()), "period_x_m");
    invalid(
        LammpsBed::new(config(), &[], &WallFrame::fixed()),
        "particles",
    );
    let mut p = row();
    p[2].position_m[1] = 0.5;
    invalid(
        LammpsBed::new(config(), &p, &WallFrame::fixed()),
        "particles[2].position_m[1]",
    );
    let floor = WallFrame {
        angular_velocity_rad_s: f64::NAN,
        ..WallFrame::fixed()
    };
    invalid(
        LammpsBed::new(config(), &row(), &floor),
        "floor.angular_velocity_rad_s",
    );
}

#[cfg(not(feature = "lammps"))]
#[test]
fn without_the_feature_new_says_so() {
    let err = LammpsBed::new(config(), &row(), &WallFrame::fixed()).unwrap_err();
    assert!(matches!(err, LammpsError::NotBuilt));
    assert_eq!(
        err.to_string(),
        "built without the `lammps` feature (needs Debian's liblammps-dev; build with --features lammps)"
    );
    assert_eq!(vibrodyn_lammps::lammps_has_exceptions(), None);
}

#[cfg(feature = "lammps")]
#[test]
fn bad_advance_is_an_error_and_the_bed_stays_usable() {
    let mut bed = LammpsBed::new(config(), &row(), &WallFrame::fixed()).expect("new");
    let e = bed.advance(0.0, &WallFrame::fixed()).unwrap_err();
    assert!(
        matches!(&e, LammpsError::Invalid { parameter, .. } if parameter == "until_time_s"),
        "{e}"
    );
    let e = bed.advance(f64::NAN, &WallFrame::fixed()).unwrap_err();
    assert!(matches!(e, LammpsError::Invalid { .. }), "{e}");
    let nan_floor = WallFrame {
        origin_m: [0.0, f64::NAN],
        ..WallFrame::fixed()
    };
    let e = bed.advance(1e-3, &nan_floor).unwrap_err();
    assert!(
        matches!(&e, LammpsError::Invalid { parameter, .. } if parameter == "floor.origin_m[1]"),
        "{e}"
    );
    // Still usable: 100 steps, the row sits on the floor and carries its weight.
    let load = bed.advance(1e-3, &WallFrame::fixed()).expect("advance");
    assert_eq!(load.steps, 100);
    assert_eq!(bed.steps(), 100);
    assert!(load.mean.force_n[1] < 0.0, "{load:?}");
}

#[cfg(feature = "lammps")]
#[test]
fn several_beds_live_in_one_process() {
    // Two beds at once (and the other tests of this binary in parallel threads).
    let mut a = LammpsBed::new(config(), &row(), &WallFrame::fixed()).expect("a");
    let mut b = LammpsBed::new(config(), &row(), &WallFrame::fixed()).expect("b");
    assert_eq!(a.world_size().expect("size"), 1);
    assert_eq!(a.world_rank().expect("rank"), 0);
    assert_eq!(a.lammps_version(), 20210929);
    println!(
        "LAMMPS built with exceptions: {:?}",
        vibrodyn_lammps::lammps_has_exceptions()
    );
    // Settle both for 0.05 s; the mean floor force of the last interval ~ the weight.
    let mut last = (None, None);
    for k in 1..=50 {
        let t = k as f64 * 1e-3;
        last = (
            Some(a.advance(t, &WallFrame::fixed()).expect("a advance")),
            Some(b.advance(t, &WallFrame::fixed()).expect("b advance")),
        );
    }
    let weight = a.total_mass_kg() * 9.81;
    let (la, lb) = (last.0.unwrap(), last.1.unwrap());
    assert_eq!(la, lb, "identical beds give identical loads");
    assert!(
        (-la.mean.force_n[1] - weight).abs() < 0.02 * weight,
        "{la:?} vs weight {weight}"
    );
    // Moment about the frame origin of the weight of the row: x_com × (−m g) on the floor.
    let com = a.centre_of_mass_m().expect("com");
    let expected = -com[0] * weight;
    assert!(
        (la.mean.torque_n_m - expected).abs() < 0.02 * expected.abs(),
        "moment {} vs {expected}",
        la.mean.torque_n_m
    );
    drop(a);
    drop(b);
    // And a new one after both are gone.
    let c = LammpsBed::new(config(), &row(), &WallFrame::fixed()).expect("c");
    assert_eq!(c.len(), 20);
    let (ke, erot) = c.kinetic_energy_j().expect("ke");
    assert!(ke >= 0.0 && erot >= 0.0);
}

#[cfg(feature = "lammps")]
#[test]
fn tilted_rotating_floor_carries_the_rolling_row() {
    // The floor frame tilted by 0.02 rad and turning slowly; the row starts 0.1 mm above it.
    let floor = |t: f64| WallFrame {
        origin_m: [0.0, -0.001],
        angle_rad: 0.02 + 0.1 * t,
        velocity_m_s: [0.0, 0.0],
        angular_velocity_rad_s: 0.1,
    };
    let th = 0.02f64;
    let mut particles = row();
    for p in &mut particles {
        p.position_m[1] = -0.001 + p.position_m[0] * th.tan() + p.radius_m / th.cos() + 1e-4;
    }
    let mut bed = LammpsBed::new(config(), &particles, &floor(0.0)).expect("new");
    let (mut fx, mut fy) = (0.0, 0.0);
    for k in 0..100 {
        let t0 = k as f64 * 1e-3;
        let load = bed.advance(t0 + 1e-3, &floor(t0)).expect("advance");
        assert!(load.mean.torque_n_m.is_finite());
        if k >= 50 {
            fx += load.mean.force_n[0] / 50.0;
            fy += load.mean.force_n[1] / 50.0;
        }
    }
    // Spheres rolling down a slope θ: the floor carries m g (1 − 5/7 sin²θ) vertically and
    // is pushed uphill (+x, the reaction to the row accelerating downhill) by 5/7 m g sin θ cos θ.
    let weight = bed.total_mass_kg() * 9.81;
    let th: f64 = 0.02 + 0.1 * 0.075; // mid-window angle
    let (ex, ey) = (
        5.0 / 7.0 * weight * th.sin() * th.cos(),
        -weight * (1.0 - 5.0 / 7.0 * th.sin().powi(2)),
    );
    println!("tilted floor: F = ({fx:.5}, {fy:.5}) N, rolling estimate ({ex:.5}, {ey:.5}) N");
    assert!((fy - ey).abs() < 0.03 * weight, "F_y {fy} vs {ey}");
    assert!((fx - ex).abs() < 0.3 * ex.abs(), "F_x {fx} vs {ex}");
}
