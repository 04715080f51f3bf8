//! Solves the complex dynamic-stiffness system at each frequency.

use crate::{GroundForce, HarmonicError, HarmonicResponse, LinearModel};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// Frequency-response solver for one [`LinearModel`].
#[derive(Debug, Clone)]
pub struct HarmonicSolver<'a> {
    model: &'a LinearModel,
}

impl<'a> HarmonicSolver<'a> {
    /// A solver for `model`.
    pub fn new(model: &'a LinearModel) -> Self {
        HarmonicSolver { model }
    }

    /// The dynamic stiffness matrix `-w^2 M + K_x + i w C_x + sum_e (k_e + i w b_e) c_e c_e^T` at
    /// `omega_rad_s`.
    pub fn dynamic_stiffness(&self, omega_rad_s: f64) -> DMatrix<Complex64> {
        let m = self.model;
        let n = m.dof();
        let w2 = omega_rad_s * omega_rad_s;
        let mut z = DMatrix::<Complex64>::from_fn(n, n, |i, j| {
            Complex64::new(
                m.extra_stiffness[(i, j)] - w2 * m.mass[(i, j)],
                omega_rad_s * m.extra_damping[(i, j)],
            )
        });
        for e in &m.elements {
            let (k, loss) = e.complex_stiffness(omega_rad_s);
            let kc = Complex64::new(k, loss);
            for i in 0..n {
                if e.coupling[i] == 0.0 {
                    continue;
                }
                for j in 0..n {
                    z[(i, j)] += kc * (e.coupling[i] * e.coupling[j]);
                }
            }
        }
        z
    }

    /// The load phasor vector at `omega_rad_s`.
    pub fn load(&self, omega_rad_s: f64) -> DVector<Complex64> {
        let n = self.model.dof();
        let mut f = DVector::<Complex64>::zeros(n);
        for load in &self.model.loads {
            let amp = load.amplitude.amplitude_n(omega_rad_s);
            for i in 0..n {
                f[i] += load.distribution[i] * amp;
            }
        }
        f
    }

    /// The steady state at `omega_rad_s`.
    pub fn solve(&self, omega_rad_s: f64) -> Result<HarmonicResponse, HarmonicError> {
        if !(omega_rad_s.is_finite() && omega_rad_s >= 0.0) {
            return Err(HarmonicError::BadFrequency { omega_rad_s });
        }
        let z = self.dynamic_stiffness(omega_rad_s);
        let f = self.load(omega_rad_s);
        let x = z
            .lu()
            .solve(&f)
            .filter(|x| x.iter().all(|c| c.re.is_finite() && c.im.is_finite()))
            .ok_or(HarmonicError::Singular { omega_rad_s })?;
        let mut total = [Complex64::new(0.0, 0.0); 2];
        let ground_forces = self
            .model
            .grounded_elements()
            .map(|(_, e)| {
                let (k, loss) = e.complex_stiffness(omega_rad_s);
                let elongation: Complex64 =
                    e.coupling.iter().zip(x.iter()).map(|(c, xi)| xi * *c).sum();
                let force = Complex64::new(k, loss) * elongation;
                let d = e.ground_direction.unwrap_or([0.0, 0.0]);
                let phasor_n = [force * d[0], force * d[1]];
                total[0] += phasor_n[0];
                total[1] += phasor_n[1];
                GroundForce {
                    name: e.name.clone(),
                    phasor_n,
                }
            })
            .collect();
        Ok(HarmonicResponse {
            omega_rad_s,
            displacement: x.iter().copied().collect(),
            ground_forces,
            foundation_force_n: total,
        })
    }

    /// The steady state at every frequency of `omegas`, in order; stops at the first failure.
    pub fn sweep(&self, omegas: &[f64]) -> Result<Vec<HarmonicResponse>, HarmonicError> {
        omegas.iter().map(|&w| self.solve(w)).collect()
    }
}
