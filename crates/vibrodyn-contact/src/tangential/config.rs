//! `TangentialLaw`: the serde-configurable enum over all built-in tangential laws.

use serde::{Deserialize, Serialize};

use super::{CundallStrack, RegularisedCoulomb, TangentialContactLaw, TangentialState};
use crate::ConfigError;

/// No friction at all (`law = "frictionless"`): the tangential force is always zero.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Frictionless {}

impl Frictionless {
    /// Tag of this law in configuration files.
    pub const LAW: &'static str = "frictionless";
}

impl TangentialContactLaw for Frictionless {
    fn force(&self, _: f64, _: f64, _: f64, state: &mut TangentialState) -> f64 {
        state.reset();
        0.0
    }

    fn stable_time_step(&self, _: f64, _: f64) -> f64 {
        f64::INFINITY
    }

    fn validate(&self) -> Result<(), ConfigError> {
        Ok(())
    }
}

/// Any built-in tangential law, selected in configuration by `law = "..."`:
///
/// ```toml
/// law = "regularised_coulomb"
/// friction_coefficient = 0.4
/// regularisation_velocity_m_per_s = 1.0e-3
/// ```
///
/// Unknown keys are rejected. Deserialisation does not check ranges: call
/// [`TangentialContactLaw::validate`] (or [`TangentialLaw::validated`]) afterwards.
/// The default is [`TangentialLaw::Frictionless`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum TangentialLaw {
    /// No friction (`law = "frictionless"`).
    Frictionless(Frictionless),
    /// Regularised Coulomb (`law = "regularised_coulomb"`).
    RegularisedCoulomb(RegularisedCoulomb),
    /// Cundall–Strack spring with slip limit (`law = "cundall_strack"`).
    CundallStrack(CundallStrack),
}

impl Default for TangentialLaw {
    fn default() -> Self {
        Self::Frictionless(Frictionless {})
    }
}

impl TangentialLaw {
    /// Configuration tag of the selected law.
    pub fn tag(&self) -> &'static str {
        match self {
            Self::Frictionless(_) => Frictionless::LAW,
            Self::RegularisedCoulomb(_) => RegularisedCoulomb::LAW,
            Self::CundallStrack(_) => CundallStrack::LAW,
        }
    }

    /// Friction coefficient μ (0 for frictionless).
    pub fn friction_coefficient(&self) -> f64 {
        match self {
            Self::Frictionless(_) => 0.0,
            Self::RegularisedCoulomb(l) => l.mu,
            Self::CundallStrack(l) => l.mu,
        }
    }

    /// Validate and return `self`.
    pub fn validated(self) -> Result<Self, ConfigError> {
        self.validate()?;
        Ok(self)
    }
}

impl TangentialContactLaw for TangentialLaw {
    #[inline]
    fn force(
        &self,
        normal_force: f64,
        slip_velocity: f64,
        dt: f64,
        state: &mut TangentialState,
    ) -> f64 {
        match self {
            Self::Frictionless(l) => l.force(normal_force, slip_velocity, dt, state),
            Self::RegularisedCoulomb(l) => l.force(normal_force, slip_velocity, dt, state),
            Self::CundallStrack(l) => l.force(normal_force, slip_velocity, dt, state),
        }
    }

    fn stable_time_step(&self, normal_force: f64, mass: f64) -> f64 {
        match self {
            Self::Frictionless(l) => l.stable_time_step(normal_force, mass),
            Self::RegularisedCoulomb(l) => l.stable_time_step(normal_force, mass),
            Self::CundallStrack(l) => l.stable_time_step(normal_force, mass),
        }
    }

    fn validate(&self) -> Result<(), ConfigError> {
        match self {
            Self::Frictionless(l) => l.validate(),
            Self::RegularisedCoulomb(l) => l.validate(),
            Self::CundallStrack(l) => l.validate(),
        }
    }
}

impl From<RegularisedCoulomb> for TangentialLaw {
    fn from(l: RegularisedCoulomb) -> Self {
        Self::RegularisedCoulomb(l)
    }
}

impl From<CundallStrack> for TangentialLaw {
    fn from(l: CundallStrack) -> Self {
        Self::CundallStrack(l)
    }
}

impl From<Frictionless> for TangentialLaw {
    fn from(l: Frictionless) -> Self {
        Self::Frictionless(l)
    }
}
