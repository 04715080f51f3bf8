//! The force evaluation: pair forces in parallel into a pair-ordered buffer, then a parallel
//! per-particle gather in fixed (pair-index) order plus wall contacts, then a sequential sum of
//! the wall load. No floating-point reduction depends on the thread count.

use rayon::prelude::*;

use crate::config::BedConfig;
use crate::error::DemError;
use crate::frame::{WallFrame, WallLoad};
use crate::history::remap;
use crate::law::{ContactKinematics, History};
use crate::neighbor::{min_image, NeighborList};
use crate::particles::Particles;
use crate::walls::WorldWall;

/// Pairs per parallel work item.
const PAIR_CHUNK: usize = 1024;
/// Particles per parallel work item.
const PARTICLE_CHUNK: usize = 256;

/// Force of one pair: on `i` (and minus it on `j`), torques on both.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct PairForce {
    force_n: [f64; 2],
    torque_i_n_m: f64,
    torque_j_n_m: f64,
    touching: bool,
}

/// Neighbour list, committed and pending (trial) histories, and scratch buffers.
#[derive(Debug, Clone)]
pub(crate) struct ForceEngine {
    pub(crate) neighbors: NeighborList,
    pub(crate) pair_committed: Vec<History>,
    pair_pending: Vec<History>,
    pair_out: Vec<PairForce>,
    /// `n × wall_stride` wall histories (stride ≥ 1 even without walls).
    pub(crate) wall_committed: Vec<History>,
    wall_pending: Vec<History>,
    wall_contrib: Vec<[f64; 3]>,
    pub(crate) wall_stride: usize,
    pending_valid: bool,
}

impl ForceEngine {
    pub(crate) fn new(config: &BedConfig, n: usize) -> Self {
        let wall_stride = config.walls.len().max(1);
        Self {
            neighbors: NeighborList::new(config.skin_m, config.periodic_x_m),
            pair_committed: Vec::new(),
            pair_pending: Vec::new(),
            pair_out: Vec::new(),
            wall_committed: vec![[0.0; 2]; n * wall_stride],
            wall_pending: vec![[0.0; 2]; n * wall_stride],
            wall_contrib: vec![[0.0; 3]; n],
            wall_stride,
            pending_valid: false,
        }
    }

    /// Rebuild the neighbour list if needed, carrying the committed history over.
    pub(crate) fn update_neighbors(&mut self, q: &[f64], radius_m: &[f64]) {
        if self.neighbors.needs_rebuild(q) {
            let old_pairs = std::mem::take(&mut self.neighbors.pairs);
            self.neighbors.build(q, radius_m);
            self.pair_committed = remap(&old_pairs, &self.pair_committed, &self.neighbors.pairs);
            let m = self.neighbors.pairs.len();
            self.pair_pending.resize(m, [0.0; 2]);
            self.pair_out.resize(m, PairForce::default());
            self.pending_valid = false;
        }
    }

    /// Promote the pending histories of the last evaluation.
    pub(crate) fn commit(&mut self) {
        if self.pending_valid {
            std::mem::swap(&mut self.pair_committed, &mut self.pair_pending);
            std::mem::swap(&mut self.wall_committed, &mut self.wall_pending);
            self.pending_valid = false;
        }
    }

    /// Accelerations `a_out` (packed ẍ, ÿ, θ̈) at state `q`, `v`; histories advanced over
    /// `dt_hist_s` into the pending buffers (0: read only). Returns the load on the walls.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn evaluate(
        &mut self,
        config: &BedConfig,
        particles: &Particles,
        frame: &WallFrame,
        q: &[f64],
        v: &[f64],
        a_out: &mut [f64],
        dt_hist_s: f64,
    ) -> Result<WallLoad, DemError> {
        let n = particles.len();
        for (what, s) in [("q", q.len()), ("v", v.len()), ("a_out", a_out.len())] {
            if s != 3 * n {
                return Err(DemError::Length {
                    what,
                    got: s,
                    expected: 3 * n,
                });
            }
        }
        if let Some(k) = q.iter().position(|x| !x.is_finite()) {
            return Err(DemError::NonFinite {
                index: k / 3,
                what: "position",
            });
        }
        if let Some(k) = v.iter().position(|x| !x.is_finite()) {
            return Err(DemError::NonFinite {
                index: k / 3,
                what: "velocity",
            });
        }
        if !frame.is_finite() {
            return Err(DemError::config("wall_frame", "must be finite"));
        }
        self.update_neighbors(q, &particles.radius_m);

        let r = &particles.radius_m;
        let m = &particles.mass_kg;
        let period = config.periodic_x_m;
        let pair_law = config.pair_law.prepared();
        let pairs = &self.neighbors.pairs;

        // 1. Pair forces, one independent slot per pair.
        self.pair_out
            .par_iter_mut()
            .zip(self.pair_pending.par_iter_mut())
            .zip(pairs.par_iter().zip(self.pair_committed.par_iter()))
            .with_min_len(PAIR_CHUNK)
            .for_each(|((out, pend), (pair, committed))| {
                let (i, j) = (pair[0] as usize, pair[1] as usize);
                let dx = min_image(q[3 * i] - q[3 * j], period);
                let dy = q[3 * i + 1] - q[3 * j + 1];
                let rsq = dx * dx + dy * dy;
                let radsum = r[i] + r[j];
                if rsq >= radsum * radsum || rsq == 0.0 {
                    *pend = [0.0; 2];
                    *out = PairForce::default();
                    return;
                }
                let dist = rsq.sqrt();
                let nrm = [dx / dist, dy / dist];
                let delta = radsum - dist;
                let kin = ContactKinematics {
                    normal: nrm,
                    overlap_m: delta,
                    r_eff_m: r[i] * r[j] / radsum,
                    m_eff_kg: m[i] * m[j] / (m[i] + m[j]),
                    relative_velocity_m_s: [v[3 * i] - v[3 * j], v[3 * i + 1] - v[3 * j + 1]],
                    spin_velocity_m_s: r[i] * v[3 * i + 2] + r[j] * v[3 * j + 2],
                };
                let mut h = *committed;
                let o = pair_law.evaluate(&kin, &mut h, dt_hist_s);
                *pend = h;
                let tor = nrm[0] * o.tangential_n[1] - nrm[1] * o.tangential_n[0];
                *out = PairForce {
                    force_n: o.force_n,
                    torque_i_n_m: -(r[i] - 0.5 * delta) * tor,
                    torque_j_n_m: -(r[j] - 0.5 * delta) * tor,
                    touching: true,
                };
            });

        // 2. Per-particle gather (fixed order) and wall contacts.
        let world: Vec<WorldWall> = config.walls.iter().map(|w| w.to_world(frame)).collect();
        let wall_law = config.wall_law.prepared();
        let stride = self.wall_stride;
        let g = config.gravity_m_s2;
        let drag = config.drag_kg_s;
        let inertia = &particles.inertia_kg_m2;
        let pair_out = &self.pair_out;
        let offsets = &self.neighbors.offsets;
        let incidence = &self.neighbors.incidence;
        let wall_committed = &self.wall_committed;
        a_out
            .par_chunks_mut(3)
            .zip(self.wall_pending.par_chunks_mut(stride))
            .zip(self.wall_contrib.par_iter_mut())
            .enumerate()
            .with_min_len(PARTICLE_CHUNK)
            .for_each(|(k, ((acc, wpend), contrib))| {
                let (vx, vy, wz) = (v[3 * k], v[3 * k + 1], v[3 * k + 2]);
                let mut f = [m[k] * g[0] - drag * vx, m[k] * g[1] - drag * vy];
                let mut tor = 0.0;
                for &e in &incidence[offsets[k] as usize..offsets[k + 1] as usize] {
                    let pf = &pair_out[(e >> 1) as usize];
                    if !pf.touching {
                        continue;
                    }
                    if e & 1 == 0 {
                        f[0] += pf.force_n[0];
                        f[1] += pf.force_n[1];
                        tor += pf.torque_i_n_m;
                    } else {
                        f[0] -= pf.force_n[0];
                        f[1] -= pf.force_n[1];
                        tor += pf.torque_j_n_m;
                    }
                }
                *contrib = [0.0; 3];
                let c = [q[3 * k], q[3 * k + 1]];
                for (w, ww) in world.iter().enumerate() {
                    let Some(wc) = ww.contact(c, r[k]) else {
                        wpend[w] = [0.0; 2];
                        continue;
                    };
                    let nrm = wc.normal;
                    // Contact point at one radius from the centre (LAMMPS' wall torque arm).
                    let p = [c[0] - r[k] * nrm[0], c[1] - r[k] * nrm[1]];
                    let vw = frame.velocity_at(p);
                    let kin = ContactKinematics {
                        normal: nrm,
                        overlap_m: wc.overlap_m,
                        r_eff_m: r[k],
                        m_eff_kg: m[k],
                        relative_velocity_m_s: [vx - vw[0], vy - vw[1]],
                        spin_velocity_m_s: r[k] * wz,
                    };
                    let mut h = wall_committed[k * stride + w];
                    let o = wall_law.evaluate(&kin, &mut h, dt_hist_s);
                    wpend[w] = h;
                    f[0] += o.force_n[0];
                    f[1] += o.force_n[1];
                    tor -= r[k] * (nrm[0] * o.tangential_n[1] - nrm[1] * o.tangential_n[0]);
                    let arm = [p[0] - frame.origin_m[0], p[1] - frame.origin_m[1]];
                    contrib[0] -= o.force_n[0];
                    contrib[1] -= o.force_n[1];
                    contrib[2] -= arm[0] * o.force_n[1] - arm[1] * o.force_n[0];
                }
                acc[0] = f[0] / m[k];
                acc[1] = f[1] / m[k];
                acc[2] = tor / inertia[k];
            });
        self.pending_valid = true;

        // 3. Wall load, summed in particle order.
        let mut load = WallLoad::default();
        for c in &self.wall_contrib {
            load.force_n[0] += c[0];
            load.force_n[1] += c[1];
            load.torque_n_m += c[2];
        }
        Ok(load)
    }
}
