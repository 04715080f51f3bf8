//! The splitting scheme `split_rk4` on the column model: the stiff rate-dependent forces
//! (the branch switch of eq. 7 and regularised friction) solved implicitly per column, the rest
//! by RK4. Its step does not depend on the regularisation, it agrees with a fine RK4 run, and
//! the implicit part passes momentum between feed and host exactly.

mod common;

use common::{column, run, trough};
use std::ops::ControlFlow;
use vibrodyn_contact::{ContactParameters, HertzStajerman, RegularisedCoulomb};
use vibrodyn_integrate::{integrate, IntegrationError, NoObserver, Scheme, State};
use vibrodyn_mbs::FedMachine;
use vibrodyn_mbs::{BodySpec, JointSpec, ModelBuilder};

const G: f64 = 9.81;
const MU: f64 = 0.4;

/// Eq. (7) with its branch switch regularised over `v_r`, friction regularised over `v_eps`.
fn law(v_r: f64, v_eps: f64) -> ContactParameters {
    ContactParameters::new(
        HertzStajerman::new(1e10, 1.5, 0.13)
            .unwrap()
            .with_rate_regularisation(v_r)
            .unwrap(),
        RegularisedCoulomb::new(MU, v_eps).unwrap(),
    )
    .unwrap()
}

/// A 5 kg layer on a fixed trough under gravity tilted by `theta`: position and mean velocity
/// over the last 0.1 s of `t_end`.
fn slide(theta: f64, v_eps: f64, scheme: &str, t_end: f64) -> (f64, f64) {
    common::slide(theta, G, law(1e-3, v_eps), scheme, t_end)
}

/// With friction regularised over 1e-5 m/s the band is a dashpot of rate 3.5e5 1/s, which
/// limits explicit steps to a few microseconds; the split scheme at 1e-4 s slides with the
/// Coulomb deceleration above the friction angle and sticks below it.
#[test]
fn friction_follows_coulomb_at_a_step_far_beyond_the_explicit_limit() {
    let v_eps = 1e-5;
    let rate = MU * G / v_eps;
    let step = 1e-4;
    assert!(rate * step > 30.0, "the test must be stiff for the step");
    let theta = 35f64.to_radians();
    let t = 0.5;
    let (x, v) = slide(theta, v_eps, &format!("split_rk4:step_s={step:e}"), t);
    let a = G * (theta.sin() - MU * theta.cos());
    let v_mean = a * (t - 0.05);
    assert!((v - v_mean).abs() < 1e-3 * v_mean, "v {v} vs {v_mean}");
    assert!(
        (x - 0.5 * a * t * t).abs() < 1e-3 * 0.5 * a * t * t,
        "x {x}"
    );
    // Below the friction angle: stuck, creeping at the regularised law's own creep
    // `v_eps tan(theta) / mu` (as RK4 does at the steps that resolve the band, tests/incline.rs).
    // This needs the carried estimate: without it each RK4 part would let the drive act for a
    // whole step before the relaxation stops the layer again, a drift of `g sin(theta) h / 2`,
    // 19 times the creep here.
    let theta = 15f64.to_radians();
    let (_, v) = slide(theta, v_eps, &format!("split_rk4:step_s={step:e}"), 0.3);
    let creep = v_eps * theta.tan() / MU;
    assert!(
        (v - creep).abs() < 1e-3 * creep,
        "creep {v} m/s, the law's {creep} m/s"
    );
}

/// Four layers on a trough shaken along 30 degrees at K = 2.2 (they fly, land and slide): after
/// 0.4 s the layers' positions agree with RK4 at 2e-6 s, and better at half the step.
#[test]
fn a_shaken_column_agrees_with_a_fine_rk4_run() {
    let w = 100.0;
    let d = [30f64.to_radians().cos(), 30f64.to_radians().sin()];
    let amplitude = 2.2 * G / (w * w) / d[1];
    let model = trough([0.0, -G], Some((d, amplitude, w)));
    let final_state = |scheme: &str| -> Vec<f64> {
        let mut system = FedMachine::new(&model)
            .with_feed("trough", Box::new(column(vec![40.0; 4], law(1e-3, 1e-3))))
            .unwrap();
        let mut last = Vec::new();
        run(&mut system, scheme, 0.4, |_, q, _| {
            last = q.to_vec();
            ControlFlow::Continue(())
        });
        last
    };
    let reference = final_state("rk4:step_s=2e-6");
    let spread = |q: &[f64]| -> f64 {
        // Largest difference of a layer coordinate from the reference, m.
        q.iter()
            .zip(&reference)
            .skip(1)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let coarse = spread(&final_state("split_rk4:step_s=1e-4"));
    let fine = spread(&final_state("split_rk4:step_s=5e-5"));
    // The layers travel about 0.14 m over the run. The landings make the positions converge at
    // first order, for RK4 as for the split scheme (docs/integrators.md): 1.2e-3 m and 7.2e-4 m
    // when this test was written, RK4 at the same steps 1.5e-3 m and 7.3e-4 m.
    assert!(coarse < 1.5e-3, "split_rk4 at 1e-4 s is {coarse:e} m off");
    assert!(
        fine < 0.75 * coarse,
        "half the step: {fine:e} m against {coarse:e} m"
    );
}

/// A trough free to slide horizontally (no spring) carrying a column whose layers slide on it:
/// friction is internal, so the horizontal momentum of trough and feed stays what it was, to
/// rounding, through the implicit solves and their impulses on the host.
#[test]
fn the_implicit_solve_passes_momentum_to_the_host_exactly() {
    let model = ModelBuilder::new()
        .gravity([0.0, -G])
        .body(
            BodySpec::new("trough", 100.0, JointSpec::prismatic("ground", [1.0, 0.0]))
                .inertia(10.0),
        )
        .compile()
        .unwrap();
    let masses = vec![10.0, 10.0];
    let mut system = FedMachine::new(&model)
        .with_feed("trough", Box::new(column(masses.clone(), law(1e-3, 1e-3))))
        .unwrap();
    let (q0, mut v0) = system.initial_state(&[0.0], &[0.0]);
    // The layers slide at 1 m/s and 0.5 m/s over a trough at rest.
    v0[1] = 1.0;
    v0[3] = 0.5;
    let momentum = |v: &[f64]| 100.0 * v[0] + masses[0] * v[1] + masses[1] * v[3];
    let before = momentum(&v0);
    let mut state = State::new(q0, v0);
    let scheme: Scheme = "split_rk4:step_s=1e-4".parse().unwrap();
    integrate(&mut system, &scheme, 0.0, 0.5, &mut state, &mut NoObserver).unwrap();
    let after = momentum(&state.v);
    assert!(
        (after - before).abs() < 1e-12 * before,
        "{before} -> {after}"
    );
    // The run did something: the layers stopped sliding on the trough.
    assert!((state.v[1] - state.v[0]).abs() < 1e-3, "{:?}", state.v);
}

/// A feed whose laws have no split is refused before any step, with the reason.
#[test]
fn laws_without_a_split_are_refused_by_name() {
    let model = trough([0.0, -G], None);
    let literal = ContactParameters::new(
        HertzStajerman::new(1e10, 1.5, 0.13).unwrap(),
        RegularisedCoulomb::new(MU, 1e-3).unwrap(),
    )
    .unwrap();
    let mut system = FedMachine::new(&model)
        .with_feed("trough", Box::new(column(vec![5.0], literal)))
        .unwrap();
    let (q0, v0) = system.initial_state(&[], &[]);
    let mut state = State::new(q0, v0);
    let scheme: Scheme = "split_rk4:step_s=1e-4".parse().unwrap();
    let err = integrate(&mut system, &scheme, 0.0, 0.1, &mut state, &mut NoObserver).unwrap_err();
    assert!(matches!(err, IntegrationError::Unsupported { .. }), "{err}");
    let text = err.to_string();
    assert!(
        text.contains("split_rk4") && text.contains("rate_regularisation_m_per_s"),
        "{text}"
    );
}

/// The estimate and the guessed pieces the column model carries between steps are cleared at
/// the start of every run: the same run twice on the same system gives the same bits.
#[test]
fn a_run_does_not_depend_on_the_systems_past() {
    let w = 100.0;
    let model = trough([0.0, -G], Some(([0.0, 1.0], 1.6 * G / (w * w), w)));
    let mut system = FedMachine::new(&model)
        .with_feed("trough", Box::new(column(vec![40.0; 3], law(1e-3, 1e-3))))
        .unwrap();
    let (q0, v0) = system.initial_state(&[], &[]);
    let scheme: Scheme = "split_rk4:step_s=2e-4".parse().unwrap();
    let mut ends = Vec::new();
    for _ in 0..2 {
        let mut state = State::new(q0.clone(), v0.clone());
        integrate(&mut system, &scheme, 0.0, 0.2, &mut state, &mut NoObserver).unwrap();
        ends.push(state);
    }
    let bits = |s: &State| -> Vec<u64> { s.q.iter().chain(&s.v).map(|x| x.to_bits()).collect() };
    assert_eq!(bits(&ends[0]), bits(&ends[1]));
    assert_ne!(ends[0].q, q0, "the run moved the layers");
}
