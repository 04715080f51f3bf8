//! Feed models on a working surface: `[[feed]]` tables.

use serde::{Deserialize, Serialize};
use vibrodyn_contact::ContactParameters;

/// A feed on a host body's working surface, selected by `model = "..."`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum FeedDescription {
    /// The feed moves with the host normal to its surface and is free along it (no friction): a
    /// point mass on a prismatic joint along the surface. The lowest-fidelity reference; in the
    /// linear analysis it gives the paper's eq. (11).
    AddedMass {
        /// Unique name (its coordinate is `<name>.s`).
        name: String,
        /// The body carrying the feed (the trough).
        host: String,
        /// Feed mass, kg (> 0).
        mass_kg: f64,
        /// Direction of the working surface in the host frame, rad (default 0: the host's x axis).
        #[serde(default)]
        surface_angle_rad: f64,
    },
    /// The paper's layered column model (section 4, eqs. 7-9).
    Columns(ColumnsDescription),
}

impl FeedDescription {
    /// The feed's name.
    pub fn name(&self) -> &str {
        match self {
            FeedDescription::AddedMass { name, .. } => name,
            FeedDescription::Columns(c) => &c.name,
        }
    }

    /// The host body's name.
    pub fn host(&self) -> &str {
        match self {
            FeedDescription::AddedMass { host, .. } => host,
            FeedDescription::Columns(c) => &c.host,
        }
    }

    /// Total feed mass, kg.
    pub fn mass_kg(&self) -> f64 {
        match self {
            FeedDescription::AddedMass { mass_kg, .. } => *mass_kg,
            FeedDescription::Columns(c) => c.mass_kg,
        }
    }
}

/// Columns of stacked layers at fixed places of a horizontal working surface. Each layer is a
/// point mass with a tangential and a normal coordinate; it touches the layer below (the bottom
/// one the host's surface at the column's place) through a normal law and a tangential law.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ColumnsDescription {
    /// Unique name (coordinates `<name>.c<k>l<j>.xi` and `.eta`).
    pub name: String,
    /// The body carrying the feed (the trough).
    pub host: String,
    /// Total feed mass, kg (> 0), split over the layers by `mass_split`.
    pub mass_kg: f64,
    /// Places of the columns along the host's x axis, m (the paper: -2d ... 2d with d = 0.8 m).
    pub columns_x_m: Vec<f64>,
    /// Height of the working surface in the host frame, m (the paper's `H_r`).
    #[serde(default)]
    pub surface_y_m: f64,
    /// Extent of the working surface along the host's x axis, `[start, end]` m: every column must
    /// lie on it.
    pub surface_extent_m: [f64; 2],
    /// Layers per column (the paper: 4).
    pub layers: usize,
    /// How the feed mass is split over the layers.
    #[serde(default)]
    pub mass_split: MassSplit,
    /// Contact laws between layers and between the bottom layer and the surface.
    pub contact: ContactParameters,
}

/// The rule that splits the feed mass over columns and layers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum MassSplit {
    /// Every layer of every column gets `mass / (columns * layers)`: a bed of uniform depth.
    #[default]
    Equal,
}
