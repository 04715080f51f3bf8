//! Long-run energy behaviour on the Kepler problem, for the figure of `docs/integrators.md`.
//!
//! Planar Kepler problem `q'' = -q / |q|^3` (mu = 1), eccentricity [`ECCENTRICITY`], started at
//! periapsis, over `t = 0..`[`T_END`] (about 637 orbits). Every scheme gets the same work,
//! 4e5 acceleration evaluations: symplectic Euler and velocity Verlet take 4e5 steps of 0.01,
//! RK4 1e5 steps of 0.04. The curve of each scheme is the maximum of `|E - E0| / |E0|` over
//! windows of [`WINDOW`] time units (the envelope of the oscillating error).
//! `crates/vibrodyn-integrate/tests/suite/energy.rs` asserts the same behaviour.

use std::ops::ControlFlow;
use std::path::Path;
use vibrodyn_integrate::{integrate, Scheme, SecondOrderSystem, State};
use vibrodyn_plot::{LinePlot, Series};

/// Orbit eccentricity.
pub const ECCENTRICITY: f64 = 0.6;

/// End time (orbital period is `2 pi`).
pub const T_END: f64 = 4000.0;

/// Width of the windows over which the error envelope is taken.
pub const WINDOW: f64 = 10.0;

/// The runs of the figure: scheme name and number of steps over [`T_END`].
pub const RUNS: [(&str, u64); 3] = [
    ("symplectic_euler", 400_000),
    ("velocity_verlet", 400_000),
    ("rk4", 100_000),
];

/// The planar Kepler problem.
#[derive(Debug, Clone, Copy, Default)]
pub struct Kepler;

impl SecondOrderSystem for Kepler {
    fn dof(&self) -> usize {
        2
    }

    fn acceleration(&mut self, _t: f64, q: &[f64], _v: &[f64], a: &mut [f64]) {
        let r2 = q[0] * q[0] + q[1] * q[1];
        let r3 = r2 * r2.sqrt();
        a[0] = -q[0] / r3;
        a[1] = -q[1] / r3;
    }
}

/// Energy `|v|^2 / 2 - 1 / |q|`.
pub fn kepler_energy(q: &[f64], v: &[f64]) -> f64 {
    0.5 * (v[0] * v[0] + v[1] * v[1]) - 1.0 / (q[0] * q[0] + q[1] * q[1]).sqrt()
}

/// The envelope of one run: `(window end time, max |dE/E0| in the window)`.
#[derive(Debug, Clone, PartialEq)]
pub struct EnergyRun {
    /// Scheme name.
    pub scheme: String,
    /// Step size, s.
    pub step_s: f64,
    /// Window end times and maximum relative energy errors.
    pub envelope: Vec<(f64, f64)>,
}

/// Runs one scheme over [`T_END`] in `steps` steps and returns its error envelope.
pub fn run(scheme: &str, steps: u64) -> Result<EnergyRun, String> {
    let h = T_END / steps as f64;
    let parsed: Scheme = format!("{scheme}:step_s={h}")
        .parse()
        .map_err(|e| format!("{scheme}: {e}"))?;
    let q0 = vec![1.0 - ECCENTRICITY, 0.0];
    let v0 = vec![0.0, ((1.0 + ECCENTRICITY) / (1.0 - ECCENTRICITY)).sqrt()];
    let e0 = kepler_energy(&q0, &v0);
    let windows = (T_END / WINDOW).round() as usize;
    let mut envelope: Vec<(f64, f64)> = (1..=windows).map(|k| (k as f64 * WINDOW, 0.0)).collect();
    let mut obs = |t: f64, q: &[f64], v: &[f64]| {
        let de = ((kepler_energy(q, v) - e0) / e0).abs();
        let k = ((t / WINDOW) as usize).min(windows - 1);
        envelope[k].1 = envelope[k].1.max(de);
        ControlFlow::Continue(())
    };
    let mut state = State::new(q0, v0);
    integrate(&mut Kepler, &parsed, 0.0, T_END, &mut state, &mut obs)
        .map_err(|e| format!("{scheme}: {e}"))?;
    Ok(EnergyRun {
        scheme: scheme.to_string(),
        step_s: h,
        envelope,
    })
}

/// Runs [`RUNS`], and writes the figure to `plot` and the envelopes to `csv` (columns
/// `scheme,step_s,t,max_rel_energy_error`) where given. Returns a printable summary.
pub fn study(plot: Option<&Path>, csv: Option<&Path>) -> Result<String, String> {
    let runs: Vec<EnergyRun> = RUNS
        .iter()
        .map(|(s, n)| run(s, *n))
        .collect::<Result<_, _>>()?;
    let mut summary = format!(
        "Kepler e = {ECCENTRICITY}, t = 0..{T_END} (4e5 acceleration evaluations per scheme), max |dE/E0|:\n"
    );
    for r in &runs {
        let first = r.envelope.first().map(|p| p.1).unwrap_or(f64::NAN);
        let last = r.envelope.last().map(|p| p.1).unwrap_or(f64::NAN);
        let max = r.envelope.iter().map(|p| p.1).fold(0.0, f64::max);
        summary.push_str(&format!(
            "  {:<17} h = {:<5} first window {first:.3e}, last window {last:.3e}, max {max:.3e}\n",
            r.scheme, r.step_s
        ));
    }
    if let Some(path) = plot {
        let mut fig = LinePlot::new(
            format!("Kepler problem, e = {ECCENTRICITY}: energy error at equal work"),
            "time [orbital units; period 2 pi]",
            format!("max |E - E0| / |E0| over {WINDOW} time units [-]"),
        )
        .log_y(true);
        for r in &runs {
            fig = fig.series(Series::new(
                format!("{} (h = {})", r.scheme, r.step_s),
                r.envelope.clone(),
            ));
        }
        crate::work_precision::create_parent(path)?;
        fig.render_png(path, (1100, 700))
            .map_err(|e| e.to_string())?;
        summary.push_str(&format!("figure written to {}\n", path.display()));
    }
    if let Some(path) = csv {
        let mut text = String::from("scheme,step_s,t,max_rel_energy_error\n");
        for r in &runs {
            for (t, e) in &r.envelope {
                text.push_str(&format!("{},{},{t},{e:e}\n", r.scheme, r.step_s));
            }
        }
        crate::work_precision::create_parent(path)?;
        std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        summary.push_str(&format!("data written to {}\n", path.display()));
    }
    Ok(summary)
}
