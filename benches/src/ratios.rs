//! The ratio table of `vibrodyn-bench`: every cost is divided by a baseline timed in the same
//! process, so that the numbers do not depend on the machine.
//!
//! - integrators on the two-mass machine ([`crate::two_mass`], 1000 steps of 1e-4 s): cost per
//!   step / RK4's cost per step, and cost per RHS evaluation / the bare RHS evaluation;
//! - frequency response ([`crate::harmonic`]): the 1901-point sweep / (1901 x one solve), and
//!   one solve of random n-DOF chains / one solve of the 2-DOF conveyor.

use crate::harmonic::{
    default_frahm_path, load_model, random_chain_model, sweep_omegas, CHAIN_SIZES,
    SOLVE_OMEGA_RAD_S,
};
use crate::timing::{measure, Timing, MIN_SAMPLE_S};
use crate::two_mass::{rhs_evals, IntegratorWorkload, TwoMassMachine, SCHEMES, STEPS, STEP_S};
use std::fmt::Write as _;
use vibrodyn_harmonic::HarmonicSolver;

/// One row of the integrator table.
#[derive(Debug, Clone, PartialEq)]
pub struct SchemeCost {
    /// Scheme config name.
    pub name: String,
    /// Median time of one run, s.
    pub run: Timing,
    /// Steps per run.
    pub steps: u64,
    /// RHS evaluations per run.
    pub rhs_evals: u64,
}

impl SchemeCost {
    /// Seconds per step.
    pub fn per_step_s(&self) -> f64 {
        self.run.median_s / self.steps as f64
    }

    /// Seconds per RHS evaluation (all of the scheme's work divided by its evaluations).
    pub fn per_rhs_s(&self) -> f64 {
        self.run.median_s / self.rhs_evals as f64
    }
}

/// Times every scheme of [`SCHEMES`] and the bare RHS; returns the rows and the bare RHS time
/// per evaluation.
pub fn integrator_costs(samples: usize) -> Result<(Vec<SchemeCost>, Timing), String> {
    let mut machine = TwoMassMachine::frahm_conveyor();
    let bare = measure(samples, MIN_SAMPLE_S, || rhs_evals(&mut machine, STEPS));
    let bare = Timing {
        median_s: bare.median_s / STEPS as f64,
        min_s: bare.min_s / STEPS as f64,
        max_s: bare.max_s / STEPS as f64,
        ..bare
    };
    let mut rows = Vec::new();
    for text in SCHEMES {
        let mut w = IntegratorWorkload::new(text)?;
        let stats = w.run()?;
        let mut failure = None;
        let run = measure(samples, MIN_SAMPLE_S, || {
            if let Err(e) = w.run() {
                failure = Some(e);
            }
        });
        if let Some(e) = failure {
            return Err(e);
        }
        rows.push(SchemeCost {
            name: w.name().to_string(),
            run,
            steps: stats.steps,
            rhs_evals: stats.rhs_evals,
        });
    }
    Ok((rows, bare))
}

/// The full table as text.
pub fn report(samples: usize) -> Result<String, String> {
    let mut out = String::new();
    let (rows, bare) = integrator_costs(samples)?;
    let rk4 = rows
        .iter()
        .find(|r| r.name == "rk4")
        .map(SchemeCost::per_step_s)
        .ok_or("rk4 missing from the benchmarked schemes")?;
    let _ = writeln!(
        out,
        "integrators on the two-mass machine: {STEPS} steps of {STEP_S:e} s per run, median of {samples} samples"
    );
    let _ = writeln!(
        out,
        "baselines: rk4 {:.2} ns/step; bare RHS {:.2} ns/eval",
        rk4 * 1e9,
        bare.median_s * 1e9
    );
    let _ = writeln!(
        out,
        "{:<18} {:>10} {:>9} {:>10} {:>10} {:>14}",
        "scheme", "ns/step", "rhs/step", "ns/rhs", "step/rk4", "per-rhs/bare"
    );
    for r in &rows {
        let _ = writeln!(
            out,
            "{:<18} {:>10.2} {:>9.3} {:>10.2} {:>10.3} {:>14.3}",
            r.name,
            r.per_step_s() * 1e9,
            r.rhs_evals as f64 / r.steps as f64,
            r.per_rhs_s() * 1e9,
            r.per_step_s() / rk4,
            r.per_rhs_s() / bare.median_s
        );
    }

    let model = load_model(&default_frahm_path())?;
    let solver = HarmonicSolver::new(&model);
    solver
        .solve(SOLVE_OMEGA_RAD_S)
        .map_err(|e| format!("harmonic solve: {e}"))?;
    let omegas = sweep_omegas();
    let solve = measure(samples, MIN_SAMPLE_S, || {
        solver.solve(SOLVE_OMEGA_RAD_S).is_ok()
    });
    let sweep = measure(samples, MIN_SAMPLE_S, || solver.sweep(&omegas).is_ok());
    let _ = writeln!(
        out,
        "\nfrequency response of the Frahm conveyor (2 DOF): one solve {:.3} us; {}-point sweep {:.3} ms; sweep / ({} x solve) = {:.3}",
        solve.median_s * 1e6,
        omegas.len(),
        sweep.median_s * 1e3,
        omegas.len(),
        sweep.median_s / (omegas.len() as f64 * solve.median_s)
    );
    for n in CHAIN_SIZES {
        let chain = random_chain_model(n)?;
        let s = HarmonicSolver::new(&chain);
        s.solve(SOLVE_OMEGA_RAD_S)
            .map_err(|e| format!("chain {n}: {e}"))?;
        let t = measure(samples, MIN_SAMPLE_S, || s.solve(SOLVE_OMEGA_RAD_S).is_ok());
        let _ = writeln!(
            out,
            "random chain n = {n:>2}: one solve {:.3} us = {:.2} x the conveyor's",
            t.median_s * 1e6,
            t.median_s / solve.median_s
        );
    }
    Ok(out)
}
