//! Coulomb friction, eq. (8), and its velocity-regularised form for explicit integration.

use crate::gt0;
use serde::{Deserialize, Serialize};

use super::{TangentialContactLaw, TangentialState};
use crate::error::rules;
use crate::ConfigError;

/// Ideal Coulomb friction `T = −μ F sgn(v)` (eq. (8)), with `sgn(0) = 0`.
///
/// Discontinuous at `v = 0`; provided as the reference the regularised laws converge to.
pub fn coulomb_force(mu: f64, normal_force: f64, slip_velocity: f64) -> f64 {
    if !gt0(normal_force) || !gt0(mu) {
        return 0.0;
    }
    if slip_velocity > 0.0 {
        -mu * normal_force
    } else if slip_velocity < 0.0 {
        mu * normal_force
    } else {
        0.0
    }
}

/// Regularised Coulomb friction: `T = −μ F clamp(v / v_ε, −1, 1)`.
///
/// Exact Coulomb for `|v| ≥ v_ε`; a viscous law with coefficient `μ F / v_ε` inside the band.
/// A stuck block therefore creeps: under a driving force `D < μF` it drifts at
/// `v = v_ε D / (μ F)`, so the drift vanishes linearly as `v_ε → 0`. The band behaves like
/// a velocity "stiffness" (decay rate) `λ = μ F / (v_ε m)` \[1/s\], which limits explicit steps
/// to `dt < 2/λ` (forward Euler on the velocity); see
/// [`RegularisedCoulomb::regularisation_rate`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegularisedCoulomb {
    /// Friction coefficient `μ` (key `friction_coefficient`); the paper uses 0.4.
    #[serde(rename = "friction_coefficient")]
    pub mu: f64,
    /// Regularisation velocity `v_ε` \[m/s\] (key `regularisation_velocity_m_per_s`).
    #[serde(rename = "regularisation_velocity_m_per_s")]
    pub v_eps: f64,
}

impl RegularisedCoulomb {
    /// Tag of this law in configuration files.
    pub const LAW: &'static str = "regularised_coulomb";

    /// Build and validate.
    pub fn new(mu: f64, v_eps: f64) -> Result<Self, ConfigError> {
        let law = Self { mu, v_eps };
        law.validate()?;
        Ok(law)
    }

    /// Decay rate `λ = μ F / (v_ε m)` \[1/s\] of the slip velocity inside the regularisation band
    /// for a body of `mass` \[kg\] under `normal_force` \[N\].
    pub fn regularisation_rate(&self, normal_force: f64, mass: f64) -> f64 {
        if normal_force > 0.0 && mass > 0.0 {
            self.mu * normal_force / (self.v_eps * mass)
        } else {
            0.0
        }
    }

    /// Creep velocity \[m/s\] of a "stuck" body under a driving tangential force `drive` \[N\]
    /// with `|drive| < μ F`: `v_ε drive / (μ F)`.
    pub fn creep_velocity(&self, normal_force: f64, drive: f64) -> f64 {
        let limit = self.mu * normal_force;
        if limit > 0.0 {
            self.v_eps * (drive / limit).clamp(-1.0, 1.0)
        } else {
            0.0
        }
    }
}

impl TangentialContactLaw for RegularisedCoulomb {
    #[inline]
    fn force(
        &self,
        normal_force: f64,
        slip_velocity: f64,
        _dt: f64,
        state: &mut TangentialState,
    ) -> f64 {
        if !gt0(normal_force) || slip_velocity.is_nan() {
            state.reset();
            return 0.0;
        }
        let x = (slip_velocity / self.v_eps).clamp(-1.0, 1.0);
        state.sliding = x.abs() >= 1.0;
        if x == 0.0 || !gt0(self.mu) {
            return 0.0;
        }
        -self.mu * normal_force * x
    }

    /// `2/λ = 2 v_ε m / (μ F)`.
    fn stable_time_step(&self, normal_force: f64, mass: f64) -> f64 {
        let rate = self.regularisation_rate(normal_force, mass);
        if rate > 0.0 {
            2.0 / rate
        } else {
            f64::INFINITY
        }
    }

    fn validate(&self) -> Result<(), ConfigError> {
        rules::non_negative(Self::LAW, "friction_coefficient", self.mu)?;
        rules::positive(Self::LAW, "regularisation_velocity_m_per_s", self.v_eps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saturates_and_opposes_slip() {
        let law = RegularisedCoulomb::new(0.4, 1e-3).unwrap();
        let mut s = TangentialState::default();
        assert_eq!(law.force(10.0, 1.0, 0.0, &mut s), -4.0);
        assert!(s.sliding);
        assert_eq!(law.force(10.0, -1.0, 0.0, &mut s), 4.0);
        assert!((law.force(10.0, 5e-4, 0.0, &mut s) + 2.0).abs() < 1e-12);
        assert!(!s.sliding);
        assert_eq!(law.force(0.0, 1.0, 0.0, &mut s), 0.0);
        assert_eq!(coulomb_force(0.4, 10.0, 0.3), -4.0);
    }
}
