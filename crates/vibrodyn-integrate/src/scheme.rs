//! Scheme selection: the serde-deserializable config enum and its `FromStr` syntax.
//!
//! Config (TOML shown; any serde format works), tagged by `scheme`:
//!
//! ```toml
//! scheme = "dopri5"
//! rtol = 1e-8
//! atol = 1e-10
//! ```
//!
//! CLI syntax (`FromStr`): `name` or `name:key=value,key=value`, e.g.
//! `hht_alpha:step_s=1e-4,alpha=-0.2`. Unknown keys are rejected and every
//! value is validated (the error names the key and the rule).

use crate::error::ConfigError;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Config of a fixed-step explicit scheme.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FixedStepConfig {
    /// Step size in seconds (default `1e-4`).
    pub step_s: f64,
}

impl Default for FixedStepConfig {
    fn default() -> Self {
        Self { step_s: 1e-4 }
    }
}

/// Config of the damped Runge–Kutta–Chebyshev scheme.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RkcConfig {
    /// Step size in seconds (default `1e-4`).
    pub step_s: f64,
    /// Stages, one evaluation each (default 3; 2 is Heun's method).
    pub stages: usize,
}

impl Default for RkcConfig {
    fn default() -> Self {
        Self {
            step_s: 1e-4,
            stages: 3,
        }
    }
}

const RKC_KEYS: &str = "step_s, stages";

impl RkcConfig {
    /// Checks every rule; the error names the key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("step_s", self.step_s)?;
        check(
            "stages",
            self.stages as f64,
            (2..=64).contains(&self.stages),
            "must be in 2..=64",
        )
    }

    fn set(&mut self, key: &str, value: &str) -> Result<(), ConfigError> {
        match key {
            "step_s" => self.step_s = parse_f64(key, value)?,
            "stages" => {
                self.stages = value.parse().map_err(|_| ConfigError::BadValue {
                    key: key.to_string(),
                    value: value.to_string(),
                })?
            }
            _ => {
                return Err(ConfigError::UnknownKey {
                    scheme: "rkc",
                    key: key.to_string(),
                    allowed: RKC_KEYS,
                })
            }
        }
        Ok(())
    }
}

/// Config of the adaptive Dormand–Prince 5(4) scheme.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Dopri5Config {
    /// Relative tolerance (default `1e-6`).
    pub rtol: f64,
    /// Absolute tolerance (default `1e-9`).
    pub atol: f64,
    /// First step; `None` (default) picks it automatically (Hairer's `hinit`).
    pub initial_step_s: Option<f64>,
    /// Smallest allowed step; going below stops the run (default `1e-12` s).
    pub min_step_s: f64,
    /// Largest allowed step (default: unlimited, i.e. the time span).
    pub max_step_s: Option<f64>,
    /// Safety factor of the step-size controller (default `0.9`).
    pub safety: f64,
    /// PI stabilisation exponent beta (Hairer's default `0.04`; `0` gives the
    /// classic I controller). The proportional exponent is `0.2 - 0.75 beta`.
    pub beta: f64,
    /// Smallest step ratio `h_new / h` (default `0.2`).
    pub fac_min: f64,
    /// Largest step ratio `h_new / h` (default `10`).
    pub fac_max: f64,
}

impl Default for Dopri5Config {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-9,
            initial_step_s: None,
            min_step_s: 1e-12,
            max_step_s: None,
            safety: 0.9,
            beta: 0.04,
            fac_min: 0.2,
            fac_max: 10.0,
        }
    }
}

/// Config of the implicit HHT-alpha scheme.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HhtAlphaConfig {
    /// Step size in seconds (default `1e-4`).
    pub step_s: f64,
    /// HHT alpha in `[-1/3, 0]` (default `-0.1`); `0` is Newmark average
    /// acceleration (trapezoidal, no numerical damping), `-1/3` damps most.
    pub alpha: f64,
    /// Newmark gamma; default `1/2 - alpha`.
    pub gamma: Option<f64>,
    /// Newmark beta; default `(1 - alpha)^2 / 4`.
    pub beta: Option<f64>,
    /// Newton convergence tolerance on the relative acceleration increment
    /// `|da|_inf <= tol max(|a_{n+1}|, |a_n|, |A_n|, |q_{n+1}|/(beta h^2), |v_{n+1}|/(gamma h))_inf`
    /// (default `1e-10`).
    pub newton_tol: f64,
    /// Maximum Newton iterations per step (default `20`).
    pub max_newton_iter: usize,
}

impl Default for HhtAlphaConfig {
    fn default() -> Self {
        Self {
            step_s: 1e-4,
            alpha: -0.1,
            gamma: None,
            beta: None,
            newton_tol: 1e-10,
            max_newton_iter: 20,
        }
    }
}

impl HhtAlphaConfig {
    /// Effective gamma (`1/2 - alpha` unless set).
    pub fn gamma_value(&self) -> f64 {
        self.gamma.unwrap_or(0.5 - self.alpha)
    }
    /// Effective beta (`(1 - alpha)^2 / 4` unless set).
    pub fn beta_value(&self) -> f64 {
        self.beta
            .unwrap_or(0.25 * (1.0 - self.alpha) * (1.0 - self.alpha))
    }
}

/// The library's default scheme, in the [`Scheme`] syntax: classic RK4 at 2.5e-5 s (the
/// steady-state engine's, the control runs' and the Python module's default).
pub const DEFAULT_SCHEME: &str = "rk4:step_s=2.5e-5";

/// The integration scheme and its parameters, selected by name.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "scheme", rename_all = "snake_case", try_from = "RawScheme")]
pub enum Scheme {
    /// Classic fourth-order Runge–Kutta on `y = [q, v]`.
    Rk4(FixedStepConfig),
    /// Damped Runge–Kutta–Chebyshev of order 2 ([`crate::rkc`]): long real stability interval.
    Rkc(RkcConfig),
    /// Semi-implicit (symplectic) Euler: kick then drift.
    SymplecticEuler(FixedStepConfig),
    /// Velocity Verlet (kick-drift-kick).
    VelocityVerlet(FixedStepConfig),
    /// Adaptive Dormand–Prince 5(4) with PI control and dense output.
    Dopri5(Dopri5Config),
    /// Implicit HHT-alpha (Hilber–Hughes–Taylor) with Newton iterations.
    HhtAlpha(HhtAlphaConfig),
    /// Strang splitting ([`crate::split_rk4`]): the system's stiff rate-dependent forces solved
    /// implicitly by the system in two half steps around an RK4 step of the rest.
    SplitRk4(FixedStepConfig),
}

/// Unvalidated mirror of [`Scheme`] used for deserialization.
#[derive(Deserialize)]
#[serde(tag = "scheme", rename_all = "snake_case")]
enum RawScheme {
    Rk4(FixedStepConfig),
    Rkc(RkcConfig),
    SymplecticEuler(FixedStepConfig),
    VelocityVerlet(FixedStepConfig),
    Dopri5(Dopri5Config),
    HhtAlpha(HhtAlphaConfig),
    SplitRk4(FixedStepConfig),
}

impl TryFrom<RawScheme> for Scheme {
    type Error = ConfigError;
    fn try_from(raw: RawScheme) -> Result<Self, ConfigError> {
        let s = match raw {
            RawScheme::Rk4(c) => Scheme::Rk4(c),
            RawScheme::Rkc(c) => Scheme::Rkc(c),
            RawScheme::SymplecticEuler(c) => Scheme::SymplecticEuler(c),
            RawScheme::VelocityVerlet(c) => Scheme::VelocityVerlet(c),
            RawScheme::Dopri5(c) => Scheme::Dopri5(c),
            RawScheme::HhtAlpha(c) => Scheme::HhtAlpha(c),
            RawScheme::SplitRk4(c) => Scheme::SplitRk4(c),
        };
        s.validate()?;
        Ok(s)
    }
}

const FIXED_KEYS: &str = "step_s";
const DOPRI5_KEYS: &str =
    "rtol, atol, initial_step_s, min_step_s, max_step_s, safety, beta, fac_min, fac_max";
const HHT_KEYS: &str = "step_s, alpha, gamma, beta, newton_tol, max_newton_iter";

fn positive(key: &'static str, value: f64) -> Result<(), ConfigError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(ConfigError::Invalid {
            key,
            value,
            rule: "must be finite and > 0",
        })
    }
}

fn check(key: &'static str, value: f64, ok: bool, rule: &'static str) -> Result<(), ConfigError> {
    if ok && !value.is_nan() {
        Ok(())
    } else {
        Err(ConfigError::Invalid { key, value, rule })
    }
}

fn parse_f64(key: &str, value: &str) -> Result<f64, ConfigError> {
    value.parse::<f64>().map_err(|_| ConfigError::BadValue {
        key: key.to_string(),
        value: value.to_string(),
    })
}

impl FixedStepConfig {
    fn validate(&self) -> Result<(), ConfigError> {
        positive("step_s", self.step_s)
    }
    fn set(&mut self, scheme: &'static str, key: &str, value: &str) -> Result<(), ConfigError> {
        match key {
            "step_s" => self.step_s = parse_f64(key, value)?,
            _ => {
                return Err(ConfigError::UnknownKey {
                    scheme,
                    key: key.to_string(),
                    allowed: FIXED_KEYS,
                })
            }
        }
        Ok(())
    }
}

impl Dopri5Config {
    /// Checks every rule; the error names the key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("rtol", self.rtol)?;
        check("rtol", self.rtol, self.rtol < 1.0, "must be < 1")?;
        positive("atol", self.atol)?;
        if let Some(h) = self.initial_step_s {
            positive("initial_step_s", h)?;
        }
        check(
            "min_step_s",
            self.min_step_s,
            self.min_step_s >= 0.0 && self.min_step_s.is_finite(),
            "must be finite and >= 0",
        )?;
        if let Some(h) = self.max_step_s {
            positive("max_step_s", h)?;
            check(
                "max_step_s",
                h,
                h >= self.min_step_s,
                "must be >= min_step_s",
            )?;
        }
        check(
            "safety",
            self.safety,
            self.safety > 0.0 && self.safety < 1.0,
            "must be in (0, 1)",
        )?;
        check(
            "beta",
            self.beta,
            (0.0..=0.2).contains(&self.beta),
            "must be in [0, 0.2]",
        )?;
        check(
            "fac_min",
            self.fac_min,
            self.fac_min > 0.0 && self.fac_min <= 1.0,
            "must be in (0, 1]",
        )?;
        check(
            "fac_max",
            self.fac_max,
            self.fac_max >= 1.0 && self.fac_max.is_finite(),
            "must be finite and >= 1",
        )?;
        Ok(())
    }

    fn set(&mut self, key: &str, value: &str) -> Result<(), ConfigError> {
        let x = parse_f64(key, value)?;
        match key {
            "rtol" => self.rtol = x,
            "atol" => self.atol = x,
            "initial_step_s" => self.initial_step_s = Some(x),
            "min_step_s" => self.min_step_s = x,
            "max_step_s" => self.max_step_s = Some(x),
            "safety" => self.safety = x,
            "beta" => self.beta = x,
            "fac_min" => self.fac_min = x,
            "fac_max" => self.fac_max = x,
            _ => {
                return Err(ConfigError::UnknownKey {
                    scheme: "dopri5",
                    key: key.to_string(),
                    allowed: DOPRI5_KEYS,
                })
            }
        }
        Ok(())
    }
}

impl HhtAlphaConfig {
    /// Checks every rule; the error names the key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("step_s", self.step_s)?;
        check(
            "alpha",
            self.alpha,
            (-1.0 / 3.0 - 1e-12..=0.0).contains(&self.alpha),
            "must be in [-1/3, 0]",
        )?;
        let gamma = self.gamma_value();
        check(
            "gamma",
            gamma,
            (0.5..=1.5).contains(&gamma),
            "must be in [1/2, 3/2] (>= 1/2 for stability)",
        )?;
        let beta = self.beta_value();
        check(
            "beta",
            beta,
            beta >= 0.25 * (gamma + 0.5) * (gamma + 0.5) - 1e-12 && beta <= 1.0,
            "must satisfy (gamma + 1/2)^2 / 4 <= beta <= 1 (unconditional stability)",
        )?;
        positive("newton_tol", self.newton_tol)?;
        check(
            "max_newton_iter",
            self.max_newton_iter as f64,
            self.max_newton_iter >= 1,
            "must be >= 1",
        )?;
        Ok(())
    }

    fn set(&mut self, key: &str, value: &str) -> Result<(), ConfigError> {
        if key == "max_newton_iter" {
            self.max_newton_iter = value.parse().map_err(|_| ConfigError::BadValue {
                key: key.to_string(),
                value: value.to_string(),
            })?;
            return Ok(());
        }
        let x = parse_f64(key, value)?;
        match key {
            "step_s" => self.step_s = x,
            "alpha" => self.alpha = x,
            "gamma" => self.gamma = Some(x),
            "beta" => self.beta = Some(x),
            "newton_tol" => self.newton_tol = x,
            _ => {
                return Err(ConfigError::UnknownKey {
                    scheme: "hht_alpha",
                    key: key.to_string(),
                    allowed: HHT_KEYS,
                })
            }
        }
        Ok(())
    }
}

impl Scheme {
    /// All scheme names, as used in configs and on the command line.
    pub const NAMES: [&'static str; 7] = [
        "rk4",
        "rkc",
        "symplectic_euler",
        "velocity_verlet",
        "dopri5",
        "hht_alpha",
        "split_rk4",
    ];

    /// The scheme with default parameters for a name.
    pub fn from_name(name: &str) -> Result<Self, ConfigError> {
        Ok(match name {
            "rk4" => Scheme::Rk4(FixedStepConfig::default()),
            "rkc" => Scheme::Rkc(RkcConfig::default()),
            "symplectic_euler" => Scheme::SymplecticEuler(FixedStepConfig::default()),
            "velocity_verlet" => Scheme::VelocityVerlet(FixedStepConfig::default()),
            "dopri5" => Scheme::Dopri5(Dopri5Config::default()),
            "hht_alpha" => Scheme::HhtAlpha(HhtAlphaConfig::default()),
            "split_rk4" => Scheme::SplitRk4(FixedStepConfig::default()),
            _ => {
                return Err(ConfigError::UnknownScheme {
                    name: name.to_string(),
                })
            }
        })
    }

    /// The config name of the scheme (`"rk4"`, `"dopri5"`, ...).
    pub fn name(&self) -> &'static str {
        match self {
            Scheme::Rk4(_) => "rk4",
            Scheme::Rkc(_) => "rkc",
            Scheme::SymplecticEuler(_) => "symplectic_euler",
            Scheme::VelocityVerlet(_) => "velocity_verlet",
            Scheme::Dopri5(_) => "dopri5",
            Scheme::HhtAlpha(_) => "hht_alpha",
            Scheme::SplitRk4(_) => "split_rk4",
        }
    }

    /// Fixed step size, or `None` for the adaptive scheme.
    pub fn step_s(&self) -> Option<f64> {
        match self {
            Scheme::Rk4(c)
            | Scheme::SymplecticEuler(c)
            | Scheme::VelocityVerlet(c)
            | Scheme::SplitRk4(c) => Some(c.step_s),
            Scheme::HhtAlpha(c) => Some(c.step_s),
            Scheme::Rkc(c) => Some(c.step_s),
            Scheme::Dopri5(_) => None,
        }
    }

    /// `true` for explicit schemes (all but `hht_alpha`).
    pub fn is_explicit(&self) -> bool {
        !matches!(self, Scheme::HhtAlpha(_))
    }

    /// Checks every parameter; the error names the key and the rule.
    pub fn validate(&self) -> Result<(), ConfigError> {
        match self {
            Scheme::Rk4(c)
            | Scheme::SymplecticEuler(c)
            | Scheme::VelocityVerlet(c)
            | Scheme::SplitRk4(c) => c.validate(),
            Scheme::Dopri5(c) => c.validate(),
            Scheme::HhtAlpha(c) => c.validate(),
            Scheme::Rkc(c) => c.validate(),
        }
    }

    /// Sets one parameter from text (`key`, `value`), as in the CLI syntax.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ConfigError> {
        match self {
            Scheme::Rk4(c) => c.set("rk4", key, value),
            Scheme::Rkc(c) => c.set(key, value),
            Scheme::SymplecticEuler(c) => c.set("symplectic_euler", key, value),
            Scheme::VelocityVerlet(c) => c.set("velocity_verlet", key, value),
            Scheme::Dopri5(c) => c.set(key, value),
            Scheme::HhtAlpha(c) => c.set(key, value),
            Scheme::SplitRk4(c) => c.set("split_rk4", key, value),
        }
    }
}

impl FromStr for Scheme {
    type Err = ConfigError;

    /// Parses `name` or `name:key=value,key=value` and validates the result.
    fn from_str(s: &str) -> Result<Self, ConfigError> {
        let (name, rest) = s.split_once(':').unwrap_or((s, ""));
        let mut scheme = Scheme::from_name(name.trim())?;
        for kv in rest.split(',').map(str::trim).filter(|kv| !kv.is_empty()) {
            let (k, v) = kv.split_once('=').ok_or_else(|| ConfigError::BadValue {
                key: String::new(),
                value: kv.to_string(),
            })?;
            scheme.set(k.trim(), v.trim())?;
        }
        scheme.validate()?;
        Ok(scheme)
    }
}

impl fmt::Display for Scheme {
    /// Formats in the `FromStr` syntax, so that `to_string().parse()` round-trips.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:", self.name())?;
        match self {
            Scheme::Rk4(c)
            | Scheme::SymplecticEuler(c)
            | Scheme::VelocityVerlet(c)
            | Scheme::SplitRk4(c) => write!(f, "step_s={:e}", c.step_s),
            Scheme::Dopri5(c) => {
                write!(
                    f,
                    "rtol={:e},atol={:e},min_step_s={:e},safety={},beta={},fac_min={},fac_max={}",
                    c.rtol, c.atol, c.min_step_s, c.safety, c.beta, c.fac_min, c.fac_max
                )?;
                if let Some(h) = c.initial_step_s {
                    write!(f, ",initial_step_s={h:e}")?;
                }
                if let Some(h) = c.max_step_s {
                    write!(f, ",max_step_s={h:e}")?;
                }
                Ok(())
            }
            Scheme::Rkc(c) => write!(f, "step_s={:e},stages={}", c.step_s, c.stages),
            Scheme::HhtAlpha(c) => {
                write!(
                    f,
                    "step_s={:e},alpha={},newton_tol={:e},max_newton_iter={}",
                    c.step_s, c.alpha, c.newton_tol, c.max_newton_iter
                )?;
                if let Some(g) = c.gamma {
                    write!(f, ",gamma={g}")?;
                }
                if let Some(b) = c.beta {
                    write!(f, ",beta={b}")?;
                }
                Ok(())
            }
        }
    }
}
