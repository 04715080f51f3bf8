//! A 2D granular particle bed stepped by LAMMPS through its C library, with the bed's floor a
//! moving granular wall whose pose is set from outside at every coupling interval, and the
//! mean wall load returned.
//!
//! * [`LammpsBed`]: the bed ([`LammpsBed::new`], [`LammpsBed::advance`], energies, centre of
//!   mass).
//! * [`LammpsBedConfig`], [`BedParticle`]: its contact law, time step, box and particles.
//! * [`IntervalLoad`]: the floor load averaged over one coupling interval.
//! * [`lammps_has_exceptions`], [`finalize_mpi`], [`finalize_mpi_at_exit`]: library
//!   configuration and MPI shutdown.
//!
//! LAMMPS is linked only with the `lammps` feature (Debian's `liblammps-dev`). Without it the
//! crate still compiles, and [`LammpsBed::new`] returns [`LammpsError::NotBuilt`].
#![warn(missing_docs)]

mod bed;
mod config;
mod error;
#[cfg(feature = "lammps")]
mod ffi;
mod library;
mod particle;

pub use bed::{IntervalLoad, LammpsBed};
pub use config::LammpsBedConfig;
pub use error::LammpsError;
pub use library::{finalize_mpi, finalize_mpi_at_exit, lammps_has_exceptions};
pub use particle::BedParticle;
