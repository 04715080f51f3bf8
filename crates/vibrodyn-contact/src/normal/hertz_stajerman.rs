//! Hertz–Stajerman hysteretic normal law, eq. (7) of Czubak's vibratory-feeder paper.

use crate::gt0;
use serde::{Deserialize, Serialize};

use super::{non_negative, pow_p, NormalContactLaw, NormalState};
use crate::error::rules;
use crate::{analytic, ConfigError};

/// Hysteretic power-law contact, eq. (7):
///
/// `F = δ^p k_H {1 − (1 − R²)/2 [1 − sgn(δ) sgn(δ̇)]}` for δ > 0, and `F = 0` for δ ≤ 0.
///
/// That is `k_H δ^p` while the overlap grows (δ̇ > 0, loading) and `R² k_H δ^p` while it
/// shrinks (δ̇ < 0, unloading). The impact velocity ratio is exactly `R` for any `k_H`, `p`,
/// mass and impact velocity (see `docs/contact-laws.md`). At exactly δ̇ = 0 the formula is
/// taken literally (`sgn(0) = 0`), which gives the mean of the two branches
/// `(1 + R²)/2 · k_H δ^p`. The branch is chosen from the sign of the rate, so no peak-overlap
/// memory is needed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HertzStajerman {
    /// Contact stiffness `k_H` \[N/m^p\] (key `stiffness_n_per_m_pow_p`).
    #[serde(rename = "stiffness_n_per_m_pow_p")]
    pub k_h: f64,
    /// Exponent `p` \[-\] (key `exponent_p`); 1.5 is Hertz, 1 is linear.
    #[serde(rename = "exponent_p")]
    pub p: f64,
    /// Restitution `R` in (0, 1] (key `restitution`); the paper uses 0.13.
    pub restitution: f64,
    /// Regularisation of the branch switch `sgn(delta')`, m/s (key
    /// `rate_regularisation_m_per_s`, default 0: the literal sign). With `v_r > 0` the sign is
    /// replaced by `clamp(delta' / v_r, -1, 1)`: the force is then continuous in the rate, a contact
    /// at rest has the unique overlap `(2 W / ((1 + R^2) k_H))^(1/p)`, and explicit integrators do
    /// not chatter between the branches; impacts faster than `v_r` keep their restitution `R`
    /// up to O(v_r / v0).
    #[serde(default, rename = "rate_regularisation_m_per_s")]
    pub rate_regularisation: f64,
}

impl HertzStajerman {
    /// Tag of this law in configuration files.
    pub const LAW: &'static str = "hertz_stajerman";

    /// Build and validate.
    pub fn new(k_h: f64, p: f64, restitution: f64) -> Result<Self, ConfigError> {
        let law = Self {
            k_h,
            p,
            restitution,
            rate_regularisation: 0.0,
        };
        law.validate()?;
        Ok(law)
    }

    /// The same law with the branch switch regularised over `v_r` m/s (see the field).
    pub fn with_rate_regularisation(mut self, v_r: f64) -> Result<Self, ConfigError> {
        self.rate_regularisation = v_r;
        self.validate()?;
        Ok(self)
    }

    /// Loading-branch force `k_H δ^p` (0 for δ ≤ 0).
    pub fn loading_force(&self, overlap: f64) -> f64 {
        if overlap > 0.0 {
            non_negative(self.k_h * pow_p(overlap, self.p))
        } else {
            0.0
        }
    }

    /// The law split into its rate-independent and rate-dependent parts at `overlap`:
    /// `F = mean + swing * s(delta')` with `mean = (1 + R^2)/2 k_H delta^p`,
    /// `swing = (1 - R^2)/2 k_H delta^p` and `s` the (regularised) sign of the rate; both 0 for
    /// `delta <= 0`. Returns `(mean, swing)`, N.
    pub fn branch_split(&self, overlap: f64) -> (f64, f64) {
        let f = self.loading_force(overlap);
        let r2 = self.restitution * self.restitution;
        (0.5 * (1.0 + r2) * f, 0.5 * (1.0 - r2) * f)
    }

    /// Peak overlap \[m\] of an impact of `mass` \[kg\] at `impact_velocity` \[m/s\] on a rigid surface.
    pub fn max_overlap(&self, mass: f64, impact_velocity: f64) -> f64 {
        analytic::max_overlap(mass, impact_velocity, self.k_h, self.p)
    }

    /// Duration \[s\] of an impact (loading + unloading) of `mass` at `impact_velocity` on a
    /// rigid surface, without gravity during contact:
    /// `(1 + 1/R) · δ_max/v0 · √π Γ(1 + 1/n)/Γ(1/2 + 1/n)`, n = p + 1.
    pub fn contact_time(&self, mass: f64, impact_velocity: f64) -> f64 {
        analytic::hertz_stajerman_contact_time(
            mass,
            impact_velocity,
            self.k_h,
            self.p,
            self.restitution,
        )
    }

    /// Overlap \[m\] reached by loading quasi-statically to `weight` \[N\]: `(W/k_H)^(1/p)`.
    ///
    /// Because of the hysteresis, a contact that arrives dynamically can come to rest anywhere
    /// between this value and `(W/(R² k_H))^(1/p)`.
    pub fn static_overlap(&self, weight: f64) -> f64 {
        analytic::static_overlap(weight, self.k_h, self.p)
    }
}

impl NormalContactLaw for HertzStajerman {
    #[inline]
    fn force(&self, overlap: f64, overlap_rate: f64, state: &mut NormalState) -> f64 {
        state.record(overlap);
        if !gt0(overlap) {
            return 0.0;
        }
        // sgn(δ) = 1 here; sgn(δ̇) with sgn(0) = 0 (NaN treated as 0).
        let s = if self.rate_regularisation > 0.0 {
            (overlap_rate / self.rate_regularisation).clamp(-1.0, 1.0)
        } else if overlap_rate > 0.0 {
            1.0
        } else if overlap_rate < 0.0 {
            -1.0
        } else {
            0.0
        };
        let s = if s.is_nan() { 0.0 } else { s };
        let r2 = self.restitution * self.restitution;
        let factor = 1.0 - 0.5 * (1.0 - r2) * (1.0 - s);
        non_negative(self.k_h * pow_p(overlap, self.p) * factor)
    }

    fn elastic_energy(&self, overlap: f64) -> f64 {
        if gt0(overlap) {
            self.k_h * overlap.powf(self.p + 1.0) / (self.p + 1.0)
        } else {
            0.0
        }
    }

    fn tangent_stiffness(&self, overlap: f64) -> f64 {
        if overlap > 0.0 {
            non_negative(self.k_h * self.p * overlap.powf(self.p - 1.0))
        } else {
            0.0
        }
    }

    fn validate(&self) -> Result<(), ConfigError> {
        rules::positive(Self::LAW, "stiffness_n_per_m_pow_p", self.k_h)?;
        rules::exponent(Self::LAW, "exponent_p", self.p)?;
        rules::restitution(Self::LAW, "restitution", self.restitution)?;
        rules::non_negative(
            Self::LAW,
            "rate_regularisation_m_per_s",
            self.rate_regularisation,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn branches() {
        let law = HertzStajerman::new(2.0, 1.0, 0.5).unwrap();
        let mut s = NormalState::default();
        assert_eq!(law.force(0.1, 1.0, &mut s), 0.2);
        assert!((law.force(0.1, -1.0, &mut s) - 0.05).abs() < 1e-15);
        assert!((law.force(0.1, 0.0, &mut s) - 0.125).abs() < 1e-15);
        assert_eq!(law.force(-0.1, 1.0, &mut s), 0.0);
        assert_eq!(s.max_overlap, 0.0);
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(HertzStajerman::new(1.0, 1.5, 0.0).is_err());
        assert!(HertzStajerman::new(1.0, 0.5, 0.5).is_err());
        assert!(HertzStajerman::new(-1.0, 1.5, 0.5).is_err());
        assert!(HertzStajerman::new(f64::NAN, 1.5, 0.5).is_err());
        assert!(HertzStajerman::new(1.0, 1.5, 1.0).is_ok());
    }
}
