//! One block of the force evaluation ([`crate::blocks`]): its particles started (gravity,
//! drag, the cross forces they receive), its pairs added, its particles finished (walls,
//! division by mass and inertia). A block is small enough to stay in cache for all three.

use crate::blocks::BlockLayout;
use crate::config::BedConfig;
use crate::forces::{any_pair_force, any_wall_contacts, pair_force, PairForce, Shapes};
use crate::frame::WallFrame;
use crate::law::{GenericLaw, History, LammpsLaw, Prepared};
use crate::particles::Particles;
use crate::walls::WorldWall;

/// What every block reads: the state, the laws, the pair list and the committed histories.
pub(crate) struct BlockPass<'a> {
    pub(crate) config: &'a BedConfig,
    pub(crate) particles: &'a Particles,
    pub(crate) frame: &'a WallFrame,
    pub(crate) shapes: Shapes<'a>,
    pub(crate) world: &'a [WorldWall],
    pub(crate) pair_law: &'a Prepared,
    pub(crate) wall_law: &'a Prepared,
    pub(crate) q: &'a [f64],
    pub(crate) v: &'a [f64],
    pub(crate) dt_hist_s: f64,
    pub(crate) pairs: &'a [[u32; 2]],
    pub(crate) pair_const: &'a [[f64; 3]],
    pub(crate) pair_committed: &'a [History],
    pub(crate) wall_committed: &'a [History],
    pub(crate) wall_stride: usize,
    pub(crate) layout: &'a BlockLayout,
}

/// What one block writes.
pub(crate) struct BlockSlices<'a> {
    /// Packed accelerations of the block's particles.
    pub(crate) acc: &'a mut [f64],
    /// The closing half kick: `dt/2` and the block's rows of `v + dt/2 a`.
    pub(crate) kick: Option<(f64, &'a mut [f64])>,
    /// Trial histories of the block's pairs.
    pub(crate) pair_pending: &'a mut [History],
    /// Trial wall histories of the block's particles.
    pub(crate) wall_pending: &'a mut [History],
    /// Wall loads of the block's particles that touch a wall, in particle order.
    pub(crate) walls: &'a mut Vec<[f64; 3]>,
}

impl BlockPass<'_> {
    /// Force and trial history of pair `p` (None: not touching).
    #[inline(always)]
    pub(crate) fn pair(&self, p: usize) -> Option<(PairForce, History)> {
        let [i, j] = self.pairs[p];
        any_pair_force(
            self.pair_law,
            self.shapes,
            self.q,
            self.v,
            &self.particles.radius_m,
            i as usize,
            j as usize,
            &self.pair_const[p],
            &self.pair_committed[p],
            self.dt_hist_s,
            self.config.periodic_x_m,
        )
    }

    /// The whole of block `t`, given the cross forces: start its particles, add its pairs, finish
    /// its particles (three tight loops over data that stays in cache).
    pub(crate) fn run_block(
        &self,
        t: usize,
        mut s: BlockSlices<'_>,
        cross_out: &[Option<(PairForce, History)>],
    ) {
        let layout = self.layout;
        let (b0, b1) = (layout.particle_start[t], layout.particle_start[t + 1]);
        let (p0, p1) = (layout.pair_start[t], layout.pair_start[t + 1]);
        debug_assert_eq!(s.pair_pending.len(), p1 - p0);
        let (q, v, dt) = (self.q, self.v, self.dt_hist_s);
        let (r, m) = (&self.particles.radius_m[..], &self.particles.mass_kg[..]);
        // 1. Gravity and drag, then the cross forces received (by particle, in pair order).
        let g = self.config.gravity_m_per_s2;
        let drag = self.config.drag_kg_s;
        for ((a, vk), mk) in s
            .acc
            .chunks_exact_mut(3)
            .zip(v[3 * b0..3 * b1].chunks_exact(3))
            .zip(&m[b0..b1])
        {
            a[0] = mk * g[0] - drag * vk[0];
            a[1] = mk * g[1] - drag * vk[1];
            a[2] = 0.0;
        }
        let incoming = &layout.incoming[layout.incoming_start[t]..layout.incoming_start[t + 1]];
        for &(j, cid) in incoming {
            if let Some((pf, _)) = &cross_out[cid as usize] {
                let l = 3 * (j as usize - b0);
                add(&mut s.acc[l..l + 3], pf, -1.0, pf.torque_j_n_m);
            }
        }
        // 2. The block's pairs in ascending order (cross pairs: the force computed before),
        // with the law chosen once for the whole loop.
        let pair_law = *self.pair_law;
        let period = self.config.periodic_x_m;
        let rows = PairRows {
            pairs: &self.pairs[p0..p1],
            pair_const: &self.pair_const[p0..p1],
            pair_committed: &self.pair_committed[p0..p1],
            first_cross: layout.cross_start[t],
            b0,
            b1,
        };
        match (pair_law, self.shapes) {
            (Prepared::Area(..), Some(_)) => rows.add(&mut s, cross_out, |i, j, c, h| {
                any_pair_force(&pair_law, self.shapes, q, v, r, i, j, c, h, dt, period)
            }),
            (Prepared::Lammps(l, alpha), _) => {
                let law = LammpsLaw(l, alpha);
                rows.add(&mut s, cross_out, |i, j, c, h| {
                    pair_force(&law, q, v, r, i, j, c, h, dt, period)
                })
            }
            (Prepared::Law(p), _) => {
                let law = GenericLaw(p);
                rows.add(&mut s, cross_out, |i, j, c, h| {
                    pair_force(&law, q, v, r, i, j, c, h, dt, period)
                })
            }
            _ => rows.add(&mut s, cross_out, |i, j, c, h| {
                pair_force(&pair_law, q, v, r, i, j, c, h, dt, period)
            }),
        }
        // 3. Walls, then the accelerations.
        for k in b0..b1 {
            self.finish(k, b0, s.acc, s.wall_pending, s.walls);
        }
        if let Some((half, v_out)) = s.kick {
            let rows = v_out.iter_mut().zip(&v[3 * b0..3 * b1]).zip(&*s.acc);
            for ((out, vk), ak) in rows {
                *out = vk + half * ak;
            }
        }
    }

    /// Finish particle `k` (block starting at `b0`): its walls, then the accelerations.
    #[inline(always)]
    fn finish(
        &self,
        k: usize,
        b0: usize,
        acc: &mut [f64],
        wall_pending: &mut [History],
        walls: &mut Vec<[f64; 3]>,
    ) {
        let p = &self.particles;
        let stride = self.wall_stride;
        let l = 3 * (k - b0);
        let a = &mut acc[l..l + 3];
        let mut f = [a[0], a[1]];
        let mut tor = a[2];
        let contrib = any_wall_contacts(
            self.wall_law,
            self.shapes,
            self.world,
            self.frame,
            self.q,
            self.v,
            p.radius_m[k],
            p.mass_kg[k],
            k,
            &self.wall_committed[k * stride..(k + 1) * stride],
            &mut wall_pending[(k - b0) * stride..(k - b0 + 1) * stride],
            self.dt_hist_s,
            &mut f,
            &mut tor,
        );
        a[0] = f[0] / p.mass_kg[k];
        a[1] = f[1] / p.mass_kg[k];
        a[2] = tor / p.inertia_kg_m2[k];
        // A particle off every wall adds exact zeros, which leave the sum's bits unchanged.
        if contrib != [0.0; 3] {
            walls.push(contrib);
        }
    }
}

/// The pairs of one block, with their constants and committed histories.
struct PairRows<'r> {
    pairs: &'r [[u32; 2]],
    pair_const: &'r [[f64; 3]],
    pair_committed: &'r [History],
    /// Cross id of the block's first cross pair.
    first_cross: usize,
    b0: usize,
    b1: usize,
}

impl PairRows<'_> {
    /// Add every pair to the block's sums in ascending order: forces from `force` for pairs
    /// inside the block (to both particles), from `cross_out` for cross pairs (to the first).
    #[inline(always)]
    fn add<F>(&self, s: &mut BlockSlices<'_>, cross_out: &[Option<(PairForce, History)>], force: F)
    where
        F: Fn(usize, usize, &[f64; 3], &History) -> Option<(PairForce, History)>,
    {
        let (b0, b1) = (self.b0, self.b1);
        let mut cid = self.first_cross;
        let rows = self
            .pairs
            .iter()
            .zip(self.pair_const)
            .zip(self.pair_committed)
            .zip(s.pair_pending.iter_mut());
        for (((pair, c), committed), pend) in rows {
            let (i, j) = (pair[0] as usize, pair[1] as usize);
            let li = 3 * (i - b0);
            let out = if j < b1 {
                force(i, j, c, committed)
            } else {
                cid += 1;
                cross_out[cid - 1]
            };
            match out {
                Some((pf, h)) => {
                    *pend = h;
                    add(&mut s.acc[li..li + 3], &pf, 1.0, pf.torque_i_n_m);
                    if j < b1 {
                        let lj = 3 * (j - b0);
                        add(&mut s.acc[lj..lj + 3], &pf, -1.0, pf.torque_j_n_m);
                    }
                }
                None => *pend = [0.0; 2],
            }
        }
    }
}

/// `a += sign × force`, `a_θ += torque` (one particle's packed sums).
#[inline(always)]
fn add(a: &mut [f64], pf: &PairForce, sign: f64, torque: f64) {
    if sign > 0.0 {
        a[0] += pf.force_n[0];
        a[1] += pf.force_n[1];
    } else {
        a[0] -= pf.force_n[0];
        a[1] -= pf.force_n[1];
    }
    a[2] += torque;
}
