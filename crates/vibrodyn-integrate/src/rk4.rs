//! Classic fourth-order Runge–Kutta (fixed step), on the first-order view.
//!
//! `k1 = f(t, y)`, `k2 = f(t + h/2, y + h/2 k1)`, `k3 = f(t + h/2, y + h/2 k2)`,
//! `k4 = f(t + h, y + h k3)`, `y1 = y + h/6 (k1 + 2 k2 + 2 k3 + k4)`.
//! Order 4, 4 evaluations per step, not symplectic (energy drifts).

use crate::first_order::FirstOrderSystem;
use crate::stats::Stats;

/// RK4 work buffers for a first-order dimension `2 n`.
#[derive(Debug, Clone)]
pub struct Rk4 {
    y: Vec<f64>,
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
}

impl Rk4 {
    /// Buffers for a first-order system of length `dim` (use `2 * dof` for a
    /// second-order system).
    pub fn new(dim: usize) -> Self {
        Self {
            y: vec![0.0; dim],
            k1: vec![0.0; dim],
            k2: vec![0.0; dim],
            k3: vec![0.0; dim],
            k4: vec![0.0; dim],
            tmp: vec![0.0; dim],
        }
    }

    /// One RK4 step of any first-order system, `y` updated in place.
    pub fn step_first_order<F: FirstOrderSystem + ?Sized>(
        &mut self,
        system: &mut F,
        t: f64,
        h: f64,
        y: &mut [f64],
        stats: &mut Stats,
    ) {
        let half = 0.5 * h;
        system.rhs(t, y, &mut self.k1);
        for i in 0..y.len() {
            self.tmp[i] = y[i] + half * self.k1[i];
        }
        system.rhs(t + half, &self.tmp, &mut self.k2);
        for i in 0..y.len() {
            self.tmp[i] = y[i] + half * self.k2[i];
        }
        system.rhs(t + half, &self.tmp, &mut self.k3);
        for i in 0..y.len() {
            self.tmp[i] = y[i] + h * self.k3[i];
        }
        system.rhs(t + h, &self.tmp, &mut self.k4);
        let h6 = h / 6.0;
        for i in 0..y.len() {
            y[i] += h6 * (self.k1[i] + 2.0 * (self.k2[i] + self.k3[i]) + self.k4[i]);
        }
        stats.rhs_evals += 4;
    }
}

crate::stepper::fixed_step_on_first_order_view!(Rk4);
