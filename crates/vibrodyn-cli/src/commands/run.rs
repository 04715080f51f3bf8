//! `vibrodyn run`: one steady state in the time domain, as a table and JSON.

use super::steady::{check_knobs, print_warnings, steady_options, strict_outcome, Knobs};
use crate::cli::RunArgs;
use crate::error::CliError;
use vibrodyn_analysis::{Settings, SteadyState};
use vibrodyn_description::MachineDescription;

/// Runs the command.
pub fn run(args: &RunArgs) -> Result<(), CliError> {
    let model = args.model.load()?;
    let machine = &model.machine;
    let options = steady_options(&args.steady, machine, args.synchronous_speed)?;
    let origin = model.origin.clone();
    check_knobs(
        machine,
        &Knobs {
            speed_flag: "synchronous-speed",
            speeds: args.synchronous_speed.as_slice(),
            feed_masses: args.feed_mass.as_slice(),
            throws: args.throw.as_slice(),
            eccentricities: args.eccentricity.as_slice(),
        },
    )?;
    crate::files::prepare_output(args.json.as_deref())?;
    let settings = Settings {
        synchronous_speed_rad_s: args.synchronous_speed,
        feed_mass_kg: args.feed_mass,
        eccentricity_m: args.eccentricity,
        throw: args.throw,
        throw_linear: args.steady.throw_linear,
        throw_tolerance: Some(args.steady.throw_tolerance),
    };
    let mut compiled = settings.compile(machine, &origin)?;
    let result = match &args.history {
        None => settings.run(&mut compiled, &options)?,
        Some(path) => with_history(
            &mut compiled,
            &settings,
            &options,
            path,
            args.history_every as usize,
            &model.provenance,
        )?,
    };
    crate::say!("{}", table(machine, &result, args.throw).trim_end())?;
    if let Some(path) = &args.json {
        let json = crate::provenance::with_json(
            serde_json::json!({
                "machine": machine.machine.name,
                "settings": settings,
                "scheme": options.scheme,
                "steady_state": result,
            }),
            &model.provenance,
        );
        let text = serde_json::to_string_pretty(&json).map_err(|e| CliError::output(path, e))?;
        crate::files::write_atomically(path, text.as_bytes())?;
    }
    print_warnings("", &result.warnings);
    strict_outcome(&args.steady, result.warnings.len())
}

/// The steady state with its time history written to `path` as it runs (the rows written are
/// kept if the run fails).
fn with_history(
    machine: &mut vibrodyn_build::CompiledMachine,
    settings: &Settings,
    options: &vibrodyn_analysis::SteadyStateOptions,
    path: &std::path::Path,
    every: usize,
    provenance: &vibrodyn_build::Provenance,
) -> Result<SteadyState, CliError> {
    use std::io::Write;
    crate::files::check_target(path)?;
    // A throw to achieve: the eccentricity is found first, then the history is that of a run
    // at it (a history spans one run of one machine).
    let iterations = if settings.throw.is_some() && !settings.throw_linear {
        settings.run(machine, options)?.throw_iterations
    } else {
        0
    };
    let machine = &*machine;
    let mut file = std::fs::File::create(path).map_err(|e| CliError::output(path, e))?;
    writeln!(file, "{}", provenance.csv_comment()).map_err(|e| CliError::output(path, e))?;
    let mut writer =
        vibrodyn_analysis::HistoryWriter::new(machine, every, std::io::BufWriter::new(file))
            .map_err(|e| CliError::output(path, e))?;
    let result =
        vibrodyn_analysis::steady_state_watched(machine, options, &mut writer).map(|mut r| {
            r.throw_iterations = iterations;
            r
        });
    let rows = writer.rows();
    let written = writer.finish().map_err(|e| CliError::output(path, e));
    match (result, written) {
        (Ok(r), Ok((out, rows))) => {
            out.into_inner()
                .map_err(|e| CliError::output(path, e.to_string()))?
                .sync_all()
                .map_err(|e| CliError::output(path, e))?;
            crate::note!("{rows} history rows in {}", path.display());
            Ok(r)
        }
        (Err(e), _) => {
            crate::note!(
                "{rows} history rows up to the failure are in {}",
                path.display()
            );
            Err(e.into())
        }
        (Ok(_), Err(e)) => Err(e),
    }
}

/// The result as an aligned text table (with the throw target, if one was aimed at).
pub fn table(machine: &MachineDescription, r: &SteadyState, target: Option<f64>) -> String {
    let mut rows: Vec<(String, String)> = vec![
        ("machine".into(), machine.machine.name.clone()),
        (
            "converged".into(),
            format!(
                "{} ({} windows, {:.2} s simulated{})",
                r.converged,
                r.windows,
                r.simulated_s,
                if r.statistical {
                    format!(
                        "; not periodic: mean of several windows, force scatter {:.1} %",
                        100.0 * r.force_scatter
                    )
                } else {
                    String::new()
                }
            ),
        ),
        (
            "settling".into(),
            if r.damped_s > 0.0 {
                format!(
                    "slow modes damped for the first {:.2} s, then plain windows",
                    r.damped_s
                )
            } else {
                "plain".into()
            },
        ),
        (
            "rotor speed [rad/s]".into(),
            format!("{:.4}", r.omega_rad_s),
        ),
    ];
    if let Some(s) = r.slip_rad_s {
        rows.push(("slip [rad/s]".into(), format!("{s:.4}")));
    }
    rows.extend([
        (
            "foundation force (1st harmonic, peak) [N]".into(),
            format!(
                "{:.2} +- {:.2} (change between the last windows {:.2} %, transient left {:.2} N)",
                r.foundation_force_n,
                r.force_uncertainty_n,
                100.0 * r.window_change,
                r.transient_n
            ),
        ),
        (
            "  along / across the vibration [N]".into(),
            format!(
                "{:.2} / {:.2}",
                r.foundation_force_along_n, r.foundation_force_across_n
            ),
        ),
        (
            "  largest deviation from the period's mean [N]".into(),
            format!("{:.2}", r.foundation_force_max_n),
        ),
        (
            "  slow part (largest deviation of a period mean) [N]".into(),
            format!(
                "{:.2} (the trough's slow motion: {:.2} % of its amplitude)",
                r.slow_force_n,
                100.0 * r.slow_motion
            ),
        ),
        (
            "vibration direction [deg]".into(),
            format!("{:.2}", r.vibration_direction_rad.to_degrees()),
        ),
        (
            "trough amplitude along / normal [mm]".into(),
            format!(
                "{:.4} / {:.4}",
                1e3 * r.trough_amplitude_along_m,
                1e3 * r.trough_amplitude_normal_m
            ),
        ),
        (
            "throw K".into(),
            match target {
                Some(k) if r.throw_iterations > 0 => format!(
                    "{:.4} (target {k}: {:+.2} %, achieved in {} runs)",
                    r.throw,
                    100.0 * (r.throw / k - 1.0),
                    r.throw_iterations
                ),
                Some(k) => format!("{:.4} (target {k}, aimed in the linear model)", r.throw),
                None => format!("{:.4}", r.throw),
            },
        ),
    ]);
    if let Some(v) = r.transport_velocity_m_s {
        rows.push(("transport velocity [m/s]".into(), format!("{v:.4}")));
    }
    if let Some(p) = r.impact_phase_rad {
        rows.push((
            "impact phase after top [deg]".into(),
            format!("{:.1} ({} impacts)", p.to_degrees(), r.impacts),
        ));
    }
    let p = r.power;
    rows.push((
        "power: motors = dampers + contacts + friction + dE/dt [W]".into(),
        format!(
            "{:.1} = {:.1} + {:.1} + {:.1} + {:.2}",
            p.motors_w, p.dampers_w, p.contacts_w, p.friction_w, p.energy_rate_w
        ),
    ));
    let width = rows.iter().map(|(k, _)| k.len()).max().unwrap_or(0);
    rows.iter()
        .map(|(k, v)| format!("{k:<width$}  {v}\n"))
        .collect()
}
