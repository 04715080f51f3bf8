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
