//! The machine's own scheme (what the command line runs a machine with no feed of dynamics of
//! its own with, `vibrodyn_build::advise_scheme_up_to`) is converged in the steady state: the
//! paper's feeder without feed, at three supply speeds across the trough's resonance and the
//! larger throw, and with 800 kg as an added mass, settle to the foundation force of RK4 at an
//! eighth of the advised step.

use vibrodyn_analysis::{steady_state, SteadyStateOptions};
use vibrodyn_build::{advise_scheme_up_to, CompiledMachine, Registry, MACHINE_SCHEME};
use vibrodyn_description::{FeedDescription, MachineDescription};

/// The largest relative force difference allowed: a tenth of the 1 % the sweeps are run at.
const TOLERANCE: f64 = 1e-3;

fn settled_force_n(machine: &CompiledMachine, scheme: &str) -> f64 {
    let options = SteadyStateOptions {
        scheme: scheme.into(),
        ..Default::default()
    };
    let result = steady_state(machine, &options).unwrap();
    assert!(result.converged, "{scheme}");
    result.foundation_force_n
}

/// RK4 at an eighth of the step of `scheme`.
fn eighth(scheme: &str) -> String {
    let h = scheme
        .parse::<vibrodyn_integrate::Scheme>()
        .unwrap()
        .step_s()
        .unwrap();
    format!("rk4:step_s={:e}", h / 8.0)
}

/// The advised scheme of `d` at the supply `omega_rad_s`, and its force against RK4 at an
/// eighth of its step, with the throw aimed at `throw` by the linear rule.
fn check(d: &MachineDescription, path: &str, omega_rad_s: f64, throw: f64) -> String {
    let advice = advise_scheme_up_to(d, Registry::standard(), Some(omega_rad_s)).scheme;
    let mut machine = CompiledMachine::compile(d, path).unwrap();
    machine.set_supply(omega_rad_s).unwrap();
    machine.aim_linear_throw(throw).unwrap();
    let coarse = settled_force_n(&machine, &advice);
    let fine = eighth(&advice);
    let reference = settled_force_n(&machine, &fine);
    let difference = (coarse / reference - 1.0).abs();
    assert!(
        difference < TOLERANCE,
        "{} feeds at {omega_rad_s} rad/s, K {throw}: {coarse} N at {advice} against \
         {reference} N at {fine}",
        d.feeds.len()
    );
    advice
}

#[test]
fn the_machine_scheme_settles_to_the_converged_force() {
    let path = format!(
        "{}/../../examples/fig5/feeder_no_feed.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let alone = MachineDescription::from_path(&path).unwrap();
    for omega in [90.0, 104.0, 125.0] {
        let advice = check(&alone, &path, omega, 2.2);
        assert_ne!(
            advice, MACHINE_SCHEME,
            "the machine's own step is the longer one"
        );
    }
    let mut loaded = alone.clone();
    loaded.feeds.push(FeedDescription {
        model: "added_mass".into(),
        name: "feed".into(),
        host: "trough".into(),
        mass_kg: 800.0,
        parameters: Default::default(),
    });
    assert_ne!(check(&loaded, &path, 104.0, 2.2), MACHINE_SCHEME);
}
