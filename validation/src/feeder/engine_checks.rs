//! The engine's checks: the step choice at the most sensitive point, and step convergence near
//! the minima of the K = 1.4 and 2.2 curves (the half-step curves also give the minima the step's
//! part of their uncertainty).

use super::sweep::{sweep, Point};
use super::{
    percent_change, sweep_scheme_at, Study, CANDIDATE_STEPS_S, CONVERGENCE_THROWS,
    HALF_STEP_SCHEME, MASSES, SWEEP_SCHEME,
};
use crate::report::{StudyResult, Table};
use rayon::prelude::*;
use std::fmt::Write as _;
use vibrodyn_analysis::{run_point, Settings, SteadyStateOptions};
use vibrodyn_description::MachineDescription;
use vibrodyn_integrate::work_precision::log_log_slope;

/// Supply speeds within this distance of a curve's smallest point are rerun at half the step.
const HALF_STEP_SPAN_RAD_S: f64 = 2.0;

/// The K = 1.4 and 2.2 curves of both masses near their smallest points, rerun at half the
/// sweep's step.
pub(super) fn half_step_points(
    machine: &MachineDescription,
    origin: &str,
    points: &[Point],
    options: &SteadyStateOptions,
) -> Vec<Point> {
    let mut grid = Vec::new();
    for &m in &MASSES {
        for &k in &CONVERGENCE_THROWS {
            let of: Vec<&Point> = points
                .iter()
                .filter(|p| p.mass_kg == m && p.throw == k)
                .collect();
            let lowest = of
                .iter()
                .filter_map(|p| p.result.as_ref().ok().map(|r| (p.supply_rad_s, r)))
                .min_by(|a, b| a.1.foundation_force_n.total_cmp(&b.1.foundation_force_n))
                .map(|(w, _)| w);
            if let Some(w0) = lowest {
                grid.extend(
                    of.iter()
                        .filter(|p| (p.supply_rad_s - w0).abs() <= HALF_STEP_SPAN_RAD_S + 1e-9)
                        .map(|p| (m, k, p.supply_rad_s)),
                );
            }
        }
    }
    let half = SteadyStateOptions {
        scheme: HALF_STEP_SCHEME.into(),
        ..options.clone()
    };
    sweep(machine, origin, &grid, &half, "feeder half step")
}

/// The engine's checks: the step choice at the most sensitive point and the half-step curves.
pub(super) fn engine_checks(study: &Study) -> StudyResult<String> {
    let Study {
        machine,
        origin,
        options,
        ..
    } = study;
    let mut md = String::new();
    // --- Step choice: the most sensitive point (the force minimum of the 800 kg, K = 1.4 curve,
    // a small difference of large forces) at several steps, each against its half.
    let mut choice = Table::new(&[
        "h [s]",
        "force at h [N]",
        "force at h/2 [N]",
        "change",
        "K at h",
        "K at h/2",
    ]);
    let sensitive = Settings {
        synchronous_speed_rad_s: Some(104.5),
        feed_mass_kg: Some(800.0),
        throw: Some(1.4),
        eccentricity_m: None,
        ..Default::default()
    };
    let choices: Vec<_> = CANDIDATE_STEPS_S
        .par_iter()
        .map(|&h| {
            let at = |step: f64| {
                let o = SteadyStateOptions {
                    scheme: sweep_scheme_at(step),
                    ..options.clone()
                };
                run_point(machine, origin, &sensitive, &o).map_err(|e| e.to_string())
            };
            (h, at(h), at(0.5 * h))
        })
        .collect();
    let mut changes: Vec<(f64, f64)> = Vec::new();
    for (h, a, b) in choices {
        let (a, b) = (a?, b?);
        changes.push((h, b.foundation_force_n / a.foundation_force_n - 1.0));
        choice.row(vec![
            format!("{h:e}"),
            format!("{:.2}", a.foundation_force_n),
            format!("{:.2}", b.foundation_force_n),
            percent_change(a.foundation_force_n, b.foundation_force_n),
            format!("{:.4}", a.throw),
            format!("{:.4}", b.throw),
        ]);
    }
    writeln!(
        md,
        "\n## Step choice (800 kg, K = 1.4, w_ss = 104.5 rad/s, near the force minimum)\n\n\
         The sweep's scheme at several steps. The change shrinks about linearly with the step \
         (first-order convergence: the regularised friction and the branch switch of eq. 7 have \
         kinks that the steps cross). {}\n",
        step_choice_sentence(&changes)
    )?;
    md.push_str(&choice.markdown());

    md.push_str(&step_convergence_table(&study.points, &study.half)?);

    Ok(md)
}

/// What the step-choice table says about the sweep's step: its change on halving, and the
/// largest step of the table whose change stays within 1 %.
fn step_choice_sentence(changes: &[(f64, f64)]) -> String {
    let sweep_step = changes
        .iter()
        .find(|(h, _)| sweep_scheme_at(*h) == SWEEP_SCHEME)
        .map(|c| c.1);
    let largest_ok = changes
        .iter()
        .filter(|c| c.1.abs() <= 0.01)
        .map(|c| c.0)
        .fold(f64::NAN, f64::max);
    let within = if largest_ok.is_nan() {
        "No step of the table stays within 1 %.".to_string()
    } else {
        format!("The largest step of the table within 1 % is {largest_ok:e} s.")
    };
    // The change on halving is e(h) - e(h/2) = e(h) (1 - 2^-p) for an error C h^p: the error at
    // h itself is the change divided by (1 - 2^-p), with p the log-log slope of the changes.
    let (steps, sizes): (Vec<f64>, Vec<f64>) = changes.iter().map(|&(h, c)| (h, c.abs())).unzip();
    let order = log_log_slope(&steps, &sizes);
    let extrapolated = match (sweep_step, order > 0.25) {
        (Some(c), true) => format!(
            " The changes fall with the step at an observed order of {order:.2} (their log-log \
             slope), so the error of the sweep's step itself, extrapolated, is about {:.2} % \
             (the change divided by 1 - 2^-p): halving checks understate the error of a \
             low-order scheme.",
            100.0 * c.abs() / (1.0 - 2f64.powf(-order))
        ),
        _ => " No order can be fitted to the changes, so the error of the sweep's step itself \
               is not extrapolated."
            .to_string(),
    };
    match sweep_step {
        Some(c) => format!(
            "The sweep uses {SWEEP_SCHEME}; halving its step changes the force here by {:+.2} % \
             ({} the 1 % aimed at).{extrapolated} {within} The half-step curves near the minima \
             (below) carry the change on halving into the minima's uncertainty.",
            100.0 * c,
            if c.abs() <= 0.01 { "within" } else { "beyond" }
        ),
        None => format!("The sweep uses {SWEEP_SCHEME}. {within}"),
    }
}

/// The table of force changes between the sweep and its rerun at half the step, per curve.
fn step_convergence_table(sweep_points: &[Point], half_points: &[Point]) -> StudyResult<String> {
    let mut table = Table::new(&[
        "m_n [kg]",
        "K",
        "points",
        "median |change|",
        "worst |change|",
        "points > 1 %",
        "where (w_ss: F at h, F at h/2, K at h, K at h/2)",
    ]);
    let mut all: Vec<f64> = Vec::new();
    for &m in &MASSES {
        for &k in &CONVERGENCE_THROWS {
            let mut changes: Vec<f64> = Vec::new();
            let mut over: Vec<String> = Vec::new();
            for h in half_points
                .iter()
                .filter(|p| p.mass_kg == m && p.throw == k)
            {
                let coarse = sweep_points
                    .iter()
                    .find(|p| p.mass_kg == m && p.throw == k && p.supply_rad_s == h.supply_rad_s);
                let (Some(Ok(a)), Ok(b)) = (coarse.map(|p| &p.result), &h.result) else {
                    over.push(format!("{}: failed", h.supply_rad_s));
                    continue;
                };
                let change = b.foundation_force_n / a.foundation_force_n - 1.0;
                changes.push(change.abs());
                if change.abs() > 0.01 {
                    over.push(format!(
                        "{}: {:.0}, {:.0} N, K {:.3}, {:.3}",
                        h.supply_rad_s,
                        a.foundation_force_n,
                        b.foundation_force_n,
                        a.throw,
                        b.throw
                    ));
                }
            }
            all.extend(&changes);
            changes.sort_by(f64::total_cmp);
            let median = changes.get(changes.len() / 2).copied().unwrap_or(f64::NAN);
            let worst = changes.last().copied().unwrap_or(f64::NAN);
            table.row(vec![
                format!("{m}"),
                format!("{k}"),
                format!("{}", changes.len()),
                format!("{:.2} %", 100.0 * median),
                format!("{:.2} %", 100.0 * worst),
                format!("{}", over.len()),
                if over.is_empty() {
                    "-".into()
                } else {
                    over.join("; ")
                },
            ]);
        }
    }
    let within = all.iter().filter(|c| **c <= 0.01).count();
    let mut md = String::new();
    writeln!(
        md,
        "\n## Step convergence near the minima ({SWEEP_SCHEME} against {HALF_STEP_SCHEME})\n\n\
         The points of the K = {} curves within {HALF_STEP_SPAN_RAD_S} rad/s of each curve's \
         smallest point, rerun at half the sweep's step (each at its own achieved K): {within} of \
         {} points change their foundation force by at most 1 %.\n",
        CONVERGENCE_THROWS
            .iter()
            .map(|k| k.to_string())
            .collect::<Vec<_>>()
            .join(" and "),
        all.len()
    )?;
    md.push_str(&table.markdown());
    Ok(md)
}
