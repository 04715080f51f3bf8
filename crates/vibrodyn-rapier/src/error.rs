//! Errors of the rapier bed.

/// Why a rapier bed could not be made.
#[derive(Debug, thiserror::Error)]
pub enum RapierError {
    /// A parameter breaks its rule.
    #[error("key `{key}`: {rule}")]
    Config {
        /// The key.
        key: &'static str,
        /// The rule, with the value.
        rule: String,
    },
    /// The fill failed.
    #[error("fill: {0}")]
    Fill(#[from] vibrodyn_dem::DemError),
}

/// `Err` naming `key` unless `value` is finite and > 0.
pub(crate) fn positive(key: &'static str, value: f64) -> Result<(), RapierError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(RapierError::Config {
            key,
            rule: format!("must be finite and > 0 (got {value})"),
        })
    }
}
