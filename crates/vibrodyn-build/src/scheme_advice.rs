//! The integration scheme advised for a machine description: each feed model states the scheme
//! its dynamics need ([`FeedBuilder::advised_scheme`]), and the machine takes the finest of them,
//! or the machine's own scheme when no feed has dynamics of its own (docs/integrators.md, "Which
//! scheme for which feed model"). The command line runs with it unless `--scheme` is given.

use crate::{FeedBuilder, Registry};
use vibrodyn_description::MachineDescription;
use vibrodyn_integrate::Scheme;

/// The scheme of a machine with no feed of dynamics of its own (no feed, or feeds that are rigid
/// parts of it): RK4 at 1e-4 s, where the machine's fastest mode (near 170 rad/s in the paper's
/// feeder) is resolved with about 370 steps per period.
pub const MACHINE_SCHEME: &str = "rk4:step_s=1e-4";

/// A scheme advised for a machine, with the reason given beside it.
#[derive(Debug, Clone, PartialEq)]
pub struct SchemeAdvice {
    /// The scheme, in the [`Scheme`] syntax (`rk4:step_s=1.25e-5`).
    pub scheme: String,
    /// Why, in a few words.
    pub reason: String,
}

impl SchemeAdvice {
    /// The advice of a feed model with dynamics of its own that states none: the library's
    /// default scheme ([`vibrodyn_integrate::DEFAULT_SCHEME`]).
    pub fn unmeasured(model: &str) -> Self {
        SchemeAdvice {
            scheme: vibrodyn_integrate::DEFAULT_SCHEME.into(),
            reason: format!(
                "feed model `{model}` states no scheme of its own: the library default"
            ),
        }
    }

    /// The advice for a machine with no feed of dynamics of its own ([`MACHINE_SCHEME`]).
    pub fn machine_alone() -> Self {
        SchemeAdvice {
            scheme: MACHINE_SCHEME.into(),
            reason: "no feed with dynamics of its own: the machine's modes set the step".into(),
        }
    }

    /// The fixed step of the advised scheme, s (infinite for an adaptive scheme or a scheme that
    /// does not parse, which the run reports when it parses it).
    fn step_s(&self) -> f64 {
        self.scheme
            .parse::<Scheme>()
            .ok()
            .and_then(|s| s.step_s())
            .unwrap_or(f64::INFINITY)
    }
}

/// The scheme advised for `machine`: among its feeds' advice (feeds of models that `registry`
/// does not know are skipped; compiling reports them), the one with the smallest fixed step, the
/// first on a tie, its reason naming the feed; [`SchemeAdvice::machine_alone`] when no feed
/// advises one.
pub fn advise_scheme(machine: &MachineDescription, registry: &Registry) -> SchemeAdvice {
    let mut best: Option<SchemeAdvice> = None;
    for feed in &machine.feeds {
        let Some(builder) = registry.feed(&feed.model) else {
            continue;
        };
        let Some(advice) = FeedBuilder::advised_scheme(builder, feed) else {
            continue;
        };
        if best.as_ref().is_none_or(|b| advice.step_s() < b.step_s()) {
            best = Some(SchemeAdvice {
                reason: format!("feed `{}`: {}", feed.name, advice.reason),
                ..advice
            });
        }
    }
    best.unwrap_or_else(SchemeAdvice::machine_alone)
}
