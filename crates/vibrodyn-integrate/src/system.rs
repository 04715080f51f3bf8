//! The second-order mechanical system trait that machines and feeds implement.

use crate::jacobian::FdJacobian;
use nalgebra::DMatrix;

/// A mechanical system in second-order form `q'' = a(t, q, v)`, `v = q'`.
///
/// The system solves its own mass matrix: [`acceleration`](Self::acceleration)
/// returns `M(q)^-1 f(t, q, v)`. Everything else is an optional hook with a
/// sensible default.
pub trait SecondOrderSystem {
    /// Number of generalised coordinates `n` (`q` and `v` both have length `n`).
    fn dof(&self) -> usize;

    /// Writes the acceleration `a = M^-1 f(t, q, v)` into `a_out` (length `n`).
    /// Must not allocate in hot loops; must be deterministic for given inputs.
    fn acceleration(&mut self, t: f64, q: &[f64], v: &[f64], a_out: &mut [f64]);

    /// Human-readable name of coordinate `i`, used in error messages
    /// (default `q[i]`). Only called on error paths.
    fn coordinate_name(&self, i: usize) -> Option<String> {
        let _ = i;
        None
    }

    /// Divergence limit for `|q_i|` (default: `divergence_factor * (|q_i(t0)| + 1)`).
    fn position_scale(&self, i: usize) -> Option<f64> {
        let _ = i;
        None
    }

    /// Divergence limit for `|v_i|` (default: `divergence_factor * (|v_i(t0)| + 1)`).
    fn velocity_scale(&self, i: usize) -> Option<f64> {
        let _ = i;
        None
    }

    /// System-specific state check run after every accepted step; return
    /// `Err(reason)` to stop the run with [`crate::IntegrationError::InvalidState`].
    fn check_state(&self, t: f64, q: &[f64], v: &[f64]) -> Result<(), String> {
        let _ = (t, q, v);
        Ok(())
    }

    /// Called before every step attempt with its start time `t` and length `h`, s (fixed-step
    /// schemes: every step, the last of a run possibly shorter; adaptive schemes: every trial,
    /// accepted or not), for systems whose state advances with the step taken, such as
    /// tangential contact springs that slip by `h` times the slip rate. Default: nothing.
    fn begin_step(&mut self, t: f64, h: f64) {
        let _ = (t, h);
    }

    /// Called once after every accepted step, with the accepted time and state
    /// (after the divergence and [`check_state`](Self::check_state) checks
    /// passed; never for rejected attempts or stages), for systems with history
    /// such as tangential contact springs. Default: nothing.
    fn accept_step(&mut self, t: f64, q: &[f64], v: &[f64]) {
        let _ = (t, q, v);
    }

    /// Whether the system splits off its stiff rate-dependent forces for the splitting scheme
    /// `split_rk4` ([`crate::split_rk4`]): `Ok` if [`set_rate_forces`](Self::set_rate_forces)
    /// and [`relax_rate_forces`](Self::relax_rate_forces) do so, `Err(why not)` otherwise.
    /// Default: `Err`.
    fn splits_rate_forces(&self) -> Result<(), String> {
        Err("this system offers no split of its rate-dependent forces".into())
    }

    /// Leaves the stiff rate-dependent forces out of [`acceleration`](Self::acceleration)
    /// (`false`) or puts them back (`true`, the state outside a splitting step). Default:
    /// nothing.
    fn set_rate_forces(&mut self, included: bool) {
        let _ = included;
    }

    /// Advances `v` by the stiff rate-dependent forces over `h` seconds, `q` frozen at `t` (the
    /// system solves this sub-problem itself, implicitly). A system may carry an estimate `F*`
    /// of these forces from step to step, applied in the explicit part
    /// ([`acceleration`](Self::acceleration) with the rate forces left out) and subtracted
    /// here, so that the split sums to the full force whatever `F*` is; it may change `F*` only
    /// when `closes_step` (the second relaxation of a step), so that `F*` is constant over each
    /// step. Default: nothing.
    fn relax_rate_forces(
        &mut self,
        t: f64,
        q: &[f64],
        v: &mut [f64],
        h: f64,
        closes_step: bool,
    ) -> Result<(), String> {
        let _ = (t, q, v, h, closes_step);
        Ok(())
    }

    /// Forgets the carried estimate of [`relax_rate_forces`](Self::relax_rate_forces) (called
    /// at the start of every run, so that a run does not depend on what the system did before).
    /// Default: nothing.
    fn forget_rate_estimate(&mut self) {}

    /// Shortest natural period of the system in seconds, if known (e.g.
    /// `2 pi sqrt(m_min / k_max)` for contacts). Quoted in divergence hints.
    fn fastest_period(&self) -> Option<f64> {
        None
    }

    /// The shortest period the explicit part of `split_rk4` sees: that of
    /// [`fastest_period`](Self::fastest_period) without the rates of the forces the system
    /// splits off. Quoted in that scheme's divergence hints. Default: `fastest_period`.
    fn fastest_period_without_rate_forces(&self) -> Option<f64> {
        self.fastest_period()
    }

    /// Jacobians `da/dq` and `da/dv` at `(t, q, v)`, where `a` is the
    /// acceleration already evaluated there. Returns the number of
    /// [`acceleration`](Self::acceleration) calls spent (0 for an analytic
    /// implementation). The default uses forward differences through `work`.
    #[allow(clippy::too_many_arguments)]
    fn acceleration_jacobian(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        work: &mut FdJacobian,
        da_dq: &mut DMatrix<f64>,
        da_dv: &mut DMatrix<f64>,
    ) -> u64 {
        work.compute(self, t, q, v, a, da_dq, da_dv)
    }
}
