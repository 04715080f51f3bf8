//! Errors of drawing a figure.

use std::path::PathBuf;

/// Why a figure could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The figure has nothing finite to draw (or a log axis has no positive value).
    #[error("figure `{title}` has no drawable data: {reason}")]
    NoData {
        /// Figure title.
        title: String,
        /// What is missing.
        reason: String,
    },
    /// The drawing backend failed (e.g. the file cannot be written).
    #[error("cannot draw figure `{path}`: {message}")]
    Backend {
        /// Output path.
        path: PathBuf,
        /// Backend message.
        message: String,
    },
}
