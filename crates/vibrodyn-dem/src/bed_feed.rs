//! `ParticleBedFeed`: the DEM bed as a [`vibrodyn_feed::FeedModel`] on a trough body.
//!
//! The walls ([`crate::Trough`]) are fixed in the host body's frame, whose origin is the host's
//! centre of mass; the wall frame of every evaluation is the host's pose and velocity. The feed's
//! coordinates are the particles' world `(x, y, θ)`, packed. The load on the walls, about the
//! frame origin, is the [`HostLoad`] (force at the centre of mass and torque about it).
//!
//! Tangential history: every evaluation uses trial springs (committed history plus one step of
//! slip, the step the integrator announced in [`FeedModel::begin_step`]; the bed's own
//! `time_step_s` until then); [`FeedModel::accept_step`] commits the trial of the last evaluation if
//! that evaluation was at the accepted positions (velocity Verlet's end-of-step evaluation,
//! DOPRI5's FSAL stage), and otherwise evaluates once more at the accepted state and commits
//! that (RK4, HHT-α, symplectic Euler: one extra evaluation per step).

use std::path::Path;

use vibrodyn_feed::{CoordinateKind, FeedModel, FeedPower, HostLoad, HostState};

use crate::bed::DemBed;
use crate::bed_spec::ParticleBedSpec;
use crate::checkpoint::Checkpoint;
use crate::config::BedConfig;
use crate::error::DemError;
use crate::forces::ForceEngine;
use crate::frame::WallFrame;
use crate::particles::Particles;
use crate::settle::SettleReport;
use crate::trough::Trough;

/// A settled DEM bed on a host body, ready for a [`vibrodyn_mbs::FedMachine`].
#[derive(Debug, Clone)]
pub struct ParticleBedFeed {
    name: String,
    config: BedConfig,
    particles: Particles,
    engine: ForceEngine,
    /// The settled bed in the host frame (positions, velocities, history), as saved.
    settled: Checkpoint,
    scratch_a: Vec<f64>,
    last_q: Vec<f64>,
    last_valid: bool,
    placed: bool,
    last_error: Option<String>,
    settle_report: Option<SettleReport>,
    /// Periodic trough: `(x_min, period)` in the host frame. Each evaluation takes every
    /// particle's image over `[x_min, x_min + period)` of the host, so that moment arms and wall
    /// velocities are those of the trough, not of a particle transported far along world x.
    periodic: Option<(f64, f64)>,
    /// Positions with the periodic images taken (scratch of every evaluation).
    imaged_q: Vec<f64>,
    /// The step the tangential history of an evaluation advances by, s: the integrator's
    /// current step ([`FeedModel::begin_step`]), the bed's `time_step_s` before the first.
    step_s: f64,
}

fn frame_of(host: &HostState) -> WallFrame {
    WallFrame {
        origin_m: host.position_m,
        angle_rad: host.angle_rad,
        velocity_m_s: host.velocity_m_s,
        angular_velocity_rad_s: host.angular_velocity_rad_s,
    }
}

impl ParticleBedFeed {
    /// Fill `spec.trough` with `spec.feed_mass_kg` of particles (lattice jitter from `seed`) and
    /// settle them on the host at rest; the feed named `name` starts from that settled bed.
    pub fn fill(name: &str, spec: &ParticleBedSpec, seed: u64) -> Result<Self, DemError> {
        let (bed, report) = spec.fill_and_settle(seed)?;
        let mut feed = Self::from_bed(name, bed)?;
        feed.settle_report = Some(report);
        feed.set_trough(&spec.trough);
        Ok(feed)
    }

    /// A feed from a settled bed saved as a [`Checkpoint`] (e.g. [`ParticleBedFeed::settled`]
    /// of an earlier feed), with the configuration of `spec` (same time step).
    pub fn from_checkpoint(
        name: &str,
        spec: &ParticleBedSpec,
        checkpoint: Checkpoint,
    ) -> Result<Self, DemError> {
        let bed = DemBed::from_checkpoint(spec.config()?, checkpoint)?;
        let mut feed = Self::from_bed(name, bed)?;
        feed.set_trough(&spec.trough);
        Ok(feed)
    }

    /// The settled bed (host frame), as [`ParticleBedFeed::save`] writes it.
    pub fn settled(&self) -> &Checkpoint {
        &self.settled
    }

    /// Use the periodic extent of `trough` (no effect for a trough with end walls): settled x
    /// positions outside `[x_min, x_max)` are moved by whole periods into it (the built-in
    /// integrator that settled the bed wraps into `[0, period)`), and every evaluation images the
    /// particles over the host's extent.
    fn set_trough(&mut self, trough: &Trough) {
        let Some(period) = trough.period_m() else {
            return;
        };
        let x_min = trough.x_min_m;
        self.periodic = Some((x_min, period));
        for k in 0..self.particles.len() {
            self.settled.q[3 * k] = image(self.settled.q[3 * k], x_min, period);
        }
    }

    /// `q` with the periodic images over the host's extent taken (or `q` itself).
    fn imaged<'a>(
        periodic: Option<(f64, f64)>,
        buf: &'a mut Vec<f64>,
        host: &HostState,
        q: &'a [f64],
    ) -> &'a [f64] {
        let Some((x_min, period)) = periodic else {
            return q;
        };
        buf.clear();
        buf.extend_from_slice(q);
        let start = host.position_m[0] + x_min;
        for x in buf.iter_mut().step_by(3) {
            *x = image(*x, start, period);
        }
        buf
    }

    /// A feed from a bed whose positions are in the host frame (host centre of mass at the
    /// origin, angle 0) and whose walls are attached to that frame.
    pub fn from_bed(name: &str, bed: DemBed) -> Result<Self, DemError> {
        if name.is_empty() {
            return Err(DemError::config("feed.name", "must not be empty"));
        }
        let settled = bed.checkpoint();
        let (config, particles, engine, _, _) = bed.into_parts();
        let n = particles.len();
        let periodic = config.periodic_x_m.map(|p| (0.0, p));
        let step_s = config.time_step_s;
        Ok(Self {
            step_s,
            name: name.to_string(),
            config,
            particles,
            engine,
            settled,
            scratch_a: vec![0.0; 3 * n],
            last_q: vec![0.0; 3 * n],
            last_valid: false,
            placed: false,
            last_error: None,
            settle_report: None,
            periodic,
            imaged_q: Vec::new(),
        })
    }

    /// Load a feed saved by [`ParticleBedFeed::save`] with the configuration of `spec` (it must
    /// have the same time step): a sweep settles once and loads the bed for every run.
    pub fn load(name: &str, spec: &ParticleBedSpec, path: &Path) -> Result<Self, DemError> {
        Self::from_checkpoint(name, spec, Checkpoint::load(path)?)
    }

    /// Save the settled bed (host frame, with its tangential history) to `path`.
    pub fn save(&self, path: &Path) -> Result<(), DemError> {
        self.settled.save(path)
    }

    /// The particles.
    pub fn particles(&self) -> &Particles {
        &self.particles
    }

    /// The bed configuration (walls in the host frame).
    pub fn config(&self) -> &BedConfig {
        &self.config
    }

    /// Settled positions in the host frame (packed `x, y, θ`).
    pub fn settled_positions(&self) -> &[f64] {
        &self.settled.q
    }

    /// What settling did, for a feed made by [`ParticleBedFeed::fill`].
    pub fn settle_report(&self) -> Option<SettleReport> {
        self.settle_report
    }

    /// The step \[s\] over which each evaluation advances the tangential history: the step of
    /// the integrator that runs the bed (the bed's own `time_step_s` before the first step).
    pub fn history_step_s(&self) -> f64 {
        self.step_s
    }

    /// The last evaluation error (wrong lengths, non-finite state), if any; the accelerations of
    /// that evaluation were NaN, so the integrator stops on it.
    pub fn last_error(&self) -> Option<&str> {
        self.last_error.as_deref()
    }

    /// Elastic energy \[J\] stored in the contacts at positions `q` on the host at `host`
    /// (loading branch of the normal laws; for energy checks with elastic laws). NaN for a `q`
    /// of the wrong length or with non-finite values.
    pub fn elastic_energy_j(&mut self, host: &HostState, q: &[f64]) -> f64 {
        if q.len() != 3 * self.particles.len() || !q.iter().all(|x| x.is_finite()) {
            return f64::NAN;
        }
        let q = Self::imaged(self.periodic, &mut self.imaged_q, host, q);
        self.engine
            .elastic_energy(&self.config, &self.particles, &frame_of(host), q)
    }

    /// Turn the settled history into the host's axes once, at the first use (LAMMPS' history is
    /// a world-axis vector; the bed was settled with the host at angle 0).
    fn place(&mut self, host: &HostState) {
        if self.placed {
            return;
        }
        self.placed = true;
        let (s, c) = host.angle_rad.sin_cos();
        let turn = |h: &mut [f64; 2]| *h = [c * h[0] - s * h[1], s * h[0] + c * h[1]];
        if self.config.pair_law.history_is_vector() {
            self.engine.pair_committed.iter_mut().for_each(turn);
        }
        if self.config.wall_law.history_is_vector() {
            self.engine.wall_committed.iter_mut().for_each(turn);
        }
    }

    fn try_evaluate(
        &mut self,
        host: &HostState,
        gravity_m_per_s2: [f64; 2],
        q: &[f64],
        v: &[f64],
        a: &mut [f64],
    ) -> Result<HostLoad, DemError> {
        self.place(host);
        self.config.gravity_m_per_s2 = gravity_m_per_s2;
        let qi = Self::imaged(self.periodic, &mut self.imaged_q, host, q);
        let load = self.engine.evaluate(
            &self.config,
            &self.particles,
            &frame_of(host),
            qi,
            v,
            a,
            self.step_s,
        )?;
        self.last_q.copy_from_slice(q);
        self.last_valid = true;
        Ok(HostLoad {
            force_n: load.force_n,
            torque_n_m: load.torque_n_m,
        })
    }
}

impl FeedModel for ParticleBedFeed {
    fn name(&self) -> &str {
        &self.name
    }

    fn dof(&self) -> usize {
        3 * self.particles.len()
    }

    fn coordinate_kind(&self, i: usize) -> CoordinateKind {
        if i % 3 == 2 {
            CoordinateKind::Rotation
        } else {
            CoordinateKind::Translation
        }
    }

    fn clone_box(&self) -> Box<dyn FeedModel> {
        Box::new(self.clone())
    }

    fn keeps_history(&self) -> bool {
        true
    }

    fn follow(&mut self, leader: &dyn FeedModel) -> bool {
        let Some(leader) = leader
            .as_any()
            .and_then(|a| a.downcast_ref::<ParticleBedFeed>())
        else {
            return false;
        };
        if leader.particles.len() != self.particles.len() {
            return false;
        }
        self.engine.follow(&leader.engine);
        // The leader's histories are in the host's axes once it has placed them.
        self.placed = leader.placed;
        self.last_valid = false;
        true
    }

    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }

    fn begin_step(&mut self, _t: f64, h: f64) {
        if h.is_finite() && h > 0.0 {
            self.step_s = h;
        }
    }

    fn coordinate_name(&self, i: usize) -> String {
        let axis = ["x", "y", "theta"][i % 3];
        format!("{}.p{}.{axis}", self.name, i / 3)
    }

    /// The settled bed placed on the host: positions through the host pose, velocities of the
    /// host's material points plus the (small) settled velocities turned into world axes.
    fn initial_state(&self, host: &HostState, _gravity_m_per_s2: [f64; 2]) -> (Vec<f64>, Vec<f64>) {
        let n = self.particles.len();
        let (s, c) = host.angle_rad.sin_cos();
        let (ql, vl) = (&self.settled.q, &self.settled.v);
        let mut q = vec![0.0; 3 * n];
        let mut v = vec![0.0; 3 * n];
        for k in 0..n {
            let (p, pv) = host.point([ql[3 * k], ql[3 * k + 1]]);
            q[3 * k] = p[0];
            q[3 * k + 1] = p[1];
            q[3 * k + 2] = ql[3 * k + 2] + host.angle_rad;
            let (vx, vy) = (vl[3 * k], vl[3 * k + 1]);
            v[3 * k] = pv[0] + c * vx - s * vy;
            v[3 * k + 1] = pv[1] + s * vx + c * vy;
            v[3 * k + 2] = vl[3 * k + 2] + host.angular_velocity_rad_s;
        }
        (q, v)
    }

    fn evaluate(
        &mut self,
        _t: f64,
        host: &HostState,
        gravity_m_per_s2: [f64; 2],
        q: &[f64],
        v: &[f64],
        a: &mut [f64],
    ) -> HostLoad {
        match self.try_evaluate(host, gravity_m_per_s2, q, v, a) {
            Ok(load) => load,
            Err(e) => {
                a.iter_mut().for_each(|x| *x = f64::NAN);
                self.last_error = Some(e.to_string());
                self.last_valid = false;
                HostLoad {
                    force_n: [f64::NAN; 2],
                    torque_n_m: f64::NAN,
                }
            }
        }
    }

    fn accept_step(&mut self, _t: f64, host: &HostState, q: &[f64], v: &[f64]) {
        let same = self.last_valid
            && self.last_q.len() == q.len()
            && self
                .last_q
                .iter()
                .zip(q)
                .all(|(a, b)| a.to_bits() == b.to_bits());
        if !same {
            let mut a = std::mem::take(&mut self.scratch_a);
            let g = self.config.gravity_m_per_s2;
            if let Err(e) = self.try_evaluate(host, g, q, v, &mut a) {
                self.last_error = Some(e.to_string());
            }
            self.scratch_a = a;
        }
        self.engine.commit();
        self.last_valid = false;
    }

    fn power(&mut self, host: &HostState, q: &[f64], v: &[f64]) -> FeedPower {
        let n = 3 * self.particles.len();
        if q.len() != n || v.len() != n || !q.iter().chain(v).all(|x| x.is_finite()) {
            return FeedPower {
                contact_w: f64::NAN,
                friction_w: f64::NAN,
            };
        }
        self.place(host);
        let q = Self::imaged(self.periodic, &mut self.imaged_q, host, q);
        let p = self.engine.power(
            &self.config,
            &self.particles,
            &frame_of(host),
            q,
            v,
            self.step_s,
        );
        FeedPower {
            contact_w: p.normal_w,
            friction_w: p.friction_w,
        }
    }

    /// The wall contacts alone (the pairs do not load the trough), the same bits as the load of
    /// [`FeedModel::evaluate`] at that state; nothing is kept for [`FeedModel::accept_step`].
    fn load(
        &mut self,
        t: f64,
        host: &HostState,
        gravity_m_per_s2: [f64; 2],
        q: &[f64],
        v: &[f64],
        scratch: &mut Vec<f64>,
    ) -> HostLoad {
        let n = 3 * self.particles.len();
        if q.len() != n || v.len() != n || !q.iter().chain(v).all(|x| x.is_finite()) {
            // Bad input: the evaluation reports it (NaN accelerations and a kept message).
            scratch.resize(n, 0.0);
            return self.evaluate(t, host, gravity_m_per_s2, q, v, scratch);
        }
        self.place(host);
        self.config.gravity_m_per_s2 = gravity_m_per_s2;
        let qi = Self::imaged(self.periodic, &mut self.imaged_q, host, q);
        let load = self.engine.wall_load(
            &self.config,
            &self.particles,
            &frame_of(host),
            qi,
            v,
            self.step_s,
        );
        HostLoad {
            force_n: load.force_n,
            torque_n_m: load.torque_n_m,
        }
    }

    fn energy(&self, gravity_m_per_s2: [f64; 2], q: &[f64], v: &[f64]) -> f64 {
        let p = &self.particles;
        (0..p.len())
            .map(|k| {
                let (m, i) = (p.mass_kg[k], p.inertia_kg_m2[k]);
                let (vx, vy, w) = (v[3 * k], v[3 * k + 1], v[3 * k + 2]);
                0.5 * m * (vx * vx + vy * vy) + 0.5 * i * w * w
                    - m * (gravity_m_per_s2[0] * q[3 * k] + gravity_m_per_s2[1] * q[3 * k + 1])
            })
            .sum()
    }

    fn mass_kg(&self) -> f64 {
        self.particles.total_mass_kg()
    }

    /// Mass-weighted mean of the particles' world positions as integrated (not imaged: with a
    /// periodic trough its x drifts with the transported material, which gives the transport
    /// velocity).
    /// Every particle at its true size: a disc, or its polygon.
    fn shapes(&self, q: &[f64]) -> Vec<vibrodyn_feed::FeedShape> {
        use vibrodyn_feed::FeedShape;
        let p = &self.particles;
        if q.len() != 3 * p.len() {
            return Vec::new();
        }
        (0..p.len())
            .map(|k| {
                let (x, y, th) = (q[3 * k], q[3 * k + 1], q[3 * k + 2]);
                match &p.polygons {
                    Some(polys) => {
                        let mut v = [[0.0; 2]; crate::MAX_POLYGON_VERTICES];
                        let n = polys[k].place(x, y, th, &mut v);
                        FeedShape::Polygon {
                            vertices_m: v[..n].to_vec(),
                        }
                    }
                    None => FeedShape::Disc {
                        centre_m: [x, y],
                        radius_m: p.radius_m[k],
                    },
                }
            })
            .collect()
    }

    fn centre_of_mass(&self, q: &[f64]) -> Option<[f64; 2]> {
        let p = &self.particles;
        if q.len() != 3 * p.len() || p.is_empty() {
            return None;
        }
        let mut c = [0.0; 2];
        for k in 0..p.len() {
            c[0] += p.mass_kg[k] * q[3 * k];
            c[1] += p.mass_kg[k] * q[3 * k + 1];
        }
        let m = p.total_mass_kg();
        Some([c[0] / m, c[1] / m])
    }

    /// Period `2π sqrt(m / k)` of the lightest particle on the wall with the whole bed's weight
    /// on that contact (the stiffest a contact gets at rest).
    fn fastest_period_s(&self, gravity_m_per_s2: [f64; 2]) -> Option<f64> {
        let p = &self.particles;
        let k = (0..p.len()).min_by(|&a, &b| p.mass_kg[a].total_cmp(&p.mass_kg[b]))?;
        let (m, r) = (p.mass_kg[k], p.radius_m[k]);
        let weight = p.total_mass_kg() * gravity_m_per_s2[0].hypot(gravity_m_per_s2[1]);
        let law = &self.config.wall_law;
        let (mut lo, mut hi) = (0.0, r);
        if law.loading_force_n(hi, r) < weight {
            return None;
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if law.loading_force_n(mid, r) < weight {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let stiffness = law.loading_stiffness_n_m(hi.max(1e-12 * r), r);
        (stiffness > 0.0).then(|| 2.0 * std::f64::consts::PI * (m / stiffness).sqrt())
    }
}

/// `x` moved by whole periods into `[start, start + period)`; unchanged (same bits) if it is
/// already there.
fn image(x: f64, start: f64, period: f64) -> f64 {
    let rel = x - start;
    if (0.0..period).contains(&rel) {
        x
    } else {
        x - period * (rel / period).floor()
    }
}
