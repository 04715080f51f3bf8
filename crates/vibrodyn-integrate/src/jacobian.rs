//! Finite-difference Jacobian of the acceleration and a small in-place dense LU.
//!
//! Both own their buffers so that implicit schemes allocate nothing per step.

use crate::system::SecondOrderSystem;
use nalgebra::DMatrix;

/// Work buffers for the forward-difference Jacobian `da/dq`, `da/dv`.
///
/// Column `j` is `(a(x + h_j e_j) - a(x)) / h_j` with
/// `h_j = sqrt(eps) * max(|x_j|, typical_j)`; `typical` defaults to 1
/// (SI units). Costs `2 n` acceleration evaluations.
#[derive(Debug, Clone)]
pub struct FdJacobian {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    typical_q: f64,
    typical_v: f64,
}

impl FdJacobian {
    /// Buffers for an `n`-DOF system.
    pub fn new(n: usize) -> Self {
        Self {
            q: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
            typical_q: 1.0,
            typical_v: 1.0,
        }
    }

    /// Sets the typical magnitudes of positions and velocities used to size the
    /// perturbation (default 1.0 each).
    pub fn with_typical_scale(mut self, q: f64, v: f64) -> Self {
        self.typical_q = q.abs().max(f64::MIN_POSITIVE);
        self.typical_v = v.abs().max(f64::MIN_POSITIVE);
        self
    }

    /// Fills `da_dq` and `da_dv` (both `n x n`) by forward differences around
    /// `(t, q, v)` where `a = a(t, q, v)`. Returns the evaluations spent (`2 n`).
    #[allow(clippy::too_many_arguments)]
    pub fn compute<S: SecondOrderSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        da_dq: &mut DMatrix<f64>,
        da_dv: &mut DMatrix<f64>,
    ) -> u64 {
        let n = q.len();
        let sqrt_eps = f64::EPSILON.sqrt();
        self.q.copy_from_slice(q);
        self.v.copy_from_slice(v);
        for j in 0..n {
            let h = sqrt_eps * q[j].abs().max(self.typical_q);
            self.q[j] = q[j] + h;
            let h = self.q[j] - q[j];
            system.acceleration(t, &self.q, &self.v, &mut self.a);
            for i in 0..n {
                da_dq[(i, j)] = (self.a[i] - a[i]) / h;
            }
            self.q[j] = q[j];
        }
        for j in 0..n {
            let h = sqrt_eps * v[j].abs().max(self.typical_v);
            self.v[j] = v[j] + h;
            let h = self.v[j] - v[j];
            system.acceleration(t, &self.q, &self.v, &mut self.a);
            for i in 0..n {
                da_dv[(i, j)] = (self.a[i] - a[i]) / h;
            }
            self.v[j] = v[j];
        }
        2 * n as u64
    }
}

/// In-place LU factorisation with partial pivoting (`P A = L U`).
/// Returns `false` if the matrix is numerically singular.
pub(crate) fn lu_factor(m: &mut DMatrix<f64>, piv: &mut [usize]) -> bool {
    let n = m.nrows();
    for k in 0..n {
        let mut p = k;
        let mut best = m[(k, k)].abs();
        for i in (k + 1)..n {
            let val = m[(i, k)].abs();
            if val > best {
                best = val;
                p = i;
            }
        }
        piv[k] = p;
        if best == 0.0 || !best.is_finite() {
            return false;
        }
        if p != k {
            m.swap_rows(k, p);
        }
        let pivot = m[(k, k)];
        for i in (k + 1)..n {
            m[(i, k)] /= pivot;
        }
        for j in (k + 1)..n {
            let mkj = m[(k, j)];
            if mkj != 0.0 {
                for i in (k + 1)..n {
                    let lik = m[(i, k)];
                    m[(i, j)] -= lik * mkj;
                }
            }
        }
    }
    true
}

/// Solves `A x = b` in place using the factors from [`lu_factor`].
pub(crate) fn lu_solve(m: &DMatrix<f64>, piv: &[usize], b: &mut [f64]) {
    let n = m.nrows();
    for k in 0..n {
        b.swap(k, piv[k]);
    }
    for i in 0..n {
        let mut s = b[i];
        for j in 0..i {
            s -= m[(i, j)] * b[j];
        }
        b[i] = s;
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for j in (i + 1)..n {
            s -= m[(i, j)] * b[j];
        }
        b[i] = s / m[(i, i)];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lu_solves_pivoted_system() {
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0]);
        let x = [1.0, -2.0, 0.5];
        let mut b: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| a[(i, j)] * x[j]).sum())
            .collect();
        let mut m = a.clone();
        let mut piv = [0usize; 3];
        assert!(lu_factor(&mut m, &mut piv));
        lu_solve(&m, &piv, &mut b);
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14);
        }
    }

    struct Lin;
    impl SecondOrderSystem for Lin {
        fn dof(&self) -> usize {
            2
        }
        fn acceleration(&mut self, _t: f64, q: &[f64], v: &[f64], a: &mut [f64]) {
            a[0] = -3.0 * q[0] + q[1] - 0.5 * v[0];
            a[1] = q[0] * q[0] - 2.0 * v[1];
        }
    }

    #[test]
    fn fd_jacobian_matches_analytic() {
        let (q, v) = ([0.7, -0.2], [0.1, 0.3]);
        let mut a = [0.0; 2];
        Lin.acceleration(0.0, &q, &v, &mut a);
        let (mut jq, mut jv) = (DMatrix::zeros(2, 2), DMatrix::zeros(2, 2));
        let mut fd = FdJacobian::new(2);
        let evals = Lin.acceleration_jacobian(0.0, &q, &v, &a, &mut fd, &mut jq, &mut jv);
        assert_eq!(evals, 4);
        assert!((jq[(0, 0)] + 3.0).abs() < 1e-6);
        assert!((jq[(0, 1)] - 1.0).abs() < 1e-6);
        assert!((jq[(1, 0)] - 1.4).abs() < 1e-6);
        assert!((jv[(1, 1)] + 2.0).abs() < 1e-6);
        assert!(jv[(1, 0)].abs() < 1e-6);
    }
}
