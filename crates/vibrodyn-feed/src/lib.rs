//! Feed models of vibrodyn, coupled to a host body's working surface (the trough).
//!
//! A feed model owns its own coordinates; they live in the same state vector as the machine's and
//! are advanced by the same integrator, but never enter the machine's dense mass matrix: a feed
//! model computes its own accelerations (its masses are lumped, so its mass matrix is diagonal)
//! and the force and torque it exerts on the host, which enter the machine through the host's
//! Jacobian ([`FedMachine`]). The cost therefore grows linearly with the size of the feed.
//!
//! Models: [`LayeredColumns`] (the paper's columns of stacked layers, eqs. 7-9) and the added-mass
//! model (a body on a prismatic joint along the surface, built by [`build_machine`]).
#![warn(missing_docs)]

mod build;
mod columns;
mod fed_machine;
mod feed_model;

pub use build::{build_machine, FeedError};
pub use columns::{LayeredColumns, MassProfile};
pub use fed_machine::{FedMachine, PowerReport, Probe};
pub use feed_model::{FeedModel, FeedPower, HostLoad, HostState};
