//! Work-precision harness: the error of one output quantity against a converged reference,
//! versus wall time and right-hand-side evaluations, for any scheme on any
//! [`SecondOrderSystem`].
//!
//! A study is a [`Problem`] (time span, initial state, run options), an [`OutputFunctional`]
//! (the number an engineer cares about: a steady-state amplitude, a rebound velocity, the final
//! state), a reference value of that functional (closed form, or a tight run via
//! [`reference_value`]) and one [`Sweep`] per scheme (the step sizes or tolerances to try).
//! [`run_sweep`] returns one [`WorkPrecisionPoint`] per value; [`to_csv`] writes them with the
//! columns `scheme,step_s_or_tol,error,wall_time_s,rhs_evals`.
//!
//! ```
//! use vibrodyn_integrate::work_precision::{run_sweep, FinalValue, Problem, Sweep};
//! use vibrodyn_integrate::{SecondOrderSystem, State};
//!
//! struct Oscillator;
//! impl SecondOrderSystem for Oscillator {
//!     fn dof(&self) -> usize { 1 }
//!     fn acceleration(&mut self, _t: f64, q: &[f64], _v: &[f64], a: &mut [f64]) { a[0] = -q[0]; }
//! }
//!
//! let problem = Problem::new(0.0, 1.0, vec![1.0], vec![0.0]);
//! let mut q_end = FinalValue(|s: &State| s.q[0]);
//! let sweep = Sweep::steps("rk4", "rk4".parse().unwrap(), &[0.1, 0.05]);
//! let points = run_sweep(&mut Oscillator, &problem, &mut q_end, 1.0f64.cos(), 1.0, &sweep, 1)
//!     .unwrap();
//! assert!(points[1].error < points[0].error / 10.0);
//! assert_eq!(points[0].rhs_evals, 4 * 10);
//! ```
//!
//! The system must be stateless between runs (or restored by the caller): the harness calls the
//! same `system` for every repeat. Wall times are the median over `repeats` runs; the work
//! counters are deterministic and come from the last run.

use crate::driver::Integrator;
use crate::error::ConfigError;
use crate::events::Event;
use crate::observer::Observer;
use crate::options::RunOptions;
use crate::scheme::Scheme;
use crate::state::State;
use crate::system::SecondOrderSystem;
use std::fmt::Write as _;
use std::ops::ControlFlow;
use std::time::Instant;

/// The quantity whose error is measured.
pub trait OutputFunctional {
    /// Called before every run (clear accumulated data here).
    fn start(&mut self) {}

    /// Called at every observer output of the run (natural steps unless the problem's
    /// `output_interval_s` is set). The default ignores it; a functional of the final state
    /// needs nothing else. Anything done here counts in the measured wall time.
    fn observe(&mut self, t: f64, q: &[f64], v: &[f64]) {
        let _ = (t, q, v);
    }

    /// The value after a run that ended at `t_final` in `state`.
    fn value(&mut self, t_final: f64, state: &State) -> f64;
}

/// A functional of the final state only, from a closure `|state| value`.
#[derive(Debug, Clone, Copy)]
pub struct FinalValue<F>(pub F);

impl<F: FnMut(&State) -> f64> OutputFunctional for FinalValue<F> {
    fn value(&mut self, _t_final: f64, state: &State) -> f64 {
        (self.0)(state)
    }
}

/// Time span, initial state and run options of a study.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Start time, s.
    pub t0: f64,
    /// End time, s.
    pub t_end: f64,
    /// Initial positions.
    pub q0: Vec<f64>,
    /// Initial velocities.
    pub v0: Vec<f64>,
    /// Run options (output spacing, divergence scale, step limit).
    pub options: RunOptions,
}

impl Problem {
    /// A problem with default [`RunOptions`].
    pub fn new(t0: f64, t_end: f64, q0: Vec<f64>, v0: Vec<f64>) -> Self {
        Self {
            t0,
            t_end,
            q0,
            v0,
            options: RunOptions::default(),
        }
    }
}

/// Which parameter of the scheme a [`Sweep`] varies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SweepParameter {
    /// `step_s` of a fixed-step scheme.
    StepS,
    /// `rtol = value`, `atol = value * atol_per_rtol` of dopri5.
    Tolerance {
        /// Ratio `atol / rtol` (the size of a "small" state component, in state units).
        atol_per_rtol: f64,
    },
}

/// One scheme and the values of its step size or tolerance to try.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// Label written in the `scheme` column (e.g. `hht_alpha(-0.3)`).
    pub label: String,
    /// The scheme with all other parameters set.
    pub scheme: Scheme,
    /// What the values set.
    pub parameter: SweepParameter,
    /// The step sizes (s) or tolerances, in any order.
    pub values: Vec<f64>,
}

impl Sweep {
    /// A step-size sweep of a fixed-step scheme.
    pub fn steps(label: impl Into<String>, scheme: Scheme, steps_s: &[f64]) -> Self {
        Self {
            label: label.into(),
            scheme,
            parameter: SweepParameter::StepS,
            values: steps_s.to_vec(),
        }
    }

    /// A tolerance sweep of dopri5 with `atol = atol_per_rtol * rtol`.
    pub fn tolerances(
        label: impl Into<String>,
        scheme: Scheme,
        tolerances: &[f64],
        atol_per_rtol: f64,
    ) -> Self {
        Self {
            label: label.into(),
            scheme,
            parameter: SweepParameter::Tolerance { atol_per_rtol },
            values: tolerances.to_vec(),
        }
    }

    /// The scheme with the swept parameter set to `value` (validated).
    pub fn scheme_at(&self, value: f64) -> Result<Scheme, ConfigError> {
        let mut scheme = self.scheme;
        match self.parameter {
            SweepParameter::StepS => scheme.set("step_s", &value.to_string())?,
            SweepParameter::Tolerance { atol_per_rtol } => {
                scheme.set("rtol", &value.to_string())?;
                scheme.set("atol", &(value * atol_per_rtol).to_string())?;
            }
        }
        scheme.validate()?;
        Ok(scheme)
    }
}

/// One run of a work-precision study.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkPrecisionPoint {
    /// The sweep's label.
    pub scheme: String,
    /// The step size (s) or tolerance of this run.
    pub step_s_or_tol: f64,
    /// `|value - reference| / error_scale`; `inf` if the run failed.
    pub error: f64,
    /// Median wall time of one run, s.
    pub wall_time_s: f64,
    /// Acceleration evaluations of one run (including finite-difference Jacobians).
    pub rhs_evals: u64,
    /// Accepted steps of one run.
    pub steps: u64,
    /// The integration error if the run failed (the point then has `error = inf`).
    pub failure: Option<String>,
}

struct Forward<'a, F: ?Sized>(&'a mut F);

impl<F: OutputFunctional + ?Sized> Observer for Forward<'_, F> {
    fn output(&mut self, t: f64, q: &[f64], v: &[f64]) -> ControlFlow<()> {
        self.0.observe(t, q, v);
        ControlFlow::Continue(())
    }
    fn event(&mut self, _event: &Event, _q: &[f64], _v: &[f64]) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

/// Runs `scheme` once over `problem` and returns the functional's value, the work counters and
/// the wall time of the run (s).
fn run_once<S, F>(
    system: &mut S,
    integrator: &mut Integrator,
    problem: &Problem,
    functional: &mut F,
    state: &mut State,
) -> Result<(f64, crate::Stats, f64), String>
where
    S: SecondOrderSystem + ?Sized,
    F: OutputFunctional + ?Sized,
{
    state.q.clear();
    state.q.extend_from_slice(&problem.q0);
    state.v.clear();
    state.v.extend_from_slice(&problem.v0);
    functional.start();
    let start = Instant::now();
    let outcome = integrator
        .run_with(
            system,
            &problem.options,
            None,
            problem.t0,
            problem.t_end,
            state,
            &mut Forward(functional),
        )
        .map_err(|e| e.to_string())?;
    let value = functional.value(outcome.t_final, state);
    let elapsed = start.elapsed().as_secs_f64();
    Ok((value, outcome.stats, elapsed))
}

/// The functional's value from one run of `scheme` (e.g. a tight dopri5 reference).
pub fn reference_value<S, F>(
    system: &mut S,
    problem: &Problem,
    functional: &mut F,
    scheme: &Scheme,
) -> Result<f64, String>
where
    S: SecondOrderSystem + ?Sized,
    F: OutputFunctional + ?Sized,
{
    let mut integrator = Integrator::new(*scheme, system.dof()).map_err(|e| e.to_string())?;
    let mut state = State::zeros(system.dof());
    run_once(system, &mut integrator, problem, functional, &mut state).map(|(v, _, _)| v)
}

/// Median of a non-empty slice (sorts it).
pub fn median(xs: &mut [f64]) -> f64 {
    xs.sort_by(|a, b| a.total_cmp(b));
    let n = xs.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        xs[n / 2]
    } else {
        0.5 * (xs[n / 2 - 1] + xs[n / 2])
    }
}

/// Runs every value of `sweep` `repeats` times (at least once) and returns one point per value.
///
/// The error is `|value - reference| / error_scale`. A run that fails (divergence, step size
/// too small, Newton failure) gives a point with `error = inf` and the message in `failure`;
/// only an invalid scheme parameter is an `Err`.
#[allow(clippy::too_many_arguments)]
pub fn run_sweep<S, F>(
    system: &mut S,
    problem: &Problem,
    functional: &mut F,
    reference: f64,
    error_scale: f64,
    sweep: &Sweep,
    repeats: usize,
) -> Result<Vec<WorkPrecisionPoint>, ConfigError>
where
    S: SecondOrderSystem + ?Sized,
    F: OutputFunctional + ?Sized,
{
    let mut points = Vec::with_capacity(sweep.values.len());
    let mut state = State::zeros(system.dof());
    let mut times = Vec::with_capacity(repeats.max(1));
    for &value in &sweep.values {
        let scheme = sweep.scheme_at(value)?;
        let mut integrator = match Integrator::new(scheme, system.dof()) {
            Ok(i) => i,
            Err(crate::IntegrationError::Config(e)) => return Err(e),
            Err(e) => unreachable!("Integrator::new only fails on config: {e}"),
        };
        times.clear();
        let mut point = WorkPrecisionPoint {
            scheme: sweep.label.clone(),
            step_s_or_tol: value,
            error: f64::INFINITY,
            wall_time_s: f64::NAN,
            rhs_evals: 0,
            steps: 0,
            failure: None,
        };
        for _ in 0..repeats.max(1) {
            match run_once(system, &mut integrator, problem, functional, &mut state) {
                Ok((v, stats, dt)) => {
                    times.push(dt);
                    point.error = (v - reference).abs() / error_scale;
                    point.rhs_evals = stats.rhs_evals;
                    point.steps = stats.steps;
                }
                Err(msg) => {
                    point.failure = Some(msg);
                    point.error = f64::INFINITY;
                    break;
                }
            }
        }
        if point.failure.is_none() {
            point.wall_time_s = median(&mut times);
        }
        points.push(point);
    }
    Ok(points)
}

/// Quotes a CSV field if it contains a comma, quote or line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// CSV text with the header `scheme,step_s_or_tol,error,wall_time_s,rhs_evals` and one row per
/// point (failed runs: `error = inf`, `wall_time_s = nan`).
pub fn to_csv(points: &[WorkPrecisionPoint]) -> String {
    let mut out = String::from("scheme,step_s_or_tol,error,wall_time_s,rhs_evals\n");
    for p in points {
        let _ = writeln!(
            out,
            "{},{:e},{:e},{:e},{}",
            csv_field(&p.scheme),
            p.step_s_or_tol,
            p.error,
            p.wall_time_s,
            p.rhs_evals
        );
    }
    out
}

/// Least-squares slope of `ln y` against `ln x` over the points where both are finite and
/// positive (`NaN` if fewer than two remain).
pub fn log_log_slope(xs: &[f64], ys: &[f64]) -> f64 {
    let pts: Vec<(f64, f64)> = xs
        .iter()
        .zip(ys)
        .filter(|(x, y)| x.is_finite() && y.is_finite() && **x > 0.0 && **y > 0.0)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if pts.len() < 2 {
        return f64::NAN;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    sxy / sxx
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_quotes_only_when_needed() {
        assert_eq!(csv_field("rk4"), "rk4");
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("a\"b"), "\"a\"\"b\"");
    }

    #[test]
    fn median_and_slope() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), 2.5);
        assert!(median(&mut []).is_nan());
        let s = log_log_slope(&[1.0, 10.0, 100.0], &[2.0, 200.0, 20000.0]);
        assert!((s - 2.0).abs() < 1e-12);
        assert!(log_log_slope(&[1.0, 0.0], &[1.0, 1.0]).is_nan());
    }

    #[test]
    fn sweep_sets_tolerances() {
        let sweep = Sweep::tolerances("dp", "dopri5".parse().unwrap(), &[1e-6], 1e-3);
        match sweep.scheme_at(1e-6).unwrap() {
            Scheme::Dopri5(c) => {
                assert_eq!(c.rtol, 1e-6);
                assert!((c.atol - 1e-9).abs() < 1e-24);
            }
            other => panic!("{other:?}"),
        }
        let bad = Sweep::steps("rk4", "rk4".parse().unwrap(), &[-1.0]);
        assert!(bad.scheme_at(-1.0).is_err());
        // A tolerance sweep on a fixed-step scheme names the bad key.
        let wrong = Sweep::tolerances("rk4", "rk4".parse().unwrap(), &[1e-6], 1.0);
        assert!(wrong.scheme_at(1e-6).is_err());
    }
}
