//! Integrates the loaded feeder for a short time (a workload for `valgrind --tool=callgrind` or
//! `perf`): `cargo run --release -p vibrodyn-benches --example profile_feeder -- [seconds]
//! [scheme] [alone]`; `alone` runs the machine without its feed.

use vibrodyn_build::CompiledMachine;
use vibrodyn_description::MachineDescription;
use vibrodyn_integrate::{integrate, NoObserver, Scheme};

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
    let path = vibrodyn_benches::feeder::default_feeder_path();
    let mut description = MachineDescription::from_path(&path).map_err(|e| e.to_string())?;
    match args.get(2).map(String::as_str) {
        None => {}
        Some("alone") => description.feeds.clear(),
        Some(other) => return Err(format!("third argument: expected `alone`, got `{other}`")),
    }
    let machine = CompiledMachine::compile(&description, &path.display().to_string())
        .map_err(|e| e.to_string())?;
    let (mut system, mut state) = machine.start_at(106.0).map_err(|e| e.to_string())?;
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
