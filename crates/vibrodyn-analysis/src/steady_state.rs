//! The steady state of a machine (with or without feed) driven by its motors.
//!
//! The run starts on the linear steady state of the description (feed as added mass) at the
//! motors' synchronous speed, then integrates window after window of whole excitation periods and
//! measures, in each window: the rotor speed, the first harmonics of the trough's motion and of
//! the foundation force, the throw coefficient, the feed's transport velocity, the phase of the
//! feed's impacts and the power flows. It stops when two consecutive windows agree within the
//! tolerance (after a minimum settling time), or at the time limit (then `converged = false`).
//!
//! Beware (docs/steady-state.md): the bounce mode of the machine on its suspension is very lightly
//! damped in the time domain, so a window-to-window test can pass before the state is steady; the
//! validation compares the engine with long plain runs.

use crate::feeds::{build_feeds, check_history_steps};
use crate::{linear_start, HarmonicAccumulator};
use num_complex::Complex64;
use std::f64::consts::PI;
use std::ops::ControlFlow;
use vibrodyn_description::{CoordinateSource, ExcitationFrequencyDescription, MachineDescription};
use vibrodyn_feed::{build_machine, FedMachine};
use vibrodyn_integrate::{integrate, Scheme, SecondOrderSystem, State};
use vibrodyn_mbs::Model;

/// A time and a point, (s, m).
type TimedPoint = (f64, [f64; 2]);

/// How a steady state is sought and measured.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyStateOptions {
    /// Integration scheme, in the `Scheme` syntax (`rk4:step_s=2.5e-5`).
    pub scheme: String,
    /// Whole excitation periods per measuring window.
    pub periods_per_window: usize,
    /// Minimum simulated time before a window may count as steady, s.
    pub settle_min_s: f64,
    /// Give up after this simulated time, s.
    pub max_s: f64,
    /// Largest relative change of foundation force, trough amplitude and rotor speed between
    /// consecutive windows for the state to count as steady.
    pub tolerance: f64,
    /// Frequency of the linear starting state, rad/s (default: the first motor's synchronous
    /// speed).
    pub start_omega_rad_s: Option<f64>,
    /// After the steady state, record this many more excitation periods of the whole state
    /// (0: none).
    pub record_periods: usize,
    /// Record every n-th step.
    pub record_every: usize,
    /// Irregular motion: when consecutive windows keep disagreeing, the state counts as
    /// statistically steady once the means of the last `statistical_windows` windows and of the
    /// `statistical_windows` before them agree within this relative tolerance; the result is then
    /// the mean of the last ones.
    pub statistical_tolerance: f64,
    /// Windows per block of the statistical test (0 switches it off).
    pub statistical_windows: usize,
    /// Sample the measured signals every n-th accepted step, and always the last step of a
    /// window (the probe costs about as much as a right-hand side; at RK4's 3.5e-5 s, 4 steps
    /// are 1.4e-4 s, about 420 samples per period, and an impact lasts tens of steps;
    /// docs/steady-state.md compares 1 and 4).
    pub sample_every: usize,
}

impl Default for SteadyStateOptions {
    fn default() -> Self {
        SteadyStateOptions {
            scheme: "rk4:step_s=2.5e-5".into(),
            periods_per_window: 20,
            settle_min_s: 2.0,
            max_s: 40.0,
            tolerance: 2e-3,
            start_omega_rad_s: None,
            record_periods: 0,
            record_every: 10,
            sample_every: 4,
            statistical_tolerance: 1e-2,
            statistical_windows: 4,
        }
    }
}

/// Power flows averaged over the measuring window, W.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct PowerAverages {
    /// Motor input.
    pub motors_w: f64,
    /// Dissipated in the machine's dampers and drag (positive).
    pub dampers_w: f64,
    /// Into the feed's normal contacts (their hysteresis dissipates it in steady state).
    pub contacts_w: f64,
    /// Dissipated by friction in the feed.
    pub friction_w: f64,
    /// Rate of change of the mechanical energy (kinetic, gravity, springs).
    pub energy_rate_w: f64,
}

/// The measured steady state (the last window).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SteadyState {
    /// Mean rotor speed (the excitation frequency), rad/s.
    pub omega_rad_s: f64,
    /// Synchronous speed of the first motor minus the rotor speed, rad/s.
    pub slip_rad_s: Option<f64>,
    /// Foundation force: major semi-axis of the first-harmonic ellipse of the total ground
    /// force, N.
    pub foundation_force_n: f64,
    /// First-harmonic amplitude of the ground force along the vibration direction, N.
    pub foundation_force_along_n: f64,
    /// ... and across it, N.
    pub foundation_force_across_n: f64,
    /// Largest deviation of the ground force from its mean over the window, N.
    pub foundation_force_max_n: f64,
    /// Direction of the trough's vibration (major axis of its centre's ellipse), rad from x.
    pub vibration_direction_rad: f64,
    /// Trough amplitude along the vibration direction, m.
    pub trough_amplitude_along_m: f64,
    /// Trough amplitude normal to the working surface (world y for a horizontal trough), m.
    pub trough_amplitude_normal_m: f64,
    /// Throw coefficient `K = A_n w^2 / g`.
    pub throw: f64,
    /// Mean velocity of the feed along the trough, m/s (None without feed).
    pub transport_velocity_m_s: Option<f64>,
    /// Phase of the feed's impacts on the trough after the trough's highest position, rad in
    /// `[0, 2 pi)` (circular mean); None if the feed does not leave the surface.
    pub impact_phase_rad: Option<f64>,
    /// Impacts counted in the window.
    pub impacts: usize,
    /// Power flows.
    pub power: PowerAverages,
    /// Simulated time, s.
    pub simulated_s: f64,
    /// Windows integrated.
    pub windows: usize,
    /// True if two consecutive windows agreed within the tolerance, or the motion is
    /// statistically steady (see `statistical`).
    pub converged: bool,
    /// True if the result is the mean over several windows of an irregular (statistically
    /// steady) motion rather than one window of a periodic one.
    pub statistical: bool,
    /// Relative standard deviation of the foundation force over the windows the result
    /// averages (0 for a single window).
    pub force_scatter: f64,
    /// Per window: end time (s), foundation force (N), trough normal amplitude (m).
    pub history: Vec<(f64, f64, f64)>,
    /// The recorded time series (see [`SteadyStateOptions::record_periods`]).
    #[serde(skip)]
    pub series: Option<TimeSeries>,
}

/// States recorded after the steady state.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TimeSeries {
    /// Coordinate names (machine, then feeds).
    pub names: Vec<String>,
    /// Times, s.
    pub t_s: Vec<f64>,
    /// The coordinates at each time.
    pub q: Vec<Vec<f64>>,
    /// World position of the trough's centre of mass at each time, m.
    pub trough_m: Vec<[f64; 2]>,
}

/// Why a steady state could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum SteadyStateError {
    /// The description cannot be used as asked.
    #[error("{0}")]
    Setup(String),
    /// The linear start failed.
    #[error(transparent)]
    Analysis(#[from] vibrodyn_mbs::AnalysisError),
    /// The integration failed (diverged, singular mass matrix, bad scheme).
    #[error("at t = {t_s:.4} s: {message}")]
    Integration {
        /// Simulated time reached, s.
        t_s: f64,
        /// What happened, with a hint.
        message: String,
    },
}

fn fed_machine<'a>(
    machine: &MachineDescription,
    model: &'a Model,
) -> Result<FedMachine<'a>, SteadyStateError> {
    let feeds = build_feeds(machine).map_err(|e| SteadyStateError::Setup(e.to_string()))?;
    let mut system = FedMachine::new(model);
    for (host, feed) in feeds {
        system = system
            .with_feed(&host, feed)
            .map_err(SteadyStateError::Setup)?;
    }
    system.set_motor_names(machine.motors.iter().map(|m| m.name.clone()).collect());
    Ok(system)
}

/// The trough (the first feed's host, else a body called `trough`) and the rotor whose speed is
/// the excitation frequency.
fn roles(machine: &MachineDescription, model: &Model) -> Result<(usize, usize), SteadyStateError> {
    let trough_name = machine
        .feeds
        .first()
        .map(|f| f.host().to_string())
        .unwrap_or_else(|| "trough".to_string());
    let trough = model.body_index(&trough_name).ok_or_else(|| {
        SteadyStateError::Setup(format!(
            "no trough: the steady-state engine measures the host of the first [[feed]], or a body named `trough` (looked for `{trough_name}`)"
        ))
    })?;
    let rotor = match &machine.machine.excitation_frequency {
        Some(ExcitationFrequencyDescription::RotorSpeed { rotor, .. }) => rotor.clone(),
        _ => machine
            .rotors
            .iter()
            .find(|r| r.coordinate == CoordinateSource::Own)
            .map(|r| r.name.clone())
            .ok_or_else(|| {
                SteadyStateError::Setup(
                    "no rotor with its own coordinate to measure the excitation frequency".into(),
                )
            })?,
    };
    let index = model
        .coordinate_index(&format!("{rotor}.phi"))
        .ok_or_else(|| {
            SteadyStateError::Setup(format!(
                "rotor `{rotor}` has no own coordinate `{rotor}.phi`"
            ))
        })?;
    Ok((trough, index))
}

/// Major semi-axis of the ellipse `Re([a, b] e^{i w t})`.
fn ellipse_major(a: Complex64, b: Complex64) -> (f64, f64) {
    // |v(t)|^2 = (|a|^2 + |b|^2)/2 + Re((a^2 + b^2) e^{2 i w t})/2; the direction at the maximum.
    let s = a * a + b * b;
    let major2 = 0.5 * (a.norm_sqr() + b.norm_sqr()) + 0.5 * s.norm();
    let phase = -0.5 * s.arg();
    let dir = [
        (a * Complex64::from_polar(1.0, phase)).re,
        (b * Complex64::from_polar(1.0, phase)).re,
    ];
    (major2.sqrt(), dir[1].atan2(dir[0]))
}

/// Runs `machine` to its steady state.
pub fn steady_state(
    machine: &MachineDescription,
    options: &SteadyStateOptions,
) -> Result<SteadyState, SteadyStateError> {
    let (model, _) = build_machine(machine).map_err(|e| SteadyStateError::Setup(e.to_string()))?;
    let (trough, rotor) = roles(machine, &model)?;
    let mut system = fed_machine(machine, &model)?;
    let mut probe = fed_machine(machine, &model)?;
    let scheme: Scheme = options
        .scheme
        .parse()
        .map_err(|e| SteadyStateError::Setup(format!("scheme `{}`: {e}", options.scheme)))?;
    check_history_steps(machine, &scheme).map_err(SteadyStateError::Setup)?;
    // Feeds with a contact history (particle beds) keep it per copy: the probe's copy commits
    // its own evaluation at every accepted step, so that it tracks the integrated one. A rapier
    // bed's copy steps its own world on the same host motion, bit for bit the same.
    let commit_probe = machine.feeds.iter().any(|f| {
        matches!(
            f,
            vibrodyn_description::FeedDescription::ParticleBed(_)
                | vibrodyn_description::FeedDescription::RapierBed(_)
        )
    });
    let mut probe_committed_t = 0.0;
    let w_ss = machine.motors.first().map(|m| m.synchronous_speed_rad_s);
    let omega0 = options
        .start_omega_rad_s
        .or(w_ss)
        .ok_or_else(|| SteadyStateError::Setup("no motor: give start_omega_rad_s".into()))?;
    let start = linear_start(machine, omega0)?;
    let (qm, vm) = start.state_for(&model, 0.0);
    let (q0, v0) = system.initial_state(&qm, &vm);
    let mut state = State::new(q0, v0);
    let g = {
        let g = model.gravity();
        g[0].hypot(g[1]).max(f64::MIN_POSITIVE)
    };
    let feed_weight = probe.feed_mass_kg() * g;
    let mut t = 0.0;
    let mut omega_ref = omega0;
    let mut history = Vec::new();
    let mut steady_windows = 0;
    let mut windows: Vec<SteadyState> = Vec::new();
    let mut scratch = Vec::new();
    loop {
        let span = options.periods_per_window as f64 * 2.0 * PI / omega_ref;
        let mut acc: Vec<HarmonicAccumulator> = (0..5)
            .map(|_| HarmonicAccumulator::hann(omega_ref, t, span))
            .collect();
        let mut force_samples: Vec<[f64; 2]> = Vec::new();
        let mut power = PowerAverages::default();
        let mut last_p: Option<(f64, vibrodyn_feed::PowerReport)> = None;
        let (mut e0, mut e1) = (None, 0.0);
        let mut com0: Option<TimedPoint> = None;
        let mut com1: Option<TimedPoint> = None;
        let mut flying = false;
        let mut impacts: Vec<f64> = Vec::new();
        let every = options.sample_every.max(1);
        let t_end = t + span;
        let mut step_index = 0usize;
        let outcome = integrate(
            &mut system,
            &scheme,
            t,
            t_end,
            &mut state,
            &mut |ts: f64, q: &[f64], v: &[f64]| {
                // Every n-th accepted step is measured, and always the window's last one (the
                // energy and centre-of-mass differences span the whole window).
                let sample = step_index.is_multiple_of(every) || ts >= t_end - 1e-9 * span;
                step_index += 1;
                // The probe measures before it commits (a particle bed commits the history of
                // its last evaluation when that was at the accepted state).
                let p = sample.then(|| probe.probe(ts, q, v, trough, &mut scratch));
                if commit_probe && ts > probe_committed_t {
                    probe.accept_step(ts, q, v);
                    probe_committed_t = ts;
                }
                let Some(p) = p else {
                    return ControlFlow::Continue(());
                };
                acc[0].push(ts, v[rotor]);
                acc[1].push(ts, p.body.position_m[0]);
                acc[2].push(ts, p.body.position_m[1]);
                acc[3].push(ts, p.ground_force_n[0]);
                acc[4].push(ts, p.ground_force_n[1]);
                force_samples.push(p.ground_force_n);
                if let Some((tp, prev)) = last_p {
                    let h = 0.5 * (ts - tp);
                    power.motors_w += h * (p.power.motors_w + prev.motors_w);
                    power.dampers_w -= h
                        * (p.power.machine_nonconservative_w - p.power.motors_w
                            + prev.machine_nonconservative_w
                            - prev.motors_w);
                    power.contacts_w += h * (p.power.feed.contact_w + prev.feed.contact_w);
                    power.friction_w += h * (p.power.feed.friction_w + prev.feed.friction_w);
                }
                last_p = Some((ts, p.power));
                e0.get_or_insert(p.power.energy_j);
                e1 = p.power.energy_j;
                if p.feed_count > 0 {
                    if let Some(c) = p.feeds[0].1 {
                        com0.get_or_insert((ts, c));
                        com1 = Some((ts, c));
                    }
                    // The feed's normal push on the trough: impacts are rising crossings of half
                    // its weight after a flight (below 5 % of its weight).
                    let push = -p.feeds[0].0.force_n[1];
                    if push < 0.05 * feed_weight {
                        flying = true;
                    } else if flying && push > 0.5 * feed_weight {
                        flying = false;
                        impacts.push(ts);
                    }
                }
                ControlFlow::Continue(())
            },
        );
        if let Err(e) = outcome {
            return Err(SteadyStateError::Integration {
                t_s: t,
                message: e.to_string(),
            });
        }
        if let Some(e) = &system.last_error {
            return Err(SteadyStateError::Integration {
                t_s: t,
                message: e.to_string(),
            });
        }
        let window = acc[0].span_s().max(f64::MIN_POSITIVE);
        t += span;
        let omega = acc[0].mean();
        let (x, y) = (acc[1].phasor(), acc[2].phasor());
        let (amp_along, direction) = ellipse_major(x, y);
        let (fx, fy) = (acc[3].phasor(), acc[4].phasor());
        let (force, _) = ellipse_major(fx, fy);
        let (s, c) = direction.sin_cos();
        let along = (fx * c + fy * s).norm();
        let across = (-fx * s + fy * c).norm();
        let mean_f = [acc[3].mean(), acc[4].mean()];
        let force_max = force_samples
            .iter()
            .map(|f| (f[0] - mean_f[0]).hypot(f[1] - mean_f[1]))
            .fold(0.0, f64::max);
        let normal = y.norm();
        let transport = match (com0, com1) {
            (Some((ta, a)), Some((tb, b))) if tb > ta => Some((b[0] - a[0]) / (tb - ta)),
            _ => None,
        };
        // Phase after the trough's highest position: y = Re(Y e^{i w t}) is highest at w t = -arg Y.
        let phases: Vec<f64> = impacts
            .iter()
            .map(|ti| (omega_ref * ti + y.arg()).rem_euclid(2.0 * PI))
            .collect();
        let impact_phase = if phases.is_empty() {
            None
        } else {
            let (sx, sy) = phases
                .iter()
                .fold((0.0, 0.0), |(a, b), p| (a + p.cos(), b + p.sin()));
            Some(sy.atan2(sx).rem_euclid(2.0 * PI))
        };
        let result = SteadyState {
            omega_rad_s: omega,
            slip_rad_s: w_ss.map(|w| w - omega),
            foundation_force_n: force,
            foundation_force_along_n: along,
            foundation_force_across_n: across,
            foundation_force_max_n: force_max,
            vibration_direction_rad: direction.rem_euclid(PI),
            trough_amplitude_along_m: amp_along,
            trough_amplitude_normal_m: normal,
            throw: normal * omega * omega / g,
            transport_velocity_m_s: transport,
            impact_phase_rad: impact_phase,
            impacts: impacts.len(),
            power: PowerAverages {
                motors_w: power.motors_w / window,
                dampers_w: power.dampers_w / window,
                contacts_w: power.contacts_w / window,
                friction_w: power.friction_w / window,
                energy_rate_w: (e1 - e0.unwrap_or(e1)) / window,
            },
            simulated_s: t,
            windows: history.len() + 1,
            converged: false,
            history: Vec::new(),
            series: None,
            statistical: false,
            force_scatter: 0.0,
        };
        let changed = |a: f64, b: f64| {
            (a - b).abs() > options.tolerance * a.abs().max(b.abs()).max(f64::MIN_POSITIVE)
        };
        if let Some(&(_, f_prev, a_prev)) = history.last() {
            let w_prev = omega_ref;
            if changed(force, f_prev) || changed(normal, a_prev) || changed(omega, w_prev) {
                steady_windows = 0;
            } else {
                steady_windows += 1;
            }
        }
        history.push((t, force, normal));
        omega_ref = omega;
        windows.push(result.clone());
        let mut result = result;
        let b = options.statistical_windows;
        let statistical = steady_windows == 0
            && b > 0
            && windows.len() >= 2 * b
            && t >= options.settle_min_s
            && {
                let n = windows.len();
                let mean = |w: &[SteadyState], f: fn(&SteadyState) -> f64| {
                    w.iter().map(f).sum::<f64>() / w.len() as f64
                };
                let (last, before) = (&windows[n - b..], &windows[n - 2 * b..n - b]);
                let same = |f: fn(&SteadyState) -> f64| {
                    let (a, c) = (mean(last, f), mean(before, f));
                    (a - c).abs()
                        <= options.statistical_tolerance
                            * a.abs().max(c.abs()).max(f64::MIN_POSITIVE)
                };
                same(|w| w.foundation_force_n)
                    && same(|w| w.trough_amplitude_normal_m)
                    && same(|w| w.omega_rad_s)
            };
        if statistical {
            result = average(&windows[windows.len() - b..]);
        }
        if (steady_windows >= 1 && t >= options.settle_min_s) || statistical || t >= options.max_s {
            let series = if options.record_periods > 0 {
                let span = options.record_periods as f64 * 2.0 * PI / omega;
                let mut series = TimeSeries {
                    names: (0..system.dof())
                        .map(|i| system.coordinate_name(i).unwrap_or_default())
                        .collect(),
                    ..Default::default()
                };
                let mut k = 0usize;
                let every = options.record_every.max(1);
                integrate(
                    &mut system,
                    &scheme,
                    t,
                    t + span,
                    &mut state,
                    &mut |ts: f64, q: &[f64], v: &[f64]| {
                        if k.is_multiple_of(every) {
                            let p = probe.probe(ts, q, v, trough, &mut scratch);
                            series.t_s.push(ts);
                            series.q.push(q.to_vec());
                            series.trough_m.push(p.body.position_m);
                        }
                        k += 1;
                        ControlFlow::Continue(())
                    },
                )
                .map_err(|e| SteadyStateError::Integration {
                    t_s: t,
                    message: e.to_string(),
                })?;
                Some(series)
            } else {
                None
            };
            return Ok(SteadyState {
                converged: steady_windows >= 1 || statistical,
                statistical,
                history,
                series,
                ..result
            });
        }
    }
}

/// The mean of several windows' measures (an irregular motion's statistical steady state).
fn average(w: &[SteadyState]) -> SteadyState {
    let n = w.len() as f64;
    let mean = |f: &dyn Fn(&SteadyState) -> f64| w.iter().map(f).sum::<f64>() / n;
    let force = mean(&|x| x.foundation_force_n);
    let var = w
        .iter()
        .map(|x| (x.foundation_force_n - force).powi(2))
        .sum::<f64>()
        / n;
    // `w` is never empty: the caller passes `statistical_windows > 0` windows.
    let last = w[w.len() - 1].clone();
    let opt_mean = |f: &dyn Fn(&SteadyState) -> Option<f64>| {
        let v: Vec<f64> = w.iter().filter_map(f).collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    };
    SteadyState {
        omega_rad_s: mean(&|x| x.omega_rad_s),
        slip_rad_s: opt_mean(&|x| x.slip_rad_s),
        foundation_force_n: force,
        foundation_force_along_n: mean(&|x| x.foundation_force_along_n),
        foundation_force_across_n: mean(&|x| x.foundation_force_across_n),
        foundation_force_max_n: w
            .iter()
            .map(|x| x.foundation_force_max_n)
            .fold(0.0, f64::max),
        trough_amplitude_along_m: mean(&|x| x.trough_amplitude_along_m),
        trough_amplitude_normal_m: mean(&|x| x.trough_amplitude_normal_m),
        throw: mean(&|x| x.throw),
        transport_velocity_m_s: opt_mean(&|x| x.transport_velocity_m_s),
        impacts: w.iter().map(|x| x.impacts).sum::<usize>() / w.len().max(1),
        power: PowerAverages {
            motors_w: mean(&|x| x.power.motors_w),
            dampers_w: mean(&|x| x.power.dampers_w),
            contacts_w: mean(&|x| x.power.contacts_w),
            friction_w: mean(&|x| x.power.friction_w),
            energy_rate_w: mean(&|x| x.power.energy_rate_w),
        },
        force_scatter: var.sqrt() / force.abs().max(f64::MIN_POSITIVE),
        ..last
    }
}

/// One study point: `settings` applied to `machine`, then its steady state.
pub fn run_point(
    machine: &MachineDescription,
    settings: &crate::Settings,
    options: &SteadyStateOptions,
) -> Result<SteadyState, SteadyStateError> {
    let machine = settings
        .apply(machine)
        .map_err(|e| SteadyStateError::Setup(e.to_string()))?;
    steady_state(&machine, options)
}
