//! Errors of the frequency-response solver.

/// Why a frequency response could not be computed.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum HarmonicError {
    /// The frequency is negative or not finite.
    #[error("omega must be a non-negative finite frequency in rad/s (got {omega_rad_s})")]
    BadFrequency {
        /// The frequency asked for.
        omega_rad_s: f64,
    },
    /// The dynamic stiffness matrix cannot be inverted at this frequency.
    #[error(
        "the dynamic stiffness matrix is singular at omega = {omega_rad_s} rad/s: a body that is \
         not connected to the ground (at omega = 0), or an undamped resonance exactly at this frequency"
    )]
    Singular {
        /// The frequency at which the solve failed.
        omega_rad_s: f64,
    },
    /// A frequency range is malformed.
    #[error("frequency range `{text}`: {rule}")]
    BadRange {
        /// The range as written.
        text: String,
        /// The rule it breaks.
        rule: String,
    },
}
