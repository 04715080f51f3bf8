//! `model = "added_mass"`: the feed moves with its host normal to the working surface and slides
//! freely along it (no friction), a point mass on a prismatic joint along the surface. The
//! lowest-fidelity reference; in the linear analysis it gives the paper's eq. (11).
//!
//! ```toml
//! [[feed]]
//! model = "added_mass"
//! name = "feed"
//! host = "trough"
//! mass_kg = 800.0
//! surface_angle_rad = 0.0     # direction of the surface in the host frame (default 0)
//! ```

use crate::{BuildError, BuiltFeed, FeedBuilder, FeedContext, MachineParts, SchemeAdvice};
use vibrodyn_description::FeedDescription;
use serde::Deserialize;
use vibrodyn_mbs::{BodySpec, JointSpec};

/// The table's own keys.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {
    /// Direction of the working surface in the host frame, rad.
    #[serde(default)]
    surface_angle_rad: f64,
}

/// The builder of `added_mass` feeds.
#[derive(Debug, Clone, Copy)]
pub struct AddedMass;

impl FeedBuilder for AddedMass {
    fn model(&self) -> &'static str {
        "added_mass"
    }

    fn build(&self, c: &FeedContext<'_>) -> Result<BuiltFeed, BuildError> {
        let p: Params = c.rules.parse(&c.feed.parameters)?;
        c.rules.positive("mass_kg", c.mass_kg)?;
        c.rules.finite("surface_angle_rad", p.surface_angle_rad)?;
        let axis = [p.surface_angle_rad.cos(), p.surface_angle_rad.sin()];
        Ok(BuiltFeed::Parts(MachineParts {
            bodies: vec![BodySpec::new(
                &c.feed.name,
                c.mass_kg,
                JointSpec::prismatic(&c.feed.host, axis),
            )],
            elements: Vec::new(),
        }))
    }

    /// None: the feed is a rigid part of the machine, whose own scheme stands (its
    /// linearization, which sets the machine's step, carries the feed as added mass).
    fn advised_scheme(&self, _feed: &FeedDescription) -> Option<SchemeAdvice> {
        None
    }
}
