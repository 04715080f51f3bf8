//! Strang splitting of a system's stiff rate-dependent forces from the rest (`split_rk4`).
//!
//! A step of length `h` is `R(h/2) E(h) R(h/2)`: `R` is the system's own implicit integration
//! of its stiff rate-dependent forces with positions frozen
//! ([`SecondOrderSystem::relax_rate_forces`]), `E` a classic RK4 step of everything else
//! ([`SecondOrderSystem::set_rate_forces`] off). Symmetric composition of two sub-flows each
//! solved to second order or better, the scheme is of order 2, with RK4's stability for the
//! non-stiff part and the implicit solve's for the stiff one: its step is bounded by the
//! elastic contacts and the machine, not by the regularisations of friction and of a
//! rate-switched contact law. Cost per step: four evaluations plus two relaxations.

use crate::error::StepFailure;
use crate::rk4::Rk4;
use crate::stats::Stats;
use crate::stepper::FixedStepScheme;
use crate::system::SecondOrderSystem;

/// `split_rk4` work buffers for a system of `n` coordinates.
#[derive(Debug, Clone)]
pub struct SplitRk4 {
    rk4: Rk4,
    /// True until the first step of a run.
    fresh: bool,
}

impl SplitRk4 {
    /// Buffers for `dof` coordinates.
    pub fn new(dof: usize) -> Self {
        Self {
            rk4: Rk4::new(2 * dof),
            fresh: true,
        }
    }
}

impl FixedStepScheme for SplitRk4 {
    fn step<S: SecondOrderSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t: f64,
        h: f64,
        q: &mut [f64],
        v: &mut [f64],
        stats: &mut Stats,
    ) -> Result<(), StepFailure> {
        let half = 0.5 * h;
        if self.fresh {
            system.forget_rate_estimate();
            self.fresh = false;
        }
        system
            .relax_rate_forces(t, q, v, half, false)
            .map_err(StepFailure::Relaxation)?;
        system.set_rate_forces(false);
        let explicit = self.rk4.step(system, t, h, q, v, stats);
        system.set_rate_forces(true);
        explicit?;
        system
            .relax_rate_forces(t + h, q, v, half, true)
            .map_err(StepFailure::Relaxation)
    }

    fn reset(&mut self) {
        self.fresh = true;
    }
}
