//! The machine's own scheme (`vibrodyn_build::MACHINE_SCHEME`, what the command line runs a
//! machine with no feed of dynamics of its own with) is converged in the steady state: the
//! paper's feeder without feed, and with 800 kg as an added mass, settle to the foundation force
//! of RK4 at an eighth of its step.

use vibrodyn_analysis::{steady_state, SteadyStateOptions};
use vibrodyn_build::{CompiledMachine, MACHINE_SCHEME};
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

#[test]
fn the_machine_scheme_settles_to_the_converged_force() {
    let path = format!(
        "{}/../../examples/fig5/feeder_no_feed.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let alone = MachineDescription::from_path(&path).unwrap();
    let mut loaded = alone.clone();
    loaded.feeds.push(FeedDescription {
        model: "added_mass".into(),
        name: "feed".into(),
        host: "trough".into(),
        mass_kg: 800.0,
        parameters: Default::default(),
    });
    let fine = format!(
        "rk4:step_s={:e}",
        MACHINE_SCHEME
            .parse::<vibrodyn_integrate::Scheme>()
            .unwrap()
            .step_s()
            .unwrap()
            / 8.0
    );
    for d in [alone, loaded] {
        let machine = CompiledMachine::compile(&d, &path).unwrap();
        let coarse = settled_force_n(&machine, MACHINE_SCHEME);
        let reference = settled_force_n(&machine, &fine);
        let difference = (coarse / reference - 1.0).abs();
        assert!(
            difference < TOLERANCE,
            "{} feeds: {coarse} N at {MACHINE_SCHEME} against {reference} N at {fine}",
            d.feeds.len()
        );
    }
}
