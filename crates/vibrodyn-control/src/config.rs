//! The control configuration (a TOML file beside the machine description; `docs/control.md`).

use serde::Deserialize;

/// A whole control run: how the machine is set up, the feed profile, the inverter, the signal,
/// the controller and the run.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlConfig {
    /// Rotor set-up.
    #[serde(default)]
    pub setup: SetupConfig,
    /// The feed mass in time.
    #[serde(default)]
    pub feed: Option<FeedConfig>,
    /// The frequency inverter.
    pub inverter: InverterConfig,
    /// The measured signal.
    #[serde(default)]
    pub signal: SignalConfig,
    /// The control law.
    pub controller: ControllerConfig,
    /// Duration and integration.
    pub run: RunConfig,
}

/// How the rotors are set before the run (once; the eccentricity stays fixed during it).
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SetupConfig {
    /// Every rotor's eccentricity, m (not with `throw`).
    pub eccentricity_m: Option<f64>,
    /// Throw coefficient K that sets the eccentricity from the linear response at the design
    /// point below (`vibrodyn_analysis::Settings::throw`).
    pub throw: Option<f64>,
    /// Design point of `throw`: the feed mass, kg.
    pub throw_feed_mass_kg: Option<f64>,
    /// Design point of `throw`: the supply frequency, rad/s (default: eq. (11) at the design
    /// feed mass).
    pub throw_synchronous_speed_rad_s: Option<f64>,
}

/// The feed mass in time.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeedConfig {
    /// `[[t_s, mass_kg], ...]`: piecewise linear, held before the first and after the last point.
    #[serde(deserialize_with = "vibrodyn_description::exact::pairs")]
    pub profile: Vec<[f64; 2]>,
}

/// The frequency inverter.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InverterConfig {
    /// The motors it feeds (default: every motor of the description).
    #[serde(default)]
    pub motors: Option<Vec<String>>,
    /// Supply frequency at the start, rad/s.
    pub initial_rad_s: f64,
    /// Lowest supply frequency, rad/s.
    pub min_rad_s: f64,
    /// Highest supply frequency, rad/s.
    pub max_rad_s: f64,
    /// Rate limit, rad/s per s.
    pub rate_rad_s2: f64,
    /// Stall guard: no rise while the slip exceeds this fraction of the slip at stall.
    #[serde(default = "default_slip_fraction")]
    pub max_slip_fraction: f64,
    /// No natural frequency of the linearized machine (feed as added mass, over the profile's
    /// masses) may lie within `[min / margin, max * margin]`.
    #[serde(default = "default_resonance_margin")]
    pub resonance_margin: f64,
}

fn default_slip_fraction() -> f64 {
    0.5
}

fn default_resonance_margin() -> f64 {
    1.1
}

/// What the controller measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SignalKind {
    /// The force on the foundation (a load cell under the suspension), N.
    #[default]
    FoundationForce,
    /// The acceleration of a body's centre (an accelerometer), m/s^2.
    BodyAcceleration,
}

/// The measured signal.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SignalConfig {
    /// Which signal.
    #[serde(default)]
    pub kind: SignalKind,
    /// The body of `body_acceleration`.
    #[serde(default)]
    pub body: Option<String>,
    /// Whole excitation periods per control step.
    #[serde(default = "default_control_periods")]
    pub control_periods: usize,
}

fn default_control_periods() -> usize {
    12
}

impl Default for SignalConfig {
    fn default() -> Self {
        SignalConfig {
            kind: SignalKind::FoundationForce,
            body: None,
            control_periods: default_control_periods(),
        }
    }
}

/// The control law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// Open loop at `supply_rad_s`.
    Fixed,
    /// Eq. (11) at the estimated feed mass plus the measured slip.
    ModelBased,
    /// Extremum seeking on the signal.
    ExtremumSeeking,
}

/// Feedforward of the extremum-seeking controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Feedforward {
    /// None: the dither alone moves the frequency.
    None,
    /// The change of eq. (11)'s frequency with the estimated feed mass.
    #[default]
    Eq11,
}

/// The control law and its parameters.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerConfig {
    /// Which law.
    pub kind: ControllerKind,
    /// `fixed`: the supply frequency, rad/s (default: the inverter's initial).
    #[serde(default)]
    pub supply_rad_s: Option<f64>,
    /// `model_based`: offset added to the supply, rad/s.
    #[serde(default)]
    pub offset_rad_s: f64,
    /// `model_based`: weight of the newest slip in its filter, (0, 1].
    #[serde(default = "default_slip_filter")]
    pub slip_filter: f64,
    /// `extremum_seeking`: feedforward.
    #[serde(default)]
    pub feedforward: Feedforward,
    /// `extremum_seeking`: dither amplitude, rad/s.
    #[serde(default = "default_dither")]
    pub dither_rad_s: f64,
    /// `extremum_seeking`: control steps per dither level.
    #[serde(default = "default_hold")]
    pub hold_steps: usize,
    /// `extremum_seeking`: unmeasured steps at the start of each level.
    #[serde(default = "default_settle")]
    pub settle_steps: usize,
    /// `extremum_seeking`: gradient gain, (rad/s) per (signal unit per rad/s).
    #[serde(default)]
    pub gain: Option<f64>,
    /// `extremum_seeking`: largest move of the centre per pattern, rad/s.
    #[serde(default = "default_max_step")]
    pub max_step_rad_s: f64,
    /// `extremum_seeking`: patterns during which the mass estimate moved more than this are
    /// not used, kg.
    #[serde(default = "default_freeze")]
    pub freeze_mass_change_kg: f64,
}

fn default_slip_filter() -> f64 {
    0.3
}
fn default_dither() -> f64 {
    0.2
}
fn default_hold() -> usize {
    2
}
fn default_settle() -> usize {
    1
}
fn default_max_step() -> f64 {
    0.4
}
fn default_freeze() -> f64 {
    40.0
}

/// Duration and integration of the run.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunConfig {
    /// Simulated time, s.
    pub duration_s: f64,
    /// Integration scheme (`rk4:step_s=2.5e-5`).
    #[serde(default = "default_scheme")]
    pub scheme: String,
    /// Sample the signals every n-th step.
    #[serde(default = "default_sample_every")]
    pub sample_every: usize,
    /// Largest number of integration steps (`duration_s / step_s` of a fixed step must not
    /// exceed it).
    #[serde(default = "default_max_steps")]
    pub max_steps: u64,
}

fn default_max_steps() -> u64 {
    vibrodyn_analysis::DEFAULT_MAX_STEPS
}

fn default_scheme() -> String {
    vibrodyn_integrate::DEFAULT_SCHEME.into()
}
fn default_sample_every() -> usize {
    4
}

impl ControlConfig {
    /// Parses a configuration from TOML text: every number finite and within
    /// `vibrodyn_description::MAX_MAGNITUDE`, every array within `MAX_ARRAY_LEN`.
    pub fn from_toml(text: &str) -> Result<Self, String> {
        let table: toml::Table = toml::from_str(text).map_err(|e| e.to_string())?;
        vibrodyn_description::check_numbers(&table, "control configuration").map_err(
            |e| match e {
                vibrodyn_description::DescriptionError::Invalid { key, rule, .. } => {
                    format!("key `{key}`: {rule}")
                }
                e => e.to_string(),
            },
        )?;
        toml::from_str(text).map_err(|e| e.to_string())
    }
}
