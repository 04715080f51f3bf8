//! The vibrodyn machine description: a TOML file that composes a machine from generic parts.
//!
//! One description serves every analysis (frequency response now; time response, sweeps and tuning
//! later). At this stage a description holds lumped masses on a common line of action, linear
//! springs between them or to the ground (viscous or hysteretic damping) and harmonic excitations.
//! The format is designed to grow into the planar multibody machine: bodies will gain inertia and a
//! joint, springs attachment points and directions, exciters rotors and motors; the keys that exist
//! now keep their meaning.
//!
//! Every key carries its SI unit in its name (`mass_kg`, `stiffness_n_per_m`). Unknown keys are
//! rejected, and [`MachineDescription::validate`] names the key and the rule of every violation.
//!
//! ```
//! use vibrodyn_description::MachineDescription;
//! let text = r#"
//! [machine]
//! name = "one_mass"
//! [[body]]
//! name = "table"
//! mass_kg = 10.0
//! [[spring]]
//! name = "mount"
//! from = "table"
//! to = "ground"
//! stiffness_n_per_m = 1.0e4
//! damping = { model = "viscous", coefficient_n_s_per_m = 20.0 }
//! [[excitation]]
//! name = "shaker"
//! body = "table"
//! force = { kind = "constant_amplitude", amplitude_n = 100.0 }
//! "#;
//! let machine = MachineDescription::from_toml_str(text, "inline").unwrap();
//! assert_eq!(machine.bodies.len(), 1);
//! ```

#![warn(missing_docs)]

mod body;
mod damping;
mod error;
mod excitation;
mod feed;
mod joint;
mod machine;
mod rotor;
mod spring;
mod validate;

pub use body::BodyDescription;
pub use damping::DampingDescription;
pub use error::DescriptionError;
pub use excitation::{ExcitationDescription, ExcitationKind};
pub use feed::{
    AreaContactDescription, BedEndsDescription, ColumnsDescription, FeedDescription,
    LammpsGranularDescription, MassSplit, ParticleBedDescription, ParticleShapeDescription,
    RadiiDescription, RapierBedDescription,
};
pub use joint::{CoordinateSource, JointDescription, JointKind};
pub use machine::{ExcitationFrequencyDescription, MachineDescription, MachineHeader, GROUND};
pub use rotor::{DragDescription, MotorDescription, RotorDescription};
pub use spring::{SpringDescription, SpringGeometryDescription};
