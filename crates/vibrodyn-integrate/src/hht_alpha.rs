//! Implicit HHT-alpha (Hilber–Hughes–Taylor) on the second-order form.
//!
//! Newmark updates with the algorithmic acceleration `a` (not `a(t, q, v)`):
//!
//! ```text
//! q1 = q + h v + h^2 ((1/2 - beta) a_n + beta a_{n+1})
//! v1 = v + h ((1 - gamma) a_n + gamma a_{n+1})
//! ```
//!
//! and the HHT-weighted equation of motion, written with accelerations
//! (the system returns `M^-1 f`):
//!
//! ```text
//! R(a_{n+1}) = a_{n+1} - (1 + alpha) A(t_{n+1}, q1, v1) + alpha A(t_n, q_n, v_n) = 0
//! ```
//!
//! `alpha in [-1/3, 0]`, `gamma = 1/2 - alpha`, `beta = (1 - alpha)^2 / 4` by
//! default: second order, unconditionally stable for linear problems,
//! spectral radius at infinity `rho_inf = (1 + alpha) / (1 - alpha)` (1 for
//! alpha = 0, i.e. Newmark average acceleration / trapezoidal rule; 0.5 for
//! alpha = -1/3). For a constant mass matrix this is exactly HHT; for a
//! configuration-dependent one it is HHT applied to `M^-1 f`.
//!
//! Newton: `J = I - (1 + alpha) (beta h^2 dA/dq + gamma h dA/dv)`, evaluated
//! (finite differences by default, see
//! [`crate::SecondOrderSystem::acceleration_jacobian`]) at the predictor of each
//! step and again whenever the increment contracts by less than a factor 10
//! (modified Newton that falls back to full Newton near contact kinks).
//! Convergence: `|da|_inf <= newton_tol * S` with the acceleration scale
//! `S = max(|a_{n+1}|, |a_n|, |A_n|, |q_{n+1}| / (beta h^2), |v_{n+1}| / (gamma h))_inf`,
//! i.e. the last increment changes accelerations, positions and velocities
//! only at the relative level `newton_tol` (robust at static equilibrium,
//! where the net acceleration vanishes but the forces do not).

use crate::error::StepFailure;
use crate::jacobian::{lu_factor, lu_solve, FdJacobian};
use crate::scheme::HhtAlphaConfig;
use crate::stats::Stats;
use crate::stepper::FixedStepScheme;
use crate::system::SecondOrderSystem;
use nalgebra::DMatrix;

/// HHT-alpha work buffers and the algorithmic acceleration carried between steps.
#[derive(Debug, Clone)]
pub struct HhtAlpha {
    alpha: f64,
    gamma: f64,
    beta: f64,
    tol: f64,
    max_iter: usize,
    a_alg: Vec<f64>,
    f_prev: Vec<f64>,
    valid: bool,
    a1: Vec<f64>,
    q1: Vec<f64>,
    v1: Vec<f64>,
    f1: Vec<f64>,
    rhs: Vec<f64>,
    jq: DMatrix<f64>,
    jv: DMatrix<f64>,
    newton: DMatrix<f64>,
    piv: Vec<usize>,
    fd: FdJacobian,
}

impl HhtAlpha {
    /// Buffers for an `n`-DOF system with the given (validated) config.
    pub fn new(config: &HhtAlphaConfig, n: usize) -> Self {
        Self {
            alpha: config.alpha,
            gamma: config.gamma_value(),
            beta: config.beta_value(),
            tol: config.newton_tol,
            max_iter: config.max_newton_iter,
            a_alg: vec![0.0; n],
            f_prev: vec![0.0; n],
            valid: false,
            a1: vec![0.0; n],
            q1: vec![0.0; n],
            v1: vec![0.0; n],
            f1: vec![0.0; n],
            rhs: vec![0.0; n],
            jq: DMatrix::zeros(n, n),
            jv: DMatrix::zeros(n, n),
            newton: DMatrix::zeros(n, n),
            piv: vec![0; n],
            fd: FdJacobian::new(n),
        }
    }

    /// Replaces the finite-difference work (e.g. to set typical scales).
    pub fn with_fd_jacobian(mut self, fd: FdJacobian) -> Self {
        self.fd = fd;
        self
    }

    /// The algorithmic acceleration `a_n` carried by the scheme.
    pub fn algorithmic_acceleration(&self) -> &[f64] {
        &self.a_alg
    }

    fn predict(&mut self, h: f64, q: &[f64], v: &[f64]) {
        let (b, g) = (self.beta, self.gamma);
        for i in 0..q.len() {
            self.q1[i] = q[i] + h * v[i] + h * h * ((0.5 - b) * self.a_alg[i] + b * self.a1[i]);
            self.v1[i] = v[i] + h * ((1.0 - g) * self.a_alg[i] + g * self.a1[i]);
        }
    }

    fn factor<S: SecondOrderSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t1: f64,
        h: f64,
        stats: &mut Stats,
    ) -> Result<(), StepFailure> {
        let evals = system.acceleration_jacobian(
            t1,
            &self.q1,
            &self.v1,
            &self.f1,
            &mut self.fd,
            &mut self.jq,
            &mut self.jv,
        );
        stats.rhs_evals += evals;
        stats.jacobian_evals += 1;
        let n = self.a1.len();
        let cq = (1.0 + self.alpha) * self.beta * h * h;
        let cv = (1.0 + self.alpha) * self.gamma * h;
        for j in 0..n {
            for i in 0..n {
                let d = if i == j { 1.0 } else { 0.0 };
                self.newton[(i, j)] = d - cq * self.jq[(i, j)] - cv * self.jv[(i, j)];
            }
        }
        stats.lu_factorizations += 1;
        if lu_factor(&mut self.newton, &mut self.piv) {
            Ok(())
        } else {
            Err(StepFailure::SingularMatrix)
        }
    }
}

impl FixedStepScheme for HhtAlpha {
    fn step<S: SecondOrderSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t: f64,
        h: f64,
        q: &mut [f64],
        v: &mut [f64],
        stats: &mut Stats,
    ) -> Result<(), StepFailure> {
        let n = q.len();
        if !self.valid {
            system.acceleration(t, q, v, &mut self.f_prev);
            stats.rhs_evals += 1;
            self.a_alg.copy_from_slice(&self.f_prev);
            self.valid = true;
        }
        let t1 = t + h;
        let alpha = self.alpha;
        // Predictor: constant algorithmic acceleration.
        self.a1.copy_from_slice(&self.a_alg);
        // Position / velocity magnitudes expressed as accelerations.
        let q_to_a = 1.0 / (self.beta * h * h);
        let v_to_a = 1.0 / (self.gamma * h);
        let mut prev_inc = f64::INFINITY;
        let mut need_jacobian = true;
        let mut converged = false;
        let mut last_inc = f64::NAN;
        for iter in 0..self.max_iter {
            self.predict(h, q, v);
            system.acceleration(t1, &self.q1, &self.v1, &mut self.f1);
            stats.rhs_evals += 1;
            stats.newton_iterations += 1;
            if need_jacobian {
                self.factor(system, t1, h, stats)?;
                need_jacobian = false;
            }
            for i in 0..n {
                self.rhs[i] = -(self.a1[i] - (1.0 + alpha) * self.f1[i] + alpha * self.f_prev[i]);
            }
            lu_solve(&self.newton, &self.piv, &mut self.rhs);
            let mut inc = 0.0f64;
            let mut amax = 0.0f64;
            let mut finite = true;
            for i in 0..n {
                self.a1[i] += self.rhs[i];
                finite &= self.a1[i].is_finite();
                inc = inc.max(self.rhs[i].abs());
                amax = amax
                    .max(self.a1[i].abs())
                    .max(self.a_alg[i].abs())
                    .max(self.f_prev[i].abs())
                    .max(self.q1[i].abs() * q_to_a)
                    .max(self.v1[i].abs() * v_to_a);
            }
            if !finite {
                // Non-finite iterate: hand the state to the divergence check.
                break;
            }
            let scaled = if amax > 0.0 { inc / amax } else { inc };
            last_inc = scaled;
            if scaled <= self.tol {
                converged = true;
                break;
            }
            // Slow (linear) contraction: the Jacobian is stale, refresh it.
            if iter > 0 && scaled > 0.1 * prev_inc {
                need_jacobian = true;
            }
            prev_inc = scaled;
        }
        self.predict(h, q, v);
        let finite = self.a1.iter().all(|x| x.is_finite());
        if !converged && finite {
            return Err(StepFailure::NewtonNotConverged {
                iterations: self.max_iter,
                increment: last_inc,
            });
        }
        q.copy_from_slice(&self.q1);
        v.copy_from_slice(&self.v1);
        // A(t1, q1, v1) from the converged HHT equation, saving one evaluation.
        for i in 0..n {
            self.f_prev[i] = (self.a1[i] + alpha * self.f_prev[i]) / (1.0 + alpha);
        }
        self.a_alg.copy_from_slice(&self.a1);
        Ok(())
    }

    fn reset(&mut self) {
        self.valid = false;
    }
}
