//! The top level of a machine description and how it is read.

use crate::{BodyDescription, DescriptionError, ExcitationDescription, SpringDescription};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The reserved body name of the immovable foundation.
pub const GROUND: &str = "ground";

/// The `[machine]` table: what the machine is.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MachineHeader {
    /// Short identifier, used in file names and plot titles.
    pub name: String,
    /// Free text for people: what the machine is and where its numbers come from.
    #[serde(default)]
    pub description: Option<String>,
}

/// A whole machine: the parts and how they are connected.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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

    /// Index of the body called `name`, or None (also for `ground`).
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }
}
