//! A body of the machine. In a lumped linear model a body is a point mass with one coordinate
//! along the machine's line of action.

use serde::{Deserialize, Serialize};

/// A body: a named mass. (Planned keys for the multibody core: inertia, joint, attachment points.)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyDescription {
    /// Unique name, used by springs and excitations to refer to the body.
    pub name: String,
    /// Mass in kg; must be positive and finite.
    pub mass_kg: f64,
    /// Free text: where the number comes from.
    #[serde(default)]
    pub note: Option<String>,
}
