//! The induction motor's static characteristic (Kloss's formula, the paper's eq. 10) acting on a
//! rotor coordinate, with a synchronous speed that may change in time (frequency inverter).

use super::{Eval, ForceElement, Resolver};
use crate::{ModelError, TimeFunction};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

/// A synchronous speed commanded while the model runs: the set point of a frequency inverter.
///
/// The model is compiled once and never changes; this handle is its one input from outside. It
/// holds a rate-limited ramp `w(t)`: from the value at the time of the last command towards the
/// commanded target at a fixed rate, constant afterwards (a [`TimeFunction::Ramp`]), so the motor
/// sees a continuous synchronous speed even when the command is changed between integration
/// chunks. Clones share the same command (every motor of one inverter holds a clone). Write it
/// only between integration chunks, from the thread that integrates: the ramp's four numbers are
/// stored separately, so a write during a right-hand-side evaluation on another thread could be
/// read half-old, half-new.
#[derive(Debug, Clone)]
pub struct SpeedCommand {
    /// `from, to, t_start, t_end` of the current ramp (f64 bits).
    ramp: Arc<[AtomicU64; 4]>,
}

impl SpeedCommand {
    /// A command holding `initial_rad_s` from the start.
    pub fn new(initial_rad_s: f64) -> Self {
        let bits = |x: f64| AtomicU64::new(x.to_bits());
        SpeedCommand {
            ramp: Arc::new([
                bits(initial_rad_s),
                bits(initial_rad_s),
                bits(0.0),
                bits(0.0),
            ]),
        }
    }

    fn part(&self, i: usize) -> f64 {
        f64::from_bits(self.ramp[i].load(Ordering::Relaxed))
    }

    /// The current ramp as a time function.
    pub fn function(&self) -> TimeFunction {
        let (from, to, t_start, t_end) = (self.part(0), self.part(1), self.part(2), self.part(3));
        if t_end > t_start {
            TimeFunction::Ramp {
                from,
                to,
                t_start,
                t_end,
            }
        } else {
            TimeFunction::Constant { value: to }
        }
    }

    /// The commanded synchronous speed at `t`, rad/s.
    pub fn value(&self, t: f64) -> f64 {
        self.function().value(t)
    }

    /// The value the ramp ends at, rad/s.
    pub fn target(&self) -> f64 {
        self.part(1)
    }

    /// From time `t_now` on, move from the current value towards `target_rad_s` at
    /// `rate_rad_s2` (> 0, rad/s per s), then hold it. A non-positive or non-finite rate, or a
    /// non-finite target, is ignored (the command keeps its ramp); the caller validates its
    /// limits.
    pub fn ramp_to(&self, t_now: f64, target_rad_s: f64, rate_rad_s2: f64) {
        if !(target_rad_s.is_finite() && rate_rad_s2.is_finite() && rate_rad_s2 > 0.0) {
            return;
        }
        let from = self.value(t_now);
        let t_end = t_now + (target_rad_s - from).abs() / rate_rad_s2;
        for (i, x) in [from, target_rad_s, t_now, t_end].into_iter().enumerate() {
            self.ramp[i].store(x.to_bits(), Ordering::Relaxed);
        }
    }
}

/// How the stall (breakdown) speed follows the synchronous speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StallSpeed {
    /// A fixed stall speed `w_ut`, rad/s (the paper's `w_ut = 15.9 * 2 pi`).
    Fixed(f64),
    /// A fixed slip speed at stall `w_ss - w_ut`, rad/s: the behaviour of a motor fed at constant
    /// V/f by an inverter, whose characteristic shifts with the synchronous speed.
    SlipSpeed(f64),
}

/// `T = 2 T_ut (w_ss - w) (w_ss - w_ut) / ((w_ss - w_ut)^2 + (w_ss - w)^2)` on coordinate `w = q'`.
#[derive(Debug, Clone)]
pub struct KlossMotor {
    name: String,
    coordinate: String,
    index: usize,
    stall_torque_n_m: f64,
    synchronous_rad_s: TimeFunction,
    stall: StallSpeed,
    command: Option<SpeedCommand>,
}

impl KlossMotor {
    /// A motor driving coordinate `coordinate` (its speed is the rotor speed in the motor's sense).
    pub fn new(
        name: &str,
        coordinate: &str,
        stall_torque_n_m: f64,
        synchronous_rad_s: TimeFunction,
        stall: StallSpeed,
    ) -> Self {
        KlossMotor {
            name: name.to_string(),
            coordinate: coordinate.to_string(),
            index: 0,
            stall_torque_n_m,
            synchronous_rad_s,
            stall,
            command: None,
        }
    }

    /// The same motor with its synchronous speed taken from `command` (a frequency inverter's
    /// set point) instead of its time function.
    pub fn with_command(mut self, command: SpeedCommand) -> Self {
        self.command = Some(command);
        self
    }

    /// Synchronous speed and stall speed at time `t`, rad/s.
    pub fn speeds(&self, t: f64) -> (f64, f64) {
        let w_ss = match &self.command {
            Some(c) => c.value(t),
            None => self.synchronous_rad_s.value(t),
        };
        let w_ut = match self.stall {
            StallSpeed::Fixed(w) => w,
            StallSpeed::SlipSpeed(d) => w_ss - d,
        };
        (w_ss, w_ut)
    }

    /// Torque (N m) at rotor speed `w` and time `t`.
    pub fn torque(&self, t: f64, w: f64) -> f64 {
        let (w_ss, w_ut) = self.speeds(t);
        let (sk, s) = (w_ss - w_ut, w_ss - w);
        2.0 * self.stall_torque_n_m * s * sk / (sk * sk + s * s)
    }

    /// The steady rotor speed (rad/s) at which the motor delivers `load_n_m` on the stable branch
    /// of the characteristic at time `t`; None when the load exceeds the stall torque.
    pub fn speed_for_load(&self, t: f64, load_n_m: f64) -> Option<f64> {
        let (w_ss, w_ut) = self.speeds(t);
        let sk = w_ss - w_ut;
        if load_n_m == 0.0 {
            return Some(w_ss);
        }
        let b = self.stall_torque_n_m / load_n_m;
        if b.abs() < 1.0 {
            return None;
        }
        // T_L = 2 T_k s sk / (s^2 + sk^2)  =>  s = sk (b - sqrt(b^2 - 1)) on the stable branch.
        let s = sk * (b - b.signum() * (b * b - 1.0).sqrt());
        Some(w_ss - s)
    }
}

impl ForceElement for KlossMotor {
    fn name(&self) -> &str {
        &self.name
    }

    fn bind(&mut self, r: &Resolver) -> Result<(), ModelError> {
        self.index = r.coordinate(&self.coordinate, "motor", &self.name)?;
        let bad = |key: &str, rule: String| ModelError::Invalid {
            key: format!("motor[{}].{key}", self.name),
            rule,
        };
        if !(self.stall_torque_n_m.is_finite() && self.stall_torque_n_m > 0.0) {
            return Err(bad(
                "stall_torque_n_m",
                format!(
                    "must be positive and finite (got {})",
                    self.stall_torque_n_m
                ),
            ));
        }
        let (w_ss, w_ut) = self.speeds(0.0);
        if !(w_ss.is_finite() && w_ut.is_finite() && w_ss > w_ut) {
            return Err(bad(
                "stall_speed_rad_s",
                format!("the stall speed ({w_ut}) must be below the synchronous speed ({w_ss})"),
            ));
        }
        Ok(())
    }

    fn add_force(&self, e: &Eval, out: &mut [f64]) {
        out[self.index] += self.torque(e.t, e.v[self.index]);
    }

    fn nonconservative_power(&self, e: &Eval) -> f64 {
        let w = e.v[self.index];
        self.torque(e.t, w) * w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_command_ramps_at_its_rate_and_holds() {
        let c = SpeedCommand::new(100.0);
        assert_eq!(c.value(5.0), 100.0);
        c.ramp_to(1.0, 104.0, 2.0);
        assert_eq!(c.value(1.0), 100.0);
        assert!((c.value(2.0) - 102.0).abs() < 1e-12);
        assert_eq!(c.value(3.0), 104.0);
        assert_eq!(c.value(50.0), 104.0);
        // A new command mid-ramp starts from where the ramp is: continuous.
        c.ramp_to(2.0, 101.0, 4.0);
        assert!((c.value(2.0) - 102.0).abs() < 1e-12);
        assert!((c.value(2.125) - 101.5).abs() < 1e-12);
        assert_eq!(c.value(3.0), 101.0);
        // Bad rates are ignored.
        c.ramp_to(3.0, 200.0, 0.0);
        c.ramp_to(3.0, f64::NAN, 1.0);
        assert_eq!(c.value(10.0), 101.0);
    }

    #[test]
    fn a_commanded_motor_follows_its_command_with_constant_slip_at_stall() {
        let c = SpeedCommand::new(106.0);
        let m = KlossMotor::new(
            "m",
            "r.phi",
            50.0,
            TimeFunction::Constant { value: 1.0 },
            StallSpeed::SlipSpeed(6.0),
        )
        .with_command(c.clone());
        assert_eq!(m.speeds(0.0), (106.0, 100.0));
        c.ramp_to(0.0, 110.0, 1.0);
        assert_eq!(m.speeds(10.0), (110.0, 104.0));
        // Stall torque at the stall speed, whatever the synchronous speed.
        assert!((m.torque(10.0, 104.0) - 50.0).abs() < 1e-12);
    }
}
