//! `vibrodyn tune`: the supply (synchronous) speed that minimises the foundation force, with the
//! paper's closed-form estimates (eqs. 11 and 13) beside it.

use super::steady::{check_knobs, print_warnings, steady_options, strict_outcome, Knobs};
use crate::cli::TuneArgs;
use crate::error::CliError;
use vibrodyn_analysis::{frahm_estimates, tune, Settings, TuneStage};

/// Runs the command.
pub fn run(args: &TuneArgs) -> Result<(), CliError> {
    if !(args.omega_tolerance.is_finite() && args.omega_tolerance > 0.0) {
        return Err(CliError::Argument {
            flag: "omega-tolerance",
            rule: format!("must be positive (got {})", args.omega_tolerance),
        });
    }
    let model = args.model.load()?;
    let machine = &model.machine;
    let top = args.bracket.0.max(args.bracket.1);
    let options = steady_options(&args.steady, machine, Some(top))?;
    let origin = model.origin.clone();
    check_knobs(
        machine,
        &Knobs {
            speed_flag: "bracket",
            speeds: &[args.bracket.0, args.bracket.1],
            feed_masses: args.feed_mass.as_slice(),
            throws: args.throw.as_slice(),
            eccentricities: args.eccentricity.as_slice(),
        },
    )?;
    crate::files::prepare_output(args.json.as_deref())?;
    let base = Settings {
        synchronous_speed_rad_s: None,
        feed_mass_kg: args.feed_mass,
        eccentricity_m: args.eccentricity,
        throw: args.throw,
        throw_linear: args.steady.throw_linear,
        throw_tolerance: Some(args.steady.throw_tolerance),
    };
    // Refuse bad values before the search starts.
    base.compile(machine, &origin)?;
    let pool = super::workers::worker_pool(args.threads)?;
    let result = pool.install(|| {
        tune(
            machine,
            &origin,
            &base,
            &options,
            args.bracket,
            args.omega_tolerance,
        )
    })?;
    crate::say!(
        "{:>6}  {:>25}  {:>19}  {:>20}  {:>7}  converged",
        "stage",
        "synchronous speed [rad/s]",
        "rotor speed [rad/s]",
        "foundation force [N]",
        "throw"
    )?;
    for p in &result.evaluations {
        crate::say!(
            "{:>6}  {:>25.4}  {:>19.4}  {:>20.3}  {:>7.4}  {}",
            match p.stage {
                TuneStage::Scan => "scan",
                TuneStage::Refine => "refine",
            },
            p.synchronous_speed_rad_s,
            p.omega_rad_s,
            p.foundation_force_n,
            p.throw,
            p.converged
        )?;
    }
    let b = &result.best;
    crate::say!("")?;
    crate::say!(
        "machine                                {}",
        machine.machine.name
    )?;
    crate::say!(
        "optimum synchronous speed [rad/s]      {:.4}  (final interval {:.4}..{:.4}, {} steady states)",
        b.synchronous_speed_rad_s,
        result.final_interval_rad_s.0,
        result.final_interval_rad_s.1,
        result.evaluations.len()
    )?;
    crate::say!(
        "rotor speed there [rad/s]              {:.4}",
        b.omega_rad_s
    )?;
    crate::say!(
        "foundation force there [N]             {:.3}{}",
        b.foundation_force_n,
        if b.converged { "" } else { " (not converged)" }
    )?;
    let estimates = frahm_estimates(
        &vibrodyn_build::CompiledMachine::compile(machine, &origin)?,
        args.feed_mass,
    );
    match &estimates {
        Ok(e) => {
            crate::say!(
                "eq. (11) sqrt(k_s/(M_r + m_n sin^2 b)) {:.4} rad/s  (k_s = {} N/m, M_r = {} kg, m_n = {} kg, beta = {:.2} deg)",
                e.eq11_rad_s,
                e.spring_stiffness_n_per_m,
                e.trough_mass_kg,
                e.feed_mass_kg,
                e.beta_rad.to_degrees()
            )?;
            crate::say!(
                "eq. (13) sqrt(k_s/M_r)                 {:.4} rad/s",
                e.eq13_rad_s
            )?;
        }
        Err(reason) => {
            crate::say!("eq. (11) sqrt(k_s/(M_r + m_n sin^2 b)) n/a: {reason}")?;
            crate::say!("eq. (13) sqrt(k_s/M_r)                 n/a: {reason}")?;
        }
    }
    if result.at_bracket_end {
        crate::note!(
            "warning: the smallest force of the scan lies at an end of the bracket {}:{}; the minimum may lie outside it (widen --bracket)",
            args.bracket.0, args.bracket.1
        );
    }
    if let Some(path) = &args.json {
        let json = crate::provenance::with_json(
            serde_json::json!({
                "machine": machine.machine.name,
                "settings": base,
                "scheme": options.scheme,
                "bracket_rad_s": [args.bracket.0, args.bracket.1],
                "omega_tolerance_rad_s": args.omega_tolerance,
                "result": result,
                "estimates": estimates.as_ref().ok(),
                "estimates_not_applicable": estimates.as_ref().err(),
            }),
            &model.provenance,
        );
        let text = serde_json::to_string_pretty(&json).map_err(|e| CliError::output(path, e))?;
        crate::files::write_atomically(path, text.as_bytes())?;
    }
    print_warnings("at the optimum", &b.warnings);
    strict_outcome(&args.steady, b.warnings.len())
}
