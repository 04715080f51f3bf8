//! Does a steady state settle sooner from its neighbour's settled state than from the linear
//! start? The loaded feeder (800 kg of columns, K = 1.4 by the linear rule, RK4 at 1.25e-5 s) is
//! settled at 104.6 rad/s from the linear start, then at two other supply speeds both from the
//! linear start and from that settled state, with and without the settling damper; each line
//! gives the simulated time to the steady state, the damped part and the force.
//!
//! `cargo run --release -p vibrodyn-benches --example warm_start`

use vibrodyn_analysis::{run_point, Settings, SteadyState, SteadyStateOptions};
use vibrodyn_description::MachineDescription;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/feeder_frahm.toml");
    let machine = MachineDescription::from_path(path)?;
    let cold = SteadyStateOptions {
        scheme: "rk4:step_s=1.25e-5".into(),
        ..Default::default()
    };
    let at = |w: f64| Settings {
        synchronous_speed_rad_s: Some(w),
        feed_mass_kg: Some(800.0),
        throw: Some(1.4),
        throw_linear: true,
        ..Default::default()
    };
    let line = |what: &str, w: f64, r: &SteadyState| {
        println!(
            "{what:<24} {w:>7.2} rad/s: {:>6.2} s simulated ({:.2} s damped), {:.3} N, converged {}",
            r.simulated_s, r.damped_s, r.foundation_force_n, r.converged
        );
    };
    let first = run_point(&machine, path, &at(104.6), &cold)?;
    line("linear start", 104.6, &first);
    for w in [104.65, 105.5] {
        line(
            "linear start",
            w,
            &run_point(&machine, path, &at(w), &cold)?,
        );
        for damp in [true, false] {
            let warm = SteadyStateOptions {
                start: first.final_state.clone(),
                damp_slow_modes: damp,
                ..cold.clone()
            };
            let what = if damp {
                "from 104.6, damped"
            } else {
                "from 104.6, plain"
            };
            line(what, w, &run_point(&machine, path, &at(w), &warm)?);
        }
    }
    Ok(())
}
