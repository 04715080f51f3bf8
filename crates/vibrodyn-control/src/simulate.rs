//! A machine with a time-varying feed, driven by an inverter whose set point a controller moves
//! between integration chunks of whole excitation periods.

use crate::config::{ControlConfig, ControllerKind, Feedforward, SignalKind};
use crate::controller::{
    Controller, Eq11, ExtremumSeeking, ExtremumSeekingParameters, FixedTuning, Measurement,
    ModelBased,
};
use crate::inverter::{Inverter, InverterLimits};
use num_complex::Complex64;
use std::f64::consts::PI;
use std::ops::ControlFlow;
use vibrodyn_analysis::{frahm_estimates, linear_start, Settings};
use vibrodyn_description::{
    CoordinateSource, ExcitationFrequencyDescription, FeedDescription, MachineDescription,
};
use vibrodyn_feed::{build_machine, FedMachine, MassProfile};
use vibrodyn_integrate::{integrate, Scheme, State};
use vibrodyn_mbs::elements::{KlossMotor, SpeedCommand, StallSpeed};
use vibrodyn_mbs::{builder_from_description, Dynamics, Model, TimeFunction};

/// Why a control run could not be set up or completed.
#[derive(Debug, thiserror::Error)]
pub enum ControlError {
    /// A configuration value breaks a rule.
    #[error("{key}: {rule}")]
    Invalid {
        /// The key, e.g. `inverter.min_rad_s`.
        key: String,
        /// The rule.
        rule: String,
    },
    /// The machine cannot be used as asked.
    #[error("{0}")]
    Setup(String),
    /// The integration failed.
    #[error("at t = {t_s:.4} s: {message}")]
    Integration {
        /// Simulated time reached, s.
        t_s: f64,
        /// What happened.
        message: String,
    },
}

fn invalid(key: &str, rule: impl Into<String>) -> ControlError {
    ControlError::Invalid {
        key: key.to_string(),
        rule: rule.into(),
    }
}

fn positive(key: &str, x: f64) -> Result<(), ControlError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(invalid(
            key,
            format!("must be positive and finite (got {x})"),
        ))
    }
}

/// One control step of a run.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ControlRow {
    /// End of the step, s.
    pub t_s: f64,
    /// Length of the step, s.
    pub dt_s: f64,
    /// The feed mass at the end of the step (the profile), kg.
    pub feed_mass_kg: f64,
    /// The controller's estimate of it from the static load, kg.
    pub mass_estimate_kg: f64,
    /// The inverter's set point at the end of the step, rad/s.
    pub supply_rad_s: f64,
    /// The target commanded for the next step (after the limits), rad/s.
    pub next_target_rad_s: f64,
    /// The controller's operating point after the step (dither centre), rad/s.
    pub operating_point_rad_s: f64,
    /// Mean rotor speed, rad/s.
    pub rotor_speed_rad_s: f64,
    /// Foundation force: major semi-axis of the first-harmonic ellipse of the ground force over
    /// the step, N.
    pub foundation_force_n: f64,
    /// The signal the controller saw (N or m/s^2).
    pub signal: f64,
    /// Mean ground force magnitude (static load), N.
    pub static_load_n: f64,
    /// Mean velocity of the feed's centre of mass along x over the step, m/s (None without feed).
    pub transport_velocity_m_s: Option<f64>,
}

/// The outcome of [`simulate`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ControlRun {
    /// One row per control step.
    pub rows: Vec<ControlRow>,
    /// Every rotor's eccentricity during the run, m.
    pub eccentricity_m: f64,
    /// The empty machine's weight used as the tare of the mass estimate, N.
    pub tare_n: f64,
    /// Natural frequencies of the linearized machine over the profile's masses, rad/s.
    pub natural_frequencies_rad_s: Vec<f64>,
    /// Times the stall guard held the set point.
    pub guard_trips: usize,
}

impl ControlRun {
    /// Step-length-weighted mean of `value` over the steps ending in `(t0, t1]`; None if no step.
    pub fn mean(
        &self,
        t0: f64,
        t1: f64,
        value: impl Fn(&ControlRow) -> Option<f64>,
    ) -> Option<f64> {
        let (mut s, mut w) = (0.0, 0.0);
        for r in self.rows.iter().filter(|r| r.t_s > t0 && r.t_s <= t1) {
            if let Some(v) = value(r) {
                s += v * r.dt_s;
                w += r.dt_s;
            }
        }
        (w > 0.0).then(|| s / w)
    }

    /// The first time after `t_from` from which `value` stays within `tolerance` of `target` for
    /// every later step (the end of the first step that does); None if the last step is outside.
    pub fn settling_time(
        &self,
        t_from: f64,
        target: f64,
        tolerance: f64,
        value: impl Fn(&ControlRow) -> f64,
    ) -> Option<f64> {
        let rows: Vec<&ControlRow> = self.rows.iter().filter(|r| r.t_s > t_from).collect();
        let last_out = rows
            .iter()
            .rposition(|r| (value(r) - target).abs() > tolerance);
        match last_out {
            None => rows.first().map(|r| r.t_s),
            Some(i) if i + 1 < rows.len() => Some(rows[i + 1].t_s),
            Some(_) => None,
        }
    }
}

/// A machine and a configuration checked against each other, ready to run.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The description with the eccentricity set and every column feed's mass at the profile's
    /// largest (the nominal mass of the scaled bed).
    pub machine: MachineDescription,
    /// The configuration.
    pub config: ControlConfig,
    /// The feed profile (None: no feed).
    pub profile: Option<MassProfile>,
    /// Eq. (11) read from the description, if the machine has the eliminator's shape.
    pub eq11: Option<Eq11>,
    /// Every rotor's eccentricity, m.
    pub eccentricity_m: f64,
    /// Natural frequencies of the linearized machine over the profile's masses, rad/s.
    pub natural_frequencies_rad_s: Vec<f64>,
    /// Empty machine's weight, N.
    pub tare_n: f64,
    /// Slip at stall of the commanded motors, rad/s.
    pub stall_slip_rad_s: f64,
}

/// The rotor whose angle and speed give the excitation's phase and frequency.
fn excitation_rotor(machine: &MachineDescription) -> Result<String, ControlError> {
    match &machine.machine.excitation_frequency {
        Some(ExcitationFrequencyDescription::RotorSpeed { rotor, .. }) => Ok(rotor.clone()),
        _ => machine
            .rotors
            .iter()
            .find(|r| r.coordinate == CoordinateSource::Own)
            .map(|r| r.name.clone())
            .ok_or_else(|| {
                ControlError::Setup(
                    "no rotor with its own coordinate gives the excitation's phase".into(),
                )
            }),
    }
}

fn with_feed_mass(machine: &MachineDescription, mass: f64) -> MachineDescription {
    let mut d = machine.clone();
    for f in &mut d.feeds {
        match f {
            FeedDescription::AddedMass { mass_kg, .. } => *mass_kg = mass,
            FeedDescription::Columns(c) => c.mass_kg = mass,
            // Other feeds (a DEM bed) keep their own mass: the profile scales column feeds.
            #[allow(unreachable_patterns)]
            _ => {}
        }
    }
    d
}

/// Checks `config` against `machine` and sets the machine up (eccentricity, nominal feed mass).
/// Every broken rule is an [`ControlError::Invalid`] naming the key.
pub fn prepare(
    machine: &MachineDescription,
    config: &ControlConfig,
) -> Result<Prepared, ControlError> {
    let c = config;
    // Run.
    positive("run.duration_s", c.run.duration_s)?;
    if c.run.sample_every == 0 {
        return Err(invalid("run.sample_every", "must be at least 1"));
    }
    c.run
        .scheme
        .parse::<Scheme>()
        .map_err(|e| invalid("run.scheme", e.to_string()))?;
    if c.signal.control_periods == 0 {
        return Err(invalid("signal.control_periods", "must be at least 1"));
    }
    // Feed.
    let has_columns = machine
        .feeds
        .iter()
        .any(|f| matches!(f, FeedDescription::Columns(_)));
    let profile = match &c.feed {
        None => None,
        Some(feed) => {
            if !has_columns {
                return Err(invalid(
                    "feed.profile",
                    "the description has no column feed ([[feed]] model = \"columns\") whose mass could change",
                ));
            }
            let points = feed.profile.iter().map(|p| (p[0], p[1])).collect();
            Some(MassProfile::new(points).map_err(|e| invalid("feed.profile", e))?)
        }
    };
    let nominal = match &profile {
        Some(p) if p.max_kg() > 0.0 => Some(p.max_kg()),
        Some(_) => {
            return Err(invalid(
                "feed.profile",
                "needs a point with a positive mass",
            ))
        }
        None => None,
    };
    let mut d = match nominal {
        Some(m) => with_feed_mass(machine, m),
        None => machine.clone(),
    };
    // Inverter.
    let inv = &c.inverter;
    positive("inverter.min_rad_s", inv.min_rad_s)?;
    positive("inverter.max_rad_s", inv.max_rad_s)?;
    positive("inverter.rate_rad_s2", inv.rate_rad_s2)?;
    if inv.max_rad_s <= inv.min_rad_s {
        return Err(invalid(
            "inverter.max_rad_s",
            format!(
                "must exceed min_rad_s ({} <= {})",
                inv.max_rad_s, inv.min_rad_s
            ),
        ));
    }
    if !(inv.initial_rad_s >= inv.min_rad_s && inv.initial_rad_s <= inv.max_rad_s) {
        return Err(invalid(
            "inverter.initial_rad_s",
            format!(
                "must lie within [min_rad_s, max_rad_s] = [{}, {}] (got {})",
                inv.min_rad_s, inv.max_rad_s, inv.initial_rad_s
            ),
        ));
    }
    if !(inv.max_slip_fraction.is_finite()
        && inv.max_slip_fraction > 0.0
        && inv.max_slip_fraction <= 1.0)
    {
        return Err(invalid(
            "inverter.max_slip_fraction",
            format!("must lie in (0, 1] (got {})", inv.max_slip_fraction),
        ));
    }
    if !(inv.resonance_margin.is_finite() && inv.resonance_margin >= 1.0) {
        return Err(invalid(
            "inverter.resonance_margin",
            format!("must be >= 1 (got {})", inv.resonance_margin),
        ));
    }
    if d.motors.is_empty() {
        return Err(invalid(
            "inverter.motors",
            "the description has no [[motor]] to feed",
        ));
    }
    let names: Vec<String> = match &inv.motors {
        Some(list) => {
            if list.is_empty() {
                return Err(invalid("inverter.motors", "names no motor"));
            }
            for n in list {
                if !d.motors.iter().any(|m| &m.name == n) {
                    return Err(invalid(
                        "inverter.motors",
                        format!("no [[motor]] named `{n}` in the description"),
                    ));
                }
            }
            list.clone()
        }
        None => d.motors.iter().map(|m| m.name.clone()).collect(),
    };
    let stall_slip = d
        .motors
        .iter()
        .filter(|m| names.contains(&m.name))
        .map(|m| m.synchronous_speed_rad_s - m.stall_speed_rad_s)
        .fold(f64::INFINITY, f64::min);
    // Rotor set-up.
    let s = &c.setup;
    if s.throw.is_some() && s.eccentricity_m.is_some() {
        return Err(invalid(
            "setup.throw",
            "give either throw or eccentricity_m, not both",
        ));
    }
    let eq11 = frahm_estimates(&d, Some(0.0)).ok().map(|e| Eq11 {
        spring_stiffness_n_per_m: e.spring_stiffness_n_per_m,
        trough_mass_kg: e.trough_mass_kg,
        beta_rad: e.beta_rad,
    });
    if let Some(e) = s.eccentricity_m {
        positive("setup.eccentricity_m", e)?;
        d = Settings {
            eccentricity_m: Some(e),
            ..Default::default()
        }
        .apply(&d)
        .map_err(|e| invalid("setup.eccentricity_m", e.to_string()))?;
    }
    if let Some(k) = s.throw {
        positive("setup.throw", k)?;
        let m = s.throw_feed_mass_kg.or(nominal);
        if let Some(m) = m {
            positive("setup.throw_feed_mass_kg", m)?;
        }
        let w = match (s.throw_synchronous_speed_rad_s, eq11) {
            (Some(w), _) => w,
            (None, Some(e)) => e.omega_rad_s(m.unwrap_or(0.0)),
            (None, None) => {
                return Err(invalid(
                    "setup.throw_synchronous_speed_rad_s",
                    "required: eq. (11) does not apply to this machine",
                ))
            }
        };
        positive("setup.throw_synchronous_speed_rad_s", w)?;
        let designed = Settings {
            synchronous_speed_rad_s: Some(w),
            feed_mass_kg: m,
            throw: Some(k),
            ..Default::default()
        }
        .apply(&d)
        .map_err(|e| invalid("setup.throw", e.to_string()))?;
        for (r, rd) in d.rotors.iter_mut().zip(&designed.rotors) {
            r.eccentricity_m = rd.eccentricity_m;
        }
    }
    let eccentricity = d.rotors.first().map_or(0.0, |r| r.eccentricity_m);
    // Signal.
    if c.signal.kind == SignalKind::BodyAcceleration {
        let body = c
            .signal
            .body
            .as_deref()
            .ok_or_else(|| invalid("signal.body", "required for body_acceleration"))?;
        if !d.bodies.iter().any(|b| b.name == body) {
            return Err(invalid("signal.body", format!("no body named `{body}`")));
        }
    }
    // Controller.
    let k = &c.controller;
    match k.kind {
        ControllerKind::Fixed => {
            let w = k.supply_rad_s.unwrap_or(inv.initial_rad_s);
            positive("controller.supply_rad_s", w)?;
            if w < inv.min_rad_s || w > inv.max_rad_s {
                return Err(invalid(
                    "controller.supply_rad_s",
                    format!(
                        "must lie within the inverter's limits [{}, {}] (got {w})",
                        inv.min_rad_s, inv.max_rad_s
                    ),
                ));
            }
        }
        ControllerKind::ModelBased => {
            if eq11.is_none() {
                return Err(invalid(
                    "controller.kind",
                    "model_based needs eq. (11): a trough on a prismatic joint with springs to its parent",
                ));
            }
            if !(k.slip_filter > 0.0 && k.slip_filter <= 1.0) {
                return Err(invalid(
                    "controller.slip_filter",
                    format!("must lie in (0, 1] (got {})", k.slip_filter),
                ));
            }
            if !k.offset_rad_s.is_finite() {
                return Err(invalid("controller.offset_rad_s", "must be finite"));
            }
        }
        ControllerKind::ExtremumSeeking => {
            positive("controller.dither_rad_s", k.dither_rad_s)?;
            let gain = k
                .gain
                .ok_or_else(|| invalid("controller.gain", "required for extremum_seeking"))?;
            positive("controller.gain", gain)?;
            positive("controller.max_step_rad_s", k.max_step_rad_s)?;
            positive("controller.freeze_mass_change_kg", k.freeze_mass_change_kg)?;
            if k.hold_steps == 0 {
                return Err(invalid("controller.hold_steps", "must be at least 1"));
            }
            if k.settle_steps >= k.hold_steps {
                return Err(invalid(
                    "controller.settle_steps",
                    format!(
                        "must be below hold_steps ({} >= {})",
                        k.settle_steps, k.hold_steps
                    ),
                ));
            }
            if 2.0 * k.dither_rad_s >= inv.max_rad_s - inv.min_rad_s {
                return Err(invalid(
                    "controller.dither_rad_s",
                    "twice the dither must fit between the inverter's limits",
                ));
            }
            if k.feedforward == Feedforward::Eq11 && eq11.is_none() {
                return Err(invalid(
                    "controller.feedforward",
                    "eq11 needs a trough on a prismatic joint with springs to its parent (use \"none\")",
                ));
            }
        }
    }
    // No resonance inside the inverter's range: the linearized machine with the feed as added
    // mass, at the profile's smallest and largest mass.
    let masses: Vec<Option<f64>> = match &profile {
        Some(p) => {
            let lo = p.points().iter().map(|q| q.1).fold(f64::INFINITY, f64::min);
            vec![Some(lo.max(1e-3)), Some(p.max_kg())]
        }
        None => vec![None],
    };
    let mut natural = Vec::new();
    for m in masses {
        let dm = match m {
            Some(m) => with_feed_mass(&d, m),
            None => d.clone(),
        };
        let lin =
            vibrodyn_mbs::linear_model(&dm).map_err(|e| ControlError::Setup(e.to_string()))?;
        let w = lin.natural_frequencies_rad_s().ok_or_else(|| {
            ControlError::Setup("the linearized mass matrix is not positive definite".into())
        })?;
        natural.extend(w.into_iter().filter(|&x| x > 1e-6));
    }
    natural.sort_by(f64::total_cmp);
    let (lo, hi) = (
        inv.min_rad_s / inv.resonance_margin,
        inv.max_rad_s * inv.resonance_margin,
    );
    if let Some(w) = natural.iter().find(|&&w| w >= lo && w <= hi) {
        let key = if *w < inv.initial_rad_s {
            "inverter.min_rad_s"
        } else {
            "inverter.max_rad_s"
        };
        return Err(invalid(
            key,
            format!(
                "the machine has a natural frequency at {w:.2} rad/s inside [min / margin, max * margin] = [{lo:.2}, {hi:.2}]: the inverter could drive it through a resonance"
            ),
        ));
    }
    // The rate limit must leave the motors most of their torque: accelerating the rotors at the
    // limit may take at most half the stall torque.
    let model = Model::from_description(&d).map_err(|e| ControlError::Setup(e.to_string()))?;
    let q0 = vec![0.0; model.dof()];
    let mass = Dynamics::new(&model).mass_matrix(&model, 0.0, &q0, &q0);
    let mut coords: Vec<(usize, f64)> = Vec::new();
    for m in d.motors.iter().filter(|m| names.contains(&m.name)) {
        let i = model
            .coordinate_index(&format!("{}.phi", m.rotor))
            .ok_or_else(|| {
                ControlError::Setup(format!("motor `{}`: its rotor has no own angle", m.name))
            })?;
        match coords.iter_mut().find(|c| c.0 == i) {
            Some(c) => c.1 += m.stall_torque_n_m,
            None => coords.push((i, m.stall_torque_n_m)),
        }
    }
    for (i, torque) in coords {
        let inertia = mass[(i, i)];
        if inertia > 0.0 {
            let limit = 0.5 * torque / inertia;
            if inv.rate_rad_s2 > limit {
                return Err(invalid(
                    "inverter.rate_rad_s2",
                    format!(
                        "at most {limit:.3} rad/s^2: accelerating the rotors ({inertia:.4} kg m^2) at the rate limit may take at most half the stall torque ({torque} N m), or the motors could fall out of their stable branch"
                    ),
                ));
            }
        }
    }
    let g = d.machine.gravity_m_per_s2[0].hypot(d.machine.gravity_m_per_s2[1]);
    let tare = model.bodies().iter().map(|b| b.mass_kg).sum::<f64>() * g;
    Ok(Prepared {
        machine: d,
        config: c.clone(),
        profile,
        eq11,
        eccentricity_m: eccentricity,
        natural_frequencies_rad_s: natural,
        tare_n: tare,
        stall_slip_rad_s: stall_slip,
    })
}

/// Major semi-axis of the ellipse `Re([a, b] e^{i phi})`.
fn ellipse_major(a: Complex64, b: Complex64) -> f64 {
    let s = a * a + b * b;
    (0.5 * (a.norm_sqr() + b.norm_sqr()) + 0.5 * s.norm()).sqrt()
}

fn build_controller(p: &Prepared) -> Box<dyn Controller> {
    let k = &p.config.controller;
    let initial = p.config.inverter.initial_rad_s;
    match k.kind {
        ControllerKind::Fixed => Box::new(FixedTuning {
            supply_rad_s: k.supply_rad_s.unwrap_or(initial),
        }),
        ControllerKind::ModelBased => Box::new(ModelBased::new(
            p.eq11.expect("checked by prepare"),
            k.offset_rad_s,
            k.slip_filter,
            initial,
        )),
        ControllerKind::ExtremumSeeking => Box::new(ExtremumSeeking::new(
            ExtremumSeekingParameters {
                dither_rad_s: k.dither_rad_s,
                hold_steps: k.hold_steps,
                settle_steps: k.settle_steps,
                gain: k.gain.unwrap_or(0.0),
                max_step_rad_s: k.max_step_rad_s,
                freeze_mass_change_kg: k.freeze_mass_change_kg,
            },
            match k.feedforward {
                Feedforward::Eq11 => p.eq11,
                Feedforward::None => None,
            },
            initial,
        )),
    }
}

/// Puts the column feeds (with the profile) on `fm`.
fn attach<'a>(
    mut fm: FedMachine<'a>,
    columns: &[(String, vibrodyn_feed::LayeredColumns)],
    p: &Prepared,
    names: &[String],
) -> Result<FedMachine<'a>, ControlError> {
    for (host, col) in columns.iter().cloned() {
        let col = match &p.profile {
            Some(pr) => col.with_mass_profile(pr.clone()),
            None => col,
        };
        fm = fm
            .with_feed(&host, Box::new(col))
            .map_err(ControlError::Setup)?;
    }
    fm.set_motor_names(names.to_vec());
    Ok(fm)
}

/// Runs the prepared machine under its controller for `run.duration_s`; `progress` is called
/// after every control step.
pub fn simulate(
    p: &Prepared,
    mut progress: impl FnMut(&ControlRow),
) -> Result<ControlRun, ControlError> {
    let c = &p.config;
    let d = &p.machine;
    let inv_cfg = &c.inverter;
    let names: Vec<String> = inv_cfg
        .motors
        .clone()
        .unwrap_or_else(|| d.motors.iter().map(|m| m.name.clone()).collect());
    // The model: the description without its motors, then the motors again, the commanded ones
    // on the inverter's set point with a constant slip at stall.
    let command = SpeedCommand::new(inv_cfg.initial_rad_s);
    let mut bare = d.clone();
    bare.motors.clear();
    let mut builder =
        builder_from_description(&bare).map_err(|e| ControlError::Setup(e.to_string()))?;
    for m in &d.motors {
        let coordinate = format!("{}.phi", m.rotor);
        let motor = if names.contains(&m.name) {
            KlossMotor::new(
                &m.name,
                &coordinate,
                m.stall_torque_n_m,
                TimeFunction::Constant {
                    value: inv_cfg.initial_rad_s,
                },
                StallSpeed::SlipSpeed(m.synchronous_speed_rad_s - m.stall_speed_rad_s),
            )
            .with_command(command.clone())
        } else {
            KlossMotor::new(
                &m.name,
                &coordinate,
                m.stall_torque_n_m,
                TimeFunction::Constant {
                    value: m.synchronous_speed_rad_s,
                },
                StallSpeed::Fixed(m.stall_speed_rad_s),
            )
        };
        builder = builder.element(motor);
    }
    let model = builder
        .compile()
        .map_err(|e| ControlError::Setup(e.to_string()))?;
    let (_, columns) = build_machine(d).map_err(|e| ControlError::Setup(e.to_string()))?;
    let mut system = attach(FedMachine::new(&model), &columns, p, &names)?;
    let mut probe = attach(FedMachine::new(&model), &columns, p, &names)?;
    let rotor = excitation_rotor(d)?;
    let rotor_index = model
        .coordinate_index(&format!("{rotor}.phi"))
        .ok_or_else(|| ControlError::Setup(format!("rotor `{rotor}` has no own angle")))?;
    let body_name = match c.signal.kind {
        SignalKind::BodyAcceleration => c.signal.body.clone().unwrap_or_default(),
        SignalKind::FoundationForce => d
            .feeds
            .first()
            .map(|f| f.host().to_string())
            .or_else(|| d.bodies.first().map(|b| b.name.clone()))
            .unwrap_or_default(),
    };
    let body = model
        .body_index(&body_name)
        .ok_or_else(|| ControlError::Setup(format!("no body named `{body_name}`")))?;
    // Start on the linear steady state at the initial supply, the feed (as added mass) at its
    // initial mass.
    let m0 = p.profile.as_ref().map(|pr| pr.mass_kg(0.0).max(1e-3));
    let start_machine = match m0 {
        Some(m) => with_feed_mass(d, m),
        None => d.clone(),
    };
    let start = linear_start(&start_machine, inv_cfg.initial_rad_s)
        .map_err(|e| ControlError::Setup(e.to_string()))?;
    let (qm, vm) = start.state_for(&model, 0.0);
    let (q0, v0) = system.initial_state(&qm, &vm);
    let mut state = State::new(q0, v0);
    let scheme = c
        .run
        .scheme
        .parse::<Scheme>()
        .map_err(|e| invalid("run.scheme", e.to_string()))?;
    let g = d.machine.gravity_m_per_s2[0].hypot(d.machine.gravity_m_per_s2[1]);
    let mut inverter = Inverter::new(
        command.clone(),
        InverterLimits {
            min_rad_s: inv_cfg.min_rad_s,
            max_rad_s: inv_cfg.max_rad_s,
            rate_rad_s2: inv_cfg.rate_rad_s2,
            max_slip_fraction: inv_cfg.max_slip_fraction,
        },
        p.stall_slip_rad_s,
    );
    let mut controller = build_controller(p);
    let mut t = 0.0;
    let mut omega_ref = inv_cfg.initial_rad_s;
    let mut rows = Vec::new();
    let mut scratch = Vec::new();
    let every = c.run.sample_every.max(1);
    loop {
        // Whole control steps only: a step that would end after the duration is not started.
        let span = c.signal.control_periods as f64 * 2.0 * PI / omega_ref;
        if t + span > c.run.duration_s + 1e-9 {
            break;
        }
        let t0 = t;
        let (mut sw, mut fx1, mut fy1, mut vx1, mut vy1) = (
            0.0,
            Complex64::default(),
            Complex64::default(),
            Complex64::default(),
            Complex64::default(),
        );
        let (mut fx0, mut fy0, mut w_mean) = (0.0, 0.0, 0.0);
        let mut com: [Option<(f64, f64)>; 2] = [None, None];
        let mut k = 0usize;
        let outcome = integrate(
            &mut system,
            &scheme,
            t0,
            t0 + span,
            &mut state,
            &mut |ts: f64, q: &[f64], v: &[f64]| {
                k += 1;
                if !(k - 1).is_multiple_of(every) {
                    return ControlFlow::Continue(());
                }
                let pr = probe.probe(ts, q, v, body, &mut scratch);
                let x = ((ts - t0) / span).clamp(0.0, 1.0);
                let w = (PI * x).sin().powi(2);
                let e = Complex64::from_polar(1.0, -q[rotor_index]);
                let f = pr.ground_force_n;
                sw += w;
                fx1 += e * (w * f[0]);
                fy1 += e * (w * f[1]);
                fx0 += w * f[0];
                fy0 += w * f[1];
                vx1 += e * (w * pr.body.velocity_m_s[0]);
                vy1 += e * (w * pr.body.velocity_m_s[1]);
                w_mean += w * v[rotor_index];
                if pr.feed_count > 0 {
                    if let Some(cm) = pr.feeds[0].1 {
                        com[0].get_or_insert((ts, cm[0]));
                        com[1] = Some((ts, cm[0]));
                    }
                }
                ControlFlow::Continue(())
            },
        );
        if let Err(e) = outcome {
            return Err(ControlError::Integration {
                t_s: t,
                message: e.to_string(),
            });
        }
        if let Some(e) = &system.last_error {
            return Err(ControlError::Integration {
                t_s: t,
                message: e.to_string(),
            });
        }
        t = t0 + span;
        if sw <= 0.0 {
            break;
        }
        let scale = 2.0 / sw;
        let force = ellipse_major(fx1 * scale, fy1 * scale);
        let rotor_speed = w_mean / sw;
        let static_load = (fx0 / sw).hypot(fy0 / sw);
        let signal = match c.signal.kind {
            SignalKind::FoundationForce => force,
            SignalKind::BodyAcceleration => ellipse_major(vx1 * scale, vy1 * scale) * rotor_speed,
        };
        let mass_estimate = if g > 0.0 && p.profile.is_some() {
            ((static_load - p.tare_n) / g).max(0.0)
        } else {
            0.0
        };
        let supply = inverter.supply_rad_s(t);
        let meas = Measurement {
            t_s: t,
            supply_rad_s: supply,
            rotor_speed_rad_s: rotor_speed,
            signal,
            static_load_n: static_load,
            mass_estimate_kg: mass_estimate,
        };
        let target = controller.update(&meas);
        let applied = inverter.command(t, target, supply - rotor_speed);
        controller.applied(applied);
        let transport = match com {
            [Some((ta, xa)), Some((tb, xb))] if tb > ta => Some((xb - xa) / (tb - ta)),
            _ => None,
        };
        let row = ControlRow {
            t_s: t,
            dt_s: span,
            feed_mass_kg: p.profile.as_ref().map_or(0.0, |pr| pr.mass_kg(t)),
            mass_estimate_kg: mass_estimate,
            supply_rad_s: supply,
            next_target_rad_s: applied,
            operating_point_rad_s: controller.operating_point_rad_s(),
            rotor_speed_rad_s: rotor_speed,
            foundation_force_n: force,
            signal,
            static_load_n: static_load,
            transport_velocity_m_s: transport,
        };
        progress(&row);
        rows.push(row);
        omega_ref = rotor_speed.max(1.0);
    }
    Ok(ControlRun {
        rows,
        eccentricity_m: p.eccentricity_m,
        tare_n: p.tare_n,
        natural_frequencies_rad_s: p.natural_frequencies_rad_s.clone(),
        guard_trips: inverter.guard_trips(),
    })
}
