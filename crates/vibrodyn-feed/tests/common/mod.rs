//! Shared set-ups of the feed tests.
#![allow(dead_code)]

use std::ops::ControlFlow;
use vibrodyn_contact::{
    ContactParameters, Frictionless, HertzStajerman, RegularisedCoulomb, TangentialLaw,
};
use vibrodyn_feed::LayeredColumns;
use vibrodyn_integrate::{integrate, Scheme, SecondOrderSystem, State};
use vibrodyn_mbs::FedMachine;
use vibrodyn_mbs::{BodySpec, JointSpec, Model, ModelBuilder, TimeFunction};

/// A trough of 100 kg that is either fixed or moves harmonically along `direction`
/// (`x = A sin(w t) d`), with gravity `gravity`.
pub fn trough(gravity: [f64; 2], motion: Option<([f64; 2], f64, f64)>) -> Model {
    let joint = match motion {
        None => JointSpec::fixed("ground"),
        Some((d, a, w)) => JointSpec::prismatic_prescribed(
            "ground",
            d,
            TimeFunction::Harmonic {
                offset: 0.0,
                amplitude: a,
                omega: w,
                phase: 0.0,
            },
        ),
    };
    ModelBuilder::new()
        .gravity(gravity)
        .body(BodySpec::new("trough", 100.0, joint).inertia(10.0))
        .compile()
        .unwrap()
}

/// Hertz–Stajerman with the paper's R, optionally regularised Coulomb friction.
pub fn contact(k: f64, friction: Option<(f64, f64)>) -> ContactParameters {
    let tangential: TangentialLaw = match friction {
        Some((mu, v_eps)) => RegularisedCoulomb::new(mu, v_eps).unwrap().into(),
        None => Frictionless {}.into(),
    };
    ContactParameters::new(HertzStajerman::new(k, 1.5, 0.13).unwrap(), tangential).unwrap()
}

/// One column of `masses.len()` layers at the trough's centre.
pub fn column(masses: Vec<f64>, contact: ContactParameters) -> LayeredColumns {
    let layers = masses.len();
    LayeredColumns::new("feed", vec![0.0], 0.0, layers, masses, contact)
}

/// Runs `system` from its feed's initial state and calls `observe(t, q, v)` at every step.
pub fn run(
    system: &mut FedMachine,
    scheme: &str,
    t_end: f64,
    mut observe: impl FnMut(f64, &[f64], &[f64]) -> ControlFlow<()>,
) {
    let n = system.machine_dof();
    let (q0, v0) = system.initial_state(&vec![0.0; n], &vec![0.0; n]);
    let scheme: Scheme = scheme.parse().unwrap();
    let mut state = State::new(q0, v0);
    assert_eq!(state.q.len(), system.dof());
    integrate(
        system,
        &scheme,
        0.0,
        t_end,
        &mut state,
        &mut |t: f64, q: &[f64], v: &[f64]| observe(t, q, v),
    )
    .unwrap();
    assert!(system.last_error.is_none());
}

/// A layer of 5 kg on a fixed trough under gravity `g` tilted by `theta` (the incline), with
/// contact laws `contact`, integrated by `scheme` for `t_end` from rest: its final position
/// along the surface and its mean velocity over the last 0.1 s.
pub fn slide(
    theta: f64,
    g: f64,
    contact: ContactParameters,
    scheme: &str,
    t_end: f64,
) -> (f64, f64) {
    let model = trough([g * theta.sin(), -g * theta.cos()], None);
    let mut system = FedMachine::new(&model)
        .with_feed("trough", Box::new(column(vec![5.0], contact)))
        .unwrap();
    let (mut x_end, mut x_before) = (0.0, None);
    run(&mut system, scheme, t_end, |t, q, _| {
        if x_before.is_none() && t >= t_end - 0.1 {
            x_before = Some(q[0]);
        }
        x_end = q[0];
        ControlFlow::Continue(())
    });
    (x_end, (x_end - x_before.unwrap()) / 0.1)
}
