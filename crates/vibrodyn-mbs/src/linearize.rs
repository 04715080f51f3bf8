//! Linearization about a static equilibrium, with uniformly rotating drives as the excitation:
//! the bridge from a multibody model to the frequency-response solver (`vibrodyn-harmonic`).
//!
//! The drive coordinates (rotor angles) are removed and move as `q_j = q0_j + ratio_j w t`. What
//! remains is `M X'' + ... = F(t)`, linearized about the equilibrium:
//!
//! - `M`: the mass matrix of the kept coordinates, averaged over a revolution of the drives (the
//!   unbalance masses move, so the exact `M` varies slightly over a period);
//! - elements: each linear spring–damper's coupling vector `c = d^T (J_a - J_b)` (its damping law
//!   is kept, so hysteretic damping stays exact in the frequency domain);
//! - extra stiffness: `-dQ/dq` by central differences at rest, minus the elements' `k c c^T`
//!   (gravity and geometric stiffness), averaged over a revolution of the drives;
//! - loads: the first harmonic of the generalized force on the kept coordinates while the drives
//!   turn, split into its `w^2` part (unbalances) and its constant part (gravity acting on moving
//!   unbalances), which is exact because the inertial bias is quadratic in the drive speed.
//!
//! Terms that oscillate with the drive angle (parametric and Coriolis terms of the moving
//! unbalances) average out over a revolution and are neglected; `docs/multibody.md` says when that
//! matters.

use crate::{Dynamics, Model};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::PI;
use vibrodyn_harmonic::{AmplitudeLaw, HarmonicLoad, LinearModel};

/// A linearized model and the coordinates it keeps.
#[derive(Debug, Clone)]
pub struct Linearization {
    /// The linear model on the kept coordinates.
    pub linear: LinearModel,
    /// Indices (in the full model) of the kept coordinates, in order.
    pub kept: Vec<usize>,
}

/// Number of drive-angle samples per revolution for averages and harmonics.
const SAMPLES: usize = 64;

impl Model {
    /// Linearizes about `q_eq` with the `drives` (coordinate index, speed ratio) turning uniformly.
    pub fn linearize(&self, t: f64, q_eq: &[f64], drives: &[(usize, f64)]) -> Linearization {
        let n = self.dof();
        let kept: Vec<usize> = (0..n)
            .filter(|i| !drives.iter().any(|d| d.0 == *i))
            .collect();
        let m = kept.len();
        let mut dynamics = Dynamics::new(self);
        let state_at = |theta: f64, omega: f64| {
            let mut q = q_eq.to_vec();
            let mut v = vec![0.0; n];
            for &(j, ratio) in drives {
                q[j] = q_eq[j] + ratio * theta;
                v[j] = ratio * omega;
            }
            (q, v)
        };
        let samples = if drives.is_empty() { 1 } else { SAMPLES };
        let thetas: Vec<f64> = (0..samples)
            .map(|k| 2.0 * PI * k as f64 / samples as f64)
            .collect();

        // Mass matrix, averaged over a revolution.
        let mut mass = DMatrix::<f64>::zeros(m, m);
        for &th in &thetas {
            let (q, v) = state_at(th, 0.0);
            let full = dynamics.mass_matrix(self, t, &q, &v);
            mass += full.select_rows(&kept).select_columns(&kept);
        }
        mass /= samples as f64;

        // Elements in linear form, at the equilibrium.
        let (q0, v0) = state_at(0.0, 0.0);
        dynamics.update(self, t, &q0, &v0);
        let e = dynamics.eval(self, t, &q0, &v0);
        let elements: Vec<_> = self
            .elements
            .iter()
            .filter_map(|el| el.linear_element(&e))
            .map(|mut le| {
                le.coupling = DVector::from_iterator(m, kept.iter().map(|&i| le.coupling[i]));
                le
            })
            .collect();

        // Total stiffness by central differences at rest, averaged; minus the elements' part.
        let mut k_total = DMatrix::<f64>::zeros(m, m);
        let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
        for &th in &thetas {
            let (mut q, v) = state_at(th, 0.0);
            for (c, &j) in kept.iter().enumerate() {
                let h = 1e-7 * (1.0 + q[j].abs());
                let qj = q[j];
                q[j] = qj + h;
                dynamics.generalized_force(self, t, &q, &v, &mut fp);
                q[j] = qj - h;
                dynamics.generalized_force(self, t, &q, &v, &mut fm);
                q[j] = qj;
                for (r, &i) in kept.iter().enumerate() {
                    k_total[(r, c)] -= (fp[i] - fm[i]) / (2.0 * h);
                }
            }
        }
        k_total /= samples as f64;
        let mut extra_stiffness = k_total;
        for le in &elements {
            extra_stiffness -= &le.coupling * le.coupling.transpose() * le.stiffness_n_per_m;
        }
        // Round-off of the differences is noise, not stiffness.
        let scale = extra_stiffness
            .iter()
            .chain(elements.iter().map(|e| &e.stiffness_n_per_m))
            .fold(0.0f64, |a, b| a.max(b.abs()));
        extra_stiffness.iter_mut().for_each(|x| {
            if x.abs() < 1e-7 * scale {
                *x = 0.0
            }
        });

        // Loads: first harmonic of Q on the kept coordinates at two drive speeds.
        let mut loads = Vec::new();
        if !drives.is_empty() {
            let mut first_harmonic = |omega: f64| {
                let mut acc = DVector::<Complex64>::zeros(m);
                let mut f = vec![0.0; n];
                for &th in &thetas {
                    let (q, v) = state_at(th, omega);
                    dynamics.generalized_force(self, t, &q, &v, &mut f);
                    let w = Complex64::from_polar(2.0 / samples as f64, -th);
                    for (r, &i) in kept.iter().enumerate() {
                        acc[r] += w * f[i];
                    }
                }
                acc
            };
            let (wa, wb) = (1.0, 2.0);
            let (fa, fb) = (first_harmonic(wa), first_harmonic(wb));
            let d2 = (&fb - &fa) / Complex64::new(wb * wb - wa * wa, 0.0);
            let d0 = &fa - &d2 * Complex64::new(wa * wa, 0.0);
            loads.push(HarmonicLoad {
                name: "drives_unbalance".into(),
                distribution: d2,
                amplitude: AmplitudeLaw::Unbalance {
                    unbalance_kg_m: 1.0,
                },
            });
            loads.push(HarmonicLoad {
                name: "drives_gravity".into(),
                distribution: d0,
                amplitude: AmplitudeLaw::Constant { amplitude_n: 1.0 },
            });
        }
        Linearization {
            linear: LinearModel {
                coordinate_names: kept
                    .iter()
                    .map(|&i| self.coordinates[i].name.clone())
                    .collect(),
                coordinate_units: kept
                    .iter()
                    .map(|&i| match self.coordinates[i].kind {
                        crate::CoordinateKind::Rotation => "rad".to_string(),
                        _ => "m".to_string(),
                    })
                    .collect(),
                mass,
                elements,
                extra_stiffness,
                extra_damping: DMatrix::zeros(m, m),
                loads,
            },
            kept,
        }
    }
}
