//! A native 2D discrete-element (DEM) particle bed for vibrodyn: discs, spheres confined to
//! the plane or convex polygons, on walls attached to a moving frame (the trough body), with deterministic
//! parallel force evaluation. See `docs/dem.md`.
//!
//! * [`DemBed`]: the bed. Its own velocity-Verlet integrator ([`DemBed::step`]) reproduces
//!   LAMMPS' `fix nve/sphere`; the coupling interface [`DemBed::accelerations`] +
//!   [`DemBed::commit_step`] lets a multibody integrator advance the bed with the machine and
//!   returns the [`WallLoad`] on the walls.
//! * [`ContactModel`]: contact models, the exact LAMMPS granular law of the peer workload
//!   ([`LammpsGranular`]) and the laws of `vibrodyn-contact`.
//! * [`Polygon`], [`AreaLaw`]: convex polygonal particles (parry2d shapes) and their
//!   area-potential contact.
//! * [`Wall`], [`WallFrame`]: floors and segments in the moving frame.
//! * [`ParticleBedFeed`]: the bed as a `vibrodyn_feed::FeedModel` on a trough body
//!   ([`Trough`], [`ParticleBedSpec`]), filled and settled once, saved and reloaded.
//! * [`LatticeFill`], [`settle()`], [`Checkpoint`], [`LammpsData`]: making, settling, saving and
//!   importing beds.
//!
//! Pictures of beds are drawn by `vibrodyn-draw`; the LAMMPS comparison is `dem-bench` of
//! `vibrodyn-benches`.
//!
//! Forces are bitwise identical for any number of rayon threads: pair forces are written to a
//! pair-ordered buffer and gathered per particle in a fixed order.
#![warn(missing_docs)]

mod bed;
mod bed_feed;
mod bed_spec;
mod block_pass;
mod blocks;
mod checkpoint;
mod config;
mod contact_power;
mod error;
mod fill;
mod forces;
mod frame;
mod history;
mod lammps_data;
mod law;
mod neighbor;
mod overlap;
mod particles;
mod polygon;
mod polygon_contact;
mod radii;
mod rng;
mod settle;
mod stats;
mod trough;
mod verlet;
mod walls;

pub use bed::DemBed;
pub use bed_feed::ParticleBedFeed;
pub use bed_spec::{ParticleBedSpec, FILL_GAP_FRACTION, FILL_JITTER_FRACTION};
pub use checkpoint::Checkpoint;
pub use config::BedConfig;
pub use contact_power::ContactPower;
pub use error::DemError;
pub use fill::{FillAmount, Filled, LatticeFill};
pub use frame::{WallFrame, WallLoad};
pub use lammps_data::LammpsData;
pub use law::{AreaLaw, ContactKinematics, ContactModel, ContactOutput, History, LammpsGranular};
pub use neighbor::NeighborList;
pub use particles::{MassModel, Particles};
pub use polygon::{Polygon, MAX_POLYGON_VERTICES};
pub use radii::RadiusDistribution;
pub use rng::SplitMix64;
pub use settle::{settle, SettleOptions, SettleReport};
pub use stats::{centre_of_mass_m, kinetic_energy_j, potential_energy_j};
pub use trough::{Trough, TroughEnds};
pub use walls::{Wall, WallContact, WorldWall};
