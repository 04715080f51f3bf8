//! A measuring copy of a run's machine: measured at accepted steps without changing the run, and
//! told every accepted step (with the step the integrator took) when a feed keeps a history
//! between steps, so that the copy follows the integrated feed: either it takes the run's
//! history over ([`MeasuringCopy::follow`], no evaluation) or it commits its own
//! ([`MeasuringCopy::commit`], one evaluation per step).

use vibrodyn_integrate::SecondOrderSystem;
use vibrodyn_mbs::FedMachine;

/// A copy of the machine that follows the run (see the module notes).
#[derive(Debug)]
pub struct MeasuringCopy<'m> {
    machine: FedMachine<'m>,
    follow_history: bool,
    committed_t: f64,
}

impl<'m> MeasuringCopy<'m> {
    /// The copy `machine` (a fresh [`vibrodyn_build::CompiledMachine::system`]).
    pub fn new(machine: FedMachine<'m>) -> Self {
        Self {
            follow_history: machine.keeps_history(),
            machine,
            committed_t: 0.0,
        }
    }

    /// The machine, to measure on.
    pub fn machine(&mut self) -> &mut FedMachine<'m> {
        &mut self.machine
    }

    /// Takes over the feed history of `leader` (the run itself) for the step ending at `t`, before
    /// `leader` commits that step: the copy then measures the accepted state as the run's feeds
    /// would, and [`Self::commit`] at `t` has nothing left to do. Feeds that cannot follow
    /// ([`vibrodyn_feed::FeedModel::follow`]) are left to [`Self::commit`].
    pub fn follow(&mut self, t: f64, leader: &FedMachine<'_>) {
        if self.follow_history && t > self.committed_t {
            self.machine
                .begin_step(self.committed_t, t - self.committed_t);
            if self.machine.follow(leader) {
                self.committed_t = t;
            }
        }
    }

    /// Commits the accepted state `(t, q, v)` (feeds with history only).
    pub fn commit(&mut self, t: f64, q: &[f64], v: &[f64]) {
        if self.follow_history && t > self.committed_t {
            self.machine
                .begin_step(self.committed_t, t - self.committed_t);
            self.machine.accept_step(t, q, v);
            self.committed_t = t;
        }
    }
}
