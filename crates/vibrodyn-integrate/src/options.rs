//! Run options shared by all schemes (output spacing, divergence scale, limits).

use crate::error::ConfigError;
use serde::{Deserialize, Serialize};

/// Options of one integration run, independent of the scheme.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunOptions {
    /// Spacing of observer outputs. dopri5: exact times `t0 + k dt` from the
    /// dense output. Fixed-step schemes: every `round(dt / step_s)`-th step.
    /// `None` (default): every natural step.
    pub output_interval_s: Option<f64>,
    /// Default divergence limit is `divergence_factor * (|x(t0)| + 1)` per
    /// coordinate unless the system provides a scale (default `1e6`).
    pub divergence_factor: f64,
    /// Maximum number of accepted + rejected steps (default `u64::MAX`).
    pub max_steps: u64,
    /// Absolute time tolerance of dopri5 event location (default `1e-12` s).
    /// Roots within `4 * event_time_tol_s` of `t0` are ignored (restart after an event).
    pub event_time_tol_s: f64,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            output_interval_s: None,
            divergence_factor: 1e6,
            max_steps: u64::MAX,
            event_time_tol_s: 1e-12,
        }
    }
}

impl RunOptions {
    /// Checks every rule; the error names the key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if let Some(dt) = self.output_interval_s {
            if !(dt > 0.0 && dt.is_finite()) {
                return Err(ConfigError::Invalid {
                    key: "output_interval_s",
                    value: dt,
                    rule: "must be finite and > 0",
                });
            }
        }
        if self.divergence_factor.is_nan() || self.divergence_factor <= 0.0 {
            return Err(ConfigError::Invalid {
                key: "divergence_factor",
                value: self.divergence_factor,
                rule: "must be > 0",
            });
        }
        if !(self.event_time_tol_s > 0.0 && self.event_time_tol_s.is_finite()) {
            return Err(ConfigError::Invalid {
                key: "event_time_tol_s",
                value: self.event_time_tol_s,
                rule: "must be finite and > 0",
            });
        }
        Ok(())
    }
}
