//! Integrates the loaded feeder for a short time (a workload for `valgrind --tool=callgrind` or
//! `perf`): `cargo run --release -p vibrodyn-benches --example profile_feeder -- [seconds]
//! [scheme] [alone | MODEL.toml]`, printing the integrator's counts and a fingerprint of the final
//! state's bits; `alone` runs the machine without its feed, a path runs that
//! machine description instead of the paper's loaded feeder (e.g.
//! `examples/feeder_frahm_polygon_bed.toml`; give its bed a `checkpoint_path` to settle it once).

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
    let (path, alone) = match args.get(2).map(String::as_str) {
        None => (vibrodyn_benches::feeder::default_feeder_path(), false),
        Some("alone") => (vibrodyn_benches::feeder::default_feeder_path(), true),
        Some(model) if model.ends_with(".toml") => (model.into(), false),
        Some(other) => {
            return Err(format!(
                "third argument: expected `alone` or a machine description (.toml), got `{other}`"
            ))
        }
    };
    let mut description = MachineDescription::from_path(&path).map_err(|e| e.to_string())?;
    if alone {
        description.feeds.clear();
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
    // A fingerprint of the final state's bits: equal fingerprints mean a change of the code left
    // the trajectory identical to the bit.
    let fingerprint = state
        .q
        .iter()
        .chain(&state.v)
        .fold(0xcbf2_9ce4_8422_2325_u64, |h, x| {
            (h ^ x.to_bits()).wrapping_mul(0x0000_0100_0000_01b3)
        });
    println!("final state fingerprint {fingerprint:016x}");
    Ok(())
}
