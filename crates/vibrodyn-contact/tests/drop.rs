//! Drop tests: a mass hits a rigid surface at v0 (no gravity during contact) and we measure the
//! rebound/impact velocity ratio, the peak overlap and the contact duration.

mod common;

use common::rk4_step;
use vibrodyn_contact::analytic;
use vibrodyn_contact::normal::hunt_crossley_restitution;
use vibrodyn_contact::{
    DampingRelation, HertzStajerman, HuntCrossley, LinearSpringDashpot, NormalContactLaw,
    NormalState,
};

struct Impact {
    ratio: f64,
    max_overlap: f64,
    duration: f64,
}

/// Integrate `m δ'' = −F(δ, δ')` from δ = 0, δ' = v0 until the contact opens.
/// `t_scale` is the expected contact duration; 20 000 RK4 steps per `t_scale`.
fn impact(law: &impl NormalContactLaw, mass: f64, v0: f64, t_scale: f64) -> Impact {
    let dt = t_scale / 20_000.0;
    let mut state = NormalState::default();
    let (mut d, mut v, mut t) = (0.0f64, v0, 0.0f64);
    let mut peak = 0.0f64;
    for _ in 0..2_000_000 {
        (d, v) = rk4_step(d, v, dt, |d, v| {
            -law.force(d, v, &mut NormalState::default()) / mass
        });
        t += dt;
        law.force(d, v, &mut state); // commit the per-contact memory once per step
        peak = peak.max(state.max_overlap);
        if d <= 0.0 {
            break;
        }
    }
    assert!(d <= 0.0, "contact did not open");
    Impact {
        ratio: -v / v0,
        max_overlap: peak,
        duration: t,
    }
}

#[test]
fn hertz_stajerman_restitution_is_exactly_r() {
    let (mass, v0, k) = (0.05, 0.4, 2.0e6);
    for p in [1.0, 1.5] {
        for r in [0.13, 0.5, 0.9] {
            let law = HertzStajerman::new(k, p, r).unwrap();
            let tc = law.contact_time(mass, v0);
            let out = impact(&law, mass, v0, tc);
            let err = (out.ratio - r).abs() / r;
            println!(
                "p={p} R={r}: ratio={:.6} (rel err {err:.2e}), peak {:.4e} vs {:.4e}, t_c {:.4e} vs {:.4e}",
                out.ratio,
                out.max_overlap,
                law.max_overlap(mass, v0),
                out.duration,
                tc
            );
            assert!(err < 0.01, "p={p} R={r}: ratio {}", out.ratio);
            let peak_err = (out.max_overlap / law.max_overlap(mass, v0) - 1.0).abs();
            assert!(peak_err < 1e-3, "peak overlap off by {peak_err}");
            assert!((out.duration / tc - 1.0).abs() < 2e-3, "contact time");
        }
    }
}

/// The regularised branch switch (`rate_regularisation_m_per_s`) keeps the restitution of
/// impacts much faster than `v_r`: within 1 % at `v0 / v_r` of 100 and more, converging as
/// `v_r / v0` shrinks.
#[test]
fn regularised_hertz_stajerman_keeps_r_for_fast_impacts() {
    let (mass, k) = (40.0, 1.0e10);
    for r in [0.13, 0.5, 0.9] {
        let mut errors = Vec::new();
        for v0 in [0.1, 0.4, 1.6] {
            let law = HertzStajerman::new(k, 1.5, r)
                .unwrap()
                .with_rate_regularisation(1e-3)
                .unwrap();
            let tc = law.contact_time(mass, v0);
            let out = impact(&law, mass, v0, 3.0 * tc);
            let err = (out.ratio - r).abs() / r;
            println!("R={r} v0={v0}: ratio {:.6} (rel err {err:.2e})", out.ratio);
            assert!(err < 0.01, "R={r} v0={v0}: ratio {}", out.ratio);
            errors.push(err);
        }
        assert!(errors[0] > errors[2], "R={r}: errors {errors:?}");
    }
}

#[test]
fn elastic_hertz_contact_time() {
    let (mass, v0, k) = (0.2, 1.0, 5.0e7);
    let law = HertzStajerman::new(k, 1.5, 1.0).unwrap();
    let tc = analytic::elastic_contact_time(mass, v0, k, 1.5);
    let out = impact(&law, mass, v0, tc);
    assert!((out.ratio - 1.0).abs() < 1e-6);
    assert!((out.duration / tc - 1.0).abs() < 1e-3);
    // Classic 2.9432 δmax / v0.
    let dmax = analytic::max_overlap(mass, v0, k, 1.5);
    assert!((tc / (dmax / v0) - 2.9432).abs() < 1e-3);
}

#[test]
fn linear_spring_dashpot_gives_its_restitution() {
    let (mass, v0, k) = (0.1f64, 0.5, 1.0e5);
    // Undamped half period; the damped (and clamped) contacts are of this order.
    let t_half = std::f64::consts::PI * (mass / k).sqrt();
    for e in [0.13, 0.5, 0.9] {
        // Exact with the no-attraction clamp.
        let law = LinearSpringDashpot::from_restitution_no_attraction(k, e, mass).unwrap();
        let out = impact(&law, mass, v0, t_half);
        println!("clamp-exact e={e}: ratio {:.6}", out.ratio);
        assert!((out.ratio - e).abs() / e < 0.01);
        // Textbook damping: the clamped law rebounds at the predicted, higher, ratio.
        let law = LinearSpringDashpot::from_restitution(k, e, mass).unwrap();
        let out = impact(&law, mass, v0, t_half);
        let predicted = law.restitution(mass);
        println!(
            "textbook e={e}: ratio {:.6}, predicted {predicted:.6}",
            out.ratio
        );
        assert!((out.ratio - predicted).abs() / predicted < 0.01);
        assert!(out.ratio > e);
    }
}

#[test]
fn hunt_crossley_restitution_relations() {
    let (mass, v0, k, p) = (0.05, 0.4, 2.0e6, 1.5);
    let tc = analytic::elastic_contact_time(mass, v0, k, p);
    // (relation, e, tolerance on |e_measured − e| / e). Closed-form relations are
    // approximations; tolerances below are what they actually achieve (see printout).
    let cases = [
        (DampingRelation::Numerical, 0.13, 0.01),
        (DampingRelation::Numerical, 0.5, 0.01),
        (DampingRelation::Numerical, 0.9, 0.01),
        (DampingRelation::Flores, 0.5, 0.10),
        (DampingRelation::Flores, 0.9, 0.02),
        (DampingRelation::LankaraniNikravesh, 0.9, 0.02),
        (DampingRelation::HuntCrossley, 0.9, 0.05),
    ];
    for (relation, e, tol) in cases {
        let law = HuntCrossley::from_restitution(k, p, e, v0, relation).unwrap();
        let out = impact(&law, mass, v0, tc * 2.0);
        let err = (out.ratio - e).abs() / e;
        println!(
            "{relation:?} e={e}: ratio {:.5} (rel err {err:.3})",
            out.ratio
        );
        assert!(err < tol, "{relation:?} e={e}: got {}", out.ratio);
        // The dimensionless helper agrees with the dimensional simulation.
        let predicted = hunt_crossley_restitution(1.5 * law.damping * v0, p);
        assert!((out.ratio - predicted).abs() < 2e-3);
    }
}
