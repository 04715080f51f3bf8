//! A bed of rigid balls stepped by [rapier2d](https://rapier.rs) (f64 build), as a
//! [`vibrodyn_feed::FeedModel`] on a trough body of a vibrodyn machine.
//!
//! Rapier is an impulse-based engine: it resolves contacts as velocity constraints (projected
//! Gauss-Seidel with soft position correction), applies restitution per impact and Coulomb
//! friction per contact, and steps its own bodies. It cannot return a contact force at an
//! arbitrary state that a machine integrator proposes, so the coupling is by operator
//! splitting: the trough is a kinematic body that rapier moves to the host's pose at the end of
//! every rapier step, and the bed's load on the host is the impulse rapier's contacts passed in
//! that step (from the change of the bed's momentum and angular momentum), held constant until
//! the next rapier step. docs/dem.md ("The rapier2d bed") explains what this does to damping and
//! accuracy.
//!
//! ```no_run
//! use vibrodyn_rapier::{RapierBed, RapierBedSpec};
//! # fn spec() -> RapierBedSpec { unimplemented!() }
//! let settled = RapierBed::fill_and_settle(&spec()).unwrap();
//! println!("{} balls, {} kg", settled.len(), settled.mass_kg());
//! ```
#![warn(missing_docs)]

mod bed;
mod error;
mod feed;
mod spec;
mod world;

pub use bed::RapierBed;
pub use error::RapierError;
pub use feed::RapierBedFeed;
pub use spec::RapierBedSpec;
pub use world::{RapierWorld, StepLoad};
