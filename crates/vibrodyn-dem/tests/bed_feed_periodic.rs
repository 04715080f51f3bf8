//! A periodic particle bed as a feed: the load on the host does not depend on which periodic
//! image of a particle the integrator carries (material transported metres along the trough
//! keeps its moment arm about the trough), the settled bed starts inside the trough's extent,
//! and the centre of mass follows the integrated (unwrapped) positions.

mod common;

use vibrodyn_dem::{ParticleBedFeed, Trough};
use vibrodyn_feed::{FeedModel, HostState};

const G: [f64; 2] = [0.0, -9.81];

fn feed() -> (ParticleBedFeed, Trough) {
    common::periodic_trough_bed(0.1, false)
}

#[test]
fn the_settled_periodic_bed_starts_inside_the_extent() {
    let (f, t) = feed();
    for x in f.settled_positions().iter().step_by(3) {
        assert!(*x >= t.x_min_m && *x < t.x_max_m, "x = {x}");
    }
}

#[test]
fn the_host_load_does_not_depend_on_the_periodic_image() {
    let (mut f, t) = feed();
    let host = HostState {
        position_m: [0.3, -0.01],
        angle_rad: 0.0,
        velocity_m_s: [0.05, 0.1],
        angular_velocity_rad_s: 0.02,
    };
    let (q, v) = f.initial_state(&host, G);
    let n = q.len();
    let mut a0 = vec![0.0; n];
    let load0 = f.evaluate(0.0, &host, G, &q, &v, &mut a0);
    // Every third particle carried 1, 2, ... periods downstream, as transport would.
    let period = t.length_m();
    let mut moved = q.clone();
    for (k, x) in moved.iter_mut().step_by(3).enumerate() {
        if k % 3 == 0 {
            *x += period * (1 + k % 7) as f64;
        }
    }
    let mut a1 = vec![0.0; n];
    let load1 = f.evaluate(0.0, &host, G, &moved, &v, &mut a1);
    let weight = f.mass_kg() * 9.81;
    for i in 0..2 {
        assert!(
            (load1.force_n[i] - load0.force_n[i]).abs() < 1e-9 * weight,
            "{load0:?} {load1:?}"
        );
    }
    // The moment of the weight about the host scales with the half-length: compare with it.
    assert!(
        (load1.torque_n_m - load0.torque_n_m).abs() < 1e-9 * weight * period,
        "{load0:?} {load1:?}"
    );
    // The images differ from the originals by the rounding of x +- whole periods, so the
    // contact forces agree to rounding relative to the largest acceleration in the bed.
    let scale = a0.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (x, y) in a0.iter().zip(&a1) {
        assert!((x - y).abs() <= 1e-9 * scale, "{x} {y} (largest {scale})");
    }
    // The centre of mass is that of the integrated positions: it moved downstream.
    let c0 = f.centre_of_mass(&q).unwrap();
    let c1 = f.centre_of_mass(&moved).unwrap();
    assert!(c1[0] - c0[0] > 0.5 * period, "{c0:?} {c1:?}");
    assert_eq!(c0[1], c1[1]);
}
