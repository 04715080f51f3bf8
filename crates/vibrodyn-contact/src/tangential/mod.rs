//! Tangential (friction) contact laws: force along the contact tangent from the normal force,
//! the slip velocity and a small per-contact state advanced by `dt`.
//!
//! Sign conventions: `slip_velocity` \[m/s\] is the tangential velocity of the body the force
//! acts on relative to its partner at the contact point; the returned force \[N\] acts on that
//! body and opposes slip (`T = −μ F sgn(v_slip)` in full sliding, eq. (8) of the paper). Its
//! magnitude never exceeds `μ F`. A non-positive (or NaN) normal force means an open contact:
//! the force is zero and the state is reset.

mod config;
mod coulomb;
mod cundall_strack;

pub use config::{Frictionless, TangentialLaw};
pub use coulomb::{coulomb_force, RegularisedCoulomb};
pub use cundall_strack::CundallStrack;

use crate::ConfigError;

/// Per-contact memory of a tangential law: a small `Copy` value a feed model keeps in a `Vec`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TangentialState {
    /// Tangential spring elongation \[m\] (Cundall–Strack); stays 0 for memoryless laws.
    pub elongation: f64,
    /// Whether the last evaluation was on the Coulomb limit (sliding).
    pub sliding: bool,
}

impl TangentialState {
    /// Forget everything (the contact opened).
    #[inline]
    pub fn reset(&mut self) {
        *self = Self::default();
    }
}

/// A tangential contact law.
///
/// [`TangentialContactLaw::force`] advances the per-contact state over one step `dt` and must be
/// called exactly once per time step per contact. Multi-stage integrators (RK) should evaluate
/// stages on a copy of the state (it is `Copy`) and commit the state once per step.
pub trait TangentialContactLaw {
    /// Tangential force \[N\] for `normal_force` \[N\] (≥ 0) and `slip_velocity` \[m/s\], advancing
    /// `state` by `dt` \[s\]. `|result| ≤ μ · normal_force`, never NaN for finite inputs.
    fn force(
        &self,
        normal_force: f64,
        slip_velocity: f64,
        dt: f64,
        state: &mut TangentialState,
    ) -> f64;

    /// Largest explicit time step \[s\] for which the law is stable on a body of `mass` \[kg\]
    /// pressed with `normal_force` \[N\] (infinite if the law imposes none). Apply a safety factor.
    fn stable_time_step(&self, normal_force: f64, mass: f64) -> f64;

    /// Check the parameters; the error names the configuration key and the broken rule.
    fn validate(&self) -> Result<(), ConfigError>;
}
