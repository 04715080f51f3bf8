//! Error types: invalid law parameters ([`ConfigError`]) and species-table problems ([`TableError`]).

use thiserror::Error;

/// A contact-law parameter broke one of its rules.
///
/// The message names the law, the configuration key (as spelled in TOML) and the rule,
/// e.g. ``hertz_stajerman: `restitution` = 1.5 is invalid: must be in (0, 1]``.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConfigError {
    /// A numeric parameter is out of its admissible range (or not finite).
    #[error("{law}: `{key}` = {value} is invalid: {rule}")]
    InvalidParameter {
        /// Law tag, e.g. `"hertz_stajerman"`.
        law: &'static str,
        /// Configuration key, e.g. `"restitution"`.
        key: &'static str,
        /// The offending value.
        value: f64,
        /// Human-readable rule that was broken, e.g. `"must be in (0, 1]"`.
        rule: &'static str,
    },
}

/// A problem with a [`crate::ContactTable`]: unknown species, duplicate or missing pairs.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TableError {
    /// Two species were given the same name.
    #[error("species `{0}` is defined more than once")]
    DuplicateSpecies(String),
    /// A species name that is not in the table.
    #[error("unknown species `{0}`")]
    UnknownSpecies(String),
    /// A species id that does not belong to this table.
    #[error("unknown species id {0}")]
    UnknownSpeciesId(usize),
    /// More species than a [`crate::SpeciesId`] can index.
    #[error("too many species (at most {max})")]
    TooManySpecies {
        /// Maximum number of species.
        max: usize,
    },
    /// A species name is empty.
    #[error("species name must not be empty")]
    EmptySpeciesName,
    /// No contact parameters were set for this (unordered) pair.
    #[error("no contact parameters for species pair (`{a}`, `{b}`)")]
    MissingPair {
        /// First species name.
        a: String,
        /// Second species name.
        b: String,
    },
    /// The same (unordered) pair was configured twice.
    #[error("species pair (`{a}`, `{b}`) is configured more than once")]
    DuplicatePair {
        /// First species name.
        a: String,
        /// Second species name.
        b: String,
    },
    /// The parameters given for a pair are invalid.
    #[error("species pair (`{a}`, `{b}`): {source}")]
    InvalidPair {
        /// First species name.
        a: String,
        /// Second species name.
        b: String,
        /// The parameter error.
        #[source]
        source: ConfigError,
    },
}

/// Rule checks shared by the laws' `validate()` methods.
pub(crate) mod rules {
    use super::ConfigError;

    fn fail(law: &'static str, key: &'static str, value: f64, rule: &'static str) -> ConfigError {
        ConfigError::InvalidParameter {
            law,
            key,
            value,
            rule,
        }
    }

    /// `value` finite and `> 0`.
    pub fn positive(law: &'static str, key: &'static str, value: f64) -> Result<(), ConfigError> {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(fail(law, key, value, "must be finite and > 0"))
        }
    }

    /// `value` finite and `>= 0`.
    pub fn non_negative(
        law: &'static str,
        key: &'static str,
        value: f64,
    ) -> Result<(), ConfigError> {
        if value.is_finite() && value >= 0.0 {
            Ok(())
        } else {
            Err(fail(law, key, value, "must be finite and >= 0"))
        }
    }

    /// `value` finite and `>= 1` (contact exponents).
    pub fn exponent(law: &'static str, key: &'static str, value: f64) -> Result<(), ConfigError> {
        if value.is_finite() && value >= 1.0 {
            Ok(())
        } else {
            Err(fail(law, key, value, "must be finite and >= 1"))
        }
    }

    /// `value` in `(0, 1]` (coefficients of restitution).
    pub fn restitution(
        law: &'static str,
        key: &'static str,
        value: f64,
    ) -> Result<(), ConfigError> {
        if value > 0.0 && value <= 1.0 {
            Ok(())
        } else {
            Err(fail(law, key, value, "must be in (0, 1]"))
        }
    }
}
