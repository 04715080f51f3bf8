//! RKC: the damped Runge–Kutta–Chebyshev scheme of order 2 (Sommeijer, Shampine and Verwer
//! 1998), fixed step, `s >= 2` stages (one evaluation each).
//!
//! Its stability region stretches along the negative real axis to about `-0.65 s^2` (damping
//! `eps = 2/13`; `s = 2` is Heun's method, `-2`), against RK4's `-2.79` for four evaluations: for
//! systems whose fastest modes are strongly damped (regularised friction, rate-switched contact
//! laws) it takes RK4's step with fewer evaluations. It is only second order and its region is
//! thin along the imaginary axis, so the oscillatory modes must be well resolved (`w h` small).
//!
//! With `w0 = 1 + eps/s^2`, Chebyshev polynomials `T_j` and
//! `b_j = T_j''(w0) / T_j'(w0)^2` (`b_0 = b_1 = b_2`), `w1 = T_s'(w0) / T_s''(w0)`:
//!
//! ```text
//! Y0 = y,  Y1 = Y0 + mu~_1 h F0,                                  mu~_1 = b_1 w1
//! Yj = (1 - mu_j - nu_j) Y0 + mu_j Y(j-1) + nu_j Y(j-2) + mu~_j h F(j-1) + gamma~_j h F0
//!      mu_j = 2 b_j w0 / b_(j-1),  nu_j = -b_j / b_(j-2),  mu~_j = 2 b_j w1 / b_(j-1),
//!      gamma~_j = -(1 - b_(j-1) T_(j-1)(w0)) mu~_j,               j = 2 .. s
//! y1 = Ys,  F_j = f(t + c_j h, Y_j)
//! ```

use crate::first_order::FirstOrderSystem;
use crate::stats::Stats;

/// The damping parameter `eps` of the stability polynomial.
pub const DAMPING: f64 = 2.0 / 13.0;

/// Coefficients of one stage `j >= 2`.
#[derive(Debug, Clone, Copy)]
struct StageCoefficients {
    mu: f64,
    nu: f64,
    mu_tilde: f64,
    gamma_tilde: f64,
    c: f64,
}

/// RKC work buffers and coefficients for `s` stages.
#[derive(Debug, Clone)]
pub struct Rkc {
    mu_tilde_1: f64,
    c1: f64,
    stages: Vec<StageCoefficients>,
    y: Vec<f64>,
    y0: Vec<f64>,
    y_prev: Vec<f64>,
    y_prev2: Vec<f64>,
    y_next: Vec<f64>,
    f0: Vec<f64>,
    f: Vec<f64>,
}

impl Rkc {
    /// `stages >= 2` stages for a second-order system of `dof` coordinates.
    pub fn new(stages: usize, dof: usize) -> Self {
        let s = stages.max(2);
        let w0 = 1.0 + DAMPING / (s * s) as f64;
        // T_j, T_j', T_j'' at w0.
        let (mut t, mut dt, mut ddt) = (vec![0.0; s + 1], vec![0.0; s + 1], vec![0.0; s + 1]);
        t[0] = 1.0;
        t[1] = w0;
        dt[1] = 1.0;
        for j in 2..=s {
            t[j] = 2.0 * w0 * t[j - 1] - t[j - 2];
            dt[j] = 2.0 * t[j - 1] + 2.0 * w0 * dt[j - 1] - dt[j - 2];
            ddt[j] = 4.0 * dt[j - 1] + 2.0 * w0 * ddt[j - 1] - ddt[j - 2];
        }
        let w1 = dt[s] / ddt[s];
        let mut b = vec![0.0; s + 1];
        for j in 2..=s {
            b[j] = ddt[j] / (dt[j] * dt[j]);
        }
        b[0] = b[2];
        b[1] = b[2];
        let a = |j: usize| 1.0 - b[j] * t[j];
        let mu_tilde_1 = b[1] * w1;
        let (mut c_prev2, mut c_prev) = (0.0, mu_tilde_1);
        let mut stages = Vec::with_capacity(s - 1);
        for j in 2..=s {
            let mu = 2.0 * b[j] * w0 / b[j - 1];
            let nu = -b[j] / b[j - 2];
            let mu_tilde = 2.0 * b[j] * w1 / b[j - 1];
            let gamma_tilde = -a(j - 1) * mu_tilde;
            let c = mu * c_prev + nu * c_prev2 + mu_tilde + gamma_tilde;
            stages.push(StageCoefficients {
                mu,
                nu,
                mu_tilde,
                gamma_tilde,
                c,
            });
            c_prev2 = c_prev;
            c_prev = c;
        }
        let n = 2 * dof;
        Rkc {
            mu_tilde_1,
            c1: mu_tilde_1,
            stages,
            y: vec![0.0; n],
            y0: vec![0.0; n],
            y_prev: vec![0.0; n],
            y_prev2: vec![0.0; n],
            y_next: vec![0.0; n],
            f0: vec![0.0; n],
            f: vec![0.0; n],
        }
    }

    /// Number of stages (evaluations per step).
    pub fn stages(&self) -> usize {
        self.stages.len() + 1
    }

    /// The amplification factor `R(z)` of one step on `y' = lambda y`, `z = lambda h` (for
    /// stability checks).
    pub fn amplification(&self, z: f64) -> f64 {
        let (mut y2, mut y1) = (1.0, 1.0 + self.mu_tilde_1 * z);
        for st in &self.stages {
            let y = (1.0 - st.mu - st.nu)
                + st.mu * y1
                + st.nu * y2
                + st.mu_tilde * z * y1
                + st.gamma_tilde * z;
            y2 = y1;
            y1 = y;
        }
        y1
    }

    /// One step of any first-order system, `y` updated in place.
    pub fn step_first_order<F: FirstOrderSystem + ?Sized>(
        &mut self,
        system: &mut F,
        t: f64,
        h: f64,
        y: &mut [f64],
        stats: &mut Stats,
    ) {
        let n = y.len();
        self.y0.copy_from_slice(y);
        system.rhs(t, &self.y0, &mut self.f0);
        for i in 0..n {
            self.y_prev2[i] = self.y0[i];
            self.y_prev[i] = self.y0[i] + self.mu_tilde_1 * h * self.f0[i];
        }
        let mut c_prev = self.c1;
        for k in 0..self.stages.len() {
            let st = self.stages[k];
            system.rhs(t + c_prev * h, &self.y_prev, &mut self.f);
            let w0 = 1.0 - st.mu - st.nu;
            for i in 0..n {
                self.y_next[i] = w0 * self.y0[i]
                    + st.mu * self.y_prev[i]
                    + st.nu * self.y_prev2[i]
                    + h * (st.mu_tilde * self.f[i] + st.gamma_tilde * self.f0[i]);
            }
            std::mem::swap(&mut self.y_prev2, &mut self.y_prev);
            std::mem::swap(&mut self.y_prev, &mut self.y_next);
            c_prev = st.c;
        }
        y.copy_from_slice(&self.y_prev);
        stats.rhs_evals += self.stages() as u64;
    }
}

crate::stepper::fixed_step_on_first_order_view!(Rkc);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_stages_are_heun_and_three_reach_further_along_the_real_axis() {
        let heun = Rkc::new(2, 1);
        for z in [-0.5f64, -1.0, -1.9] {
            let r = heun.amplification(z);
            assert!((r - (1.0 + z + 0.5 * z * z)).abs() < 1e-12, "z {z}: {r}");
        }
        let three = Rkc::new(3, 1);
        // Order 2: R(z) = 1 + z + z^2/2 + O(z^3).
        let z = 1e-3;
        assert!((three.amplification(z) - (1.0 + z + 0.5 * z * z)).abs() < 1e-9);
        // Stable to -6.18 with eps = 2/13 (about -0.69 s^2; RK4: -2.79).
        let edge = (1..=800)
            .map(|k| -0.01 * k as f64)
            .take_while(|&z| three.amplification(z).abs() <= 1.0)
            .last()
            .unwrap();
        assert!((edge + 6.18).abs() < 0.02, "stability edge {edge}");
        // The stage times end at the step's end.
        assert!((three.stages.last().unwrap().c - 1.0).abs() < 1e-12);
    }
}
