//! `DemBed`: the particle bed, its own velocity-Verlet stepping, and the coupling interface
//! (`accelerations` + `commit_step`) for a multibody integrator.

use crate::checkpoint::Checkpoint;
use crate::config::BedConfig;
use crate::error::DemError;
use crate::forces::{ForceEngine, Kick};
use crate::frame::{WallFrame, WallLoad};
use crate::history::remap;
use crate::particles::Particles;
use crate::stats;
use crate::verlet;

/// A 2D DEM bed: particles, walls on a moving frame, contact laws and per-contact history.
///
/// State is packed per particle as `(x, y, θ)` positions and `(vx, vy, ω)` velocities.
#[derive(Debug, Clone)]
pub struct DemBed {
    config: BedConfig,
    particles: Particles,
    engine: ForceEngine,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    /// The velocities the closing half kick writes (swapped with `v` after each step).
    v_spare: Vec<f64>,
    accel_valid: bool,
    time_origin_s: f64,
    steps: u64,
}

impl DemBed {
    /// A bed with the given particles and initial state (packed, `3 n` values each).
    pub fn new(
        config: BedConfig,
        particles: Particles,
        q: Vec<f64>,
        v: Vec<f64>,
    ) -> Result<Self, DemError> {
        config.validate(&particles)?;
        let n = particles.len();
        check_state(n, &q, &v)?;
        let engine = ForceEngine::new(&config, n);
        Ok(Self {
            config,
            particles,
            engine,
            q,
            v,
            a: vec![0.0; 3 * n],
            v_spare: vec![0.0; 3 * n],
            accel_valid: false,
            time_origin_s: 0.0,
            steps: 0,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &BedConfig {
        &self.config
    }

    /// The particles.
    pub fn particles(&self) -> &Particles {
        &self.particles
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.particles.len()
    }

    /// Always false (a bed has at least one particle).
    pub fn is_empty(&self) -> bool {
        self.particles.is_empty()
    }

    /// Packed positions `(x, y, θ)` \[m, m, rad\].
    pub fn positions(&self) -> &[f64] {
        &self.q
    }

    /// Packed velocities `(vx, vy, ω)` \[m/s, m/s, rad/s\].
    pub fn velocities(&self) -> &[f64] {
        &self.v
    }

    /// Packed accelerations of the last built-in step.
    pub fn accelerations_last(&self) -> &[f64] {
        &self.a
    }

    /// Time \[s\] of the built-in integrator: origin + steps × dt.
    pub fn time_s(&self) -> f64 {
        self.time_origin_s + self.steps as f64 * self.config.time_step_s
    }

    /// Steps taken by the built-in integrator.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Neighbour-list builds so far.
    pub fn neighbor_builds(&self) -> u64 {
        self.engine.neighbors.builds()
    }

    /// Replace the state (keeps the tangential history; resets the cached accelerations).
    pub fn set_state(&mut self, q: Vec<f64>, v: Vec<f64>) -> Result<(), DemError> {
        check_state(self.len(), &q, &v)?;
        self.q = q;
        self.v = v;
        self.accel_valid = false;
        Ok(())
    }

    /// Set the viscous drag \[kg/s\] (e.g. off after settling).
    pub fn set_drag_kg_s(&mut self, drag_kg_s: f64) -> Result<(), DemError> {
        crate::error::non_negative("drag_kg_s", drag_kg_s)?;
        self.config.drag_kg_s = drag_kg_s;
        self.accel_valid = false;
        Ok(())
    }

    /// Restart the clock of the built-in integrator at `time_s` (step count 0).
    pub fn reset_time(&mut self, time_s: f64) {
        self.time_origin_s = time_s;
        self.steps = 0;
    }

    /// **Coupling interface.** Accelerations `a_out` (packed `ẍ, ÿ, θ̈`, `3 n` values) of the
    /// particles at state `q`, `v` with the walls at `wall`, and the load the bed exerts on the
    /// walls (force and moment about the wall frame origin).
    ///
    /// The tangential springs are evaluated as *trial* values: the committed history, rotated
    /// onto the current tangent, plus the current slip rate times `config.time_step_s`, clipped
    /// to the Coulomb limit. Nothing is committed, so any number of calls (stages of a
    /// Runge–Kutta step, Newton iterations) see the same committed history. Call
    /// [`DemBed::commit_step`] once per accepted step to keep the trial values of the most
    /// recent call.
    pub fn accelerations(
        &mut self,
        wall: &WallFrame,
        q: &[f64],
        v: &[f64],
        a_out: &mut [f64],
    ) -> Result<WallLoad, DemError> {
        self.engine.evaluate(
            &self.config,
            &self.particles,
            wall,
            q,
            v,
            a_out,
            self.config.time_step_s,
        )
    }

    /// Commit the trial tangential history of the most recent [`DemBed::accelerations`] call
    /// (once per accepted step). A no-op if there was no evaluation since the last commit.
    pub fn commit_step(&mut self) {
        self.engine.commit();
    }

    /// One velocity-Verlet step of `config.time_step_s` (LAMMPS `run` with `fix nve/sphere`):
    /// half kick, drift, forces at the new positions and half-step velocities with the walls
    /// at `frame(t + dt)` (history advanced and committed), half kick. Returns the wall load
    /// of that force evaluation.
    pub fn step<F: Fn(f64) -> WallFrame>(&mut self, frame: &F) -> Result<WallLoad, DemError> {
        let dt = self.config.time_step_s;
        if !self.accel_valid {
            // Setup evaluation: history read, not advanced (LAMMPS `setup`).
            let t = self.time_s();
            self.engine.evaluate(
                &self.config,
                &self.particles,
                &frame(t),
                &self.q,
                &self.v,
                &mut self.a,
                0.0,
            )?;
            self.engine.commit();
            self.accel_valid = true;
        }
        // Half kick, drift and the scan of the new state in one pass; forces and the closing
        // half kick (into the spare velocity buffer) in another.
        let scanned = verlet::kick_drift_scan(
            &mut self.q,
            &mut self.v,
            &self.a,
            dt,
            self.config.periodic_x_m,
            &self.engine.neighbors,
        );
        self.steps += 1;
        let rebuild = match scanned {
            Ok(r) => r,
            Err(e) => {
                self.accel_valid = false;
                return Err(e);
            }
        };
        let t = self.time_s();
        let wall = frame(t);
        if !wall.is_finite() {
            self.accel_valid = false;
            return Err(DemError::config("wall_frame", "must be finite"));
        }
        self.v_spare.resize(self.v.len(), 0.0);
        self.engine.evaluate_scanned(
            &self.config,
            &self.particles,
            &wall,
            &self.q,
            &self.v,
            &mut self.a,
            dt,
            rebuild,
            Some(Kick {
                half_dt_s: 0.5 * dt,
                v_out: &mut self.v_spare,
            }),
        );
        std::mem::swap(&mut self.v, &mut self.v_spare);
        self.engine.commit();
        Ok(self.engine.last_load())
    }

    /// `steps` built-in steps; returns the wall load of the last one.
    pub fn run<F: Fn(f64) -> WallFrame>(
        &mut self,
        steps: u64,
        frame: &F,
    ) -> Result<WallLoad, DemError> {
        let mut load = WallLoad::default();
        for _ in 0..steps {
            load = self.step(frame)?;
        }
        Ok(load)
    }

    /// Take the bed apart (for the feed model, which drives the force engine itself).
    pub(crate) fn into_parts(self) -> (BedConfig, Particles, ForceEngine, Vec<f64>, Vec<f64>) {
        (self.config, self.particles, self.engine, self.q, self.v)
    }

    /// Translational and rotational kinetic energy \[J\].
    pub fn kinetic_energy_j(&self) -> (f64, f64) {
        stats::kinetic_energy_j(&self.particles, &self.v)
    }

    /// Centre of mass \[m\].
    pub fn centre_of_mass_m(&self) -> [f64; 2] {
        stats::centre_of_mass_m(&self.particles, &self.q)
    }

    /// Elastic energy \[J\] stored in all contacts (pairs and walls at `frame`) on the loading
    /// branch of the laws: for energy-conservation checks.
    pub fn elastic_energy_j(&mut self, frame: &WallFrame) -> f64 {
        self.engine
            .elastic_energy(&self.config, &self.particles, frame, &self.q)
    }

    /// The full state (particles, positions, velocities, accelerations, clock, committed
    /// history) for [`Checkpoint::save`].
    pub fn checkpoint(&self) -> Checkpoint {
        let pairs = &self.engine.neighbors.pairs;
        let pair_history = pairs
            .iter()
            .zip(&self.engine.pair_committed)
            .filter(|(_, h)| h[0] != 0.0 || h[1] != 0.0)
            .map(|(p, h)| (*p, *h))
            .collect();
        let stride = self.engine.wall_stride;
        let wall_history = self
            .engine
            .wall_committed
            .iter()
            .enumerate()
            .filter(|(_, h)| h[0] != 0.0 || h[1] != 0.0)
            .map(|(k, h)| ([(k / stride) as u32, (k % stride) as u32], *h))
            .collect();
        Checkpoint {
            time_origin_s: self.time_origin_s,
            steps: self.steps,
            time_step_s: self.config.time_step_s,
            particles: self.particles.clone(),
            q: self.q.clone(),
            v: self.v.clone(),
            a: self.accel_valid.then(|| self.a.clone()),
            pair_history,
            wall_history,
        }
    }

    /// Rebuild a bed from `config` and a [`Checkpoint`]; continuing it gives the same bits as
    /// continuing the bed it was taken from.
    pub fn from_checkpoint(config: BedConfig, cp: Checkpoint) -> Result<Self, DemError> {
        if cp.time_step_s.to_bits() != config.time_step_s.to_bits() {
            return Err(DemError::config(
                "time_step_s",
                format!(
                    "checkpoint was taken with {} s, configuration has {} s",
                    cp.time_step_s, config.time_step_s
                ),
            ));
        }
        let mut bed = Self::new(config, cp.particles, cp.q, cp.v)?;
        let n = bed.len();
        let stride = bed.engine.wall_stride;
        bed.engine.update_neighbors(&bed.q, &bed.particles);
        let (saved_pairs, saved_hist): (Vec<[u32; 2]>, Vec<_>) =
            cp.pair_history.into_iter().unzip();
        if saved_pairs.windows(2).any(|w| w[0] >= w[1])
            || saved_pairs
                .iter()
                .any(|p| p[0] >= p[1] || p[1] as usize >= n)
        {
            return Err(DemError::config(
                "checkpoint.pairs",
                "pairs must be i < j < n in ascending order",
            ));
        }
        bed.engine.pair_committed = remap(&saved_pairs, &saved_hist, &bed.engine.neighbors.pairs);
        for (pw, h) in cp.wall_history {
            let (k, w) = (pw[0] as usize, pw[1] as usize);
            if k >= n || w >= stride {
                return Err(DemError::config(
                    "checkpoint.walls",
                    format!("wall history entry ({k}, {w}) out of range"),
                ));
            }
            bed.engine.wall_committed[k * stride + w] = h;
        }
        if let Some(a) = cp.a {
            if a.len() != 3 * n {
                return Err(DemError::Length {
                    what: "checkpoint.a",
                    got: a.len(),
                    expected: 3 * n,
                });
            }
            bed.a = a;
            bed.accel_valid = true;
        }
        bed.time_origin_s = cp.time_origin_s;
        bed.steps = cp.steps;
        Ok(bed)
    }
}

fn check_state(n: usize, q: &[f64], v: &[f64]) -> Result<(), DemError> {
    for (what, s) in [("q", q), ("v", v)] {
        if s.len() != 3 * n {
            return Err(DemError::Length {
                what,
                got: s.len(),
                expected: 3 * n,
            });
        }
        if let Some(k) = s.iter().position(|x| !x.is_finite()) {
            return Err(DemError::NonFinite { index: k / 3, what });
        }
    }
    Ok(())
}
