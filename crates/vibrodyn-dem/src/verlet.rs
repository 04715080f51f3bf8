//! Velocity-Verlet half steps (the update of LAMMPS `fix nve/sphere` in the plane), on flat
//! blocks of the packed arrays so the loops vectorise.

use rayon::prelude::*;

use crate::error::DemError;
use crate::neighbor::{wrap, NeighborList, Scan};

/// Particles per parallel work item.
const CHUNK: usize = 1024;

/// The opening half step: `v += dt/2 a`, then `q += dt v` (x, y, θ), x wrapped into
/// `[0, period)` when periodic; with the scan of the new state folded into the same pass: the
/// first non-finite position or velocity as an error, else whether `list` must be rebuilt.
/// (The closing half kick is fused into the force evaluation, [`crate::forces::Kick`].)
pub(crate) fn kick_drift_scan(
    q: &mut [f64],
    v: &mut [f64],
    a: &[f64],
    dt: f64,
    period_m: Option<f64>,
    list: &NeighborList,
) -> Result<bool, DemError> {
    let half = 0.5 * dt;
    q.par_chunks_mut(3 * CHUNK)
        .zip(v.par_chunks_mut(3 * CHUNK))
        .zip(a.par_chunks(3 * CHUNK))
        .enumerate()
        .map(|(c, ((q, v), a))| {
            for ((q, v), a) in q.iter_mut().zip(v.iter_mut()).zip(a) {
                *v += half * a;
                *q += dt * *v;
            }
            if let Some(p) = period_m {
                for x in q.iter_mut().step_by(3) {
                    *x = wrap(*x, p);
                }
            }
            list.scan_rows(c * CHUNK, q, v)
        })
        .reduce(Scan::default, Scan::merge)
        .verdict(list.rows())
}
