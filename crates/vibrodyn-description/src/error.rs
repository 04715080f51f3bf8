//! Errors of reading and validating a machine description.

use std::path::PathBuf;

/// Why a machine description could not be read or is not a valid machine.
#[derive(Debug, thiserror::Error)]
pub enum DescriptionError {
    /// The file could not be read.
    #[error("cannot read machine description `{path}`: {source}")]
    Io {
        /// The path that was asked for.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The file is not valid TOML or does not match the format (unknown key, wrong type, ...).
    #[error("machine description `{origin}` does not match the format: {message}")]
    Parse {
        /// Where the text came from (a path or a label).
        origin: String,
        /// The parser's message, with line and column.
        message: String,
    },
    /// A value breaks a rule of the format.
    #[error("machine description `{origin}`: key `{key}`: {rule}")]
    Invalid {
        /// Where the text came from (a path or a label).
        origin: String,
        /// The offending key, e.g. `body[1].mass_kg`.
        key: String,
        /// The rule that was broken, e.g. "must be positive and finite (got -3)".
        rule: String,
    },
}
