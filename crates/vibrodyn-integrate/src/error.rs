//! Error types: configuration errors and run-time integration errors.

use crate::divergence::StateQuantity;
use thiserror::Error;

/// A scheme or run configuration that breaks a rule. Messages name the key and the rule.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConfigError {
    /// A numeric key violates its rule (e.g. `step_s` must be > 0).
    #[error("invalid `{key}` = {value}: {rule}")]
    Invalid {
        /// The offending key, as spelled in the config.
        key: &'static str,
        /// The rejected value.
        value: f64,
        /// The rule it breaks.
        rule: &'static str,
    },
    /// The scheme name is not known.
    #[error("unknown integration scheme `{name}` (known: rk4, rkc, symplectic_euler, velocity_verlet, dopri5, hht_alpha)")]
    UnknownScheme {
        /// The name given.
        name: String,
    },
    /// A key that the scheme does not accept.
    #[error("unknown key `{key}` for scheme `{scheme}` (allowed: {allowed})")]
    UnknownKey {
        /// Scheme name.
        scheme: &'static str,
        /// The key given.
        key: String,
        /// Comma-separated list of accepted keys.
        allowed: &'static str,
    },
    /// A `key=value` pair whose value does not parse.
    #[error("cannot parse `{key}={value}`: expected `key=number`")]
    BadValue {
        /// The key (possibly empty).
        key: String,
        /// The text that failed to parse.
        value: String,
    },
}

/// Why a single step of a scheme failed (converted to [`IntegrationError`] by the driver).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StepFailure {
    /// Newton iterations did not converge.
    #[error("Newton iteration did not converge after {iterations} iterations (last scaled increment {increment:e})")]
    NewtonNotConverged {
        /// Iterations performed.
        iterations: usize,
        /// Last scaled increment norm.
        increment: f64,
    },
    /// The Newton matrix is numerically singular.
    #[error("singular Newton matrix")]
    SingularMatrix,
    /// The system's implicit solve of its rate-dependent forces failed (`split_rk4`).
    #[error("{0}")]
    Relaxation(String),
}

/// Failure of an integration run. On any error the caller's state holds the
/// last good (finite) state, never NaN.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum IntegrationError {
    /// Invalid configuration.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// State vectors do not match the system dimension.
    #[error("state has {got} {what} but the system has {expected} degrees of freedom")]
    DimensionMismatch {
        /// `"positions"` or `"velocities"`.
        what: &'static str,
        /// `system.dof()`.
        expected: usize,
        /// Length supplied.
        got: usize,
    },
    /// `t_end < t0` or a non-finite time.
    #[error("invalid time span t0 = {t0} s, t_end = {t_end} s (need finite t_end >= t0)")]
    InvalidTimeSpan {
        /// Start time.
        t0: f64,
        /// End time.
        t_end: f64,
    },
    /// The initial state is non-finite.
    #[error("initial {quantity} of `{coordinate}` is not finite ({value})")]
    NonFiniteInitialState {
        /// Coordinate name.
        coordinate: String,
        /// Position or velocity.
        quantity: StateQuantity,
        /// The value.
        value: f64,
    },
    /// The state became non-finite or exceeded its divergence scale.
    #[error(
        "integration diverged at t = {time_s} s: {quantity} of `{coordinate}` = {value:e}; {hint}"
    )]
    Diverged {
        /// Time at the end of the offending step.
        time_s: f64,
        /// Name of the coordinate (from [`crate::SecondOrderSystem::coordinate_name`]).
        coordinate: String,
        /// Whether the position or the velocity diverged.
        quantity: StateQuantity,
        /// The offending value (may be infinite or NaN; the returned state is not).
        value: f64,
        /// What to do about it, quoting step and fastest period where known.
        hint: String,
    },
    /// The system's own [`crate::SecondOrderSystem::check_state`] rejected the state.
    #[error("system rejected the state at t = {time_s} s: {reason}")]
    InvalidState {
        /// Time at the end of the offending step.
        time_s: f64,
        /// The system's reason.
        reason: String,
    },
    /// The adaptive step size fell below `min_step_s`.
    #[error("step size {step_s:e} s fell below min_step_s = {min_step_s:e} s at t = {time_s} s; the problem may be too stiff for dopri5 (try hht_alpha) or the tolerances too tight")]
    StepSizeTooSmall {
        /// Current time.
        time_s: f64,
        /// Proposed step.
        step_s: f64,
        /// Configured minimum.
        min_step_s: f64,
    },
    /// A step of an implicit scheme failed.
    #[error("step from t = {time_s} s with step_s = {step_s:e} s failed: {failure}; reduce step_s or check the Jacobian")]
    StepFailed {
        /// Time at the start of the step.
        time_s: f64,
        /// Step size.
        step_s: f64,
        /// What went wrong.
        failure: StepFailure,
    },
    /// The scheme needs something of the system that it does not offer.
    #[error("scheme {scheme} cannot run this system: {why}")]
    Unsupported {
        /// The scheme's name.
        scheme: &'static str,
        /// What the system lacks.
        why: String,
    },
    /// `max_steps` exhausted before `t_end`.
    #[error("maximum number of steps ({max_steps}) reached at t = {time_s} s")]
    TooManySteps {
        /// Time reached.
        time_s: f64,
        /// Configured limit.
        max_steps: u64,
    },
}
