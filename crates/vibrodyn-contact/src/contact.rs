//! A contact model for one pair of species: a normal law plus a tangential law, their combined
//! per-contact state, and a single evaluation entry point.

use serde::{Deserialize, Serialize};

use crate::normal::{NormalContactLaw, NormalLaw, NormalState};
use crate::tangential::{TangentialContactLaw, TangentialLaw, TangentialState};
use crate::ConfigError;

/// Contact parameters of one species pair:
///
/// ```toml
/// [normal]
/// law = "hertz_stajerman"
/// stiffness_n_per_m_pow_p = 1.0e6
/// exponent_p = 1.5
/// restitution = 0.13
/// [tangential]            # optional, default frictionless
/// law = "regularised_coulomb"
/// friction_coefficient = 0.4
/// regularisation_velocity_m_per_s = 1.0e-3
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactParameters {
    /// Normal law.
    pub normal: NormalLaw,
    /// Tangential law (default: frictionless).
    #[serde(default)]
    pub tangential: TangentialLaw,
}

/// Combined per-contact memory (three machine words and a flag; `Copy`, `Default`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactState {
    /// Memory of the normal law.
    pub normal: NormalState,
    /// Memory of the tangential law.
    pub tangential: TangentialState,
}

/// Normal and tangential force of one contact evaluation \[N\].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactForce {
    /// Repulsive normal force (≥ 0).
    pub normal: f64,
    /// Tangential force on the body whose slip velocity was given (opposes slip).
    pub tangential: f64,
}

impl ContactParameters {
    /// Pair a normal and a tangential law (validated).
    pub fn new(
        normal: impl Into<NormalLaw>,
        tangential: impl Into<TangentialLaw>,
    ) -> Result<Self, ConfigError> {
        let p = Self {
            normal: normal.into(),
            tangential: tangential.into(),
        };
        p.validate()?;
        Ok(p)
    }

    /// Check both laws.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.normal.validate()?;
        self.tangential.validate()
    }

    /// Evaluate both laws for one step: normal force from `overlap`/`overlap_rate`, then the
    /// tangential force from that normal force and `slip_velocity`, advancing `state` by `dt`.
    #[inline]
    pub fn evaluate(
        &self,
        overlap: f64,
        overlap_rate: f64,
        slip_velocity: f64,
        dt: f64,
        state: &mut ContactState,
    ) -> ContactForce {
        let normal = self.normal.force(overlap, overlap_rate, &mut state.normal);
        let tangential = self
            .tangential
            .force(normal, slip_velocity, dt, &mut state.tangential);
        ContactForce { normal, tangential }
    }

    /// Smaller of the two laws' explicit step limits \[s\] at `overlap` for a body of `mass`,
    /// taking the normal force the loading branch gives at zero rate.
    pub fn stable_time_step(&self, overlap: f64, mass: f64) -> f64 {
        let normal_force = self.normal.force(overlap, 0.0, &mut NormalState::default());
        self.normal
            .stable_time_step(overlap, mass)
            .min(self.tangential.stable_time_step(normal_force, mass))
    }
}
