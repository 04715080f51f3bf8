//! A linear spring (with its damping) between two bodies or between a body and the ground.

use crate::damping::DampingDescription;
use serde::{Deserialize, Serialize};

/// A linear spring element. Its elongation is `x_from - x_to` along the line of action; `to` (or
/// `from`) may be the reserved name `ground`. (Planned keys for the multibody core: attachment
/// points and a direction or point-to-point geometry.)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringDescription {
    /// Unique name, used in output columns (e.g. `ground_force_<name>_N`).
    pub name: String,
    /// First end: a body name or `ground`.
    pub from: String,
    /// Second end: a body name or `ground`.
    pub to: String,
    /// Stiffness in N/m; must be non-negative and finite.
    pub stiffness_n_per_m: f64,
    /// Damping law; none when omitted.
    #[serde(default)]
    pub damping: DampingDescription,
    /// Free text: where the numbers come from.
    #[serde(default)]
    pub note: Option<String>,
}
