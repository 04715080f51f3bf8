//! The options of the steady-state commands (`run`, `sweep`, `tune`), checked the same way on
//! each; the knobs a description must have for the values asked, and the values' ranges; the
//! warnings of a result, printed the same way by each.

use crate::cli::SteadyArgs;
use crate::error::CliError;
use vibrodyn_analysis::{SteadyStateOptions, Warning};
use vibrodyn_description::{MachineDescription, MAX_MAGNITUDE};

/// `Err` for `--flag` unless `x` is finite, of magnitude at most `MAX_MAGNITUDE`, and positive
/// (or non-negative if `zero_ok`).
fn check_value(flag: &'static str, x: f64, zero_ok: bool) -> Result<(), CliError> {
    let sign_ok = if zero_ok { x >= 0.0 } else { x > 0.0 };
    let rule = if !x.is_finite() || !sign_ok {
        let what = if zero_ok { "non-negative" } else { "positive" };
        format!("must be {what} and finite (got {x})")
    } else if x > MAX_MAGNITUDE {
        format!("must be at most {MAX_MAGNITUDE:e} (got {x:e}; values are in SI units)")
    } else {
        return Ok(());
    };
    Err(CliError::Argument { flag, rule })
}

/// The steady-state options of `args` for `machine`, checked; without `--scheme`, the scheme
/// advised for the machine's feeds ([`vibrodyn_build::advise_scheme_up_to`], its own step
/// resolving `top_speed_rad_s`, the highest supply speed the command runs at), said on standard
/// error.
pub(crate) fn steady_options(
    args: &SteadyArgs,
    machine: &MachineDescription,
    top_speed_rad_s: Option<f64>,
) -> Result<SteadyStateOptions, CliError> {
    check_value("max-time", args.max_time, false)?;
    if !(args.min_time.is_finite() && args.min_time >= 0.0 && args.min_time <= args.max_time) {
        return Err(CliError::Argument {
            flag: "min-time",
            rule: format!("must be between 0 and --max-time (got {})", args.min_time),
        });
    }
    check_value("tolerance", args.tolerance, false)?;
    check_value("K-tolerance", args.throw_tolerance, false)?;
    if let Some(w) = args.max_wall_time {
        check_value("max-wall-time", w, false)?;
    }
    if args.max_steps == 0 {
        return Err(CliError::Argument {
            flag: "max-steps",
            rule: "must be at least 1".into(),
        });
    }
    let text = match &args.scheme {
        Some(text) => text.clone(),
        None => {
            let advice = vibrodyn_build::advise_scheme_up_to(
                machine,
                vibrodyn_build::Registry::standard(),
                top_speed_rad_s,
            );
            crate::note!(
                "scheme: {} ({}; --scheme to choose another)",
                advice.scheme,
                advice.reason
            );
            advice.scheme
        }
    };
    let scheme = text
        .parse::<vibrodyn_integrate::Scheme>()
        .map_err(|e| CliError::Argument {
            flag: "scheme",
            rule: format!("`{text}`: {e}"),
        })?;
    vibrodyn_analysis::check_step_budget(&scheme, args.max_time, args.max_steps).map_err(|e| {
        CliError::Argument {
            flag: "scheme",
            rule: e.to_string(),
        }
    })?;
    Ok(SteadyStateOptions {
        scheme: text,
        max_s: args.max_time,
        settle_min_s: args.min_time,
        tolerance: args.tolerance,
        max_steps: args.max_steps,
        max_wall_s: args.max_wall_time,
        sample_every: args.sample_every as usize,
        periods_per_window: args.window_periods as usize,
        damp_slow_modes: !args.plain_settling,
        ..Default::default()
    })
}

/// The values a steady-state command sets on the description, by flag.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Knobs<'a> {
    /// The flag of the supply speed (`omega` for sweeps, `synchronous-speed` for runs).
    pub speed_flag: &'static str,
    /// Supply speeds, rad/s.
    pub speeds: &'a [f64],
    /// Feed masses, kg.
    pub feed_masses: &'a [f64],
    /// Throw targets.
    pub throws: &'a [f64],
    /// Eccentricities, m.
    pub eccentricities: &'a [f64],
}

/// Checks the values asked for (ranges) and that `machine` can take them: a motor for a speed
/// (or for any steady state), a feed for a feed mass, rotors for an eccentricity or a throw, not
/// both `--K` and `--eccentricity`. The same rules on every command.
pub(crate) fn check_knobs(machine: &MachineDescription, k: &Knobs<'_>) -> Result<(), CliError> {
    for &w in k.speeds {
        check_value(k.speed_flag, w, false)?;
    }
    for &m in k.feed_masses {
        check_value("feed-mass", m, false)?;
    }
    for &t in k.throws {
        check_value("K", t, false)?;
    }
    for &e in k.eccentricities {
        check_value("eccentricity", e, true)?;
    }
    if machine.motors.is_empty() {
        return Err(CliError::Argument {
            flag: k.speed_flag,
            rule: "a steady state is driven by the motors' supply, but the description has no \
                   [[motor]]"
                .into(),
        });
    }
    if !k.feed_masses.is_empty() && machine.feeds.is_empty() {
        return Err(CliError::Argument {
            flag: "feed-mass",
            rule: "the description has no [[feed]]".into(),
        });
    }
    let (throw, eccentricity) = (!k.throws.is_empty(), !k.eccentricities.is_empty());
    if throw && eccentricity {
        return Err(CliError::Argument {
            flag: "eccentricity",
            rule: "cannot be combined with --K, which sets the eccentricity".into(),
        });
    }
    if (throw || eccentricity) && machine.rotors.is_empty() {
        return Err(CliError::Argument {
            flag: if throw { "K" } else { "eccentricity" },
            rule: "the description has no [[rotor]]".into(),
        });
    }
    Ok(())
}

/// Prints `warnings` on stderr, each prefixed with `context` (e.g. a point) if given.
pub(crate) fn print_warnings(context: &str, warnings: &[Warning]) {
    for w in warnings {
        if context.is_empty() {
            crate::note!("warning: {w}");
        } else {
            crate::note!("warning: {context}: {w}");
        }
    }
}

/// `Err(Strict)` if `--strict` was given and there were `count` warnings.
pub(crate) fn strict_outcome(args: &SteadyArgs, count: usize) -> Result<(), CliError> {
    if args.strict && count > 0 {
        Err(CliError::Strict { count })
    } else {
        Ok(())
    }
}
