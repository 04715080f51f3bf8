//! Accelerated settling: the machine's slow suspension modes damped while a run settles.
//!
//! A vibratory machine stands on soft springs: its frame bounces and sways on them at a few Hz,
//! far below the excitation, and with the springs' damping tuned to the excitation
//! (`b = psi k / (2 pi w)`) these modes are almost undamped in the time domain. A transient in
//! them lives for minutes, and two measuring windows can agree while the state still drifts.
//!
//! While a run settles, [`Settling`] adds to the machine's accelerations, for every slow mode `j`
//! of the linearized machine (feeds as added mass; natural frequency `0 < w_j <= w / 4`),
//!
//! ```text
//! a += -phi_j c_j (eta_j(t) - eta_j(t - T)) / T,    eta_j = phi_j^T M q / (phi_j^T M phi_j),
//! ```
//!
//! with `T` the excitation period and `c_j = 2 zeta w_j`, `zeta = 0.6`: a modal damper on the mean
//! rate of the mode over the last period. A motion of period `T` has zero mean rate over a period,
//! so the term vanishes on every periodic steady state: it takes the slow motion out without
//! changing the state the run converges to. It is switched off before the windows that count,
//! and the engine then checks that the slow motion stays out (docs/steady-state.md).
//!
//! The delay `T` limits the damper to slow modes: for the delay equation
//! `eta'' + c (eta(t) - eta(t-T)) / T + w_j^2 eta = 0`, `zeta = 0.6` decays every mode with
//! `w_j T <= pi / 2` (`w_j <= w / 4`) by more than 1e3 in three seconds at the paper's
//! 104 rad/s (from the suspension's 4.8 rad/s up; the decay rate is about `zeta w_j`),
//! and a mode near `w / 2` would be driven unstable, so faster modes are left alone.

use std::collections::VecDeque;
use vibrodyn_build::{BuildError, CompiledMachine};
use vibrodyn_integrate::{FdJacobian, SecondOrderSystem};
use vibrodyn_mbs::FedMachine;

/// Damping ratio of the settling damper on each slow mode.
const SETTLING_DAMPING_RATIO: f64 = 0.6;
/// Slow modes are those at or below this fraction of the excitation frequency.
const SLOW_FRACTION: f64 = 0.25;

/// One slow mode of the machine on the coordinates of the nonlinear machine.
#[derive(Debug, Clone, PartialEq)]
pub struct SlowMode {
    /// Natural frequency, rad/s.
    pub frequency_rad_s: f64,
    /// `(machine coordinate, phi entry)`: the shape.
    shape: Vec<(usize, f64)>,
    /// `(machine coordinate, (M phi)_i / (phi^T M phi))`: the modal projection.
    projection: Vec<(usize, f64)>,
    /// Damping rate `c_j = 2 zeta w_j`, 1/s.
    rate_per_s: f64,
}

impl SlowMode {
    /// The modal coordinate of the machine coordinates `q`.
    fn coordinate(&self, q: &[f64]) -> f64 {
        self.projection.iter().map(|&(i, w)| w * q[i]).sum()
    }
}

/// The slow modes of a machine at an excitation frequency.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SlowModes {
    /// The modes, ascending in frequency.
    pub modes: Vec<SlowMode>,
}

impl SlowModes {
    /// The modes of `machine`'s linearization (feeds as added mass) with natural frequency in
    /// `(0, w / 4]` at the excitation frequency `omega_rad_s`, on the nonlinear machine's
    /// coordinates (a coordinate of the linear model that the machine does not have, such as a
    /// lumped feed's sliding, is left out of the projection).
    pub fn of(machine: &CompiledMachine, omega_rad_s: f64) -> Result<Self, BuildError> {
        let linearized = machine.linearize()?;
        let linear = &linearized.linearization.linear;
        let Some(modes) = linear.modes() else {
            return Ok(SlowModes::default());
        };
        let model = machine.model();
        let coordinate: Vec<Option<usize>> = linearized
            .linearization
            .kept
            .iter()
            .map(|&k| model.coordinate_index(&linearized.names[k]))
            .collect();
        let slow = modes
            .into_iter()
            .filter(|m| {
                m.frequency_rad_s > 1e-6 && m.frequency_rad_s <= SLOW_FRACTION * omega_rad_s
            })
            .filter_map(|m| {
                let phi = nalgebra::DVector::from_vec(m.shape.clone());
                let m_phi = &linear.mass * &phi;
                let modal_mass = phi.dot(&m_phi);
                if !(modal_mass.is_finite() && modal_mass > 0.0) {
                    return None;
                }
                let pairs = |values: &[f64]| -> Vec<(usize, f64)> {
                    coordinate
                        .iter()
                        .zip(values)
                        .filter_map(|(c, &x)| c.map(|i| (i, x)))
                        .filter(|&(_, x)| x != 0.0)
                        .collect()
                };
                let projection: Vec<f64> = m_phi.iter().map(|x| x / modal_mass).collect();
                Some(SlowMode {
                    frequency_rad_s: m.frequency_rad_s,
                    shape: pairs(&m.shape),
                    projection: pairs(&projection),
                    rate_per_s: 2.0 * SETTLING_DAMPING_RATIO * m.frequency_rad_s,
                })
            })
            .collect();
        Ok(SlowModes { modes: slow })
    }
}

/// A fed machine with the settling damper of its slow modes (see the module notes): the
/// system the steady-state engine integrates.
#[derive(Debug)]
pub struct Settling<'s, 'm> {
    inner: &'s mut FedMachine<'m>,
    modes: &'s SlowModes,
    period_s: f64,
    active: bool,
    /// Accepted `(t, eta_1, ..., eta_n)`, flat, oldest first.
    history: VecDeque<f64>,
}

impl<'s, 'm> Settling<'s, 'm> {
    /// `inner` with the damper of `modes` at the excitation period `period_s`, on if `active`.
    pub fn new(
        inner: &'s mut FedMachine<'m>,
        modes: &'s SlowModes,
        period_s: f64,
        active: bool,
    ) -> Self {
        Settling {
            inner,
            modes,
            period_s,
            active: active && !modes.modes.is_empty(),
            history: VecDeque::new(),
        }
    }

    /// True while the damper acts.
    pub fn is_active(&self) -> bool {
        self.active
    }

    /// Switches the damper off (for good: the windows that count are plain).
    pub fn switch_off(&mut self) {
        self.active = false;
        self.history.clear();
    }

    /// Sets the excitation period the mean rates are taken over, s.
    pub fn set_period(&mut self, period_s: f64) {
        if period_s.is_finite() && period_s > 0.0 {
            self.period_s = period_s;
        }
    }

    /// The machine integrated.
    pub fn machine(&mut self) -> &mut FedMachine<'m> {
        self.inner
    }

    fn stride(&self) -> usize {
        1 + self.modes.modes.len()
    }

    /// Modal coordinate `j` at time `t` from the accepted history.
    fn past(&self, j: usize, t: f64) -> Option<(f64, f64)> {
        interpolate(&self.history, self.stride(), j, t)
    }
}

/// Entry `j` of a flat history of `(t, x_1, ..., x_n)` records (`stride = n + 1`, oldest first)
/// at time `t`: `(t, x_j(t))` linear between the records around `t`, the oldest record if `t` is
/// before it, the newest if after.
fn interpolate(history: &VecDeque<f64>, stride: usize, j: usize, t: f64) -> Option<(f64, f64)> {
    let n = history.len() / stride;
    if n == 0 {
        return None;
    }
    let at = |k: usize| (history[k * stride], history[k * stride + 1 + j]);
    if t <= at(0).0 {
        return Some(at(0));
    }
    let (mut lo, mut hi) = (0usize, n - 1);
    if at(hi).0 <= t {
        return Some(at(hi));
    }
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if at(mid).0 <= t {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let ((ta, ea), (tb, eb)) = (at(lo), at(hi));
    let f = (t - ta) / (tb - ta);
    Some((t, ea + f * (eb - ea)))
}

impl SecondOrderSystem for Settling<'_, '_> {
    fn dof(&self) -> usize {
        self.inner.dof()
    }

    fn acceleration(&mut self, t: f64, q: &[f64], v: &[f64], a_out: &mut [f64]) {
        self.inner.acceleration(t, q, v, a_out);
        if !self.active {
            return;
        }
        let period = self.period_s;
        for (j, mode) in self.modes.modes.iter().enumerate() {
            let Some((t_past, eta_past)) = self.past(j, t - period) else {
                continue;
            };
            // Before a whole period has been seen, the mean rate over what has been.
            let span = t - t_past;
            if span < 0.5 * period {
                continue;
            }
            let rate = (mode.coordinate(q) - eta_past) / span.max(period);
            let push = mode.rate_per_s * rate;
            for &(i, phi) in &mode.shape {
                a_out[i] -= phi * push;
            }
        }
    }

    fn coordinate_name(&self, i: usize) -> Option<String> {
        self.inner.coordinate_name(i)
    }

    fn position_scale(&self, i: usize) -> Option<f64> {
        self.inner.position_scale(i)
    }

    fn velocity_scale(&self, i: usize) -> Option<f64> {
        self.inner.velocity_scale(i)
    }

    fn check_state(&self, t: f64, q: &[f64], v: &[f64]) -> Result<(), String> {
        self.inner.check_state(t, q, v)
    }

    fn splits_rate_forces(&self) -> Result<(), String> {
        self.inner.splits_rate_forces()
    }

    fn set_rate_forces(&mut self, included: bool) {
        self.inner.set_rate_forces(included);
    }

    fn relax_rate_forces(
        &mut self,
        t: f64,
        q: &[f64],
        v: &mut [f64],
        h: f64,
        closes_step: bool,
    ) -> Result<(), String> {
        self.inner.relax_rate_forces(t, q, v, h, closes_step)
    }

    fn forget_rate_estimate(&mut self) {
        self.inner.forget_rate_estimate();
    }

    fn fastest_period_without_rate_forces(&self) -> Option<f64> {
        self.inner.fastest_period_without_rate_forces()
    }

    fn begin_step(&mut self, t: f64, h: f64) {
        self.inner.begin_step(t, h);
    }

    fn accept_step(&mut self, t: f64, q: &[f64], v: &[f64]) {
        self.inner.accept_step(t, q, v);
        if !self.active {
            return;
        }
        self.history.push_back(t);
        for mode in &self.modes.modes {
            self.history.push_back(mode.coordinate(q));
        }
        // Keep a little more than one period.
        let s = self.stride();
        while self.history.len() >= 2 * s && self.history[s] < t - 1.5 * self.period_s {
            self.history.drain(..s);
        }
    }

    fn fastest_period(&self) -> Option<f64> {
        self.inner.fastest_period()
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
        // The damper's delayed term is left out of the Jacobian (it only slows the settling
        // of implicit schemes' Newton iterations a little).
        self.inner
            .acceleration_jacobian(t, q, v, a, work, da_dq, da_dv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The history answers with linear interpolation between accepted states.
    #[test]
    fn the_past_is_interpolated_between_accepted_states() {
        let history: VecDeque<f64> = [0.0, 1.0, 1.0, 3.0].into_iter().collect();
        assert_eq!(interpolate(&history, 2, 0, 0.5), Some((0.5, 2.0)));
        assert_eq!(interpolate(&history, 2, 0, -1.0), Some((0.0, 1.0)));
        assert_eq!(interpolate(&history, 2, 0, 2.0), Some((1.0, 3.0)));
        assert_eq!(interpolate(&VecDeque::new(), 2, 0, 2.0), None);
    }

    /// The delay equation of one damped mode, `eta'' + c (eta(t) - eta(t - T)) / T + w_j^2 eta
    /// = 0`, stepped with a small fixed step: the largest |eta| over the last 0.2 s of `t_end`
    /// from a unit displacement.
    fn delayed_decay(w_j: f64, omega: f64, t_end: f64) -> f64 {
        let period = 2.0 * std::f64::consts::PI / omega;
        let h = period / 400.0;
        let c = 2.0 * SETTLING_DAMPING_RATIO * w_j;
        let lag = 400;
        let mut eta = vec![1.0f64];
        let mut v = 0.0;
        let steps = (t_end / h) as usize;
        let mut late: f64 = 0.0;
        for n in 0..steps {
            let now = eta[n];
            let past = if n >= lag { eta[n - lag] } else { 1.0 };
            v += h * (-c * (now - past) / period - w_j * w_j * now);
            eta.push(now + h * v);
            if (n as f64) * h > t_end - 0.2 {
                late = late.max(eta[n + 1].abs());
            }
        }
        late
    }

    /// The damper's delay limits it to slow modes: at 104 rad/s the suspension's modes (4.8 and
    /// 19 rad/s) and a mode at a quarter of the excitation lose three orders of magnitude in
    /// three seconds, and a mode at half the excitation is driven unstable (why faster modes are
    /// left alone).
    #[test]
    fn the_delayed_damper_settles_modes_up_to_a_quarter_of_the_excitation() {
        let omega = 104.0;
        for w_j in [4.8, 19.0, SLOW_FRACTION * omega] {
            let left = delayed_decay(w_j, omega, 3.0);
            assert!(left < 1e-3, "w_j = {w_j}: {left} left after 3 s");
        }
        assert!(delayed_decay(0.5 * omega, omega, 2.0) > 1.0);
    }
}
