//! Undamped natural frequencies of a linear model (the resonances a sweep will show).

use crate::LinearModel;
use nalgebra::SymmetricEigen;

impl LinearModel {
    /// The undamped natural frequencies in rad/s, ascending: `sqrt` of the eigenvalues of
    /// `K v = w^2 M v`, with `K = K_x + sum_e k_e c_e c_e^T` (symmetrized). Rigid-body modes give 0. Returns None when
    /// the mass matrix is not positive definite.
    pub fn natural_frequencies_rad_s(&self) -> Option<Vec<f64>> {
        let mut k = self.extra_stiffness.clone();
        for e in &self.elements {
            k += &e.coupling * e.coupling.transpose() * e.stiffness_n_per_m;
        }
        // M = L L^T; solve the standard problem L^-1 K L^-T.
        let chol = self.mass.clone().cholesky()?;
        let l_inv = chol.l().try_inverse()?;
        let a = &l_inv * k * l_inv.transpose();
        let a = (&a + a.transpose()) * 0.5;
        let mut w: Vec<f64> = SymmetricEigen::new(a)
            .eigenvalues
            .iter()
            .map(|&l| l.max(0.0).sqrt())
            .collect();
        w.sort_by(f64::total_cmp);
        Some(w)
    }
}
