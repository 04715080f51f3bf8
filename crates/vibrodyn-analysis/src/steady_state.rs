//! The steady state of a machine (with or without feed) driven by its motors.
//!
//! The run starts on the linear steady state of the description (feed as added mass) at the
//! motors' synchronous speed, then integrates window after window of whole excitation periods and
//! measures, in each window: the rotor speed, the first harmonics of the trough's motion and of
//! the foundation force, the throw coefficient, the feed's transport velocity, the phase of the
//! feed's impacts and the power flows.
//!
//! The machine's slow suspension modes are almost undamped in the time domain, so a
//! window-to-window test alone can pass while the state still drifts. While the run settles they
//! are damped by a term that vanishes on every periodic state ([`crate::settling`]); the damper is
//! then switched off, and only the plain windows after it count: the state is steady when two
//! consecutive plain windows agree within the tolerance and the slow motion of the trough (the
//! spread of its period-mean position) is below `slow_tolerance` of its amplitude, or, for an irregular
//! motion, when two blocks of windows agree in the mean. Every result reports its
//! window-to-window change or scatter, the slow force and an estimate of the transient left
//! (docs/steady-state.md).

use crate::leading::Leading;
use crate::limits::{check_step_budget, Budget, LimitError};
use crate::meter::{impact_phase, Reference, WindowMeasure, WindowMeter};
use crate::settling::{Settling, SlowModes};
use crate::warnings::{result_warnings, sampling_warning, step_warning, Warning};
use crate::watcher::StepWatcher;
use std::cell::RefCell;
use std::f64::consts::PI;
use vibrodyn_build::{BuildError, CompiledMachine};
use vibrodyn_integrate::{integrate, IntegrationError, Scheme, SecondOrderSystem, State};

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
    /// Frequency of the linear starting state, rad/s (default: the motors' supply speed).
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
    /// Largest number of integration steps (a fixed step is checked before the run:
    /// `max_s / step_s` must not exceed it).
    pub max_steps: u64,
    /// Largest wall-clock time of the run, s (None: no limit).
    pub max_wall_s: Option<f64>,
    /// Set from elsewhere (a Ctrl-C seen by the caller) to stop the run with
    /// [`LimitError::Interrupted`].
    pub cancel: Option<crate::CancelFlag>,
    /// Damp the slow suspension modes while the run settles ([`crate::settling`]); false: plain
    /// settling (every window counts).
    pub damp_slow_modes: bool,
    /// Longest simulated time with the settling damper on, s: it is switched off at the first
    /// window end after `settle_min_s` where two damped windows agree, or after this time.
    pub damped_max_s: f64,
    /// Largest slow motion of the trough (the spread of its period-mean position), relative to
    /// its vibration amplitude, for a steady state.
    pub slow_tolerance: f64,
    /// Where the run starts: None, on the linear steady state; Some, from a state reached before
    /// (a run continued after a change of the machine's parameters).
    pub start: Option<RunState>,
}

/// A state of a run: time and the full state of the fed machine.
#[derive(Debug, Clone, PartialEq)]
pub struct RunState {
    /// Simulated time, s.
    pub t_s: f64,
    /// Coordinates (machine, then feeds).
    pub q: Vec<f64>,
    /// Their rates.
    pub v: Vec<f64>,
}

impl Default for SteadyStateOptions {
    fn default() -> Self {
        SteadyStateOptions {
            scheme: vibrodyn_integrate::DEFAULT_SCHEME.into(),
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
            max_steps: crate::limits::DEFAULT_MAX_STEPS,
            max_wall_s: None,
            cancel: None,
            damp_slow_modes: true,
            damped_max_s: 10.0,
            slow_tolerance: 1e-2,
            start: None,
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
    /// Supply (synchronous) speed of the motors minus the rotor speed, rad/s.
    pub slip_rad_s: Option<f64>,
    /// Foundation force: major semi-axis of the first-harmonic ellipse of the total ground
    /// force, N.
    pub foundation_force_n: f64,
    /// First-harmonic amplitude of the ground force along the vibration direction, N.
    pub foundation_force_along_n: f64,
    /// ... and across it, N.
    pub foundation_force_across_n: f64,
    /// Largest deviation of the ground force from its mean over its excitation period, N (the
    /// slow motion excluded; it is `slow_force_n`).
    pub foundation_force_max_n: f64,
    /// Slow part of the ground force: the largest deviation of a period's mean force from the
    /// window's mean, N (0 on a motion of the excitation period).
    #[serde(default)]
    pub slow_force_n: f64,
    /// Slow motion of the trough: the largest deviation of a period's mean position of its
    /// centre from the window's mean, relative to its vibration amplitude along the vibration.
    #[serde(default)]
    pub slow_motion: f64,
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
    /// Relative change of the foundation force between the last two windows that count.
    #[serde(default)]
    pub window_change: f64,
    /// Estimate of the change of the foundation force still to come, N: the geometric tail of
    /// the last window-to-window changes when they shrink, else the last change (a periodic
    /// state); the difference of the two blocks' means (an irregular one).
    #[serde(default)]
    pub transient_n: f64,
    /// Uncertainty of the foundation force, N: the larger of the last change and the transient
    /// left (a periodic state), `sqrt((scatter F)^2 + transient^2)` (an irregular one).
    #[serde(default)]
    pub force_uncertainty_n: f64,
    /// Simulated time with the settling damper on, s (0: plain settling).
    #[serde(default)]
    pub damped_s: f64,
    /// Steady states computed to reach a throw target (0: the eccentricity as given; see
    /// [`crate::steady_state_at_throw`]).
    #[serde(default)]
    pub throw_iterations: usize,
    /// The excitation rotor's eccentricity the result was run at, m (after a throw target's
    /// correction, the final one).
    #[serde(default)]
    pub eccentricity_m: Option<f64>,
    /// Per window: end time (s), foundation force (N), trough normal amplitude (m).
    pub history: Vec<(f64, f64, f64)>,
    /// What makes this result untrustworthy (empty if nothing): see [`Warning`].
    #[serde(default)]
    pub warnings: Vec<Warning>,
    /// The recorded time series (see [`SteadyStateOptions::record_periods`]).
    #[serde(skip)]
    pub series: Option<TimeSeries>,
    /// The state the run ended in (to continue it).
    #[serde(skip)]
    pub final_state: Option<RunState>,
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
    /// The machine cannot be compiled or analysed as asked.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// The integration scheme is not valid.
    #[error("scheme `{scheme}`: {source}")]
    Scheme {
        /// The scheme as given.
        scheme: String,
        /// Why.
        #[source]
        source: vibrodyn_integrate::ConfigError,
    },
    /// No frequency to start from.
    #[error("no motor gives the supply speed: give `start_omega_rad_s` (or motors on one supply)")]
    NoSupply,
    /// The integration failed (diverged, bad step).
    #[error("at t = {t_s:.4} s: {source}")]
    Integration {
        /// Simulated time reached, s.
        t_s: f64,
        /// What happened, with a hint.
        #[source]
        source: IntegrationError,
    },
    /// A bound of the run (steps, wall-clock time) was reached.
    #[error(transparent)]
    Limit(#[from] LimitError),
    /// The first measuring window is longer than the time limit.
    #[error(
        "the first measuring window ({periods} periods at {omega_rad_s:.4} rad/s, {span_s:.4} s) \
         ends after the time limit of {max_s} s (--max-time): raise --max-time"
    )]
    WindowTooLong {
        /// Periods per window.
        periods: usize,
        /// Frequency of the window, rad/s.
        omega_rad_s: f64,
        /// The window's length, s.
        span_s: f64,
        /// The time limit, s.
        max_s: f64,
    },
    /// A measured value came out non-finite (never written).
    #[error("at t = {t_s:.4} s: the measured {quantity} is {value}; the run is not trustworthy (check the values of the description)")]
    NonFinite {
        /// Simulated time, s.
        t_s: f64,
        /// Which value.
        quantity: &'static str,
        /// It.
        value: f64,
    },
    /// The machine could not be evaluated (a singular mass matrix).
    #[error("at t = {t_s:.4} s: {source}")]
    Evaluation {
        /// Simulated time reached, s.
        t_s: f64,
        /// What happened.
        #[source]
        source: vibrodyn_mbs::SimulationError,
    },
}

/// A window's measures as a steady state (its convergence fields not yet set).
fn window_result(
    m: &WindowMeasure,
    omega_ref: f64,
    supply: Option<f64>,
    g: f64,
    simulated_s: f64,
    windows: usize,
) -> SteadyState {
    let omega = m.omega_rad_s;
    let [x, y] = m.body_m;
    let (amp_along, direction) = WindowMeasure::ellipse_major(x, y);
    let [fx, fy] = m.force_n;
    let (force, _) = WindowMeasure::ellipse_major(fx, fy);
    let (s, c) = direction.sin_cos();
    let normal = y.norm();
    SteadyState {
        omega_rad_s: omega,
        slip_rad_s: supply.map(|w| w - omega),
        foundation_force_n: force,
        foundation_force_along_n: (fx * c + fy * s).norm(),
        foundation_force_across_n: (-fx * s + fy * c).norm(),
        foundation_force_max_n: m.force_max_n,
        slow_force_n: m.slow_force_n,
        slow_motion: m.slow_motion_m / amp_along.max(f64::MIN_POSITIVE),
        vibration_direction_rad: direction.rem_euclid(PI),
        trough_amplitude_along_m: amp_along,
        trough_amplitude_normal_m: normal,
        throw: normal * omega * omega / g,
        transport_velocity_m_s: m.transport_velocity_m_s,
        impact_phase_rad: impact_phase(&m.impacts_s, omega_ref, y),
        impacts: m.impacts_s.len(),
        power: m.power,
        simulated_s,
        windows,
        converged: false,
        history: Vec::new(),
        warnings: Vec::new(),
        series: None,
        statistical: false,
        force_scatter: 0.0,
        window_change: 0.0,
        transient_n: 0.0,
        force_uncertainty_n: 0.0,
        damped_s: 0.0,
        throw_iterations: 0,
        eccentricity_m: None,
        final_state: None,
    }
}

/// True if the means of the last `b` windows and of the `b` before them agree within the
/// relative tolerance in force, trough amplitude and rotor speed.
fn statistically_steady(windows: &[SteadyState], b: usize, tolerance: f64) -> bool {
    let n = windows.len();
    if b == 0 || n < 2 * b {
        return false;
    }
    let mean = |w: &[SteadyState], f: fn(&SteadyState) -> f64| {
        w.iter().map(f).sum::<f64>() / w.len() as f64
    };
    let (last, before) = (&windows[n - b..], &windows[n - 2 * b..n - b]);
    let same = |f: fn(&SteadyState) -> f64| {
        let (a, c) = (mean(last, f), mean(before, f));
        (a - c).abs() <= tolerance * a.abs().max(c.abs()).max(f64::MIN_POSITIVE)
    };
    same(|w| w.foundation_force_n)
        && same(|w| w.trough_amplitude_normal_m)
        && same(|w| w.omega_rad_s)
}

/// Told every accepted state `(t, q, v)` of a run.
pub type StepObserver<'a> = dyn FnMut(f64, &[f64], &[f64]) + 'a;

/// A [`StepObserver`] as a [`StepWatcher`] that only observes.
struct Observing<'o, 'a>(&'o mut StepObserver<'a>);

impl StepWatcher for Observing<'_, '_> {
    fn observe(&mut self, t: f64, q: &[f64], v: &[f64]) {
        (self.0)(t, q, v)
    }
}

/// Runs the compiled `machine` (its supply and parameters as set) to its steady state.
pub fn steady_state(
    machine: &CompiledMachine,
    options: &SteadyStateOptions,
) -> Result<SteadyState, SteadyStateError> {
    steady_state_observed(machine, options, &mut |_, _, _| {})
}

/// [`steady_state`], with `observer` told every accepted state `(t, q, v)` of the run.
pub fn steady_state_observed(
    machine: &CompiledMachine,
    options: &SteadyStateOptions,
    observer: &mut StepObserver<'_>,
) -> Result<SteadyState, SteadyStateError> {
    steady_state_watched(machine, options, &mut Observing(observer))
}

/// [`steady_state`], with `watcher` told every accepted state `(t, q, v)` of the run and, before
/// each commit, the run's machine (for a time history, [`crate::HistoryWriter`], which then
/// measures without evaluating its copy once more per step).
pub fn steady_state_watched(
    machine: &CompiledMachine,
    options: &SteadyStateOptions,
    watcher: &mut dyn StepWatcher,
) -> Result<SteadyState, SteadyStateError> {
    let scheme: Scheme = options
        .scheme
        .parse()
        .map_err(|source| SteadyStateError::Scheme {
            scheme: options.scheme.clone(),
            source,
        })?;
    let trough = machine.trough()?;
    let rotor = machine.excitation_rotor()?;
    let w_ss = machine.supply_rad_s();
    let omega0 = options
        .start_omega_rad_s
        .or(w_ss)
        .ok_or(SteadyStateError::NoSupply)?;
    for (name, value) in [
        ("max_s", options.max_s),
        ("damped_max_s", options.damped_max_s),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(LimitError::BadOption {
                name,
                rule: format!("must be positive and finite (got {value})"),
            }
            .into());
        }
    }
    check_step_budget(&scheme, options.max_s, options.max_steps)?;
    let mut budget =
        Budget::new(options.max_steps, options.max_wall_s).cancel(options.cancel.clone());
    let step_warning = step_warning(machine, &scheme);
    let (mut system, mut state, t_start) = match &options.start {
        None => {
            let (system, state) = machine.start_at(omega0)?;
            (system, state, 0.0)
        }
        Some(start) => {
            let system = machine.system();
            let n = vibrodyn_integrate::SecondOrderSystem::dof(&system);
            if start.q.len() != n || start.v.len() != n || !start.t_s.is_finite() {
                return Err(LimitError::BadOption {
                    name: "start",
                    rule: format!(
                        "a state of {} coordinates at a finite time, for a machine of {n}",
                        start.q.len()
                    ),
                }
                .into());
            }
            (
                system,
                State::new(start.q.clone(), start.v.clone()),
                start.t_s,
            )
        }
    };
    let slow_modes = if options.damp_slow_modes {
        SlowModes::of(machine, omega0)?
    } else {
        SlowModes::default()
    };
    // In cells: the run hands its feed history to the meter's copy and to the observer at every
    // accepted step ([`Leading`]), and both then measure the accepted state.
    let observer = RefCell::new(watcher);
    let meter = RefCell::new(WindowMeter::new(
        machine.system(),
        trough,
        rotor,
        Reference::Frequency,
        options.sample_every,
    ));
    let g = {
        let g = machine.model().gravity();
        g[0].hypot(g[1]).max(f64::MIN_POSITIVE)
    };
    let mut t = t_start;
    let mut omega_ref = omega0;
    let mut history = Vec::new();
    // The windows that count: those after the settling damper was switched off.
    let mut counted: Vec<SteadyState> = Vec::new();
    let mut last_damped: Option<SteadyState> = None;
    // The quadrature warning of the last window (adaptive schemes only).
    let mut sampling: Option<Warning> = None;
    let mut damped_s = 0.0;
    let mut settling = Settling::new(
        &mut system,
        &slow_modes,
        2.0 * PI / omega_ref,
        options.damp_slow_modes,
    );
    let changed = |a: f64, b: f64| {
        (a - b).abs() > options.tolerance * a.abs().max(b.abs()).max(f64::MIN_POSITIVE)
    };
    let agree = |a: &SteadyState, b: &SteadyState| {
        !(changed(a.foundation_force_n, b.foundation_force_n)
            || changed(a.trough_amplitude_normal_m, b.trough_amplitude_normal_m)
            || changed(a.omega_rad_s, b.omega_rad_s))
    };
    loop {
        let span = options.periods_per_window as f64 * 2.0 * PI / omega_ref;
        // `max_s` is a hard limit: a window that would end after it is not started.
        if t - t_start + span > options.max_s * (1.0 + 1e-12) {
            let Some(last) = counted.last().or(last_damped.as_ref()) else {
                return Err(SteadyStateError::WindowTooLong {
                    periods: options.periods_per_window,
                    omega_rad_s: omega_ref,
                    span_s: span,
                    max_s: options.max_s,
                });
            };
            let result = SteadyState {
                converged: false,
                history,
                damped_s,
                final_state: Some(RunState {
                    t_s: t,
                    q: state.q.as_slice().to_vec(),
                    v: state.v.as_slice().to_vec(),
                }),
                ..with_uncertainty(last.clone(), &counted, false, 0)
            };
            return Ok(with_warnings(machine, result, [&step_warning, &sampling]));
        }
        settling.set_period(2.0 * PI / omega_ref);
        meter.borrow_mut().start(t, span, omega_ref);
        let follow = |ts: f64, leader: &vibrodyn_mbs::FedMachine<'_>| {
            meter.borrow_mut().follow(ts, leader);
            observer.borrow_mut().follow(ts, leader);
        };
        let mut leading = Leading {
            run: &mut settling,
            follow: &follow,
        };
        let outcome = integrate(
            &mut leading,
            &scheme,
            t,
            t + span,
            &mut state,
            &mut |ts: f64, q: &[f64], v: &[f64]| {
                meter.borrow_mut().observe(ts, q, v);
                observer.borrow_mut().observe(ts, q, v);
                budget.tick(ts)
            },
        );
        if let Err(source) = outcome {
            return Err(SteadyStateError::Integration { t_s: t, source });
        }
        if let Some(e) = budget.take_exceeded() {
            return Err(e.into());
        }
        if let Some(source) = settling.machine().last_error.clone() {
            return Err(SteadyStateError::Evaluation { t_s: t, source });
        }
        let measure = meter.borrow().finish().expect("the window was started");
        sampling = sampling_warning(&scheme, &measure, measure.omega_rad_s);
        t += span;
        let result = window_result(&measure, omega_ref, w_ss, g, t - t_start, history.len() + 1);
        check_finite(&result, t)?;
        history.push((
            t,
            result.foundation_force_n,
            result.trough_amplitude_normal_m,
        ));
        omega_ref = result.omega_rad_s;
        if settling.is_active() {
            let settled = last_damped.as_ref().is_some_and(|p| agree(p, &result))
                && t - t_start >= options.settle_min_s;
            if settled || t - t_start >= options.damped_max_s {
                settling.switch_off();
                damped_s = t - t_start;
            }
            last_damped = Some(result);
            continue;
        }
        counted.push(result.clone());
        let periodic = counted.len() >= 2
            && agree(&counted[counted.len() - 2], &result)
            && result.slow_motion <= options.slow_tolerance
            && t - t_start >= options.settle_min_s;
        let b = options.statistical_windows;
        // Without the damper, a slow transient cannot be told from the slow motion an irregular
        // feed keeps up: the slow motion must be small for any steady state.
        let statistical = !periodic
            && t - t_start >= options.settle_min_s
            && (damped_s > 0.0 || result.slow_motion <= options.slow_tolerance)
            && statistically_steady(&counted, b, options.statistical_tolerance);
        if periodic || statistical {
            let result = if statistical {
                average(&counted[counted.len() - b..])
            } else {
                result
            };
            let result = with_uncertainty(result, &counted, statistical, b);
            let series = if options.record_periods > 0 {
                Some(record(
                    settling.machine(),
                    &mut meter.borrow_mut(),
                    &scheme,
                    &mut state,
                    t,
                    omega_ref,
                    options,
                    &mut budget,
                    &mut **observer.borrow_mut(),
                )?)
            } else {
                None
            };
            let result = SteadyState {
                converged: true,
                statistical,
                history,
                series,
                damped_s,
                final_state: Some(RunState {
                    t_s: t,
                    q: state.q.as_slice().to_vec(),
                    v: state.v.as_slice().to_vec(),
                }),
                ..result
            };
            return Ok(with_warnings(machine, result, [&step_warning, &sampling]));
        }
    }
}

/// `result` with its convergence measures from the windows that count (`counted`, the result
/// among or after them): the last window-to-window change, the transient left and the force's
/// uncertainty; `statistical` with blocks of `b` windows.
fn with_uncertainty(
    mut result: SteadyState,
    counted: &[SteadyState],
    statistical: bool,
    b: usize,
) -> SteadyState {
    let forces: Vec<f64> = counted.iter().map(|w| w.foundation_force_n).collect();
    let n = forces.len();
    let f = result.foundation_force_n;
    if n >= 2 {
        let last = forces[n - 1] - forces[n - 2];
        result.window_change = last.abs() / forces[n - 1].abs().max(f64::MIN_POSITIVE);
        result.transient_n = last.abs();
        if n >= 3 {
            let before = forces[n - 2] - forces[n - 3];
            let ratio = last / before;
            // Shrinking changes of one sign: a geometric decay with that ratio has
            // `last * r / (1 - r)` still to come.
            if ratio.is_finite() && ratio > 0.0 && ratio < 1.0 {
                result.transient_n = last.abs() * ratio / (1.0 - ratio);
            }
        }
    }
    if statistical && b > 0 && n >= 2 * b {
        let mean = |w: &[f64]| w.iter().sum::<f64>() / w.len() as f64;
        result.transient_n = (mean(&forces[n - b..]) - mean(&forces[n - 2 * b..n - b])).abs();
        result.force_uncertainty_n = (result.force_scatter * f).hypot(result.transient_n);
    } else {
        result.force_uncertainty_n = result.transient_n.max(result.window_change * f.abs());
    }
    result
}

/// `result` with its warnings: those of the result and the step's.
fn with_warnings(
    machine: &CompiledMachine,
    mut result: SteadyState,
    run: [&Option<Warning>; 2],
) -> SteadyState {
    result.eccentricity_m = machine.eccentricity_m();
    result.warnings = result_warnings(machine, &result);
    result.warnings.extend(run.into_iter().flatten().cloned());
    result
}

/// `Err` naming the first measured value of `r` that is not finite.
fn check_finite(r: &SteadyState, t_s: f64) -> Result<(), SteadyStateError> {
    let p = r.power;
    let values = [
        ("rotor speed", r.omega_rad_s),
        ("foundation force", r.foundation_force_n),
        ("largest foundation force", r.foundation_force_max_n),
        ("trough amplitude", r.trough_amplitude_along_m),
        ("trough normal amplitude", r.trough_amplitude_normal_m),
        ("throw", r.throw),
        ("vibration direction", r.vibration_direction_rad),
        (
            "transport velocity",
            r.transport_velocity_m_s.unwrap_or(0.0),
        ),
        ("impact phase", r.impact_phase_rad.unwrap_or(0.0)),
        ("motor power", p.motors_w),
        ("damper power", p.dampers_w),
        ("contact power", p.contacts_w),
        ("friction power", p.friction_w),
        ("energy rate", p.energy_rate_w),
    ];
    match values.iter().find(|(_, v)| !v.is_finite()) {
        Some(&(quantity, value)) => Err(SteadyStateError::NonFinite {
            t_s,
            quantity,
            value,
        }),
        None => Ok(()),
    }
}

/// Records `options.record_periods` more periods of the whole state from `t`.
#[allow(clippy::too_many_arguments)]
fn record(
    system: &mut vibrodyn_mbs::FedMachine<'_>,
    meter: &mut WindowMeter<'_>,
    scheme: &Scheme,
    state: &mut State,
    t: f64,
    omega: f64,
    options: &SteadyStateOptions,
    budget: &mut Budget,
    observer: &mut dyn StepWatcher,
) -> Result<TimeSeries, SteadyStateError> {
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
        system,
        scheme,
        t,
        t + span,
        state,
        &mut |ts: f64, q: &[f64], v: &[f64]| {
            if k.is_multiple_of(every) {
                let trough = meter.body_position(ts, q, v);
                series.t_s.push(ts);
                series.q.push(q.to_vec());
                series.trough_m.push(trough);
            }
            k += 1;
            observer.observe(ts, q, v);
            budget.tick(ts)
        },
    )
    .map_err(|source| SteadyStateError::Integration { t_s: t, source })?;
    if let Some(e) = budget.take_exceeded() {
        return Err(e.into());
    }
    Ok(series)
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
        slow_force_n: w.iter().map(|x| x.slow_force_n).fold(0.0, f64::max),
        slow_motion: w.iter().map(|x| x.slow_motion).fold(0.0, f64::max),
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

/// One study point: the description compiled once with `settings` (feed mass, eccentricity),
/// its supply and throw set, then its steady state ([`crate::Settings::run`]).
pub fn run_point(
    description: &vibrodyn_description::MachineDescription,
    origin: &str,
    settings: &crate::Settings,
    options: &SteadyStateOptions,
) -> Result<SteadyState, SteadyStateError> {
    let mut machine = settings.compile(description, origin)?;
    settings.run(&mut machine, options)
}
