//! `model = "columns"`: the paper's layered column model (section 4, eqs. 7-9), columns of
//! stacked layers at fixed places of the host's working surface (`vibrodyn_feed::LayeredColumns`).
//!
//! ```toml
//! [[feed]]
//! model = "columns"
//! name = "feed"
//! host = "trough"
//! mass_kg = 800.0
//! columns_x_m = [-1.6, -0.8, 0.0, 0.8, 1.6]
//! surface_y_m = 0.0
//! surface_extent_m = [-2.0, 2.0]
//! layers = 4
//! mass_split = "equal"
//! contact.normal = { law = "hertz_stajerman", ... }
//! contact.tangential = { law = "regularised_coulomb", ... }
//! ```

use crate::{BuildError, BuiltFeed, FeedBuilder, FeedContext, SchemeAdvice};
use vibrodyn_description::FeedDescription;
use serde::Deserialize;
use vibrodyn_contact::{ContactParameters, TangentialLaw};
use vibrodyn_feed::LayeredColumns;

/// The table's own keys.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {
    /// Places of the columns along the host's x axis, m.
    columns_x_m: Vec<f64>,
    /// Height of the working surface in the host frame, m.
    #[serde(default)]
    surface_y_m: f64,
    /// Extent of the working surface along the host's x axis, `[start, end]` m.
    #[serde(deserialize_with = "vibrodyn_description::exact::pair")]
    surface_extent_m: [f64; 2],
    /// Layers per column.
    layers: usize,
    /// How the feed mass is split over the layers.
    #[serde(default)]
    mass_split: MassSplit,
    /// Contact laws between layers and between the bottom layer and the surface.
    contact: ContactParameters,
}

/// The rule that splits the feed mass over columns and layers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
enum MassSplit {
    /// Every layer of every column gets `mass / (columns * layers)`: a bed of uniform depth.
    #[default]
    Equal,
}

/// The builder of `columns` feeds.
#[derive(Debug, Clone, Copy)]
pub struct Columns;

impl FeedBuilder for Columns {
    fn model(&self) -> &'static str {
        "columns"
    }

    fn build(&self, c: &FeedContext<'_>) -> Result<BuiltFeed, BuildError> {
        let r = &c.rules;
        let p: Params = r.parse(&c.feed.parameters)?;
        r.positive("mass_kg", c.mass_kg)?;
        r.finite("surface_y_m", p.surface_y_m)?;
        r.finite_pair("surface_extent_m", p.surface_extent_m)?;
        let [a, b] = p.surface_extent_m;
        if a >= b {
            return Err(r.fail(
                "surface_extent_m",
                format!("must be [start, end] with start < end (got [{a}, {b}])"),
            ));
        }
        if p.columns_x_m.is_empty() {
            return Err(r.fail("columns_x_m", "needs at least one column"));
        }
        for (k, x) in p.columns_x_m.iter().enumerate() {
            if !(x.is_finite() && *x >= a && *x <= b) {
                return Err(r.fail(
                    &format!("columns_x_m[{k}]"),
                    format!("column at {x} m lies outside the working surface [{a}, {b}] m"),
                ));
            }
        }
        if let Err(e) = p.contact.validate() {
            return Err(r.fail("contact", e.to_string()));
        }
        if matches!(p.contact.tangential, TangentialLaw::CundallStrack(_)) {
            return Err(r.fail(
                "contact.tangential.law",
                "the column model needs a history-free tangential law \
                 (`regularised_coulomb` or `frictionless`): its forces are evaluated at every \
                 stage of a multi-stage integrator",
            ));
        }
        let MassSplit::Equal = p.mass_split;
        let columns = LayeredColumns::equal(
            &c.feed.name,
            p.columns_x_m,
            p.surface_y_m,
            p.layers,
            c.mass_kg,
            p.contact,
        )
        .map_err(|e| {
            let (key, rule) = e.split_once(": ").unwrap_or(("", e.as_str()));
            r.fail(key, rule)
        })?;
        Ok(BuiltFeed::Model(Box::new(columns)))
    }

    /// The splitting scheme at 2e-4 s: the setting of `vibrodyn-bench feeder`'s settled table
    /// within 1 % of the converged foundation force at both feed masses and both throws, at a
    /// fifth of the instructions of the explicit settings near it (docs/integrators.md, "Which
    /// scheme for which feed model"). It needs every feed to split its rate-dependent forces:
    /// beside a feed advised another scheme, RK4 at 1.25e-5 s, the explicit setting measured
    /// before it.
    fn advised_scheme(&self, _feed: &FeedDescription) -> Option<SchemeAdvice> {
        Some(SchemeAdvice {
            scheme: "split_rk4:step_s=2e-4".into(),
            reason: "layered columns: the step within 1 % of the converged settled force at \
                     both feed masses and both throws (vibrodyn-bench feeder)"
                .into(),
            alongside: Some("rk4:step_s=1.25e-5".into()),
        })
    }
}
