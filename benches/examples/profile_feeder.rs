//! Integrates the loaded feeder for a short time (a workload for `valgrind --tool=callgrind` or
//! `perf`): `cargo run --release -p vibrodyn-benches --example profile_feeder -- [seconds] [scheme]`.

use vibrodyn_analysis::linear_start;
use vibrodyn_description::MachineDescription;
use vibrodyn_feed::{build_machine, FedMachine};
use vibrodyn_integrate::{integrate, NoObserver, Scheme, State};

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seconds: f64 = args
        .first()
        .map_or(Ok(0.2), |s| s.parse())
        .map_err(|e| format!("seconds: {e}"))?;
    let scheme: Scheme = args
        .get(1)
        .map_or("rk4:step_s=2.5e-5", |s| s.as_str())
        .parse()
        .map_err(|e| format!("{e}"))?;
    let machine = MachineDescription::from_path(vibrodyn_benches::feeder::default_feeder_path())
        .map_err(|e| e.to_string())?;
    let (model, columns) = build_machine(&machine).map_err(|e| e.to_string())?;
    let start = linear_start(&machine, 106.0).map_err(|e| e.to_string())?;
    let (qm, vm) = start.state_for(&model, 0.0);
    let mut system = FedMachine::new(&model);
    for (host, c) in columns {
        system = system.with_feed(&host, Box::new(c))?;
    }
    let (q, v) = system.initial_state(&qm, &vm);
    let mut state = State::new(q, v);
    let out = integrate(
        &mut system,
        &scheme,
        0.0,
        seconds,
        &mut state,
        &mut NoObserver,
    )
    .map_err(|e| e.to_string())?;
    println!("{:?}", out.stats);
    Ok(())
}
