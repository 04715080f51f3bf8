//! The compile layer of vibrodyn: a machine description (`vibrodyn-description`) becomes a
//! [`CompiledMachine`] once, and every analysis runs that.
//!
//! The physics crates (`vibrodyn-mbs`, `-feed`, `-dem`, `-contact`, `-harmonic`, `-integrate`)
//! know nothing of the file format; this crate maps each table of a description onto their parts
//! and checks every value where it is used, naming its key (`KIND.NAME.KEY`, e.g.
//! `feed.feed.layers`). Feed models and force elements are found through a [`Registry`]: a new
//! one is a [`FeedBuilder`] or an [`ElementBuilder`] in one file and one line of registration
//! (docs/extending.md).
//!
//! ```
//! use vibrodyn_build::CompiledMachine;
//! use vibrodyn_description::MachineDescription;
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/feeder_frahm.toml");
//! let description = MachineDescription::from_path(path).unwrap();
//! let machine = CompiledMachine::compile(&description, path).unwrap();
//! assert_eq!(machine.model().dof(), 5);                 // frame x, y, theta; rotor; trough
//! assert_eq!(machine.feeds().count(), 1);                // the columns of layers
//! assert_eq!(machine.supply_rad_s(), Some(106.0));
//! ```
#![warn(missing_docs)]

mod compiled;
mod elements;
mod error;
mod feeds;
pub mod files;
mod linear;
mod lumped;
mod machine;
pub mod provenance;
mod registry;
mod rules;
mod scheme_advice;

pub use compiled::{compile_count, CompiledMachine, Inputs, Motor, Roles};
pub use error::BuildError;
pub use linear::{LinearStart, Linearized};
pub use lumped::lumped_linear_model;
pub use provenance::Provenance;
pub use registry::{
    BuiltFeed, ElementBuilder, ElementContext, FeedBuilder, FeedContext, MachineParts, Registry,
};
pub use rules::Rules;
pub use scheme_advice::{
    advise_scheme, advise_scheme_up_to, machine_step_s, SchemeAdvice, MACHINE_SCHEME,
    MACHINE_STEP_RAD,
};

use vibrodyn_description::{CoordinateSource, MachineDescription};
use vibrodyn_harmonic::LinearModel;

/// The linear model of any description for the frequency-response solver: a lumped description
/// maps directly ([`lumped_linear_model`]); a multibody one is compiled, its static equilibrium
/// found under gravity with the rotor angles held, and it is linearized about it with every rotor
/// that owns its angle turning at the analysis frequency (geared rotors follow through their
/// ratio); motors and drag do not enter, feeds enter as added mass.
pub fn linear_model(
    description: &MachineDescription,
    origin: &str,
) -> Result<LinearModel, BuildError> {
    if !description.is_multibody() {
        return lumped_linear_model(description, origin);
    }
    for r in &description.rotors {
        if matches!(r.coordinate, CoordinateSource::PrescribedRate { .. }) {
            return Err(BuildError::invalid(
                origin,
                format!("rotor.{}.coordinate", r.name),
                format!(
                    "rotor `{}` has a prescribed motion; give it its own coordinate to compute a \
                     frequency response (the analysis turns it at each frequency)",
                    r.name
                ),
            ));
        }
    }
    let machine = CompiledMachine::compile(description, origin)?;
    Ok(machine.linearize()?.linearization.linear)
}
