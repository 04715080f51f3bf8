//! The integration scheme advised for a machine description: each feed model states the scheme
//! its dynamics need ([`FeedBuilder::advised_scheme`]), and the machine takes the finest of them,
//! or the machine's own scheme when no feed has dynamics of its own (docs/integrators.md, "Which
//! scheme for which feed model"). The command line runs with it unless `--scheme` is given.
//!
//! The machine's own scheme is RK4 at the step `h = MACHINE_STEP_RAD / w_top`, where `w_top` is
//! the larger of the machine's highest natural frequency (linearized, feeds as added mass) and
//! its highest excitation frequency (the fixed one, the fastest motor supply, or the top of a
//! sweep), rounded down to two significant digits. The rule was measured on the paper's feeder
//! (docs/integrators.md); a machine whose time scales cannot be found keeps [`MACHINE_SCHEME`].

use crate::{CompiledMachine, FeedBuilder, Inputs, Registry};
use vibrodyn_description::MachineDescription;
use vibrodyn_integrate::Scheme;

/// The scheme of a machine whose time scales cannot be found (it does not compile or
/// linearize, or has neither an elastic mode nor an excitation frequency): RK4 at 1e-4 s.
pub const MACHINE_SCHEME: &str = "rk4:step_s=1e-4";

/// `h w_top` of the machine's own RK4 step (see the module's documentation): at 0.25 (1.4e-3 s
/// on the paper's feeder) the settled foundation force of the feeder without feed is within
/// 2.2e-4 of RK4 at 1.25e-5 s at 90, 104 and 125 rad/s and K = 1.4 and 2.2, the error falling
/// with the fourth power of the step, and RK4's stability limit (2.78) is 11 times away.
pub const MACHINE_STEP_RAD: f64 = 0.25;

/// The machine's own RK4 step for the time scale `w_top_rad_s` (rad/s), s:
/// `MACHINE_STEP_RAD / w_top_rad_s` rounded down to two significant digits, so that the
/// scheme's text is short and the step never exceeds the rule's.
pub fn machine_step_s(w_top_rad_s: f64) -> f64 {
    let h = MACHINE_STEP_RAD / w_top_rad_s;
    let scale = 10f64.powi(h.log10().floor() as i32 - 1);
    let rounded = (h / scale).floor() * scale;
    // Shortest text for the rounded value (e.g. 1.4e-3 rather than 1.4000000000000002e-3).
    format!("{rounded:.1e}").parse().unwrap_or(rounded)
}

/// A scheme advised for a machine, with the reason given beside it.
#[derive(Debug, Clone, PartialEq)]
pub struct SchemeAdvice {
    /// The scheme, in the [`Scheme`] syntax (`rk4:step_s=1.25e-5`).
    pub scheme: String,
    /// Why, in a few words.
    pub reason: String,
    /// The scheme this feed needs when another feed of the machine advises a different scheme
    /// (`None`: the same as [`SchemeAdvice::scheme`]): a feed advised a scheme that needs every
    /// feed's cooperation (`split_rk4`) states the plain scheme that holds for it as well.
    pub alongside: Option<String>,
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
            alongside: None,
        }
    }

    /// The advice for a machine with no feed of dynamics of its own: RK4 at
    /// [`machine_step_s`] of the larger of its highest natural frequency and its highest
    /// excitation frequency (or `top_speed_rad_s`, the top of a sweep, where larger); compiled
    /// with `registry`. [`MACHINE_SCHEME`] when neither time scale can be found.
    pub fn machine_alone(
        machine: &MachineDescription,
        registry: &Registry,
        top_speed_rad_s: Option<f64>,
    ) -> Self {
        let compiled =
            CompiledMachine::compile_with(machine, "advice", registry, &Inputs::default()).ok();
        let mode = compiled
            .as_ref()
            .and_then(CompiledMachine::fastest_natural_frequency_rad_s);
        let excitation = compiled
            .as_ref()
            .and_then(CompiledMachine::excitation_top_rad_s)
            .into_iter()
            .chain(top_speed_rad_s)
            .filter(|w| w.is_finite() && *w > 0.0)
            .reduce(f64::max);
        let top = mode.into_iter().chain(excitation).reduce(f64::max);
        match top {
            Some(w) => SchemeAdvice {
                scheme: format!("rk4:step_s={:e}", machine_step_s(w)),
                reason: format!(
                    "no feed with dynamics of its own: h = {MACHINE_STEP_RAD} / {w:.1} rad/s, \
                     the larger of the fastest mode ({}) and the highest excitation ({})",
                    mode.map_or("none".into(), |w| format!("{w:.1} rad/s")),
                    excitation.map_or("none".into(), |w| format!("{w:.1} rad/s")),
                ),
                alongside: None,
            },
            None => SchemeAdvice {
                scheme: MACHINE_SCHEME.into(),
                reason: "no feed with dynamics of its own, and the machine's time scales are \
                         unknown (no elastic mode or excitation frequency found)"
                    .into(),
                alongside: None,
            },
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
/// advises one. When the feeds advise schemes of different names, each takes its
/// [`SchemeAdvice::alongside`] scheme first.
pub fn advise_scheme(machine: &MachineDescription, registry: &Registry) -> SchemeAdvice {
    advise_scheme_up_to(machine, registry, None)
}

/// [`advise_scheme`] for runs whose excitation may reach `top_speed_rad_s` (a sweep's or a
/// search's highest supply speed, rad/s), which the machine's own step then resolves too.
pub fn advise_scheme_up_to(
    machine: &MachineDescription,
    registry: &Registry,
    top_speed_rad_s: Option<f64>,
) -> SchemeAdvice {
    let advised: Vec<(&str, SchemeAdvice)> = machine
        .feeds
        .iter()
        .filter_map(|feed| {
            let builder = registry.feed(&feed.model)?;
            FeedBuilder::advised_scheme(builder, feed).map(|a| (feed.name.as_str(), a))
        })
        .collect();
    let name = |a: &SchemeAdvice| a.scheme.split(':').next().unwrap_or("").to_string();
    let mixed = advised.windows(2).any(|w| name(&w[0].1) != name(&w[1].1));
    let mut best: Option<SchemeAdvice> = None;
    for (feed, mut advice) in advised {
        if mixed {
            if let Some(plain) = advice.alongside.take() {
                advice.reason = format!("{} (with the other feeds: {plain})", advice.reason);
                advice.scheme = plain;
            }
        }
        if best.as_ref().is_none_or(|b| advice.step_s() < b.step_s()) {
            best = Some(SchemeAdvice {
                reason: format!("feed `{feed}`: {}", advice.reason),
                ..advice
            });
        }
    }
    best.unwrap_or_else(|| SchemeAdvice::machine_alone(machine, registry, top_speed_rad_s))
}
