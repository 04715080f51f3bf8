//! Pluggable granular contact laws for vibrodyn, as pure functions of overlap, rates and a
//! small per-contact state.
//!
//! * [`normal`]: [`HertzStajerman`] (eq. (7) of Czubak's feeder paper), [`HuntCrossley`],
//!   [`LinearSpringDashpot`], behind the [`NormalContactLaw`] trait and the configurable
//!   [`NormalLaw`] enum.
//! * [`tangential`]: [`RegularisedCoulomb`] (eq. (8) regularised), [`CundallStrack`],
//!   [`Frictionless`], behind [`TangentialContactLaw`] and [`TangentialLaw`].
//! * [`species`]: named materials and the symmetric [`ContactTable`] of per-pair parameters.
//! * [`analytic`]: closed-form overlaps and contact times for defaults and tests.
//!
//! The laws know nothing about bodies. A feed model keeps one [`ContactState`] (a small `Copy`
//! struct) per contact in a `Vec` and calls [`ContactParameters::evaluate`] once per step;
//! no evaluation allocates. See `docs/contact-laws.md` for equations and derivations.
#![warn(missing_docs)]

pub mod analytic;
pub mod contact;
pub mod error;
pub mod normal;
pub mod species;
pub mod tangential;

pub use contact::{ContactForce, ContactParameters, ContactState};
pub use error::{ConfigError, TableError};
pub use normal::{
    DampingRelation, HertzStajerman, HuntCrossley, LinearSpringDashpot, NormalContactLaw,
    NormalLaw, NormalState,
};
pub use species::{ContactTable, ContactTableConfig, PairConfig, Species, SpeciesId};
pub use tangential::{
    CundallStrack, Frictionless, RegularisedCoulomb, TangentialContactLaw, TangentialLaw,
    TangentialState,
};

/// Feed–feed restitution `R` used in the paper (eq. (7)).
pub const PAPER_RESTITUTION: f64 = 0.13;
/// Friction coefficient `μ` used in the paper (eq. (8)).
pub const PAPER_FRICTION_COEFFICIENT: f64 = 0.4;

/// `x > 0`, false for NaN (keeps NaN-safe guards readable).
#[inline]
pub(crate) fn gt0(x: f64) -> bool {
    x > 0.0
}
