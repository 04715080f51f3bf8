//! Damping of a spring element: none, viscous, or the paper's hysteretic loss factor.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The damping law of a spring element.
///
/// `hysteretic` is the paper's convention `b = psi k / (2 pi w)`: a viscous coefficient evaluated
/// at the excitation frequency `w`, so that the energy lost per cycle, `pi b w X^2 = psi k X^2 / 2`,
/// is the fraction `psi` of the peak strain energy `k X^2 / 2`, whatever the frequency. In the
/// frequency domain it is the complex stiffness `k (1 + i psi / (2 pi))`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum DampingDescription {
    /// No damping.
    #[default]
    None,
    /// A dashpot with a constant coefficient.
    Viscous {
        /// Damping coefficient in N s/m; must be non-negative and finite.
        coefficient_n_s_per_m: f64,
    },
    /// Hysteretic (frequency-independent loss) damping with loss factor `psi`.
    Hysteretic {
        /// Dissipation coefficient `psi` (energy lost per cycle over peak strain energy), >= 0.
        loss_factor_psi: f64,
    },
}

impl DampingDescription {
    /// The equivalent viscous coefficient in N s/m at circular frequency `omega_rad_s`, for a spring
    /// of stiffness `stiffness_n_per_m`. Hysteretic damping is infinite at zero frequency (its
    /// product with the frequency stays finite); use [`Self::loss_modulus_n_per_m`] there.
    pub fn viscous_equivalent_n_s_per_m(&self, stiffness_n_per_m: f64, omega_rad_s: f64) -> f64 {
        match *self {
            DampingDescription::None => 0.0,
            DampingDescription::Viscous {
                coefficient_n_s_per_m,
            } => coefficient_n_s_per_m,
            DampingDescription::Hysteretic { loss_factor_psi } => {
                loss_factor_psi * stiffness_n_per_m / (2.0 * PI * omega_rad_s)
            }
        }
    }

    /// The imaginary part `w b` of the complex stiffness `k + i w b`, in N/m, at `omega_rad_s`.
    pub fn loss_modulus_n_per_m(&self, stiffness_n_per_m: f64, omega_rad_s: f64) -> f64 {
        match *self {
            DampingDescription::None => 0.0,
            DampingDescription::Viscous {
                coefficient_n_s_per_m,
            } => coefficient_n_s_per_m * omega_rad_s,
            DampingDescription::Hysteretic { loss_factor_psi } => {
                loss_factor_psi * stiffness_n_per_m / (2.0 * PI)
            }
        }
    }
}
