//! The force evaluation, in contiguous particle blocks ([`crate::blocks`]): first the forces
//! of the pairs that cross from one block into a later one (in parallel), then every block on
//! its own (in parallel): each particle's force starts from gravity and drag, takes the cross
//! forces it receives, then its block's pairs in ascending pair order (each computed once and
//! added to both particles, Newton's third law), then its walls. Every particle adds its
//! contributions in ascending pair order for any block count, so the results are the same bits
//! for any number of threads. The wall load is summed in particle order at the end.

use rayon::prelude::*;

use crate::block_pass::{BlockPass, BlockSlices};
use crate::blocks::{block_count, BlockLayout};
use crate::config::BedConfig;
use crate::error::DemError;
use crate::frame::{WallFrame, WallLoad};
use crate::history::remap;
use crate::law::{ContactKinematics, History, LawEval, Prepared};
use crate::neighbor::{min_image, NeighborList};
use crate::particles::Particles;
use crate::polygon::Polygon;
use crate::polygon_contact::{self, Rotated};
use crate::walls::WorldWall;

/// Cross pairs per parallel work item.
const CROSS_CHUNK: usize = 64;

/// Force of one pair: on `i` (and minus it on `j`), torques on both.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct PairForce {
    pub(crate) force_n: [f64; 2],
    pub(crate) torque_i_n_m: f64,
    pub(crate) torque_j_n_m: f64,
}

/// Neighbour list, committed and pending (trial) histories, and scratch buffers.
#[derive(Debug, Clone)]
pub(crate) struct ForceEngine {
    pub(crate) neighbors: NeighborList,
    pub(crate) pair_committed: Vec<History>,
    pair_pending: Vec<History>,
    /// Per pair: `[r_i + r_j, r_i r_j/(r_i + r_j), m_i m_j/(m_i + m_j)]` (set at each rebuild).
    pair_const: Vec<[f64; 3]>,
    /// The blocks of the current neighbour list and thread count.
    layout: BlockLayout,
    /// Forces and trial histories of the cross pairs (None: not touching), by cross id.
    cross_out: Vec<Option<(PairForce, History)>>,
    /// Per block: the wall loads of its particles that touch a wall, in particle order.
    block_walls: Vec<Vec<[f64; 3]>>,
    /// The walls in world coordinates of the current evaluation (reused buffer).
    world: Vec<WorldWall>,
    /// `n × wall_stride` wall histories (stride ≥ 1 even without walls).
    pub(crate) wall_committed: Vec<History>,
    wall_pending: Vec<History>,
    pub(crate) wall_stride: usize,
    /// One particle's trial wall histories for [`Self::wall_load`] (reused buffer).
    wall_trial: Vec<History>,
    pending_valid: bool,
    /// The wall load of the last evaluation.
    last_load: WallLoad,
    /// Polygons turned to the angles of the current evaluation.
    pub(crate) rotated: Rotated,
    /// The laws with their constants, prepared once (the laws of a bed do not change).
    pub(crate) pair_law: Prepared,
    pub(crate) wall_law: Prepared,
}

/// The polygons of a bed and their turned vertices (None: round particles).
pub(crate) type Shapes<'a> = Option<(&'a [Polygon], &'a Rotated)>;

impl ForceEngine {
    pub(crate) fn new(config: &BedConfig, n: usize) -> Self {
        let wall_stride = config.walls.len().max(1);
        Self {
            neighbors: NeighborList::new(config.skin_m, config.periodic_x_m),
            pair_committed: Vec::new(),
            pair_pending: Vec::new(),
            pair_const: Vec::new(),
            layout: BlockLayout::default(),
            cross_out: Vec::new(),
            block_walls: Vec::new(),
            world: Vec::with_capacity(config.walls.len()),
            wall_committed: vec![[0.0; 2]; n * wall_stride],
            wall_pending: vec![[0.0; 2]; n * wall_stride],
            wall_stride,
            wall_trial: vec![[0.0; 2]; wall_stride],
            pending_valid: false,
            last_load: WallLoad::default(),
            rotated: Rotated::default(),
            pair_law: config.pair_law.prepared(),
            wall_law: config.wall_law.prepared(),
        }
    }

    /// Rebuild the neighbour list if needed (see [`Self::rebuild_neighbors`]).
    pub(crate) fn update_neighbors(&mut self, q: &[f64], particles: &Particles) {
        if self.neighbors.needs_rebuild(q) {
            self.rebuild_neighbors(q, particles);
        }
    }

    /// Rebuild the neighbour list, carrying the committed history over, and set the per-pair
    /// constants.
    fn rebuild_neighbors(&mut self, q: &[f64], particles: &Particles) {
        let (r, m) = (&particles.radius_m, &particles.mass_kg);
        let old_pairs = std::mem::take(&mut self.neighbors.pairs);
        self.neighbors.build(q, r);
        self.pair_committed = remap(&old_pairs, &self.pair_committed, &self.neighbors.pairs);
        let np = self.neighbors.pairs.len();
        self.pair_pending.resize(np, [0.0; 2]);
        self.pair_const.clear();
        self.pair_const.extend(self.neighbors.pairs.iter().map(|p| {
            let (i, j) = (p[0] as usize, p[1] as usize);
            let radsum = r[i] + r[j];
            [radsum, r[i] * r[j] / radsum, m[i] * m[j] / (m[i] + m[j])]
        }));
        self.pending_valid = false;
    }

    /// Take over `leader`'s committed histories (and its neighbour list, if it differs from
    /// this one's): this engine then evaluates any state exactly as `leader` would.
    pub(crate) fn follow(&mut self, leader: &ForceEngine) {
        if self.neighbors.pairs == leader.neighbors.pairs {
            self.pair_committed.clone_from(&leader.pair_committed);
            self.wall_committed.clone_from(&leader.wall_committed);
        } else {
            self.clone_from(leader);
        }
        self.pending_valid = false;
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
        if !frame.is_finite() {
            return Err(DemError::config("wall_frame", "must be finite"));
        }
        let rebuild = self.neighbors.scan(q, v)?;
        self.evaluate_scanned(
            config, particles, frame, q, v, a_out, dt_hist_s, rebuild, None,
        );
        Ok(self.last_load)
    }

    /// [`Self::evaluate`] of a state already checked (lengths, finite values, frame) whose scan
    /// said `rebuild`; with `kick`, also the closing half kick of velocity Verlet,
    /// `v_out = v + dt/2 a`, fused into the same pass. The wall load is [`Self::last_load`].
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn evaluate_scanned(
        &mut self,
        config: &BedConfig,
        particles: &Particles,
        frame: &WallFrame,
        q: &[f64],
        v: &[f64],
        a_out: &mut [f64],
        dt_hist_s: f64,
        rebuild: bool,
        kick: Option<Kick<'_>>,
    ) {
        let n = particles.len();
        if rebuild {
            self.rebuild_neighbors(q, particles);
        }
        if let Some(polys) = &particles.polygons {
            self.rotated.update(polys, q);
        }
        self.world.clear();
        self.world
            .extend(config.walls.iter().map(|w| w.to_world(frame)));
        let blocks = block_count(n, rayon::current_num_threads());
        self.layout.update(&self.neighbors, n, blocks);
        let shapes = particles.polygons.as_deref().map(|p| (p, &self.rotated));
        let pass = BlockPass {
            config,
            particles,
            frame,
            shapes,
            world: &self.world,
            pair_law: &self.pair_law,
            wall_law: &self.wall_law,
            q,
            v,
            dt_hist_s,
            pairs: &self.neighbors.pairs,
            pair_const: &self.pair_const,
            pair_committed: &self.pair_committed,
            wall_committed: &self.wall_committed,
            wall_stride: self.wall_stride,
            layout: &self.layout,
        };

        // 1. Cross pairs, one independent slot each.
        self.cross_out.clear();
        self.cross_out.resize(self.layout.cross.len(), None);
        self.cross_out
            .par_iter_mut()
            .zip(self.layout.cross.par_iter())
            .with_min_len(CROSS_CHUNK)
            .for_each(|(out, &p)| *out = pass.pair(p as usize));

        // 2. The blocks, each on its own slices.
        self.block_walls.resize_with(blocks, Vec::new);
        let slices = split_blocks(
            &self.layout,
            self.wall_stride,
            a_out,
            kick,
            &mut self.pair_pending,
            &mut self.wall_pending,
            &mut self.block_walls,
        );
        let cross_out = &self.cross_out;
        if blocks == 1 {
            for (t, s) in slices.into_iter().enumerate() {
                pass.run_block(t, s, cross_out);
            }
        } else {
            slices
                .into_par_iter()
                .enumerate()
                .with_max_len(1)
                .for_each(|(t, s)| pass.run_block(t, s, cross_out));
        }

        // 3. Wall load, summed in particle order.
        let mut load = WallLoad::default();
        for c in self.block_walls.iter().flatten() {
            load.force_n[0] += c[0];
            load.force_n[1] += c[1];
            load.torque_n_m += c[2];
        }
        self.pending_valid = true;
        self.last_load = load;
    }

    /// The load on the walls at `(q, v)` with the walls at `frame`, the tangential springs taken
    /// as the trial values an evaluation with history step `dt_hist_s` would use: the wall
    /// contacts alone, summed in particle order as [`Self::evaluate`] sums them (so the same
    /// bits), without the pairs and without touching the pending histories. Inputs must be
    /// valid (lengths `3 n`, finite).
    pub(crate) fn wall_load(
        &mut self,
        config: &BedConfig,
        particles: &Particles,
        frame: &WallFrame,
        q: &[f64],
        v: &[f64],
        dt_hist_s: f64,
    ) -> WallLoad {
        if let Some(polys) = &particles.polygons {
            self.rotated.update(polys, q);
        }
        self.world.clear();
        self.world
            .extend(config.walls.iter().map(|w| w.to_world(frame)));
        let shapes = particles.polygons.as_deref().map(|p| (p, &self.rotated));
        let stride = self.wall_stride;
        self.wall_trial.resize(stride, [0.0; 2]);
        let mut load = WallLoad::default();
        for k in 0..particles.len() {
            let (mut f, mut tor) = ([0.0; 2], 0.0);
            let c = any_wall_contacts(
                &self.wall_law,
                shapes,
                &self.world,
                frame,
                q,
                v,
                particles.radius_m[k],
                particles.mass_kg[k],
                k,
                &self.wall_committed[k * stride..(k + 1) * stride],
                &mut self.wall_trial,
                dt_hist_s,
                &mut f,
                &mut tor,
            );
            if c != [0.0; 3] {
                load.force_n[0] += c[0];
                load.force_n[1] += c[1];
                load.torque_n_m += c[2];
            }
        }
        load
    }

    /// The wall load of the last evaluation.
    pub(crate) fn last_load(&self) -> WallLoad {
        self.last_load
    }
}

/// The closing half kick of velocity Verlet, fused into a force evaluation.
pub(crate) struct Kick<'a> {
    /// `dt/2` \[s\].
    pub(crate) half_dt_s: f64,
    /// Receives `v + dt/2 a` (packed, `3 n` values).
    pub(crate) v_out: &'a mut [f64],
}

/// The mutable slices of each block: its accelerations, pair and wall histories, wall loads.
fn split_blocks<'a>(
    layout: &BlockLayout,
    wall_stride: usize,
    mut a_out: &'a mut [f64],
    kick: Option<Kick<'a>>,
    mut pair_pending: &'a mut [History],
    mut wall_pending: &'a mut [History],
    block_walls: &'a mut [Vec<[f64; 3]>],
) -> Vec<BlockSlices<'a>> {
    let mut out = Vec::with_capacity(layout.len());
    let half_dt_s = kick.as_ref().map_or(0.0, |k| k.half_dt_s);
    let mut v_out = kick.map(|k| k.v_out);
    for (t, walls) in block_walls.iter_mut().enumerate().take(layout.len()) {
        let np = layout.particle_start[t + 1] - layout.particle_start[t];
        let npair = layout.pair_start[t + 1] - layout.pair_start[t];
        let (acc, rest) = std::mem::take(&mut a_out).split_at_mut(3 * np);
        a_out = rest;
        let (pend, rest) = std::mem::take(&mut pair_pending).split_at_mut(npair);
        pair_pending = rest;
        let (wpend, rest) = std::mem::take(&mut wall_pending).split_at_mut(wall_stride * np);
        wall_pending = rest;
        let kick = v_out.as_mut().map(|v| {
            let (mine, rest) = std::mem::take(v).split_at_mut(3 * np);
            *v = rest;
            (half_dt_s, mine)
        });
        walls.clear();
        out.push(BlockSlices {
            acc,
            kick,
            pair_pending: pend,
            wall_pending: wpend,
            walls,
        });
    }
    out
}

/// The force of pair `(i, j)`: the area law for polygons, else [`pair_force`].
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn any_pair_force(
    law: &Prepared,
    shapes: Shapes<'_>,
    q: &[f64],
    v: &[f64],
    r: &[f64],
    i: usize,
    j: usize,
    c: &[f64; 3],
    committed: &History,
    dt_hist_s: f64,
    period: Option<f64>,
) -> Option<(PairForce, History)> {
    if let (Prepared::Area(area, zeta), Some((polys, rot))) = (law, shapes) {
        let mut h = *committed;
        let pc = polygon_contact::pair_contact(
            area, *zeta, rot, polys, q, v, i, j, c[2], &mut h, dt_hist_s, period,
        )?;
        return Some((
            PairForce {
                force_n: pc.force_n,
                torque_i_n_m: pc.torque_i_n_m,
                torque_j_n_m: pc.torque_j_n_m,
            },
            h,
        ));
    }
    pair_force(law, q, v, r, i, j, c, committed, dt_hist_s, period)
}

/// The force of pair `(i, j)` with constants `c` (`[r_i + r_j, R*, m*]`) and its trial history,
/// or None if the particles do not touch.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn pair_force<L: LawEval>(
    law: &L,
    q: &[f64],
    v: &[f64],
    r: &[f64],
    i: usize,
    j: usize,
    c: &[f64; 3],
    committed: &History,
    dt_hist_s: f64,
    period: Option<f64>,
) -> Option<(PairForce, History)> {
    let (qi, qj) = (triple(q, i), triple(q, j));
    let dx = min_image(qi[0] - qj[0], period);
    let dy = qi[1] - qj[1];
    let rsq = dx * dx + dy * dy;
    let radsum = c[0];
    if rsq >= radsum * radsum || rsq == 0.0 {
        return None;
    }
    let (vi, vj) = (triple(v, i), triple(v, j));
    let (ri, rj) = (r[i], r[j]);
    let dist = rsq.sqrt();
    let nrm = [dx / dist, dy / dist];
    let delta = radsum - dist;
    let kin = ContactKinematics {
        normal: nrm,
        overlap_m: delta,
        r_eff_m: c[1],
        m_eff_kg: c[2],
        relative_velocity_m_s: [vi[0] - vj[0], vi[1] - vj[1]],
        spin_velocity_m_s: ri * vi[2] + rj * vj[2],
    };
    let mut h = *committed;
    let o = law.eval(&kin, &mut h, dt_hist_s);
    let tor = nrm[0] * o.tangential_n[1] - nrm[1] * o.tangential_n[0];
    Some((
        PairForce {
            force_n: o.force_n,
            torque_i_n_m: -(ri - 0.5 * delta) * tor,
            torque_j_n_m: -(rj - 0.5 * delta) * tor,
        },
        h,
    ))
}

/// The packed `(x, y, θ)` (or velocity) triple of particle `k`: one bounds check for three
/// values.
#[inline(always)]
fn triple(s: &[f64], k: usize) -> &[f64; 3] {
    s[3 * k..3 * k + 3]
        .try_into()
        .expect("a range of three is three values")
}

/// Wall contacts of particle `k`: the area law for polygons, else [`wall_contacts`].
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn any_wall_contacts(
    law: &Prepared,
    shapes: Shapes<'_>,
    world: &[WorldWall],
    frame: &WallFrame,
    q: &[f64],
    v: &[f64],
    rk: f64,
    mk: f64,
    k: usize,
    committed: &[History],
    pending: &mut [History],
    dt_hist_s: f64,
    f: &mut [f64; 2],
    tor: &mut f64,
) -> [f64; 3] {
    let (Prepared::Area(area, zeta), Some((_, rot))) = (law, shapes) else {
        return wall_contacts(
            law, world, frame, q, v, rk, mk, k, committed, pending, dt_hist_s, f, tor,
        );
    };
    let mut contrib = [0.0; 3];
    let c = [q[3 * k], q[3 * k + 1]];
    for (w, ww) in world.iter().enumerate() {
        let mut h = committed[w];
        let Some(pc) = polygon_contact::wall_contact(
            area,
            *zeta,
            rot.of(k),
            rk,
            q,
            v,
            k,
            mk,
            ww,
            frame,
            &mut h,
            dt_hist_s,
        ) else {
            pending[w] = [0.0; 2];
            continue;
        };
        pending[w] = h;
        let fo = pc;
        f[0] += fo.force_n[0];
        f[1] += fo.force_n[1];
        *tor += fo.torque_i_n_m;
        contrib[0] -= fo.force_n[0];
        contrib[1] -= fo.force_n[1];
        contrib[2] += polygon_contact::wall_moment_about_origin(
            c,
            frame.origin_m,
            fo.force_n,
            fo.torque_i_n_m,
        );
    }
    contrib
}

/// Wall contacts of particle `k` (radius `rk`, mass `mk`): adds their forces and torques to `f`,
/// `tor`, writes the trial histories to `pending`, and returns the particle's contribution to
/// the wall load (force, moment about the frame origin), summed in wall order from zero.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn wall_contacts(
    law: &Prepared,
    world: &[WorldWall],
    frame: &WallFrame,
    q: &[f64],
    v: &[f64],
    rk: f64,
    mk: f64,
    k: usize,
    committed: &[History],
    pending: &mut [History],
    dt_hist_s: f64,
    f: &mut [f64; 2],
    tor: &mut f64,
) -> [f64; 3] {
    let mut contrib = [0.0; 3];
    let (vx, vy, wz) = (v[3 * k], v[3 * k + 1], v[3 * k + 2]);
    let c = [q[3 * k], q[3 * k + 1]];
    for (w, ww) in world.iter().enumerate() {
        let Some(wc) = ww.contact(c, rk) else {
            pending[w] = [0.0; 2];
            continue;
        };
        let nrm = wc.normal;
        // Contact point at one radius from the centre (LAMMPS' wall torque arm).
        let p = [c[0] - rk * nrm[0], c[1] - rk * nrm[1]];
        let vw = frame.velocity_at(p);
        let kin = ContactKinematics {
            normal: nrm,
            overlap_m: wc.overlap_m,
            r_eff_m: rk,
            m_eff_kg: mk,
            relative_velocity_m_s: [vx - vw[0], vy - vw[1]],
            spin_velocity_m_s: rk * wz,
        };
        let mut h = committed[w];
        let o = law.evaluate(&kin, &mut h, dt_hist_s);
        pending[w] = h;
        f[0] += o.force_n[0];
        f[1] += o.force_n[1];
        *tor -= rk * (nrm[0] * o.tangential_n[1] - nrm[1] * o.tangential_n[0]);
        let arm = [p[0] - frame.origin_m[0], p[1] - frame.origin_m[1]];
        contrib[0] -= o.force_n[0];
        contrib[1] -= o.force_n[1];
        contrib[2] -= arm[0] * o.force_n[1] - arm[1] * o.force_n[0];
    }
    contrib
}
