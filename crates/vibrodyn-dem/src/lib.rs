//! A native 2D discrete-element (DEM) particle bed for vibrodyn: discs, spheres confined to
//! the plane or convex polygons, on walls attached to a moving frame (the trough body), with deterministic
//! parallel force evaluation. See `docs/dem.md`.
//!
//! * [`DemBed`]: the bed. Its own velocity-Verlet integrator ([`DemBed::step`]) reproduces
//!   LAMMPS' `fix nve/sphere`; the coupling interface [`DemBed::accelerations`] +
//!   [`DemBed::commit_step`] lets a multibody integrator advance the bed with the machine and
//!   returns the [`WallLoad`] on the walls.
//! * [`law`]: contact models, the exact LAMMPS granular law of the peer workload
//!   ([`LammpsGranular`]) and the laws of `vibrodyn-contact`.
//! * [`Polygon`], [`AreaLaw`]: convex polygonal particles (parry2d shapes) and their
//!   area-potential contact.
//! * [`Wall`], [`WallFrame`]: floors and segments in the moving frame.
//! * [`ParticleBedFeed`]: the bed as a `vibrodyn_feed::FeedModel` on a trough body
//!   ([`Trough`], [`ParticleBedSpec`]), filled and settled once, saved and reloaded.
//! * [`LatticeFill`], [`settle()`], [`Checkpoint`], [`LammpsData`]: making, settling, saving and
//!   importing beds.
//!
//! Forces are bitwise identical for any number of rayon threads: pair forces are written to a
//! pair-ordered buffer and gathered per particle in a fixed order.
#![warn(missing_docs)]

pub mod bed;
pub mod bed_feed;
pub mod bed_spec;
pub mod checkpoint;
pub mod config;
pub mod contact_power;
pub mod error;
pub mod fill;
mod forces;
pub mod frame;
mod history;
pub mod lammps_data;
pub mod law;
pub mod neighbor;
mod overlap;
pub mod particles;
pub mod polygon;
mod polygon_contact;
pub mod radii;
pub mod rng;
pub mod settle;
pub mod shaken_trough;
pub mod snapshot;
pub mod stats;
pub mod trough;
mod verlet;
pub mod walls;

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
pub use law::{AreaLaw, ContactModel, LammpsGranular};
pub use particles::{MassModel, Particles};
pub use polygon::{Polygon, MAX_POLYGON_VERTICES};
pub use radii::RadiusDistribution;
pub use settle::{settle, SettleOptions, SettleReport};
pub use shaken_trough::{ShakenTrough, ShakenTroughPictures};
pub use snapshot::{write_snapshot, SnapshotAnimation, SnapshotScene, SnapshotView};
pub use trough::{Trough, TroughEnds};
pub use walls::Wall;
