//! The loaded feeder's speed: simulated seconds per wall second on one core, for the machine
//! alone and with its feed, each against a baseline scheme run in the same process
//! ([`BASELINE_SCHEME`]); the foundation-force error of every scheme against a converged
//! reference on a set of points covering both feed masses and both throws of the step checks
//! ([`ERROR_POINTS`]); and the cost of one steady state.

use crate::timing::median_seconds;
use std::path::{Path, PathBuf};
use vibrodyn_analysis::WorkPrecisionSpec;
use vibrodyn_analysis::{steady_state, work_precision, Quantity, SteadyStateOptions};
use vibrodyn_build::{advise_scheme, CompiledMachine, Registry};
use vibrodyn_description::MachineDescription;
use vibrodyn_integrate::work_precision::Sweep;
use vibrodyn_integrate::{integrate, NoObserver, Scheme};

/// The schemes the report times and measures: a label, the scheme without its step or
/// tolerance, and the step (s) or relative tolerance.
pub const SCHEMES: [(&str, &str, f64); 8] = [
    ("rkc(3)", "rkc:stages=3", 3.5e-5),
    ("rk4", "rk4", 3.5e-5),
    ("rk4", "rk4", 2.5e-5),
    ("rk4", "rk4", 1.25e-5),
    ("split_rk4", "split_rk4", 4e-4),
    ("split_rk4", "split_rk4", 2e-4),
    ("split_rk4", "split_rk4", 1e-4),
    ("dopri5", "dopri5", 1e-6),
];

/// The scheme every speed is divided by, run in the same process: RK4 at 2.5e-5 s.
pub const BASELINE_SCHEME: &str = "rk4:step_s=2.5e-5";

/// The points of the error table: (feed mass, kg; throw coefficient K), at the description's
/// supply speed, the throw aimed by the linear rule.
pub const ERROR_POINTS: [(f64, f64); 4] = [(400.0, 1.4), (400.0, 2.2), (800.0, 1.4), (800.0, 2.2)];

/// Simulated time of an error run from the linear start, s (the force is measured over the last
/// [`ERROR_WINDOW_S`]).
pub const ERROR_RUN_S: f64 = 2.0;

/// The window of the force measurement, s.
pub const ERROR_WINDOW_S: f64 = 1.0;

/// The step of the first RK4 reference, s; the reference is refined once, to half of it, and
/// the two are compared.
pub const REFERENCE_STEP_S: f64 = 7.2e-6;

/// The full scheme text of entry `(base, value)` of [`SCHEMES`].
fn scheme_text(base: &str, value: f64) -> String {
    let (name, rest) = base.split_once(':').unwrap_or((base, ""));
    let parameter = if name == "dopri5" {
        format!("rtol={value:e},atol={:e}", value * 1e-3)
    } else {
        format!("step_s={value:e}")
    };
    if rest.is_empty() {
        format!("{name}:{parameter}")
    } else {
        format!("{name}:{parameter},{rest}")
    }
}

/// `examples/feeder_frahm.toml` of this workspace.
pub fn default_feeder_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/feeder_frahm.toml")
}

/// Integrates `machine` for `seconds` of simulated time from its linear start with `scheme`;
/// returns the wall time of the integration alone, s (the machine's compilation, the linear
/// start and the feed's initial state are set up before the clock starts).
fn integrate_plain(
    machine: &CompiledMachine,
    scheme: &Scheme,
    seconds: f64,
) -> Result<f64, String> {
    let (mut system, mut state) = machine.start_at(106.0).map_err(|e| e.to_string())?;
    let clock = std::time::Instant::now();
    integrate(
        &mut system,
        scheme,
        0.0,
        seconds,
        &mut state,
        &mut NoObserver,
    )
    .map_err(|e| e.to_string())?;
    Ok(clock.elapsed().as_secs_f64())
}

/// The median of `repeats` integration times of [`integrate_plain`], s.
fn median_integration_s(
    repeats: usize,
    machine: &CompiledMachine,
    scheme: &Scheme,
    seconds: f64,
) -> Result<f64, String> {
    let mut times = Vec::with_capacity(repeats.max(1));
    for _ in 0..repeats.max(1) {
        times.push(integrate_plain(machine, scheme, seconds)?);
    }
    Ok(crate::timing::median(&mut times))
}

/// The foundation-force error of every scheme of [`SCHEMES`] at the point `(mass_kg, throw)`
/// against the RK4 reference, and the reference's self-agreement (relative errors of the
/// first-harmonic amplitude over the last [`ERROR_WINDOW_S`]) and the reference's scheme.
fn errors_at(
    description: &MachineDescription,
    origin: &str,
    mass_kg: f64,
    throw: f64,
) -> Result<(Vec<Option<f64>>, f64, String), String> {
    let machine = machine_at(description, origin, mass_kg, throw)?;
    let parse =
        |text: &str| -> Result<Scheme, String> { text.parse().map_err(|e| format!("{text}: {e}")) };
    let sweeps = SCHEMES
        .iter()
        .map(|&(label, base, value)| {
            let scheme = parse(&scheme_text(base, value))?;
            Ok(if base == "dopri5" {
                Sweep::tolerances(label, scheme, &[value], 1e-3)
            } else {
                Sweep::steps(label, scheme, &[value])
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    let spec = WorkPrecisionSpec {
        sweeps,
        t_end_s: ERROR_RUN_S,
        quantity: Quantity::FoundationForce,
        window_s: ERROR_WINDOW_S,
        output_interval_s: None,
        repeats: 1,
        reference_scheme: parse("rk4")?,
        reference_tolerance: 1e-3,
        max_refinements: 1,
        reference_start: Some(REFERENCE_STEP_S),
        initial_offsets: Vec::new(),
        known_value: None,
    };
    let report = work_precision(&machine, &spec)?;
    let errors = report.rows.iter().map(|r| r.error).collect();
    Ok((
        errors,
        report.reference.agreement.unwrap_or(f64::NAN),
        report.reference.scheme,
    ))
}

/// The machine of `description` with `mass_kg` of feed and the throw `throw` aimed.
fn machine_at(
    description: &MachineDescription,
    origin: &str,
    mass_kg: f64,
    throw: f64,
) -> Result<CompiledMachine, String> {
    let mut d = description.clone();
    let feed = d
        .feeds
        .first_mut()
        .ok_or_else(|| format!("{origin}: the error table needs a [[feed]]"))?;
    feed.mass_kg = mass_kg;
    let mut machine = CompiledMachine::compile(&d, origin).map_err(|e| e.to_string())?;
    machine.aim_linear_throw(throw).map_err(|e| e.to_string())?;
    Ok(machine)
}

/// The settled foundation force (N) of `machine` with `scheme`, with whether it converged and
/// whether it is the mean of an irregular motion.
fn settled_force(machine: &CompiledMachine, scheme: &str) -> Result<(f64, bool, bool), String> {
    let options = SteadyStateOptions {
        scheme: scheme.into(),
        ..SteadyStateOptions::default()
    };
    let s = steady_state(machine, &options).map_err(|e| format!("{scheme}: {e}"))?;
    Ok((s.foundation_force_n, s.converged, s.statistical))
}

/// The settled table: at every point of [`ERROR_POINTS`], the steady state's foundation force
/// of every scheme of [`SCHEMES`] against the steady state of RK4 at [`REFERENCE_STEP_S`] and
/// at half of it.
fn settled_table(description: &MachineDescription, origin: &str) -> Result<String, String> {
    let mut out = format!(
        "settled foundation force (the steady state, default options) against the steady state \
         of rk4 at {REFERENCE_STEP_S:e} s, relative; the reference's own change at half its \
         step beside it (* marks an irregular motion, its force the mean of several windows; \
         ! a run that did not converge):\n"
    );
    let mut header = String::from("scheme                         ");
    let mut cells: Vec<Vec<String>> = vec![Vec::new(); SCHEMES.len()];
    let mut largest = vec![0.0f64; SCHEMES.len()];
    let mut references = Vec::new();
    let mark = |converged: bool, statistical: bool| match (converged, statistical) {
        (false, _) => "!",
        (true, true) => "*",
        (true, false) => " ",
    };
    for &(mass, throw) in &ERROR_POINTS {
        header.push_str(&format!(" | {mass:>4.0} kg K {throw:.1}"));
        let machine = machine_at(description, origin, mass, throw)?;
        let reference = format!("rk4:step_s={REFERENCE_STEP_S:e}");
        let half = format!("rk4:step_s={:e}", REFERENCE_STEP_S / 2.0);
        let (f_ref, c_ref, s_ref) = settled_force(&machine, &reference)?;
        let (f_half, c_half, s_half) = settled_force(&machine, &half)?;
        references.push(format!(
            "{mass:.0} kg K {throw:.1}: {f_ref:.1} N{}, at half the step {:.2e}{}",
            mark(c_ref, s_ref),
            (f_half - f_ref).abs() / f_ref,
            mark(c_half, s_half)
        ));
        for (row, &(_, base, value)) in SCHEMES.iter().enumerate() {
            let text = scheme_text(base, value);
            match settled_force(&machine, &text) {
                Ok((f, converged, statistical)) => {
                    let e = (f - f_ref).abs() / f_ref;
                    largest[row] = largest[row].max(e);
                    cells[row].push(format!("{e:>12.2e}{}", mark(converged, statistical)));
                }
                Err(_) => {
                    largest[row] = f64::INFINITY;
                    cells[row].push(format!("{:>13}", "failed"));
                }
            }
        }
    }
    out.push_str(&header);
    out.push_str(" | largest\n");
    for (row, &(_, base, value)) in SCHEMES.iter().enumerate() {
        out.push_str(&format!(
            "{:<31} | {} | {:>7.2e}\n",
            scheme_text(base, value),
            cells[row].join(" | "),
            largest[row]
        ));
    }
    out.push_str(&format!("references: {}\n\n", references.join("; ")));
    Ok(out)
}

/// The report: speed with and without feed against the baseline, and at each one's advised
/// scheme; unless `speed_only`, the force errors on the point set and one steady state.
pub fn report(path: &Path, repeats: usize, speed_only: bool) -> Result<String, String> {
    let description = MachineDescription::from_path(path).map_err(|e| e.to_string())?;
    let origin = path.display().to_string();
    let machine = CompiledMachine::compile(&description, &origin).map_err(|e| e.to_string())?;
    let mut bare_description = description.clone();
    bare_description.feeds.clear();
    let bare = CompiledMachine::compile(&bare_description, &origin).map_err(|e| e.to_string())?;
    let seconds = 2.0;
    let baseline: Scheme = BASELINE_SCHEME.parse().map_err(|e| format!("{e}"))?;
    let base_bare = median_integration_s(repeats, &bare, &baseline, seconds)?;
    let base_fed = median_integration_s(repeats, &machine, &baseline, seconds)?;
    let mut out = format!(
        "feeder speed on one core ({}; {seconds} s simulated per timing, median of {repeats}; the \
         integration alone, set-up excluded); x baseline = speed / the speed of {BASELINE_SCHEME} \
         timed in this process ({:.1} sim s / wall s alone, {:.1} with feed)\n",
        path.display(),
        seconds / base_bare,
        seconds / base_fed,
    );
    out.push_str("scheme                          | alone [sim s / wall s] | x baseline | with feed [sim s / wall s] | x baseline | feed cost ratio\n");
    for &(_, base, value) in &SCHEMES {
        let text = scheme_text(base, value);
        let scheme: Scheme = text.parse().map_err(|e| format!("{text}: {e}"))?;
        let t_bare = median_integration_s(repeats, &bare, &scheme, seconds)?;
        let t_fed = median_integration_s(repeats, &machine, &scheme, seconds)?;
        out.push_str(&format!(
            "{text:<31} | {:>22.1} | {:>10.2} | {:>26.1} | {:>10.2} | {:>15.2}\n",
            seconds / t_bare,
            base_bare / t_bare,
            seconds / t_fed,
            base_fed / t_fed,
            t_fed / t_bare
        ));
    }
    for (label, m, d, base) in [
        ("machine alone", &bare, &bare_description, base_bare),
        ("with feed", &machine, &description, base_fed),
    ] {
        let advice = advise_scheme(d, Registry::standard());
        let scheme: Scheme = advice
            .scheme
            .parse()
            .map_err(|e| format!("{}: {e}", advice.scheme))?;
        let t = median_integration_s(repeats, m, &scheme, seconds)?;
        out.push_str(&format!(
            "{label} at its advised scheme {} ({}): {:.1} sim s / wall s, {:.2} x baseline\n",
            advice.scheme,
            advice.reason,
            seconds / t,
            base / t
        ));
    }
    if speed_only {
        return Ok(out);
    }
    out.push_str(&format!(
        "\nfoundation-force error (first-harmonic amplitude over the last {ERROR_WINDOW_S} s of \
         {ERROR_RUN_S} s from the linear start, relative) against the rk4 reference, at the \
         description's supply speed with the throw aimed by the linear rule:\n"
    ));
    let mut columns = Vec::new();
    let mut header = String::from("scheme                         ");
    for &(mass, throw) in &ERROR_POINTS {
        columns.push(errors_at(&description, &origin, mass, throw)?);
        header.push_str(&format!(" | {mass:>4.0} kg K {throw:.1}"));
    }
    out.push_str(&header);
    out.push_str(" | largest\n");
    for (row, &(_, base, value)) in SCHEMES.iter().enumerate() {
        let mut line = format!("{:<31}", scheme_text(base, value));
        let mut largest: f64 = 0.0;
        for (errors, _, _) in &columns {
            match errors.get(row).copied().flatten() {
                Some(e) => {
                    largest = largest.max(e);
                    line.push_str(&format!(" | {:>13.2e}", e));
                }
                None => {
                    largest = f64::INFINITY;
                    line.push_str(&format!(" | {:>13}", "failed"));
                }
            }
        }
        out.push_str(&format!("{line} | {largest:>7.2e}\n"));
    }
    let agreement: Vec<String> = columns
        .iter()
        .map(|(_, a, scheme)| format!("{scheme} agrees with twice its step to {a:.1e}"))
        .collect();
    out.push_str(&format!(
        "references, point by point: {}\n\n",
        agreement.join("; ")
    ));
    out.push_str(&settled_table(&description, &origin)?);
    // The validation sweep's scheme (validation/src/feeder.rs) and the library default.
    for scheme in ["rkc:step_s=3.5e-5,stages=3", "rk4:step_s=2.5e-5"] {
        let options = SteadyStateOptions {
            scheme: scheme.into(),
            ..SteadyStateOptions::default()
        };
        let mut simulated = 0.0;
        let t_point = median_seconds(repeats.min(3), || {
            simulated = steady_state(&machine, &options)
                .map_err(|e| e.to_string())?
                .simulated_s;
            Ok(())
        })?;
        out.push_str(&format!(
            "one steady state ({}): {t_point:.2} s wall for {simulated:.2} s simulated ({:.1} sim s / wall s with the measurements)\n",
            options.scheme,
            simulated / t_point
        ));
    }
    Ok(out)
}
