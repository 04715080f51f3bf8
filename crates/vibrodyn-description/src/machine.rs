//! The top level of a machine description and how it is read.

use crate::{
    BodyDescription, DescriptionError, DragDescription, ExcitationDescription, MotorDescription,
    RotorDescription, SpringDescription,
};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The reserved body name of the immovable foundation.
pub const GROUND: &str = "ground";

/// The `[machine]` table: what the machine is.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct MachineHeader {
    /// Short identifier, used in file names and plot titles.
    pub name: String,
    /// Free text for people: what the machine is and where its numbers come from.
    #[serde(default)]
    pub description: Option<String>,
    /// Gravity acceleration in world coordinates, m/s^2 (default none; `[0.0, -9.81]` for a
    /// machine in the vertical plane).
    #[serde(default)]
    pub gravity_m_per_s2: [f64; 2],
    /// The excitation frequency at which hysteretic loss factors are turned into dashpots in the
    /// time domain (`b = psi k / (2 pi w)`); default: the speed of the first rotor, or 1 rad/s.
    #[serde(default)]
    pub excitation_frequency: Option<ExcitationFrequencyDescription>,
}

/// Where the time-domain excitation frequency `w` of `b = psi k / (2 pi w)` comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ExcitationFrequencyDescription {
    /// A fixed value.
    Fixed {
        /// rad/s (> 0).
        omega_rad_s: f64,
    },
    /// The current speed of a rotor, never below a floor.
    RotorSpeed {
        /// Rotor name.
        rotor: String,
        /// Floor, rad/s (> 0).
        min_rad_s: f64,
    },
}

/// A whole machine: the parts and how they are connected.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct MachineDescription {
    /// What the machine is.
    pub machine: MachineHeader,
    /// The bodies (`[[body]]` tables), at least one.
    #[serde(default, rename = "body")]
    pub bodies: Vec<BodyDescription>,
    /// The springs (`[[spring]]` tables).
    #[serde(default, rename = "spring")]
    pub springs: Vec<SpringDescription>,
    /// The harmonic excitations (`[[excitation]]` tables).
    #[serde(default, rename = "excitation")]
    pub excitations: Vec<ExcitationDescription>,
    /// Unbalanced rotor exciters (`[[rotor]]` tables).
    #[serde(default, rename = "rotor")]
    pub rotors: Vec<RotorDescription>,
    /// Induction motors (`[[motor]]` tables).
    #[serde(default, rename = "motor")]
    pub motors: Vec<MotorDescription>,
    /// Bearing drag (`[[drag]]` tables).
    #[serde(default, rename = "drag")]
    pub drags: Vec<DragDescription>,
}

impl MachineDescription {
    /// Reads, parses and validates a description from a TOML file.
    pub fn from_path(path: impl AsRef<Path>) -> Result<Self, DescriptionError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| DescriptionError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses and validates a description from TOML text; `origin` labels error messages.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, DescriptionError> {
        let machine: MachineDescription =
            toml::from_str(text).map_err(|e| DescriptionError::Parse {
                origin: origin.to_string(),
                message: e.to_string().trim_end().to_string(),
            })?;
        machine.validate(origin)?;
        Ok(machine)
    }

    /// Checks every rule of the format; the first violation is returned with its key.
    pub fn validate(&self, origin: &str) -> Result<(), DescriptionError> {
        crate::validate::validate(self, origin)
    }

    /// True when the description uses joints or rotors: it needs the multibody core
    /// (`vibrodyn-mbs`), not the lumped linear model.
    pub fn is_multibody(&self) -> bool {
        self.bodies.iter().any(|b| b.joint.is_some())
            || !self.rotors.is_empty()
            || self.machine.gravity_m_per_s2 != [0.0, 0.0]
    }

    /// Index of the body called `name`, or None (also for `ground`).
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }
}
