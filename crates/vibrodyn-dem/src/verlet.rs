//! Velocity-Verlet half steps (the update of LAMMPS `fix nve/sphere` in the plane), on flat
//! blocks of the packed arrays so the loops vectorise.

use rayon::prelude::*;

use crate::neighbor::wrap;

/// Particles per parallel work item.
const CHUNK: usize = 1024;

/// `v += dt/2 a`, then `q += dt v` (x, y, θ); x wrapped into `[0, period)` when periodic.
pub(crate) fn kick_drift(q: &mut [f64], v: &mut [f64], a: &[f64], dt: f64, period_m: Option<f64>) {
    let half = 0.5 * dt;
    q.par_chunks_mut(3 * CHUNK)
        .zip(v.par_chunks_mut(3 * CHUNK))
        .zip(a.par_chunks(3 * CHUNK))
        .for_each(|((q, v), a)| {
            for ((q, v), a) in q.iter_mut().zip(v.iter_mut()).zip(a) {
                *v += half * a;
                *q += dt * *v;
            }
            if let Some(p) = period_m {
                for x in q.iter_mut().step_by(3) {
                    *x = wrap(*x, p);
                }
            }
        });
}

/// `v += dt/2 a`.
pub(crate) fn kick(v: &mut [f64], a: &[f64], dt: f64) {
    let half = 0.5 * dt;
    v.par_chunks_mut(3 * CHUNK)
        .zip(a.par_chunks(3 * CHUNK))
        .for_each(|(v, a)| {
            for (v, a) in v.iter_mut().zip(a) {
                *v += half * a;
            }
        });
}
