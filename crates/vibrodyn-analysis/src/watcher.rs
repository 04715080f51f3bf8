//! What a steady-state run tells the code that watches it (a time-history writer, a caller's
//! closure): every accepted state, and, before the run commits each step, the run's machine, so
//! that a watcher measuring on a copy of it can take the run's feed history over instead of
//! evaluating its copy once more per step ([`crate::MeasuringCopy::follow`]).

use vibrodyn_mbs::FedMachine;

/// Watches a run step by step ([`crate::steady_state_watched`]; a closure that only observes
/// goes to [`crate::steady_state_observed`]).
pub trait StepWatcher {
    /// Called before the run commits the step ending at `t`, with the run's machine in its
    /// committed state. Default: nothing.
    fn follow(&mut self, t: f64, leader: &FedMachine<'_>) {
        let _ = (t, leader);
    }

    /// Told the accepted state `(t, q, v)`, after the run committed it.
    fn observe(&mut self, t: f64, q: &[f64], v: &[f64]);
}
