//! `vibrodyn work-precision`: integrators benchmarked on any machine description (with or
//! without feed): the error of a chosen quantity against a reference the command computes and
//! checks, beside wall time and work, the observed order of each fixed-step scheme, a CSV and
//! log-log figures (vibrodyn_analysis::work_precision).

use crate::cli::WorkPrecisionArgs;
use crate::error::CliError;
use vibrodyn_analysis::{
    rows_csv, work_precision, Quantity, WorkPrecisionReport, WorkPrecisionSpec,
};
use vibrodyn_build::CompiledMachine;
use vibrodyn_integrate::work_precision::Sweep;
use vibrodyn_integrate::Scheme;
use vibrodyn_plot::{LinePlot, Series};

fn bad(flag: &'static str, rule: impl Into<String>) -> CliError {
    CliError::Argument {
        flag,
        rule: rule.into(),
    }
}

/// The machine's fastest period, s: its feeds' contacts, else its highest natural frequency.
fn fastest_period(machine: &CompiledMachine) -> Option<f64> {
    use vibrodyn_integrate::SecondOrderSystem;
    if let Some(p) = machine.system().fastest_period() {
        return Some(p);
    }
    let w = machine.fastest_natural_frequency_rad_s()?;
    Some(2.0 * std::f64::consts::PI / w)
}

/// The excitation period of the machine, if it has an excitation frequency.
fn excitation_period(machine: &CompiledMachine) -> Option<f64> {
    let w = machine.excitation_top_rad_s()?;
    Some(2.0 * std::f64::consts::PI / w)
}

/// Runs the command.
pub fn run(args: &WorkPrecisionArgs) -> Result<(), CliError> {
    let model = args.model.load()?;
    for p in [args.out.as_deref(), args.plot.as_deref()]
        .into_iter()
        .flatten()
    {
        crate::files::check_target(p)?;
    }
    let quantity: Quantity = args
        .quantity
        .parse()
        .map_err(|e: String| bad("quantity", e))?;
    let machine = CompiledMachine::compile(&model.machine, &model.origin)?;
    let period = excitation_period(&machine);
    let t_end = match args.t_end {
        Some(t) if t.is_finite() && t > 0.0 => t,
        Some(t) => return Err(bad("t-end", format!("must be positive (got {t})"))),
        None => period.map_or(1.0, |p| 20.0 * p),
    };
    let window = args
        .window
        .unwrap_or_else(|| period.map_or(0.2 * t_end, |p| (10.0 * p).min(0.5 * t_end)));
    if !(window > 0.0 && window < t_end) {
        return Err(bad(
            "window",
            format!("must lie in (0, t-end) (got {window})"),
        ));
    }
    let steps: Vec<f64> = match &args.steps {
        Some(list) => list.0.clone(),
        None => {
            let p = fastest_period(&machine).ok_or_else(|| {
                bad(
                    "steps",
                    "the machine reports no fastest period: give the steps",
                )
            })?;
            (0..6).map(|k| p / 10.0 / 2f64.powi(k)).collect()
        }
    };
    let tolerances: Vec<f64> = match &args.tolerances {
        Some(list) => list.0.clone(),
        None => (3..=9).map(|k| 10f64.powi(-k)).collect(),
    };
    let mut sweeps = Vec::new();
    for text in args.schemes.split(',').map(str::trim) {
        let scheme: Scheme = text
            .parse()
            .map_err(|e| bad("schemes", format!("`{text}`: {e}")))?;
        sweeps.push(match scheme.step_s() {
            Some(_) => Sweep::steps(text, scheme, &steps),
            None => Sweep::tolerances(text, scheme, &tolerances, 1e-3),
        });
    }
    let reference_scheme: Scheme = args
        .reference
        .parse()
        .map_err(|e| bad("reference", format!("`{}`: {e}", args.reference)))?;
    let mut initial_offsets = Vec::new();
    for a in &args.initial {
        let (name, value) = a
            .split_once('=')
            .ok_or_else(|| bad("initial", format!("`{a}`: expected COORDINATE=OFFSET")))?;
        let v: f64 = value
            .trim()
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| bad("initial", format!("`{a}`: the offset is not a number")))?;
        initial_offsets.push((name.trim().to_string(), v));
    }
    let spec = WorkPrecisionSpec {
        sweeps,
        t_end_s: t_end,
        quantity: quantity.clone(),
        window_s: window,
        output_interval_s: args.output_interval,
        repeats: args.repeats as usize,
        reference_scheme,
        reference_tolerance: args.reference_tolerance,
        max_refinements: 6,
        reference_start: None,
        initial_offsets,
        known_value: None,
    };
    let report = work_precision(&machine, &spec).map_err(CliError::Result)?;
    print(&model.machine.machine.name, &quantity, t_end, &report)?;
    if let Some(path) = &args.out {
        let text = format!(
            "{}\n{}",
            model.provenance.csv_comment(),
            rows_csv(&report.rows)
        );
        crate::files::write_atomically(path, text.as_bytes())?;
    }
    if let Some(path) = &args.plot {
        plot(path, &model, &quantity, &report)?;
    }
    Ok(())
}

fn print(
    name: &str,
    quantity: &Quantity,
    t_end: f64,
    report: &WorkPrecisionReport,
) -> Result<(), CliError> {
    let r = &report.reference;
    crate::say!(
        "{name}: {quantity} after {t_end:.4} s; reference {} (successive references agree to {}{})",
        r.scheme,
        r.agreement.map_or("-".into(), |a| format!("{a:.2e}")),
        if r.converged {
            ""
        } else {
            ", NOT within the tolerance"
        }
    )?;
    crate::say!(
        "{:<22} {:>10} {:>12} {:>12} {:>12} {:>10} {:>9}",
        "scheme",
        "step/rtol",
        "error",
        "wall [s]",
        "rhs evals",
        "steps",
        "rejected"
    )?;
    for row in &report.rows {
        match (&row.error, &row.failure) {
            (Some(e), _) => crate::say!(
                "{:<22} {:>10.3e} {:>12.3e} {:>12.3e} {:>12} {:>10} {:>9}",
                row.scheme,
                row.value,
                e,
                row.wall_time_s,
                row.rhs_evals,
                row.steps,
                row.rejected_steps
            )?,
            (None, f) => crate::say!(
                "{:<22} {:>10.3e} failed: {}",
                row.scheme,
                row.value,
                f.as_deref().unwrap_or("no result")
            )?,
        }
    }
    for (label, order) in &report.orders {
        match order {
            Some(p) => crate::say!("observed order of {label}: {p:.2}")?,
            None => {
                crate::say!("observed order of {label}: too few points in the asymptotic range")?
            }
        }
    }
    Ok(())
}

/// Two figures: error against wall time (`path`) and against evaluations (`<stem>_evals.png`).
fn plot(
    path: &std::path::Path,
    model: &crate::model::Model,
    quantity: &Quantity,
    report: &WorkPrecisionReport,
) -> Result<(), CliError> {
    let evals = path.with_file_name(format!(
        "{}_evals.png",
        path.file_stem()
            .map_or("wp".into(), |s| s.to_string_lossy().into_owned())
    ));
    crate::files::check_target(&evals)?;
    let mut labels: Vec<&str> = Vec::new();
    for r in &report.rows {
        if !labels.contains(&r.scheme.as_str()) {
            labels.push(&r.scheme);
        }
    }
    for (file, x_label, x_of) in [
        (path, "wall time of one run [s]", 0),
        (evals.as_path(), "right-hand-side evaluations", 1),
    ] {
        let mut p = LinePlot::new(
            format!("{}: work-precision", model.machine.machine.name),
            x_label,
            format!("error of {quantity} [-]"),
        )
        .log_x(true)
        .log_y(true)
        .footnote(model.provenance.line());
        for label in &labels {
            let pts: Vec<(f64, f64)> = report
                .rows
                .iter()
                .filter(|r| r.scheme == *label)
                .filter_map(|r| {
                    let x = if x_of == 0 {
                        r.wall_time_s
                    } else {
                        r.rhs_evals as f64
                    };
                    r.error
                        .filter(|e| *e > 0.0 && e.is_finite())
                        .map(|e| (x, e))
                })
                .collect();
            if !pts.is_empty() {
                p = p.series(Series::new(*label, pts).with_markers());
            }
        }
        vibrodyn_build::files::write_via(file, |tmp| {
            p.render_png(tmp, (1100, 750)).map_err(|e| e.to_string())
        })
        .map_err(|e| CliError::output(file, e))?;
    }
    Ok(())
}
