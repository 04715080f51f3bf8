//! `LammpsError`: every failure of the LAMMPS bed, naming the parameter and the rule, or the
//! LAMMPS command and LAMMPS' own message.

use thiserror::Error;

/// Errors of the LAMMPS bed.
#[derive(Debug, Error)]
pub enum LammpsError {
    /// The crate was compiled without its `lammps` feature, so there is no LAMMPS to run.
    #[error(
        "built without the `lammps` feature (needs Debian's liblammps-dev; build with --features lammps)"
    )]
    NotBuilt,
    /// An input value breaks a rule (`parameter` names it).
    #[error("invalid `{parameter}`: {rule}")]
    Invalid {
        /// Name of the offending parameter.
        parameter: String,
        /// The rule it breaks, with the value.
        rule: String,
    },
    /// LAMMPS reported an error for a command (only possible when the library was built with
    /// C++ exceptions; otherwise LAMMPS ends the process itself).
    #[error("LAMMPS error in `{command}`: {message}")]
    Lammps {
        /// The command (or library call) that failed.
        command: String,
        /// LAMMPS' message.
        message: String,
    },
    /// A library call returned no data (a missing compute or fix, or a failed open).
    #[error("LAMMPS returned no data for {what}")]
    Missing {
        /// What was asked for.
        what: String,
    },
    /// The LAMMPS state is not what the bed expects (step count, sample count).
    #[error("LAMMPS state mismatch: {0}")]
    State(String),
    /// MPI was finalised by [`crate::finalize_mpi`]; no LAMMPS instance can be made after it.
    #[error("MPI has been finalised in this process; no LAMMPS instance can be opened any more")]
    MpiFinalized,
    /// A temporary file could not be written.
    #[error("{path}: {source}")]
    Io {
        /// File path.
        path: String,
        /// Underlying error.
        source: std::io::Error,
    },
}

impl LammpsError {
    /// An [`LammpsError::Invalid`] for `parameter` breaking `rule`.
    pub fn invalid(parameter: impl Into<String>, rule: impl Into<String>) -> Self {
        Self::Invalid {
            parameter: parameter.into(),
            rule: rule.into(),
        }
    }
}

/// `value` must be finite and > 0.
pub(crate) fn positive(parameter: &str, value: f64) -> Result<(), LammpsError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(LammpsError::invalid(
            parameter,
            format!("must be finite and > 0, got {value}"),
        ))
    }
}

/// `value` must be finite.
pub(crate) fn finite(parameter: &str, value: f64) -> Result<(), LammpsError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(LammpsError::invalid(
            parameter,
            format!("must be finite, got {value}"),
        ))
    }
}
