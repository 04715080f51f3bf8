//! Feed models of vibrodyn, coupled to a host body's working surface (the trough).
//!
//! A feed model owns its own coordinates; they live in the same state vector as the machine's and
//! are advanced by the same integrator, but never enter the machine's dense mass matrix: a feed
//! model computes its own accelerations (its masses are lumped, so its mass matrix is diagonal)
//! and the force and torque it exerts on the host, which enter the machine through the host's
//! Jacobian (`vibrodyn_mbs::FedMachine`). The cost therefore grows linearly with the size of the
//! feed. This crate knows no machine: it depends on the contact laws only.
//!
//! Models: [`LayeredColumns`] (the paper's columns of stacked layers, eqs. 7-9). The DEM beds live
//! in `vibrodyn-dem` and `vibrodyn-rapier`; the added-mass model is a body of the machine itself.
//! Which feed a machine description asks for is decided by the compile layer (`vibrodyn-build`).
#![warn(missing_docs)]

mod column_relax;
mod columns;
mod feed_model;

pub use columns::{LayeredColumns, MassProfile};
pub use feed_model::{CoordinateKind, FeedModel, FeedPower, FeedShape, HostLoad, HostState};
