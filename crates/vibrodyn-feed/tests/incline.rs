//! Friction (eq. 8) through the column model: a layer on a surface inclined by `theta` sticks for
//! `tan(theta) < mu` and slides with `g (sin(theta) - mu cos(theta))` otherwise. The column model
//! assumes a nearly horizontal working surface (its normal coordinate is vertical, as in eq. 9),
//! so the incline is made by tilting gravity instead of the surface: the same mechanics.

mod common;

use common::contact;
use vibrodyn_contact::{ContactParameters, HuntCrossley, RegularisedCoulomb};

const G: f64 = 9.81;
const MU: f64 = 0.4;

/// The paper's eq. (7) normal law, or a Hunt–Crossley one without a hysteresis band (so that
/// the normal force at rest is steady and the creep of the regularised law is measured alone).
fn law(hysteretic: bool, v_eps: f64) -> ContactParameters {
    if hysteretic {
        contact(1e10, Some((MU, v_eps)))
    } else {
        ContactParameters::new(
            HuntCrossley::new(1e10, 1.5, 5.0).unwrap(),
            RegularisedCoulomb::new(MU, v_eps).unwrap(),
        )
        .unwrap()
    }
}

/// Final position along the surface after `t_end` from rest, and the mean velocity over the last
/// 0.1 s.
fn slide(theta: f64, v_eps: f64, t_end: f64, hysteretic: bool) -> (f64, f64) {
    // Inside the band the friction is a dashpot of rate mu g cos(theta) / v_eps: keep RK4 stable.
    let rate = MU * G * theta.cos() / v_eps;
    let step = (0.5 / rate).min(1e-5);
    common::slide(
        theta,
        G,
        law(hysteretic, v_eps),
        &format!("rk4:step_s={step:e}"),
        t_end,
    )
}

#[test]
fn slides_with_coulomb_deceleration_above_the_friction_angle() {
    for theta_deg in [25.0f64, 35.0, 50.0] {
        let theta = theta_deg.to_radians();
        let t = 0.5;
        let (x, v) = slide(theta, 1e-4, t, true);
        let a = G * (theta.sin() - MU * theta.cos());
        // Mean velocity over [t - 0.1, t]; the regularisation band is crossed in v_eps / a.
        let v_mean = a * (t - 0.05);
        assert!(
            (v - v_mean).abs() < 1e-3 * v_mean,
            "theta {theta_deg}: v {v} vs {v_mean}"
        );
        assert!(
            (x - 0.5 * a * t * t).abs() < 1e-3 * 0.5 * a * t * t,
            "theta {theta_deg}: x {x}"
        );
    }
}

#[test]
fn sticks_below_the_friction_angle_and_the_creep_vanishes_with_the_regularisation() {
    let theta = 15f64.to_radians();
    assert!(theta.tan() < MU);
    let mut creep = Vec::new();
    for v_eps in [1e-3, 1e-4, 1e-5] {
        let (_, v) = slide(theta, v_eps, 0.3, false);
        // Inside the band the law is viscous: the layer creeps at v_eps tan(theta) / mu.
        let predicted = v_eps * theta.tan() / MU;
        assert!(
            (v - predicted).abs() < 1e-3 * predicted,
            "v_eps {v_eps}: creep {v} vs {predicted}"
        );
        creep.push(v);
    }
    assert!(
        creep[0] > 9.0 * creep[1] && creep[1] > 9.0 * creep[2],
        "creep {creep:?}"
    );
}
