//! The fixed-step scheme trait: one step of size `h` on `(q, v)` in place.

use crate::error::StepFailure;
use crate::stats::Stats;
use crate::system::SecondOrderSystem;

/// A one-step method with a fixed step, advancing `(q, v)` from `t` to `t + h`.
///
/// Implementors own their work buffers (created once for a dimension) and
/// must not allocate in [`step`](Self::step). They count their acceleration
/// evaluations in `stats.rhs_evals` (the driver counts steps).
pub trait FixedStepScheme {
    /// Advances `(q, v)` in place from `t` to `t + h`.
    fn step<S: SecondOrderSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t: f64,
        h: f64,
        q: &mut [f64],
        v: &mut [f64],
        stats: &mut Stats,
    ) -> Result<(), StepFailure>;

    /// Forgets cached data (e.g. the acceleration reused by FSAL schemes);
    /// called by the driver at the start of every run.
    fn reset(&mut self) {}
}

/// Implements [`FixedStepScheme`] for a scheme that steps the first-order view: it has a
/// `y: Vec<f64>` buffer of length `2 n` and a method
/// `step_first_order(&mut self, system: &mut impl FirstOrderSystem, t, h, y: &mut [f64], stats)`.
macro_rules! fixed_step_on_first_order_view {
    ($scheme:ty) => {
        impl $crate::stepper::FixedStepScheme for $scheme {
            fn step<S: $crate::system::SecondOrderSystem + ?Sized>(
                &mut self,
                system: &mut S,
                t: f64,
                h: f64,
                q: &mut [f64],
                v: &mut [f64],
                stats: &mut $crate::stats::Stats,
            ) -> Result<(), $crate::error::StepFailure> {
                let n = q.len();
                let mut y = std::mem::take(&mut self.y);
                y[..n].copy_from_slice(q);
                y[n..].copy_from_slice(v);
                self.step_first_order(
                    &mut $crate::first_order::FirstOrderView::new(system),
                    t,
                    h,
                    &mut y,
                    stats,
                );
                q.copy_from_slice(&y[..n]);
                v.copy_from_slice(&y[n..]);
                self.y = y;
                Ok(())
            }
        }
    };
}
pub(crate) use fixed_step_on_first_order_view;
