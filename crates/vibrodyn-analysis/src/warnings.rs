//! What makes a computed steady state untrustworthy, found by checks with stated tolerances: a run
//! that did not converge, a rotor beyond its motor's breakdown (stalled), a power balance that
//! does not close, a fixed step beyond the explicit stability limit the tool states, an adaptive
//! scheme's steps too long for the window's quadrature.
//!
//! A warning does not make a run fail: the result is still written (a sweep through resonance
//! legitimately holds stalled points). The command line prints every warning and, with
//! `--strict`, exits with status 3 when there is one.

use crate::SteadyState;
use vibrodyn_build::CompiledMachine;
use vibrodyn_integrate::Scheme;

/// The largest residual of the power balance, motors minus (dampers + contacts + friction +
/// dE/dt), as a fraction of the motors' input: 5 %.
pub const POWER_BALANCE_TOLERANCE: f64 = 0.05;

/// Why a steady state should not be trusted as it is.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Warning {
    /// No two consecutive windows agreed before the time limit.
    NotConverged {
        /// Windows integrated.
        windows: usize,
        /// Simulated time, s.
        simulated_s: f64,
    },
    /// The rotor turns slower than the motor's breakdown speed (supply minus the slip at
    /// stall): the motor is on the unstable branch of its characteristic and cannot keep it.
    RotorStalled {
        /// The motor.
        motor: String,
        /// Rotor speed, rad/s.
        omega_rad_s: f64,
        /// The motor's breakdown speed, rad/s.
        breakdown_rad_s: f64,
    },
    /// The window-averaged power flows do not balance within [`POWER_BALANCE_TOLERANCE`].
    PowerBalance {
        /// Motors' input, W.
        motors_w: f64,
        /// Motors minus dampers, contacts, friction and the energy rate, W.
        residual_w: f64,
    },
    /// The throw coefficient aimed at was not achieved within the tolerance
    /// ([`crate::steady_state_at_throw`]).
    ThrowMissed {
        /// The target.
        target: f64,
        /// What the last run achieved.
        achieved: f64,
        /// Steady states computed.
        runs: usize,
    },
    /// An adaptive scheme's uneven steps measured too far apart for the window's trapezoidal
    /// quadrature: its relative error, estimated as `(2 w dt)^2 / 12` for samples `dt` apart (a
    /// signal at the excitation frequency `w` times the demodulating `e^{-i w t}` oscillates at
    /// `2 w`), exceeds [`QUADRATURE_TOLERANCE`] (docs/integrators.md, "Why not `dopri5` in a
    /// steady state"). Equal steps do not have this error.
    CoarseSampling {
        /// The scheme.
        scheme: String,
        /// The largest time between consecutive measured states of the last window, s.
        interval_s: f64,
        /// The excitation period, s.
        period_s: f64,
        /// The estimated relative quadrature error, `(2 w dt)^2 / 12`.
        error_estimate: f64,
    },
    /// An explicit fixed step longer than the fastest period over pi (docs/integrators.md).
    StepBeyondLimit {
        /// The scheme.
        scheme: String,
        /// Its step, s.
        step_s: f64,
        /// The limit, s.
        limit_s: f64,
    },
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Warning::NotConverged {
                windows,
                simulated_s,
            } => write!(
                f,
                "not converged: {windows} windows in {simulated_s:.2} s did not agree within the \
                 tolerance; the values are the last window's (raise --max-time)"
            ),
            Warning::RotorStalled {
                motor,
                omega_rad_s,
                breakdown_rad_s,
            } => write!(
                f,
                "rotor stalled: it turns at {omega_rad_s:.2} rad/s, below the breakdown speed \
                 {breakdown_rad_s:.2} rad/s of motor `{motor}`; the motor cannot bring it to the \
                 supply speed (the load or the unbalance is too large for it)"
            ),
            Warning::PowerBalance {
                motors_w,
                residual_w,
            } => write!(
                f,
                "power balance does not close: motors {motors_w:.1} W minus dissipation and dE/dt \
                 leaves {residual_w:.1} W ({:.1} % of the input, tolerance {:.0} %); the step does \
                 not resolve the contact and friction powers, or the integration gains or loses \
                 energy: reduce the step",
                100.0 * residual_w / motors_w.abs().max(f64::MIN_POSITIVE),
                100.0 * POWER_BALANCE_TOLERANCE
            ),
            Warning::ThrowMissed {
                target,
                achieved,
                runs,
            } => write!(
                f,
                "throw missed: K = {achieved:.4} achieved after {runs} runs, aimed at {target} \
                 ({:+.2} %); the eccentricity cannot reach it (an irregular motion, or a stalled \
                 rotor)",
                100.0 * (achieved / target - 1.0)
            ),
            Warning::CoarseSampling {
                scheme,
                interval_s,
                period_s,
                error_estimate,
            } => write!(
                f,
                "{scheme} measured states up to {interval_s:.3e} s apart ({:.1} per excitation \
                 period of {period_s:.4} s) with uneven steps: the window's quadrature may be off \
                 by about {:.2} % (tolerance {:.1} %); cap the step (`max_step_s`), measure every \
                 step (--sample-every 1) or use a fixed-step scheme",
                period_s / interval_s.max(f64::MIN_POSITIVE),
                100.0 * error_estimate,
                100.0 * QUADRATURE_TOLERANCE
            ),
            Warning::StepBeyondLimit {
                scheme,
                step_s,
                limit_s,
            } => write!(
                f,
                "{scheme} step_s = {step_s:e} s is beyond the explicit stability limit {limit_s:.3e} s \
                 (the fastest period over pi, docs/integrators.md); the results may be a numerical \
                 artefact: reduce step_s"
            ),
        }
    }
}

/// The largest estimated relative error of a window's trapezoidal quadrature over uneven steps,
/// `(2 w dt)^2 / 12`, that passes without a warning: 1e-3, a tenth of the 1 % the sweeps are run at.
pub const QUADRATURE_TOLERANCE: f64 = 1e-3;

/// The [`Warning::CoarseSampling`] of a window of `measure` at the excitation frequency
/// `omega_rad_s`, for an adaptive `scheme` (fixed steps are equal and give none).
pub fn sampling_warning(
    scheme: &Scheme,
    measure: &crate::WindowMeasure,
    omega_rad_s: f64,
) -> Option<Warning> {
    if scheme.step_s().is_some() {
        return None;
    }
    let interval_s = measure.largest_sample_interval_s;
    let error_estimate = (2.0 * omega_rad_s * interval_s).powi(2) / 12.0;
    (error_estimate > QUADRATURE_TOLERANCE).then(|| Warning::CoarseSampling {
        scheme: scheme.name().to_string(),
        interval_s,
        period_s: 2.0 * std::f64::consts::PI / omega_rad_s,
        error_estimate,
    })
}

/// The explicit step limit of `machine`: its fastest period over pi, if it reports one.
pub fn step_limit_s(machine: &CompiledMachine) -> Option<f64> {
    use vibrodyn_integrate::SecondOrderSystem;
    over_pi(machine.system().fastest_period())
}

/// The step limit of the explicit part of the splitting scheme on `machine`: its fastest
/// period without the rates of the forces its feeds split off, over pi.
pub fn split_step_limit_s(machine: &CompiledMachine) -> Option<f64> {
    use vibrodyn_integrate::SecondOrderSystem;
    over_pi(machine.system().fastest_period_without_rate_forces())
}

fn over_pi(period_s: Option<f64>) -> Option<f64> {
    period_s
        .filter(|p| p.is_finite() && *p > 0.0)
        .map(|p| p / std::f64::consts::PI)
}

/// The warning for an explicit fixed-step `scheme` beyond `machine`'s step limit, if any (for
/// `split_rk4`, the limit of its explicit part).
pub fn step_warning(machine: &CompiledMachine, scheme: &Scheme) -> Option<Warning> {
    let step_s = scheme.step_s()?;
    let limit_s = if matches!(scheme, Scheme::SplitRk4(_)) {
        split_step_limit_s(machine)?
    } else {
        step_limit_s(machine)?
    };
    (scheme.is_explicit() && step_s > limit_s).then(|| Warning::StepBeyondLimit {
        scheme: scheme.name().to_string(),
        step_s,
        limit_s,
    })
}

/// The warnings of the steady state `result` of `machine` (convergence, stall, power balance).
pub fn result_warnings(machine: &CompiledMachine, result: &SteadyState) -> Vec<Warning> {
    let mut out = Vec::new();
    if !result.converged {
        out.push(Warning::NotConverged {
            windows: result.windows,
            simulated_s: result.simulated_s,
        });
    }
    if let Some(slip) = result.slip_rad_s {
        if let Some(m) = machine
            .motors()
            .iter()
            .filter(|m| slip > m.stall_slip_rad_s)
            .min_by(|a, b| a.stall_slip_rad_s.total_cmp(&b.stall_slip_rad_s))
        {
            out.push(Warning::RotorStalled {
                motor: m.name.clone(),
                omega_rad_s: result.omega_rad_s,
                breakdown_rad_s: result.omega_rad_s + slip - m.stall_slip_rad_s,
            });
        }
    }
    let p = result.power;
    let residual_w = p.motors_w - (p.dampers_w + p.contacts_w + p.friction_w + p.energy_rate_w);
    if residual_w.abs() > POWER_BALANCE_TOLERANCE * p.motors_w.abs() {
        out.push(Warning::PowerBalance {
            motors_w: p.motors_w,
            residual_w,
        });
    }
    out
}
