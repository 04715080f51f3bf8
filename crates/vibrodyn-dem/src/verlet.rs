//! Velocity-Verlet half steps (the update of LAMMPS `fix nve/sphere` in the plane).

use rayon::prelude::*;

/// Particles per parallel work item.
const CHUNK: usize = 512;

/// `v += dt/2 a`, then `q += dt v` (x, y, θ); x wrapped into `[0, period)` when periodic.
pub(crate) fn kick_drift(q: &mut [f64], v: &mut [f64], a: &[f64], dt: f64, period_m: Option<f64>) {
    let half = 0.5 * dt;
    q.par_chunks_mut(3)
        .zip(v.par_chunks_mut(3))
        .zip(a.par_chunks(3))
        .with_min_len(CHUNK)
        .for_each(|((q, v), a)| {
            for d in 0..3 {
                v[d] += half * a[d];
                q[d] += dt * v[d];
            }
            if let Some(p) = period_m {
                q[0] = q[0].rem_euclid(p);
            }
        });
}

/// `v += dt/2 a`.
pub(crate) fn kick(v: &mut [f64], a: &[f64], dt: f64) {
    let half = 0.5 * dt;
    v.par_chunks_mut(3)
        .zip(a.par_chunks(3))
        .with_min_len(CHUNK)
        .for_each(|(v, a)| {
            for d in 0..3 {
                v[d] += half * a[d];
            }
        });
}
