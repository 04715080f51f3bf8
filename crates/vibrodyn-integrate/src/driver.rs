//! The driver: runs any [`Scheme`] on any [`SecondOrderSystem`] from `t0` to
//! `t_end`, calling an [`Observer`], detecting events and divergence.

use crate::divergence::{adaptive_hint, coordinate_name, fixed_step_hint, DivergenceGuard};
use crate::dopri5::{Dopri5, StepOutcome};
use crate::error::{IntegrationError, StepFailure};
use crate::events::{crossing, illinois, secant, Event, EventFunction};
use crate::first_order::FirstOrderView;
use crate::hht_alpha::HhtAlpha;
use crate::observer::Observer;
use crate::options::RunOptions;
use crate::rk4::Rk4;
use crate::rkc::Rkc;
use crate::scheme::Scheme;
use crate::split_rk4::SplitRk4;
use crate::state::State;
use crate::stats::Stats;
use crate::stepper::FixedStepScheme;
use crate::symplectic_euler::SymplecticEuler;
use crate::system::SecondOrderSystem;
use crate::velocity_verlet::VelocityVerlet;
use crate::StateQuantity;

/// Roots closer than `RESTART_WINDOW * event_time_tol_s` to `t0` are ignored:
/// after a restart from a located event the state lies just past the root,
/// and reversing the motion (an impact law) would re-trigger it at once.
const RESTART_WINDOW: f64 = 4.0;

/// Summary of a finished (or early-stopped) run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// Time of the returned state (`t_end`, or where the observer stopped).
    pub t_final: f64,
    /// Work counters.
    pub stats: Stats,
    /// `true` if the observer returned `ControlFlow::Break`.
    pub stopped_early: bool,
}

enum Engine {
    Rk4(Rk4),
    Rkc(Rkc),
    SymplecticEuler(SymplecticEuler),
    VelocityVerlet(VelocityVerlet),
    Dopri5(Box<Dopri5>),
    HhtAlpha(Box<HhtAlpha>),
    SplitRk4(SplitRk4),
}

impl FixedStepScheme for Engine {
    fn step<S: SecondOrderSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t: f64,
        h: f64,
        q: &mut [f64],
        v: &mut [f64],
        stats: &mut Stats,
    ) -> Result<(), StepFailure> {
        match self {
            Engine::Rk4(s) => s.step(system, t, h, q, v, stats),
            Engine::Rkc(s) => s.step(system, t, h, q, v, stats),
            Engine::SymplecticEuler(s) => s.step(system, t, h, q, v, stats),
            Engine::VelocityVerlet(s) => s.step(system, t, h, q, v, stats),
            Engine::HhtAlpha(s) => s.step(system, t, h, q, v, stats),
            Engine::SplitRk4(s) => s.step(system, t, h, q, v, stats),
            Engine::Dopri5(_) => unreachable!("dopri5 is driven adaptively"),
        }
    }

    fn reset(&mut self) {
        match self {
            Engine::Rk4(s) => s.reset(),
            Engine::Rkc(s) => s.reset(),
            Engine::SymplecticEuler(s) => s.reset(),
            Engine::VelocityVerlet(s) => s.reset(),
            Engine::HhtAlpha(s) => s.reset(),
            Engine::SplitRk4(s) => s.reset(),
            Engine::Dopri5(s) => s.reset(),
        }
    }
}

/// How the driver should treat a user-supplied fixed-step scheme
/// (see [`integrate_custom`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedStepRun {
    /// Name quoted in divergence hints.
    pub name: &'static str,
    /// Step size in seconds (> 0).
    pub step_s: f64,
    /// Whether the scheme is explicit (changes the divergence hint).
    pub explicit: bool,
}

/// A scheme with work buffers allocated once for a system dimension; reuse it
/// across runs to avoid any allocation in the stepping loop.
pub struct Integrator {
    scheme: Scheme,
    engine: Engine,
    work: Work,
}

/// Driver buffers shared by all schemes.
struct Work {
    dof: usize,
    y: Vec<f64>,
    y_prev: Vec<f64>,
    y_dense: Vec<f64>,
    g0: Vec<f64>,
    g1: Vec<f64>,
    gt: Vec<f64>,
    pending: Vec<(f64, usize, bool)>,
    guard: DivergenceGuard,
}

/// Mutable run context shared by the fixed and adaptive loops.
struct Ctx<'o, 'e> {
    options: &'o RunOptions,
    events: Option<&'e mut dyn EventFunction>,
    t0: f64,
    t_end: f64,
    stats: Stats,
}

/// Which stepping loop to run.
enum Loop<'a, F> {
    Fixed(&'a mut F, FixedStepRun),
    Adaptive(&'a mut Dopri5),
}

impl Integrator {
    /// Validates `scheme` and allocates buffers for an `dof`-DOF system.
    pub fn new(scheme: Scheme, dof: usize) -> Result<Self, IntegrationError> {
        scheme.validate()?;
        let engine = match &scheme {
            Scheme::Rk4(_) => Engine::Rk4(Rk4::new(2 * dof)),
            Scheme::Rkc(c) => Engine::Rkc(Rkc::new(c.stages, dof)),
            Scheme::SymplecticEuler(_) => Engine::SymplecticEuler(SymplecticEuler::new(dof)),
            Scheme::VelocityVerlet(_) => Engine::VelocityVerlet(VelocityVerlet::new(dof)),
            Scheme::Dopri5(c) => Engine::Dopri5(Box::new(Dopri5::new(*c, 2 * dof))),
            Scheme::HhtAlpha(c) => Engine::HhtAlpha(Box::new(HhtAlpha::new(c, dof))),
            Scheme::SplitRk4(_) => Engine::SplitRk4(SplitRk4::new(dof)),
        };
        Ok(Self {
            scheme,
            engine,
            work: Work::new(dof),
        })
    }

    /// The scheme in use.
    pub fn scheme(&self) -> &Scheme {
        &self.scheme
    }

    /// Runs from `t0` to `t_end` with default [`RunOptions`] and no events.
    pub fn run<S, O>(
        &mut self,
        system: &mut S,
        t0: f64,
        t_end: f64,
        state: &mut State,
        observer: &mut O,
    ) -> Result<Outcome, IntegrationError>
    where
        S: SecondOrderSystem + ?Sized,
        O: Observer + ?Sized,
    {
        self.run_with(
            system,
            &RunOptions::default(),
            None,
            t0,
            t_end,
            state,
            observer,
        )
    }

    /// Runs from `t0` to `t_end` with options and optional event functions.
    /// `state` is read at `t0` and holds the final state on return; on error
    /// it holds the last good (finite, checked) state.
    #[allow(clippy::too_many_arguments)]
    pub fn run_with<S, O>(
        &mut self,
        system: &mut S,
        options: &RunOptions,
        events: Option<&mut dyn EventFunction>,
        t0: f64,
        t_end: f64,
        state: &mut State,
        observer: &mut O,
    ) -> Result<Outcome, IntegrationError>
    where
        S: SecondOrderSystem + ?Sized,
        O: Observer + ?Sized,
    {
        if matches!(self.scheme, Scheme::SplitRk4(_)) {
            system
                .splits_rate_forces()
                .map_err(|why| IntegrationError::Unsupported {
                    scheme: self.scheme.name(),
                    why,
                })?;
        }
        let body = match &mut self.engine {
            Engine::Dopri5(dp) => Loop::Adaptive(dp),
            engine => Loop::Fixed(
                engine,
                FixedStepRun {
                    name: self.scheme.name(),
                    step_s: self.scheme.step_s().expect("fixed-step scheme"),
                    explicit: self.scheme.is_explicit(),
                },
            ),
        };
        self.work
            .run(body, system, options, events, t0, t_end, state, observer)
    }
}

impl Work {
    fn new(dof: usize) -> Self {
        Self {
            dof,
            y: vec![0.0; 2 * dof],
            y_prev: vec![0.0; 2 * dof],
            y_dense: vec![0.0; 2 * dof],
            g0: Vec::new(),
            g1: Vec::new(),
            gt: Vec::new(),
            pending: Vec::new(),
            guard: DivergenceGuard::default(),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn run<S, O, F>(
        &mut self,
        body: Loop<'_, F>,
        system: &mut S,
        options: &RunOptions,
        events: Option<&mut dyn EventFunction>,
        t0: f64,
        t_end: f64,
        state: &mut State,
        observer: &mut O,
    ) -> Result<Outcome, IntegrationError>
    where
        S: SecondOrderSystem + ?Sized,
        O: Observer + ?Sized,
        F: FixedStepScheme,
    {
        options.validate()?;
        let n = self.dof;
        for (what, got) in [
            ("coordinates (system.dof())", system.dof()),
            ("positions", state.q.len()),
            ("velocities", state.v.len()),
        ] {
            if got != n {
                return Err(IntegrationError::DimensionMismatch {
                    what,
                    expected: n,
                    got,
                });
            }
        }
        if !(t0.is_finite() && t_end.is_finite() && t_end >= t0) {
            return Err(IntegrationError::InvalidTimeSpan { t0, t_end });
        }
        for (quantity, xs) in [
            (StateQuantity::Position, &state.q),
            (StateQuantity::Velocity, &state.v),
        ] {
            if let Some(i) = xs.iter().position(|x| !x.is_finite()) {
                return Err(IntegrationError::NonFiniteInitialState {
                    coordinate: coordinate_name(system, i),
                    quantity,
                    value: xs[i],
                });
            }
        }
        self.y[..n].copy_from_slice(&state.q);
        self.y[n..].copy_from_slice(&state.v);
        self.y_prev.copy_from_slice(&self.y);
        self.guard
            .reset(system, &state.q, &state.v, options.divergence_factor);
        let mut ctx = Ctx {
            options,
            events,
            t0,
            t_end,
            stats: Stats::default(),
        };
        if let Some(ev) = ctx.events.as_mut() {
            let m = ev.count();
            self.g0.resize(m, 0.0);
            self.g1.resize(m, 0.0);
            self.gt.resize(m, 0.0);
            ev.evaluate(t0, &state.q, &state.v, &mut self.g0);
        }
        ctx.stats.outputs += 1;
        let result = if observer.output(t0, &state.q, &state.v).is_break() {
            Ok((t0, true))
        } else {
            match body {
                Loop::Adaptive(dp) => {
                    dp.reset();
                    self.run_adaptive(dp, system, &mut ctx, observer)
                }
                Loop::Fixed(stepper, info) => {
                    stepper.reset();
                    self.run_fixed(stepper, &info, system, &mut ctx, observer)
                }
            }
        };
        state.q.copy_from_slice(&self.y[..n]);
        state.v.copy_from_slice(&self.y[n..]);
        let (t_final, stopped_early) = result?;
        Ok(Outcome {
            t_final,
            stats: ctx.stats,
            stopped_early,
        })
    }

    /// Restores the last good state into `y` and returns `err`.
    fn fail<T>(&mut self, err: IntegrationError) -> Result<T, IntegrationError> {
        self.y.copy_from_slice(&self.y_prev);
        Err(err)
    }

    fn check_after_step<S: SecondOrderSystem + ?Sized>(
        &mut self,
        system: &S,
        t: f64,
        hint: impl FnOnce(Option<f64>) -> String,
    ) -> Result<(), IntegrationError> {
        let n = self.dof;
        let (q, v) = self.y.split_at(n);
        let res = self.guard.check(system, t, q, v, hint).and_then(|_| {
            system
                .check_state(t, q, v)
                .map_err(|reason| IntegrationError::InvalidState { time_s: t, reason })
        });
        match res {
            Ok(()) => Ok(()),
            Err(e) => self.fail(e),
        }
    }

    fn run_fixed<S, O, F>(
        &mut self,
        stepper: &mut F,
        info: &FixedStepRun,
        system: &mut S,
        ctx: &mut Ctx<'_, '_>,
        observer: &mut O,
    ) -> Result<(f64, bool), IntegrationError>
    where
        S: SecondOrderSystem + ?Sized,
        O: Observer + ?Sized,
        F: FixedStepScheme + ?Sized,
    {
        let n = self.dof;
        let h = info.step_s;
        let span = ctx.t_end - ctx.t0;
        if span == 0.0 {
            return Ok((ctx.t0, false));
        }
        let n_steps = ((span / h) - 1e-9).ceil().max(1.0) as u64;
        let stride = ctx
            .options
            .output_interval_s
            .map(|dt| (dt / h).round().max(1.0) as u64)
            .unwrap_or(1);
        let (name, explicit) = (info.name, info.explicit);
        // The splitting scheme's explicit part does not see the rates of the forces split off.
        let split_period =
            (name == "split_rk4").then(|| system.fastest_period_without_rate_forces());
        let tol = ctx.options.event_time_tol_s;
        for k in 1..=n_steps {
            let t_a = ctx.t0 + (k - 1) as f64 * h;
            let t_b = if k == n_steps {
                ctx.t_end
            } else {
                ctx.t0 + k as f64 * h
            };
            if k > ctx.options.max_steps {
                return Err(IntegrationError::TooManySteps {
                    time_s: t_a,
                    max_steps: ctx.options.max_steps,
                });
            }
            self.y_prev.copy_from_slice(&self.y);
            let (q, v) = self.y.split_at_mut(n);
            system.begin_step(t_a, t_b - t_a);
            if let Err(failure) = stepper.step(system, t_a, t_b - t_a, q, v, &mut ctx.stats) {
                let (q, v) = self.y.split_at(n);
                if self.guard.find(q, v).is_none() {
                    return self.fail(IntegrationError::StepFailed {
                        time_s: t_a,
                        step_s: t_b - t_a,
                        failure,
                    });
                }
            }
            ctx.stats.steps += 1;
            self.check_after_step(system, t_b, |p| {
                fixed_step_hint(name, h, split_period.unwrap_or(p), explicit)
            })?;
            let (q, v) = self.y.split_at(n);
            system.accept_step(t_b, q, v);
            if let Some(ev) = ctx.events.as_mut() {
                ev.evaluate(t_b, q, v, &mut self.g1);
                self.pending.clear();
                for i in 0..self.g1.len() {
                    if let Some(rising) = crossing(ev.direction(i), self.g0[i], self.g1[i]) {
                        let te = secant(t_a, self.g0[i], t_b, self.g1[i]);
                        if te - ctx.t0 > RESTART_WINDOW * tol {
                            self.pending.push((te, i, rising));
                        }
                    }
                }
                self.pending.sort_by(|a, b| a.0.total_cmp(&b.0));
                std::mem::swap(&mut self.g0, &mut self.g1);
                for &(time_s, index, rising) in &self.pending {
                    let event = Event {
                        index,
                        time_s,
                        rising,
                        step_bracket: (t_a, t_b),
                        located: false,
                    };
                    ctx.stats.events += 1;
                    if observer.event(&event, q, v).is_break() {
                        return Ok((t_b, true));
                    }
                }
            }
            if k % stride == 0 || k == n_steps {
                ctx.stats.outputs += 1;
                if observer.output(t_b, q, v).is_break() {
                    return Ok((t_b, true));
                }
            }
        }
        Ok((ctx.t_end, false))
    }

    fn run_adaptive<S, O>(
        &mut self,
        dp: &mut Dopri5,
        system: &mut S,
        ctx: &mut Ctx<'_, '_>,
        observer: &mut O,
    ) -> Result<(f64, bool), IntegrationError>
    where
        S: SecondOrderSystem + ?Sized,
        O: Observer + ?Sized,
    {
        let n = self.dof;
        let span = ctx.t_end - ctx.t0;
        if span == 0.0 {
            return Ok((ctx.t0, false));
        }
        let cfg = *dp.config();
        let h_max = cfg.max_step_s.unwrap_or(span).min(span);
        let mut h = match cfg.initial_step_s {
            Some(h0) => h0.min(h_max),
            None => dp.initial_step(
                &mut FirstOrderView::new(&mut *system),
                ctx.t0,
                &self.y,
                h_max,
                &mut ctx.stats,
            ),
        };
        let mut t = ctx.t0;
        let dt_out = ctx.options.output_interval_s;
        let mut k_out: u64 = 1;
        let tol = ctx.options.event_time_tol_s;
        let mut attempts: u64 = 0;
        while t < ctx.t_end {
            if attempts >= ctx.options.max_steps {
                return Err(IntegrationError::TooManySteps {
                    time_s: t,
                    max_steps: ctx.options.max_steps,
                });
            }
            attempts += 1;
            let remaining = ctx.t_end - t;
            let mut h_try = h.min(h_max);
            let last = h_try * 1.01 >= remaining;
            if last {
                h_try = remaining;
            }
            if (!last && h_try < cfg.min_step_s) || t + h_try <= t {
                return Err(IntegrationError::StepSizeTooSmall {
                    time_s: t,
                    step_s: h_try,
                    min_step_s: cfg.min_step_s,
                });
            }
            self.y_prev.copy_from_slice(&self.y);
            system.begin_step(t, h_try);
            let outcome = dp.try_step(
                &mut FirstOrderView::new(&mut *system),
                t,
                &mut self.y,
                h_try,
                &mut ctx.stats,
            );
            let h_next = match outcome {
                StepOutcome::Rejected { h_next, .. } => {
                    h = h_next;
                    continue;
                }
                StepOutcome::Accepted { h_next, .. } => h_next,
            };
            ctx.stats.steps += 1;
            let t_a = t;
            let t_b = if last { ctx.t_end } else { t + h_try };
            self.check_after_step(system, t_b, |p| adaptive_hint(h_try, p))?;
            {
                let (q, v) = self.y.split_at(n);
                system.accept_step(t_b, q, v);
            }
            let dp = &*dp;

            // Locate events on the dense output.
            self.pending.clear();
            if let Some(ev) = ctx.events.as_mut() {
                let (q, v) = self.y.split_at(n);
                ev.evaluate(t_b, q, v, &mut self.g1);
                for i in 0..self.g1.len() {
                    if let Some(rising) = crossing(ev.direction(i), self.g0[i], self.g1[i]) {
                        let (yd, gt) = (&mut self.y_dense, &mut self.gt);
                        let te = illinois(t_a, self.g0[i], t_b, self.g1[i], tol, |tc| {
                            dp.dense(tc, yd);
                            let (qd, vd) = yd.split_at(n);
                            ev.evaluate(tc, qd, vd, gt);
                            gt[i]
                        });
                        if te - ctx.t0 > RESTART_WINDOW * tol {
                            self.pending.push((te, i, rising));
                        }
                    }
                }
                self.pending.sort_by(|a, b| a.0.total_cmp(&b.0));
                std::mem::swap(&mut self.g0, &mut self.g1);
            }

            // Interleave outputs (before each event) and events.
            let mut stop_at: Option<f64> = None;
            'report: {
                for &(time_s, index, rising) in &self.pending {
                    if let Some(dt) = dt_out {
                        while let Some(to) = next_output(ctx.t0, ctx.t_end, dt, k_out) {
                            if to >= time_s {
                                break;
                            }
                            k_out += 1;
                            dp.dense(to, &mut self.y_dense);
                            let (qd, vd) = self.y_dense.split_at(n);
                            ctx.stats.outputs += 1;
                            if observer.output(to, qd, vd).is_break() {
                                stop_at = Some(to);
                                break 'report;
                            }
                        }
                    }
                    dp.dense(time_s, &mut self.y_dense);
                    let (qd, vd) = self.y_dense.split_at(n);
                    let event = Event {
                        index,
                        time_s,
                        rising,
                        step_bracket: (t_a, t_b),
                        located: true,
                    };
                    ctx.stats.events += 1;
                    if observer.event(&event, qd, vd).is_break() {
                        stop_at = Some(time_s);
                        break 'report;
                    }
                }
                match dt_out {
                    Some(dt) => {
                        while let Some(to) = next_output(ctx.t0, ctx.t_end, dt, k_out) {
                            if to > t_b {
                                break;
                            }
                            k_out += 1;
                            dp.dense(to, &mut self.y_dense);
                            let (qd, vd) = self.y_dense.split_at(n);
                            ctx.stats.outputs += 1;
                            if observer.output(to, qd, vd).is_break() {
                                stop_at = Some(to);
                                break 'report;
                            }
                        }
                        if last {
                            let (q, v) = self.y.split_at(n);
                            ctx.stats.outputs += 1;
                            if observer.output(t_b, q, v).is_break() {
                                return Ok((t_b, true));
                            }
                        }
                    }
                    None => {
                        let (q, v) = self.y.split_at(n);
                        ctx.stats.outputs += 1;
                        if observer.output(t_b, q, v).is_break() {
                            return Ok((t_b, true));
                        }
                    }
                }
            }
            if let Some(ts) = stop_at {
                self.y.copy_from_slice(&self.y_dense);
                return Ok((ts, true));
            }
            t = t_b;
            h = h_next;
        }
        Ok((ctx.t_end, false))
    }
}

/// Output time `t0 + k dt` if it lies strictly before `t_end` (the final
/// output at `t_end` is made separately).
fn next_output(t0: f64, t_end: f64, dt: f64, k: u64) -> Option<f64> {
    let to = t0 + k as f64 * dt;
    (to < t_end - 1e-9 * dt).then_some(to)
}

/// Integrates `system` with `scheme` from `t0` to `t_end` with default
/// [`RunOptions`] and no events. See [`Integrator::run_with`].
pub fn integrate<S, O>(
    system: &mut S,
    scheme: &Scheme,
    t0: f64,
    t_end: f64,
    state: &mut State,
    observer: &mut O,
) -> Result<Outcome, IntegrationError>
where
    S: SecondOrderSystem + ?Sized,
    O: Observer + ?Sized,
{
    Integrator::new(*scheme, system.dof())?.run(system, t0, t_end, state, observer)
}

/// Like [`integrate`], with run options and optional event functions.
#[allow(clippy::too_many_arguments)]
pub fn integrate_with<S, O>(
    system: &mut S,
    scheme: &Scheme,
    options: &RunOptions,
    events: Option<&mut dyn EventFunction>,
    t0: f64,
    t_end: f64,
    state: &mut State,
    observer: &mut O,
) -> Result<Outcome, IntegrationError>
where
    S: SecondOrderSystem + ?Sized,
    O: Observer + ?Sized,
{
    Integrator::new(*scheme, system.dof())?
        .run_with(system, options, events, t0, t_end, state, observer)
}

/// Runs a user-supplied [`FixedStepScheme`] through the same driver as the
/// built-in schemes (outputs, events within one step, divergence detection,
/// statistics), without registering it in [`Scheme`].
#[allow(clippy::too_many_arguments)]
pub fn integrate_custom<S, O, F>(
    system: &mut S,
    stepper: &mut F,
    run: &FixedStepRun,
    options: &RunOptions,
    events: Option<&mut dyn EventFunction>,
    t0: f64,
    t_end: f64,
    state: &mut State,
    observer: &mut O,
) -> Result<Outcome, IntegrationError>
where
    S: SecondOrderSystem + ?Sized,
    O: Observer + ?Sized,
    F: FixedStepScheme,
{
    if !(run.step_s > 0.0 && run.step_s.is_finite()) {
        return Err(crate::error::ConfigError::Invalid {
            key: "step_s",
            value: run.step_s,
            rule: "must be finite and > 0",
        }
        .into());
    }
    Work::new(system.dof()).run(
        Loop::Fixed(stepper, *run),
        system,
        options,
        events,
        t0,
        t_end,
        state,
        observer,
    )
}
