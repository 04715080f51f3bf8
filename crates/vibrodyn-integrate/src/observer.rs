//! Observer callbacks: outputs at fixed or natural times, and located events.

use crate::events::Event;
use std::ops::ControlFlow;

/// Receives the solution during a run. Returning `ControlFlow::Break(())`
/// stops the run early (the driver returns `Ok` with `stopped_early = true`).
pub trait Observer {
    /// Called at every output time (dense output for dopri5 when
    /// `output_interval_s` is set, natural step ends otherwise), including
    /// `t0` and the final time.
    fn output(&mut self, t: f64, q: &[f64], v: &[f64]) -> ControlFlow<()>;

    /// Called for each detected event with the state at the event (dopri5:
    /// interpolated at the located time; fixed-step schemes: the step end).
    /// On `Break` the run stops and the caller's state is that state.
    fn event(&mut self, event: &Event, q: &[f64], v: &[f64]) -> ControlFlow<()> {
        let _ = (event, q, v);
        ControlFlow::Continue(())
    }
}

impl<F> Observer for F
where
    F: FnMut(f64, &[f64], &[f64]) -> ControlFlow<()>,
{
    fn output(&mut self, t: f64, q: &[f64], v: &[f64]) -> ControlFlow<()> {
        self(t, q, v)
    }
}

/// An observer that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl Observer for NoObserver {
    fn output(&mut self, _t: f64, _q: &[f64], _v: &[f64]) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

/// An observer that records every output and event (allocates; for tests,
/// examples and post-processing).
#[derive(Debug, Clone, Default)]
pub struct Trajectory {
    /// Output times.
    pub t: Vec<f64>,
    /// Positions at the output times.
    pub q: Vec<Vec<f64>>,
    /// Velocities at the output times.
    pub v: Vec<Vec<f64>>,
    /// Events in the order reported.
    pub events: Vec<Event>,
    /// Stop the run at the first event.
    pub stop_at_event: bool,
}

impl Observer for Trajectory {
    fn output(&mut self, t: f64, q: &[f64], v: &[f64]) -> ControlFlow<()> {
        self.t.push(t);
        self.q.push(q.to_vec());
        self.v.push(v.to_vec());
        ControlFlow::Continue(())
    }

    fn event(&mut self, event: &Event, _q: &[f64], _v: &[f64]) -> ControlFlow<()> {
        self.events.push(*event);
        if self.stop_at_event {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}
