//! Harmonic excitations acting on a body along the line of action.

use serde::{Deserialize, Serialize};

/// How the amplitude of a harmonic excitation depends on the frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ExcitationKind {
    /// Rotating unbalance (or a counter-rotating pair whose resultant is rectilinear): force
    /// amplitude `m e w^2` along the line of action. Give either `unbalance_kg_m` (the product `m e`
    /// of all rotors together) or a rated force at a rated frequency, from which `m e = P0 / w0^2`.
    RotatingUnbalance {
        /// Static unbalance `m e` of all rotors together, kg m.
        #[serde(default)]
        unbalance_kg_m: Option<f64>,
        /// Rated force amplitude `P0` in N at `rated_omega_rad_s`.
        #[serde(default)]
        rated_force_n: Option<f64>,
        /// Rated circular frequency in rad/s at which the force amplitude is `rated_force_n`.
        #[serde(default)]
        rated_omega_rad_s: Option<f64>,
    },
    /// A force of constant amplitude, whatever the frequency.
    ConstantAmplitude {
        /// Force amplitude in N.
        amplitude_n: f64,
    },
}

/// A harmonic force `F(w) cos(w t + phase)` acting on one body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExcitationDescription {
    /// Unique name.
    pub name: String,
    /// The body the force acts on.
    pub body: String,
    /// Phase of the force in rad (default 0).
    #[serde(default)]
    pub phase_rad: f64,
    /// Amplitude law, e.g. `force = { kind = "constant_amplitude", amplitude_n = 100.0 }`.
    pub force: ExcitationKind,
    /// Free text: where the numbers come from.
    #[serde(default)]
    pub note: Option<String>,
}

impl ExcitationDescription {
    /// Force amplitude in N at circular frequency `omega_rad_s`. Assumes a validated description.
    pub fn amplitude_n(&self, omega_rad_s: f64) -> f64 {
        match self.force {
            ExcitationKind::RotatingUnbalance { .. } => {
                self.unbalance_kg_m().unwrap_or(0.0) * omega_rad_s * omega_rad_s
            }
            ExcitationKind::ConstantAmplitude { amplitude_n } => amplitude_n,
        }
    }

    /// The static unbalance `m e` in kg m of a rotating-unbalance excitation (None otherwise or when
    /// it is not specified consistently).
    pub fn unbalance_kg_m(&self) -> Option<f64> {
        match self.force {
            ExcitationKind::RotatingUnbalance {
                unbalance_kg_m: Some(me),
                rated_force_n: None,
                rated_omega_rad_s: None,
            } => Some(me),
            ExcitationKind::RotatingUnbalance {
                unbalance_kg_m: None,
                rated_force_n: Some(p0),
                rated_omega_rad_s: Some(w0),
            } => Some(p0 / (w0 * w0)),
            _ => None,
        }
    }
}
