//! Velocity Verlet (kick-drift-kick), with one acceleration evaluation per step.
//!
//! ```text
//! v_half = v + h/2 a_n
//! q1     = q + h v_half
//! a1     = a(t + h, q1, v_pred),   v_pred = v + h a_n  (= 2 v_half - v)
//! v1     = v_half + h/2 a1
//! ```
//!
//! `a1` is reused as `a_n` of the next step (first-same-as-last). For
//! `a = a(t, q)` the predictor is irrelevant and this is exactly the
//! symplectic, time-reversible Störmer–Verlet method (order 2). For velocity-
//! dependent forces (damping, regularised friction) the velocity at the new
//! time is not yet known; it is replaced by the explicit predictor
//! `v_pred = v + h a_n`, which is `O(h^2)` away from `v1`, so the method stays
//! second order but is only approximately symplectic. (Evaluating at `v_half`
//! instead would make it first order.)

use crate::error::StepFailure;
use crate::stats::Stats;
use crate::stepper::FixedStepScheme;
use crate::system::SecondOrderSystem;

/// Velocity Verlet work buffers and the cached acceleration.
#[derive(Debug, Clone)]
pub struct VelocityVerlet {
    a: Vec<f64>,
    v_pred: Vec<f64>,
    valid: bool,
}

impl VelocityVerlet {
    /// Buffers for an `n`-DOF system.
    pub fn new(n: usize) -> Self {
        Self {
            a: vec![0.0; n],
            v_pred: vec![0.0; n],
            valid: false,
        }
    }
}

impl FixedStepScheme for VelocityVerlet {
    fn step<S: SecondOrderSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t: f64,
        h: f64,
        q: &mut [f64],
        v: &mut [f64],
        stats: &mut Stats,
    ) -> Result<(), StepFailure> {
        if !self.valid {
            system.acceleration(t, q, v, &mut self.a);
            stats.rhs_evals += 1;
            self.valid = true;
        }
        let half = 0.5 * h;
        for i in 0..q.len() {
            self.v_pred[i] = v[i] + h * self.a[i];
            v[i] += half * self.a[i];
            q[i] += h * v[i];
        }
        system.acceleration(t + h, q, &self.v_pred, &mut self.a);
        stats.rhs_evals += 1;
        for i in 0..q.len() {
            v[i] += half * self.a[i];
        }
        Ok(())
    }

    fn reset(&mut self) {
        self.valid = false;
    }
}
