//! `Leading`: a run's system that hands its machine to the measuring copies that follow it (a
//! window meter's, a history writer's) at every accepted step, before committing the step
//! itself. A copy then measures the accepted state as the run's own feeds would, with no
//! evaluation of its own to keep up (a particle bed's copy otherwise evaluates the whole bed once
//! more per step: with velocity Verlet, as much as the run itself).

use vibrodyn_integrate::{FdJacobian, SecondOrderSystem};
use vibrodyn_mbs::FedMachine;

use crate::settling::Settling;

/// The run (`run`) with what follows it (`follow`, told the accepted time and the run's machine
/// before each commit); every other call is passed through.
pub(crate) struct Leading<'r, 's, 'm> {
    pub(crate) run: &'r mut Settling<'s, 'm>,
    pub(crate) follow: &'r dyn Fn(f64, &FedMachine<'_>),
}

impl SecondOrderSystem for Leading<'_, '_, '_> {
    fn dof(&self) -> usize {
        self.run.dof()
    }

    fn acceleration(&mut self, t: f64, q: &[f64], v: &[f64], a_out: &mut [f64]) {
        self.run.acceleration(t, q, v, a_out);
    }

    fn coordinate_name(&self, i: usize) -> Option<String> {
        self.run.coordinate_name(i)
    }

    fn position_scale(&self, i: usize) -> Option<f64> {
        self.run.position_scale(i)
    }

    fn velocity_scale(&self, i: usize) -> Option<f64> {
        self.run.velocity_scale(i)
    }

    fn check_state(&self, t: f64, q: &[f64], v: &[f64]) -> Result<(), String> {
        self.run.check_state(t, q, v)
    }

    fn splits_rate_forces(&self) -> Result<(), String> {
        self.run.splits_rate_forces()
    }

    fn set_rate_forces(&mut self, included: bool) {
        self.run.set_rate_forces(included);
    }

    fn relax_rate_forces(
        &mut self,
        t: f64,
        q: &[f64],
        v: &mut [f64],
        h: f64,
        closes_step: bool,
    ) -> Result<(), String> {
        self.run.relax_rate_forces(t, q, v, h, closes_step)
    }

    fn forget_rate_estimate(&mut self) {
        self.run.forget_rate_estimate();
    }

    fn fastest_period_without_rate_forces(&self) -> Option<f64> {
        self.run.fastest_period_without_rate_forces()
    }

    fn begin_step(&mut self, t: f64, h: f64) {
        self.run.begin_step(t, h);
    }

    fn accept_step(&mut self, t: f64, q: &[f64], v: &[f64]) {
        (self.follow)(t, self.run.machine());
        self.run.accept_step(t, q, v);
    }

    fn fastest_period(&self) -> Option<f64> {
        self.run.fastest_period()
    }

    fn acceleration_jacobian(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        work: &mut FdJacobian,
        da_dq: &mut nalgebra::DMatrix<f64>,
        da_dv: &mut nalgebra::DMatrix<f64>,
    ) -> u64 {
        self.run
            .acceleration_jacobian(t, q, v, a, work, da_dq, da_dv)
    }
}
