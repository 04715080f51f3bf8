//! A machine with feeds on its bodies, as one second-order system for the integrators.

use crate::{CoordinateKind, Dynamics, Frame, Model, SimulationError, TimeFunction};
use vibrodyn_feed::{FeedModel, FeedPower, HostLoad, HostState};
use vibrodyn_integrate::SecondOrderSystem;

/// A feed attached to a host body, with the offset of its coordinates in the state vector.
#[derive(Debug)]
struct Attached {
    feed: Box<dyn FeedModel>,
    host: Frame,
    offset: usize,
}

impl Clone for Attached {
    fn clone(&self) -> Self {
        Attached {
            feed: self.feed.clone_box(),
            host: self.host,
            offset: self.offset,
        }
    }
}

/// Why a feed cannot be attached.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FeedError {
    /// The host body does not exist.
    #[error("feed `{feed}`: no body named `{host}` to carry it")]
    UnknownHost {
        /// The feed's name.
        feed: String,
        /// The host asked for.
        host: String,
    },
}

/// Power flows of a fed machine at one instant, W.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PowerReport {
    /// Sum of the machine elements' non-conservative power (motors positive, dampers and drag
    /// negative).
    pub machine_nonconservative_w: f64,
    /// Power delivered by the motors alone (the elements that are motors,
    /// [`crate::ForceElement::as_motor`]).
    pub motors_w: f64,
    /// Power flows inside the feeds.
    pub feed: FeedPower,
    /// Mechanical energy of machine and feeds (kinetic, gravity, springs), J.
    pub energy_j: f64,
}

/// What one feed does at a probed instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FeedSample {
    /// Its load on its host.
    pub load: HostLoad,
    /// Its centre of mass (world), if it has positions, m.
    pub centre_of_mass_m: Option<[f64; 2]>,
}

/// One sample of a fed machine (see [`FedMachine::probe`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probe<'s> {
    /// Power flows and energy.
    pub power: PowerReport,
    /// Force passed to the ground, N.
    pub ground_force_n: [f64; 2],
    /// Pose and velocity of the probed body.
    pub body: HostState,
    /// Each feed's load and centre of mass, in attachment order.
    pub feeds: &'s [FeedSample],
}

/// The machine of a [`Model`] with feed models on its bodies. State: the machine's coordinates
/// first, then each feed's. The machine block is dense (its mass matrix); every feed block has
/// its own (diagonal) dynamics and acts on its host through the host's Jacobian.
///
/// It holds the mutable data of a run (MuJoCo's `mjData`): the model's evaluation workspace with
/// the values of its control channels ([`FedMachine::set_control`]) and the feeds' states.
#[derive(Debug, Clone)]
pub struct FedMachine<'a> {
    model: &'a Model,
    dynamics: Dynamics,
    feeds: Vec<Attached>,
    force: Vec<f64>,
    samples: Vec<FeedSample>,
    scratch: Vec<f64>,
    foundation: Option<Vec<usize>>,
    /// The last evaluation error (singular mass matrix), if any.
    pub last_error: Option<SimulationError>,
}

impl<'a> FedMachine<'a> {
    /// The machine of `model` without feed, its controls at their defaults.
    pub fn new(model: &'a Model) -> Self {
        FedMachine {
            model,
            dynamics: Dynamics::new(model),
            feeds: Vec::new(),
            force: vec![0.0; model.dof()],
            samples: Vec::new(),
            scratch: Vec::new(),
            foundation: None,
            last_error: None,
        }
    }

    /// Counts only the elements of index `elements` ([`Model::elements`]) in the foundation
    /// force (`None`: every element attached to the ground).
    pub fn with_foundation(mut self, elements: Option<Vec<usize>>) -> Self {
        self.foundation = elements;
        self
    }

    /// Puts `feed` on body `host`; fails with the body's name if it does not exist.
    pub fn with_feed(mut self, host: &str, feed: Box<dyn FeedModel>) -> Result<Self, FeedError> {
        let index = self
            .model
            .body_index(host)
            .ok_or_else(|| FeedError::UnknownHost {
                feed: feed.name().to_string(),
                host: host.to_string(),
            })?;
        let offset = self.dof();
        self.feeds.push(Attached {
            feed,
            host: Frame::Body(index),
            offset,
        });
        self.samples.push(FeedSample::default());
        Ok(self)
    }

    /// Sets control channel `index` of the model ([`Model::controls`]) to `value`.
    pub fn set_control(&mut self, index: usize, value: TimeFunction) -> Result<(), String> {
        self.dynamics.set_control(index, value)
    }

    /// The current values of the control channels.
    pub fn controls(&self) -> &[TimeFunction] {
        self.dynamics.controls()
    }

    /// The machine model.
    pub fn model(&self) -> &'a Model {
        self.model
    }

    /// Number of machine coordinates (the feeds' follow).
    pub fn machine_dof(&self) -> usize {
        self.model.dof()
    }

    /// The feeds and the offsets of their coordinates.
    pub fn feeds(&self) -> impl Iterator<Item = (&dyn FeedModel, usize)> {
        self.feeds.iter().map(|a| (a.feed.as_ref(), a.offset))
    }

    /// Mutable access to feed `k` (in attachment order), e.g. to give it a mass profile.
    pub fn feed_mut(&mut self, k: usize) -> Option<&mut (dyn FeedModel + 'static)> {
        self.feeds.get_mut(k).map(|a| a.feed.as_mut())
    }

    /// True if any feed keeps a history between steps ([`FeedModel::keeps_history`]).
    pub fn keeps_history(&self) -> bool {
        self.feeds.iter().any(|a| a.feed.keeps_history())
    }

    /// Takes over the history of every feed of `leader` (a machine compiled from the same
    /// description, e.g. the run this machine measures) that keeps one, without evaluating
    /// ([`FeedModel::follow`]). Returns false if a feed could not; that feed keeps its own history.
    pub fn follow(&mut self, leader: &FedMachine<'_>) -> bool {
        if self.feeds.len() != leader.feeds.len() {
            return false;
        }
        let mut all = true;
        for (mine, theirs) in self.feeds.iter_mut().zip(&leader.feeds) {
            if mine.feed.keeps_history() {
                all &= mine.feed.follow(theirs.feed.as_ref());
            }
        }
        all
    }

    fn host_state(dynamics: &Dynamics, host: Frame) -> HostState {
        let k = dynamics.kinematics().frame(host);
        HostState {
            position_m: k.r,
            angle_rad: k.theta,
            velocity_m_s: k.v,
            angular_velocity_rad_s: k.omega,
        }
    }

    /// Initial state: machine coordinates `q_machine`, `v_machine`, each feed at rest on its host
    /// (its own static state, moving with the host's surface).
    pub fn initial_state(&mut self, q_machine: &[f64], v_machine: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let (mut q, mut v) = (q_machine.to_vec(), v_machine.to_vec());
        self.dynamics.update(self.model, 0.0, q_machine, v_machine);
        let g = self.model.gravity();
        for a in &self.feeds {
            let host = Self::host_state(&self.dynamics, a.host);
            let (qf, vf) = a.feed.initial_state(&host, g);
            q.extend(qf);
            v.extend(vf);
        }
        (q, v)
    }

    /// The force the machine passes to the ground at `(t, q, v)`, N.
    pub fn ground_force(&mut self, t: f64, q: &[f64], v: &[f64]) -> [f64; 2] {
        let n = self.model.dof();
        self.dynamics
            .ground_force_of(self.model, t, &q[..n], &v[..n], self.foundation.as_deref())
    }

    /// Every force element's own quantities at `(t, q, v)`: `(element, quantity, value)`.
    pub fn element_outputs(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
    ) -> Vec<(String, &'static str, f64)> {
        let n = self.model.dof();
        self.dynamics
            .element_outputs(self.model, t, &q[..n], &v[..n])
    }

    /// Evaluates every feed at `(t, q, v)` (the kinematics must be current) into the samples.
    fn sample_feeds(&mut self, t: f64, q: &[f64], v: &[f64]) {
        let g = self.model.gravity();
        for (a, sample) in self.feeds.iter_mut().zip(&mut self.samples) {
            let host = Self::host_state(&self.dynamics, a.host);
            let m = a.feed.dof();
            let r = a.offset..a.offset + m;
            let load = a
                .feed
                .load(t, &host, g, &q[r.clone()], &v[r.clone()], &mut self.scratch);
            *sample = FeedSample {
                load,
                centre_of_mass_m: a.feed.centre_of_mass(&q[r]),
            };
        }
    }

    /// The loads of the feeds on their hosts at `(t, q, v)` and each feed's centre of mass, in
    /// attachment order.
    pub fn feed_loads(&mut self, t: f64, q: &[f64], v: &[f64]) -> &[FeedSample] {
        let n = self.model.dof();
        self.dynamics.update(self.model, t, &q[..n], &v[..n]);
        self.sample_feeds(t, q, v);
        &self.samples
    }

    /// Everything an analysis samples at `(t, q, v)` with one kinematics update: the power
    /// report, the ground force, the pose and velocity of body `body`, and each feed's load on its
    /// host and centre of mass.
    pub fn probe(&mut self, t: f64, q: &[f64], v: &[f64], body: usize) -> Probe<'_> {
        let power = self.power(t, q, v);
        let n = self.model.dof();
        let ground_force_n = self.dynamics.ground_force_of(
            self.model,
            t,
            &q[..n],
            &v[..n],
            self.foundation.as_deref(),
        );
        let body_state = Self::host_state(&self.dynamics, Frame::Body(body));
        self.sample_feeds(t, q, v);
        Probe {
            power,
            ground_force_n,
            body: body_state,
            feeds: &self.samples,
        }
    }

    /// Total mass of the feeds, kg.
    pub fn feed_mass_kg(&self) -> f64 {
        self.feeds.iter().map(|a| a.feed.mass_kg()).sum()
    }

    /// Power flows and energy at `(t, q, v)`.
    pub fn power(&mut self, t: f64, q: &[f64], v: &[f64]) -> PowerReport {
        let n = self.model.dof();
        let (qm, vm) = (&q[..n], &v[..n]);
        let energy = self.dynamics.energy(self.model, t, qm, vm);
        let e = self.dynamics.eval(self.model, t, qm, vm);
        let motors_w: f64 = self
            .model
            .elements()
            .iter()
            .filter(|el| el.as_motor().is_some())
            .map(|el| el.nonconservative_power(&e))
            .sum();
        let g = self.model.gravity();
        let mut report = PowerReport {
            machine_nonconservative_w: energy.nonconservative_power_w,
            motors_w,
            feed: FeedPower::default(),
            energy_j: energy.mechanical_j(),
        };
        for a in &mut self.feeds {
            let host = Self::host_state(&self.dynamics, a.host);
            let m = a.feed.dof();
            let (qf, vf) = (&q[a.offset..a.offset + m], &v[a.offset..a.offset + m]);
            let p = a.feed.power(&host, qf, vf);
            report.feed.contact_w += p.contact_w;
            report.feed.friction_w += p.friction_w;
            report.energy_j += a.feed.energy(g, qf, vf);
        }
        report
    }

    fn try_acceleration(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: &mut [f64],
    ) -> Result<(), SimulationError> {
        let n = self.model.dof();
        let mut force = std::mem::take(&mut self.force);
        self.dynamics
            .generalized_force(self.model, t, &q[..n], &v[..n], &mut force);
        let g = self.model.gravity();
        for at in &mut self.feeds {
            let host = Self::host_state(&self.dynamics, at.host);
            let m = at.feed.dof();
            let r = at.offset..at.offset + m;
            let load: HostLoad =
                at.feed
                    .evaluate(t, &host, g, &q[r.clone()], &v[r.clone()], &mut a[r]);
            let kin = self.dynamics.kinematics();
            kin.add_point_force(at.host, [0.0, 0.0], load.force_n, &mut force);
            kin.add_torque(at.host, load.torque_n_m, &mut force);
        }
        let result = self.dynamics.solve_mass(self.model, t, &mut force);
        a[..n].copy_from_slice(&force);
        self.force = force;
        result
    }

    /// The feeds' stiff rate-dependent contact forces over `h` seconds at frozen positions
    /// ([`FeedModel::relax_rate_forces`]); the impulses they pass to their hosts change the
    /// machine's velocities by `M^-1 J^T impulse`.
    fn try_relax_rate_forces(
        &mut self,
        t: f64,
        q: &[f64],
        v: &mut [f64],
        h: f64,
        closes_step: bool,
    ) -> Result<(), String> {
        if self.feeds.is_empty() {
            return Ok(());
        }
        let n = self.model.dof();
        self.dynamics.update(self.model, t, &q[..n], &v[..n]);
        let mut impulse = std::mem::take(&mut self.force);
        impulse.iter_mut().for_each(|x| *x = 0.0);
        let mut result = Ok(());
        for at in &mut self.feeds {
            let host = Self::host_state(&self.dynamics, at.host);
            let r = at.offset..at.offset + at.feed.dof();
            match at
                .feed
                .relax_rate_forces(t, &host, &q[r.clone()], &mut v[r], h, closes_step)
            {
                Ok(load) => {
                    let kin = self.dynamics.kinematics();
                    kin.add_point_force(at.host, [0.0, 0.0], load.force_n, &mut impulse);
                    kin.add_torque(at.host, load.torque_n_m, &mut impulse);
                }
                Err(why) => {
                    result = Err(why);
                    break;
                }
            }
        }
        if result.is_ok() {
            result = self
                .dynamics
                .solve_mass(self.model, t, &mut impulse)
                .map_err(|e| e.to_string());
        }
        if result.is_ok() {
            for (vi, dv) in v[..n].iter_mut().zip(&impulse) {
                *vi += dv;
            }
        }
        self.force = impulse;
        result
    }

    /// The machine's size `R = max(1 m, largest distance of a named body point from its body's
    /// centre of mass)`, m.
    fn size_m(&self) -> f64 {
        self.model
            .bodies()
            .iter()
            .flat_map(|b| b.points.iter().map(|(_, p)| p[0].hypot(p[1])))
            .fold(1.0, f64::max)
    }

    /// The feed that owns state index `i` (>= the machine's coordinates) and `i` within it.
    /// The kind of coordinate `i` (machine first, then each feed's): metres or radians.
    pub fn coordinate_kind(&self, i: usize) -> Option<CoordinateKind> {
        let n = self.model.dof();
        if i < n {
            return self.model.coordinates().get(i).map(|c| c.kind);
        }
        self.feed_at(i).map(|(a, j)| a.feed.coordinate_kind(j))
    }

    fn feed_at(&self, i: usize) -> Option<(&Attached, usize)> {
        self.feeds
            .iter()
            .find(|a| i >= a.offset && i < a.offset + a.feed.dof())
            .map(|a| (a, i - a.offset))
    }
}

impl SecondOrderSystem for FedMachine<'_> {
    fn dof(&self) -> usize {
        self.model.dof() + self.feeds.iter().map(|a| a.feed.dof()).sum::<usize>()
    }

    fn acceleration(&mut self, t: f64, q: &[f64], v: &[f64], a_out: &mut [f64]) {
        if let Err(e) = self.try_acceleration(t, q, v, a_out) {
            a_out.iter_mut().for_each(|x| *x = f64::NAN);
            self.last_error = Some(e);
        }
    }

    fn splits_rate_forces(&self) -> Result<(), String> {
        self.feeds
            .iter()
            .try_for_each(|a| a.feed.splits_rate_forces())
    }

    fn set_rate_forces(&mut self, included: bool) {
        for a in &mut self.feeds {
            a.feed.set_rate_forces(included);
        }
    }

    fn relax_rate_forces(
        &mut self,
        t: f64,
        q: &[f64],
        v: &mut [f64],
        h: f64,
        closes_step: bool,
    ) -> Result<(), String> {
        self.try_relax_rate_forces(t, q, v, h, closes_step)
    }

    fn forget_rate_estimate(&mut self) {
        for a in &mut self.feeds {
            a.feed.forget_rate_estimate();
        }
    }

    /// The feeds' fastest periods without the rates of the forces they split off
    /// ([`FeedModel::fastest_period_without_rate_forces_s`]), if any feed reports one.
    fn fastest_period_without_rate_forces(&self) -> Option<f64> {
        let g = self.model.gravity();
        self.feeds
            .iter()
            .filter_map(|a| a.feed.fastest_period_without_rate_forces_s(g))
            .reduce(f64::min)
    }

    fn begin_step(&mut self, t: f64, h: f64) {
        for a in &mut self.feeds {
            a.feed.begin_step(t, h);
        }
    }

    /// Tells the feeds that keep a history ([`FeedModel::keeps_history`]) the accepted state;
    /// without such a feed it costs nothing (no kinematics update).
    fn accept_step(&mut self, t: f64, q: &[f64], v: &[f64]) {
        if !self.keeps_history() {
            return;
        }
        let n = self.model.dof();
        self.dynamics.update(self.model, t, &q[..n], &v[..n]);
        for a in self.feeds.iter_mut().filter(|a| a.feed.keeps_history()) {
            let host = Self::host_state(&self.dynamics, a.host);
            let m = a.feed.dof();
            let r = a.offset..a.offset + m;
            a.feed.accept_step(t, &host, &q[r.clone()], &v[r]);
        }
    }

    fn coordinate_name(&self, i: usize) -> Option<String> {
        let n = self.model.dof();
        if i < n {
            return self.model.coordinates().get(i).map(|c| c.name.clone());
        }
        self.feed_at(i).map(|(a, j)| a.feed.coordinate_name(j))
    }

    /// Divergence limit on `|q_i|`.
    ///
    /// - Machine translations: the machine's size `R = max(1 m, largest distance of a named body
    ///   point from its body's centre of mass)` (4 m for the paper's feeder, whose frame carries
    ///   its coil springs at +-4 m). Machine coordinates are displacements from the description's
    ///   placement (millimetres of vibration, centimetres of static deflection): a body that has
    ///   moved by the size of its machine has left its suspension.
    /// - Machine rotations: the run options' default (`None`): rotor angles grow without bound.
    /// - Feed coordinates: the default (`None`): feed is transported along the trough, so its
    ///   coordinates along the surface grow without bound in a long run, and which feed
    ///   coordinate is vertical is not known generically. A contact blow-up shows in the
    ///   velocities first, which are limited ([`velocity_scale`](Self::velocity_scale)).
    fn position_scale(&self, i: usize) -> Option<f64> {
        match self.model.coordinates().get(i) {
            Some(c) if c.kind == CoordinateKind::Translation => Some(self.size_m()),
            _ => None,
        }
    }

    /// Divergence limit on `|v_i|`: for every translational coordinate, of the machine and of
    /// the feeds, `V = max(10 m/s, 2 sqrt(2 |g| R))`, twice the speed that throws a body as high
    /// as the machine is large (`R` as in [`position_scale`](Self::position_scale); 17.7 m/s for
    /// the paper's feeder, whose trough moves at about 0.2 m/s). No vibratory machine or its
    /// feed moves at that speed; a stiff contact integrated with too large a step ejects its
    /// layer far faster (`tests/divergence.rs`), which the default limit (`1e6` times the initial
    /// speed) lets through.
    ///
    /// A feed coordinate counts as translational by its [`FeedModel::coordinate_kind`]; the
    /// others (angles of DEM particles, say) and the machine's rotations (rotors spin at
    /// 100 rad/s and more) keep the default limit.
    fn velocity_scale(&self, i: usize) -> Option<f64> {
        let g = self.model.gravity();
        let limit = (2.0 * (2.0 * g[0].hypot(g[1]) * self.size_m()).sqrt()).max(10.0);
        let kind = match self.model.coordinates().get(i) {
            Some(c) => c.kind,
            None => {
                let (a, j) = self.feed_at(i)?;
                a.feed.coordinate_kind(j)
            }
        };
        (kind == CoordinateKind::Translation).then_some(limit)
    }

    fn fastest_period(&self) -> Option<f64> {
        let g = self.model.gravity();
        self.feeds
            .iter()
            .filter_map(|a| a.feed.fastest_period_s(g))
            .reduce(f64::min)
    }
}
