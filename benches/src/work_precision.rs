//! Work-precision studies: every scheme over a range of steps or tolerances on a machine
//! description, against a converged reference of one output quantity, written as CSV and log-log
//! figures. The studies are descriptions under `examples/` run by the one mechanism the
//! `vibrodyn work-precision` command runs (`vibrodyn_analysis::work_precision`):
//!
//! - [`Study::TwoMass`]: `examples/work_precision/two_mass.toml`, the Fig. 4 conveyor as a
//!   two-body chain forced at 106 rad/s, started on its periodic steady state and run for
//!   [`TWO_MASS_PERIODS`] forcing periods; the quantity is the trough's history;
//! - [`Study::HertzBounce`]: `examples/work_precision/hertz_bounce.toml`, a 1 kg block dropped
//!   from 50 mm onto a stiff Hunt–Crossley contact; the quantity is the mechanical energy after
//!   [`BOUNCE_T_END_S`] (several bounces);
//! - [`Study::Feeder`]: `examples/feeder_frahm.toml`, the paper's feeder with 800 kg of feed in
//!   5 x 4 layers, motors driving, from its linear start for [`FEEDER_T_END_S`]; the quantity is
//!   the foundation force over the last [`FEEDER_WINDOW_S`], sampled every [`FEEDER_SAMPLE_S`],
//!   against an RK4 reference at [`FEEDER_REFERENCE_STEP_S`] checked against twice that step;
//! - [`Study::FeederStiff`]: `examples/work_precision/feeder_stiff_regularisation.toml`, the same
//!   feeder with its friction and branch-switch regularisations ten times tighter (1e-4 m/s),
//!   the same quantity against RK4 at [`FEEDER_STIFF_REFERENCE_STEP_S`] checked against twice
//!   that step: where the regularisations, not the machine, bound the explicit schemes' steps.

use std::path::{Path, PathBuf};
use vibrodyn_analysis::{work_precision, Quantity, WorkPrecisionReport, WorkPrecisionSpec};
use vibrodyn_build::CompiledMachine;
use vibrodyn_description::MachineDescription;
use vibrodyn_integrate::work_precision::{to_csv, Sweep, WorkPrecisionPoint};
use vibrodyn_integrate::Scheme;
use vibrodyn_plot::{LinePlot, Series};

/// Forcing periods of the two-mass study.
pub const TWO_MASS_PERIODS: f64 = 10.0;

/// Duration of the bouncing-mass study, s.
pub const BOUNCE_T_END_S: f64 = 0.35;

/// Standard gravity, m/s^2.
pub const GRAVITY_M_S2: f64 = 9.81;

/// Simulated time of the feeder study from the linear start, s.
pub const FEEDER_T_END_S: f64 = 2.0;

/// Measuring window of the feeder study (the last part of the run), s.
pub const FEEDER_WINDOW_S: f64 = 1.0;

/// Spacing of the observer outputs (the samples of the ground force) of the feeder study, s.
/// The same for every scheme, so that the functional is the same quadrature of the trajectory.
pub const FEEDER_SAMPLE_S: f64 = 1e-4;

/// Step of the RK4 reference of the feeder study, s (checked against twice this step).
pub const FEEDER_REFERENCE_STEP_S: f64 = 1.5625e-6;

/// Step of the RK4 reference of the stiff feeder study, s (checked against twice this step).
pub const FEEDER_STIFF_REFERENCE_STEP_S: f64 = 7.8125e-7;

/// Timed runs per point of the feeder study at most (`--repeats` is capped to it): one sweep
/// takes about a minute of CPU, the implicit scheme alone a third of it, and the cost axis that
/// matters is the evaluation count, which does not depend on the timing.
pub const FEEDER_MAX_REPEATS: usize = 1;

/// The studies of `vibrodyn-bench work-precision --system ...`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Study {
    /// The linear two-mass machine, steady-state trough amplitude.
    TwoMass,
    /// The mass bouncing on a stiff Hunt–Crossley contact, energy left at the end.
    HertzBounce,
    /// The paper's feeder with 800 kg of feed in 5 x 4 layers, foundation force.
    Feeder,
    /// The same feeder with its regularisations ten times tighter, foundation force.
    FeederStiff,
}

impl Study {
    /// Names accepted by `--system`.
    pub const NAMES: [&'static str; 4] = ["two_mass", "hertz_bounce", "feeder", "feeder_stiff"];

    /// The study of a `--system` name.
    pub fn from_name(name: &str) -> Result<Self, String> {
        match name {
            "two_mass" => Ok(Study::TwoMass),
            "hertz_bounce" => Ok(Study::HertzBounce),
            "feeder" => Ok(Study::Feeder),
            "feeder_stiff" => Ok(Study::FeederStiff),
            other => Err(format!(
                "unknown system `{other}` (known: {})",
                Self::NAMES.join(", ")
            )),
        }
    }

    /// The `--system` name.
    pub fn name(self) -> &'static str {
        match self {
            Study::TwoMass => "two_mass",
            Study::HertzBounce => "hertz_bounce",
            Study::Feeder => "feeder",
            Study::FeederStiff => "feeder_stiff",
        }
    }

    /// What the error axis measures.
    pub fn error_label(self) -> &'static str {
        match self {
            Study::TwoMass => "relative error of the trough amplitude [-]",
            Study::HertzBounce => "error of the final energy / initial energy [-]",
            Study::Feeder | Study::FeederStiff => "relative error of the foundation force [-]",
        }
    }

    /// The sweeps of every scheme (steps in s, dopri5 tolerances with a scaled `atol`).
    pub fn sweeps(self) -> Vec<Sweep> {
        let p = |s: &str| -> Scheme { s.parse().expect("valid built-in scheme") };
        // `n` steps from `hi`, each half the one before.
        let halvings =
            |hi: f64, n: usize| -> Vec<f64> { (0..n).map(|k| hi / 2f64.powi(k as i32)).collect() };
        let decades = |hi: f64, n: usize, per_decade: usize| -> Vec<f64> {
            (0..n)
                .map(|k| hi * 10f64.powf(-(k as f64) / per_decade as f64))
                // Four significant digits, so that the CSV shows readable values.
                .map(|x| format!("{x:.3e}").parse().unwrap_or(x))
                .collect()
        };
        match self {
            // Fastest period 37.4 ms: rk4 is stable up to 16.9 ms, Verlet up to 11.9 ms.
            Study::TwoMass => vec![
                Sweep::steps("rk4", p("rk4"), &decades(4e-3, 9, 4)),
                Sweep::steps(
                    "velocity_verlet",
                    p("velocity_verlet"),
                    &decades(4e-3, 13, 4),
                ),
                Sweep::steps(
                    "symplectic_euler",
                    p("symplectic_euler"),
                    &decades(1e-3, 13, 4),
                ),
                Sweep::tolerances("dopri5", p("dopri5"), &decades(1e-3, 19, 2), 1e-3),
                Sweep::steps(
                    "hht_alpha(-0.1)",
                    p("hht_alpha:alpha=-0.1"),
                    &decades(4e-3, 13, 4),
                ),
                Sweep::steps(
                    "hht_alpha(0)",
                    p("hht_alpha:alpha=0"),
                    &decades(4e-3, 13, 4),
                ),
            ],
            // Linearised contact period at the first impact: 0.50 ms.
            Study::HertzBounce => vec![
                Sweep::steps("rk4", p("rk4"), &decades(1e-4, 9, 4)),
                Sweep::steps(
                    "velocity_verlet",
                    p("velocity_verlet"),
                    &decades(1e-4, 13, 4),
                ),
                Sweep::steps(
                    "symplectic_euler",
                    p("symplectic_euler"),
                    &decades(1e-4, 13, 4),
                ),
                Sweep::tolerances("dopri5", p("dopri5"), &decades(1e-3, 17, 2), 1e-3),
                Sweep::steps(
                    "hht_alpha(-0.1)",
                    p("hht_alpha:alpha=-0.1"),
                    &decades(1e-3, 13, 4),
                ),
                Sweep::steps(
                    "hht_alpha(-0.3)",
                    p("hht_alpha:alpha=-0.3"),
                    &decades(1e-3, 13, 4),
                ),
            ],
            // Halvings, so that every step divides the sample spacing FEEDER_SAMPLE_S (or is a
            // multiple of it): all runs sample the ground force at the same times. The stiffest
            // contact (40 kg layer under three layers, k_H = 1e10) has a period of about 3 ms
            // near rest; the regularised friction and contact rate are stiffer (see
            // docs/integrators.md, section 8).
            Study::Feeder => {
                vec![
                    Sweep::steps("rk4", p("rk4"), &halvings(2e-4, 7)),
                    Sweep::steps("split_rk4", p("split_rk4"), &halvings(4e-4, 7)),
                    Sweep::steps("rkc(3)", p("rkc:stages=3"), &halvings(2e-4, 7)),
                    Sweep::steps("velocity_verlet", p("velocity_verlet"), &halvings(1e-4, 7)),
                    Sweep::steps(
                        "symplectic_euler",
                        p("symplectic_euler"),
                        &halvings(1e-4, 7),
                    ),
                    Sweep::tolerances("dopri5", p("dopri5"), &decades(1e-3, 13, 2), 1e-3),
                    Sweep::steps(
                        "hht_alpha(-0.1)",
                        p("hht_alpha:alpha=-0.1"),
                        &halvings(2e-4, 5),
                    ),
                ]
            }
            // The schemes of the stiff studies above that are not far behind: the explicit
            // ones with long stability (rk4, rkc) against the splitting scheme.
            Study::FeederStiff => {
                vec![
                    Sweep::steps("rk4", p("rk4"), &halvings(1e-4, 7)),
                    Sweep::steps("split_rk4", p("split_rk4"), &halvings(4e-4, 6)),
                    Sweep::steps("rkc(3)", p("rkc:stages=3"), &halvings(1e-4, 7)),
                ]
            }
        }
    }

    /// The description the study runs.
    pub fn description_path(self) -> PathBuf {
        let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples");
        match self {
            Study::TwoMass => examples.join("work_precision/two_mass.toml"),
            Study::HertzBounce => examples.join("work_precision/hertz_bounce.toml"),
            Study::Feeder => crate::feeder::default_feeder_path(),
            Study::FeederStiff => examples.join("work_precision/feeder_stiff_regularisation.toml"),
        }
    }

    /// The study's specification (`repeats` timed runs per point).
    pub fn spec(self, repeats: usize) -> Result<WorkPrecisionSpec, String> {
        let rk4: Scheme = "rk4".parse().map_err(|e| format!("{e}"))?;
        let base = WorkPrecisionSpec {
            sweeps: self.sweeps(),
            t_end_s: 1.0,
            quantity: Quantity::State,
            window_s: 0.5,
            output_interval_s: None,
            repeats,
            reference_scheme: rk4,
            reference_tolerance: 1e-9,
            max_refinements: 6,
            reference_start: None,
            initial_offsets: Vec::new(),
            known_value: None,
        };
        Ok(match self {
            Study::TwoMass => WorkPrecisionSpec {
                t_end_s: TWO_MASS_PERIODS * 2.0 * std::f64::consts::PI / 106.0,
                quantity: Quantity::Coordinate("trough.s".into()),
                ..base
            },
            Study::HertzBounce => WorkPrecisionSpec {
                t_end_s: BOUNCE_T_END_S,
                quantity: Quantity::Energy,
                initial_offsets: vec![("block.y".into(), 0.05)],
                reference_tolerance: 1e-8,
                ..base
            },
            Study::Feeder => WorkPrecisionSpec {
                t_end_s: FEEDER_T_END_S,
                quantity: Quantity::FoundationForce,
                window_s: FEEDER_WINDOW_S,
                output_interval_s: Some(FEEDER_SAMPLE_S),
                repeats: repeats.min(FEEDER_MAX_REPEATS),
                reference_start: Some(2.0 * FEEDER_REFERENCE_STEP_S),
                max_refinements: 1,
                reference_tolerance: 1e-4,
                ..base
            },
            Study::FeederStiff => WorkPrecisionSpec {
                t_end_s: FEEDER_T_END_S,
                quantity: Quantity::FoundationForce,
                window_s: FEEDER_WINDOW_S,
                output_interval_s: Some(FEEDER_SAMPLE_S),
                repeats: repeats.min(FEEDER_MAX_REPEATS),
                reference_start: Some(2.0 * FEEDER_STIFF_REFERENCE_STEP_S),
                max_refinements: 1,
                reference_tolerance: 1e-4,
                ..base
            },
        })
    }

    /// Runs every sweep `repeats` times per point (median wall time) and returns the points and a
    /// one-line description of the reference.
    pub fn run(self, repeats: usize) -> Result<(Vec<WorkPrecisionPoint>, String), String> {
        let path = self.description_path();
        let origin = path.display().to_string();
        let description = MachineDescription::from_path(&path).map_err(|e| e.to_string())?;
        let machine = CompiledMachine::compile(&description, &origin).map_err(|e| e.to_string())?;
        let spec = self.spec(repeats)?;
        let report = work_precision(&machine, &spec)?;
        let text = format!(
            "`{}` ({}), {} over {:.4} s; reference {} (successive references agree to {:.2e}{}); timed {} x per point",
            path.file_name().and_then(|n| n.to_str()).unwrap_or("model"),
            description.machine.description.as_deref().unwrap_or(&description.machine.name),
            spec.quantity,
            spec.t_end_s,
            report.reference.scheme,
            report.reference.agreement.unwrap_or(f64::NAN),
            if report.reference.converged { "" } else { ", not within the tolerance" },
            spec.repeats,
        );
        Ok((points(&report), text))
    }
}

/// The rows of a report as the harness's points (a failed run has an infinite error).
pub fn points(report: &WorkPrecisionReport) -> Vec<WorkPrecisionPoint> {
    report
        .rows
        .iter()
        .map(|r| WorkPrecisionPoint {
            scheme: r.scheme.clone(),
            step_s_or_tol: r.value,
            error: r.error.unwrap_or(f64::INFINITY),
            wall_time_s: r.wall_time_s,
            rhs_evals: r.rhs_evals,
            steps: r.steps,
            failure: r.failure.clone(),
        })
        .collect()
}

/// The two log-log figures of a study: error vs wall time at `path`, error vs RHS evaluations
/// at `<stem>_rhs_evals.png` next to it. Returns the second path. Failed runs are left out.
pub fn plot_points(
    points: &[WorkPrecisionPoint],
    title: &str,
    error_label: &str,
    path: &Path,
) -> Result<std::path::PathBuf, String> {
    let mut labels: Vec<&str> = Vec::new();
    for p in points {
        if !labels.contains(&p.scheme.as_str()) {
            labels.push(&p.scheme);
        }
    }
    let ok = |p: &&WorkPrecisionPoint| p.failure.is_none() && p.error > 0.0;
    let mut by_time = LinePlot::new(
        format!("{title}: error vs wall time"),
        "wall time per run [s]",
        error_label,
    )
    .log_x(true)
    .log_y(true);
    let mut by_evals = LinePlot::new(
        format!("{title}: error vs RHS evaluations"),
        "acceleration evaluations per run [-]",
        error_label,
    )
    .log_x(true)
    .log_y(true);
    for label in &labels {
        let mine: Vec<&WorkPrecisionPoint> = points
            .iter()
            .filter(|p| p.scheme == *label)
            .filter(ok)
            .collect();
        by_time = by_time.series(Series::new(
            *label,
            mine.iter().map(|p| (p.wall_time_s, p.error)).collect(),
        ));
        by_evals = by_evals.series(Series::new(
            *label,
            mine.iter().map(|p| (p.rhs_evals as f64, p.error)).collect(),
        ));
    }
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .ok_or_else(|| format!("plot path {} has no file name", path.display()))?;
    let evals_path = path.with_file_name(format!("{stem}_rhs_evals.png"));
    create_parent(path)?;
    by_time
        .render_png(path, (1100, 750))
        .map_err(|e| e.to_string())?;
    by_evals
        .render_png(&evals_path, (1100, 750))
        .map_err(|e| e.to_string())?;
    Ok(evals_path)
}

/// Creates the parent directory of `path` if it has one.
pub fn create_parent(path: &Path) -> Result<(), String> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    Ok(())
}

/// Writes the CSV of `points` to `path` (creating the parent directory).
pub fn write_csv(points: &[WorkPrecisionPoint], path: &Path) -> Result<(), String> {
    create_parent(path)?;
    std::fs::write(path, to_csv(points))
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// For each scheme: the cheapest run (fewest RHS evaluations) reaching `target` error, as
/// `(label, step or tol, rhs evals, wall time)`; schemes that never reach it are left out.
pub fn cheapest_at(points: &[WorkPrecisionPoint], target: f64) -> Vec<(String, f64, u64, f64)> {
    let mut labels: Vec<&str> = Vec::new();
    for p in points {
        if !labels.contains(&p.scheme.as_str()) {
            labels.push(&p.scheme);
        }
    }
    labels
        .iter()
        .filter_map(|l| {
            points
                .iter()
                .filter(|p| p.scheme == *l && p.failure.is_none() && p.error <= target)
                .min_by_key(|p| p.rhs_evals)
                .map(|p| {
                    (
                        p.scheme.clone(),
                        p.step_s_or_tol,
                        p.rhs_evals,
                        p.wall_time_s,
                    )
                })
        })
        .collect()
}

/// A printable summary: per scheme, the error range and the cheapest run at `1e-3`, `1e-6` and
/// `1e-9`, plus any failed runs.
pub fn summary(points: &[WorkPrecisionPoint]) -> String {
    let mut out = String::new();
    for target in [1e-3, 1e-6, 1e-9] {
        out.push_str(&format!("cheapest run with error <= {target:e}:\n"));
        let mut rows = cheapest_at(points, target);
        rows.sort_by_key(|r| r.2);
        for (label, x, evals, time) in rows {
            out.push_str(&format!(
                "  {label:<18} step/tol {x:<10.3e} rhs evals {evals:>9}  wall {time:.3e} s\n"
            ));
        }
    }
    for p in points.iter().filter(|p| p.failure.is_some()) {
        out.push_str(&format!(
            "failed: {} at {:e}: {}\n",
            p.scheme,
            p.step_s_or_tol,
            p.failure.as_deref().unwrap_or("")
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn study_names_round_trip_and_bad_names_are_errors() {
        for n in Study::NAMES {
            assert_eq!(Study::from_name(n).unwrap().name(), n);
        }
        let e = Study::from_name("machine_with_feed").unwrap_err();
        assert!(e.contains("two_mass"), "{e}");
    }

    #[test]
    fn every_sweep_value_is_a_valid_scheme() {
        for study in [
            Study::TwoMass,
            Study::HertzBounce,
            Study::Feeder,
            Study::FeederStiff,
        ] {
            for sweep in study.sweeps() {
                for &x in &sweep.values {
                    sweep.scheme_at(x).unwrap();
                }
            }
        }
    }

    #[test]
    fn the_two_mass_study_runs_on_its_description() {
        let mut spec = Study::TwoMass.spec(1).unwrap();
        spec.sweeps = vec![Sweep::steps("rk4", "rk4".parse().unwrap(), &[1e-3, 5e-4])];
        let path = Study::TwoMass.description_path();
        let d = MachineDescription::from_path(&path).unwrap();
        let m = CompiledMachine::compile(&d, &path.display().to_string()).unwrap();
        let pts = points(&work_precision(&m, &spec).unwrap());
        // Fourth order: halving the step cuts the error by about 16.
        let ratio = pts[0].error / pts[1].error;
        assert!((10.0..25.0).contains(&ratio), "{ratio}");
        let csv = to_csv(&pts);
        let mut lines = csv.lines();
        assert_eq!(
            lines.next(),
            Some("scheme,step_s_or_tol,error,wall_time_s,rhs_evals")
        );
        assert_eq!(lines.count(), 2);
    }
}
