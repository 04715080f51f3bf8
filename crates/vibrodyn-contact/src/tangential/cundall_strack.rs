//! Cundall–Strack tangential spring(-dashpot) with a Coulomb slip limit.

use crate::gt0;
use serde::{Deserialize, Serialize};

use super::{TangentialContactLaw, TangentialState};
use crate::error::rules;
use crate::ConfigError;

/// Cundall–Strack friction: a tangential spring of elongation `s` (the per-contact state) in
/// parallel with an optional dashpot, capped by Coulomb's limit.
///
/// Each call advances `s ← s + v dt`, forms the trial force `T* = −k_t s − c_t v`, and
/// * sticks (`T = T*`) if `|T*| ≤ μ F`,
/// * slides otherwise: `T = μ F sgn(T*)` and the spring is reset to the slip limit,
///   `s = −T / k_t`, so `|s| = μ F / k_t`.
///
/// A stuck contact holds exactly (no creep): the body rests at `s = D / k_t` under a driving
/// force `D < μ F`. Explicit steps must resolve the tangential oscillation,
/// `dt < 2/ω (√(1 + ζ²) − ζ)` with `ω = √(k_t/m)`, `ζ = c_t/(2√(k_t m))`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CundallStrack {
    /// Tangential stiffness `k_t` \[N/m\] (key `tangential_stiffness_n_per_m`).
    #[serde(rename = "tangential_stiffness_n_per_m")]
    pub k_t: f64,
    /// Tangential dashpot `c_t` \[N·s/m\] (key `tangential_damping_n_s_per_m`, optional, default 0).
    #[serde(rename = "tangential_damping_n_s_per_m", default)]
    pub c_t: f64,
    /// Friction coefficient `μ` (key `friction_coefficient`).
    #[serde(rename = "friction_coefficient")]
    pub mu: f64,
}

impl CundallStrack {
    /// Tag of this law in configuration files.
    pub const LAW: &'static str = "cundall_strack";

    /// Build and validate.
    pub fn new(k_t: f64, c_t: f64, mu: f64) -> Result<Self, ConfigError> {
        let law = Self { k_t, c_t, mu };
        law.validate()?;
        Ok(law)
    }

    /// Dashpot `c_t = 2 ζ √(k_t m)` giving damping ratio `zeta` for a body of `mass` \[kg\].
    pub fn critical_fraction_damping(k_t: f64, zeta: f64, mass: f64) -> f64 {
        2.0 * zeta * (k_t * mass).sqrt()
    }

    /// Elongation \[m\] at which the spring alone reaches the slip limit, `μ F / k_t`.
    pub fn slip_elongation(&self, normal_force: f64) -> f64 {
        if normal_force > 0.0 {
            self.mu * normal_force / self.k_t
        } else {
            0.0
        }
    }
}

impl TangentialContactLaw for CundallStrack {
    #[inline]
    fn force(
        &self,
        normal_force: f64,
        slip_velocity: f64,
        dt: f64,
        state: &mut TangentialState,
    ) -> f64 {
        if !gt0(normal_force) || !slip_velocity.is_finite() || !dt.is_finite() {
            state.reset();
            return 0.0;
        }
        let s = state.elongation + slip_velocity * dt;
        let trial = -self.k_t * s - self.c_t * slip_velocity;
        let limit = self.mu * normal_force;
        if trial.abs() <= limit && s.is_finite() {
            state.elongation = s;
            state.sliding = false;
            trial
        } else {
            let t = if trial >= 0.0 { limit } else { -limit };
            let t = if t.is_nan() { 0.0 } else { t };
            // Cap the spring at the slip limit (finite even for infinite normal force).
            let cap = (self.mu * normal_force / self.k_t).min(f64::MAX);
            state.elongation = if trial >= 0.0 { -cap } else { cap };
            if state.elongation.is_nan() {
                state.elongation = 0.0;
            }
            state.sliding = true;
            t
        }
    }

    fn stable_time_step(&self, _normal_force: f64, mass: f64) -> f64 {
        if !gt0(mass) {
            return f64::INFINITY;
        }
        let w = (self.k_t / mass).sqrt();
        let z = self.c_t / (2.0 * (self.k_t * mass).sqrt());
        2.0 / w * ((1.0 + z * z).sqrt() - z)
    }

    fn validate(&self) -> Result<(), ConfigError> {
        rules::positive(Self::LAW, "tangential_stiffness_n_per_m", self.k_t)?;
        rules::non_negative(Self::LAW, "tangential_damping_n_s_per_m", self.c_t)?;
        rules::non_negative(Self::LAW, "friction_coefficient", self.mu)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sticks_then_slides() {
        let law = CundallStrack::new(100.0, 0.0, 0.5).unwrap();
        let mut s = TangentialState::default();
        // 1 cm of elongation: 1 N < μF = 5 N, sticks.
        let t = law.force(10.0, 1.0, 0.01, &mut s);
        assert!((t + 1.0).abs() < 1e-12 && !s.sliding);
        // 10 cm more: trial −11 N, capped at −5 N, spring at the slip limit.
        let t = law.force(10.0, 10.0, 0.01, &mut s);
        assert_eq!(t, -5.0);
        assert!(s.sliding && (s.elongation - 0.05).abs() < 1e-15);
        // Contact opens: reset.
        assert_eq!(law.force(0.0, 1.0, 0.01, &mut s), 0.0);
        assert_eq!(s, TangentialState::default());
    }
}
