//! Work counters for work-precision benchmarks.

use serde::Serialize;

/// Counters accumulated over one integration run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (adaptive schemes only).
    pub rejected_steps: u64,
    /// Calls of [`crate::SecondOrderSystem::acceleration`] (right-hand-side
    /// evaluations), including those spent on finite-difference Jacobians.
    pub rhs_evals: u64,
    /// Jacobian evaluations (implicit schemes only).
    pub jacobian_evals: u64,
    /// LU factorisations of the Newton matrix (implicit schemes only).
    pub lu_factorizations: u64,
    /// Newton iterations (implicit schemes only).
    pub newton_iterations: u64,
    /// Events reported to the observer.
    pub events: u64,
    /// Output calls made to the observer.
    pub outputs: u64,
}
