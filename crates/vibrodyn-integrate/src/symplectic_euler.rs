//! Semi-implicit (symplectic) Euler: kick, then drift with the new velocity.
//!
//! `v1 = v + h a(t, q, v)`, `q1 = q + h v1`. Order 1, 1 evaluation per step,
//! symplectic for `a = a(q)` (bounded energy error, no drift). Velocity-
//! dependent forces are evaluated at the old velocity (explicit in `v`).

use crate::error::StepFailure;
use crate::stats::Stats;
use crate::stepper::FixedStepScheme;
use crate::system::SecondOrderSystem;

/// Symplectic Euler work buffer.
#[derive(Debug, Clone)]
pub struct SymplecticEuler {
    a: Vec<f64>,
}

impl SymplecticEuler {
    /// Buffers for an `n`-DOF system.
    pub fn new(n: usize) -> Self {
        Self { a: vec![0.0; n] }
    }
}

impl FixedStepScheme for SymplecticEuler {
    fn step<S: SecondOrderSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t: f64,
        h: f64,
        q: &mut [f64],
        v: &mut [f64],
        stats: &mut Stats,
    ) -> Result<(), StepFailure> {
        system.acceleration(t, q, v, &mut self.a);
        stats.rhs_evals += 1;
        for i in 0..q.len() {
            v[i] += h * self.a[i];
            q[i] += h * v[i];
        }
        Ok(())
    }
}
