//! The induction motor's static characteristic (Kloss's formula, the paper's eq. 10) acting on a
//! rotor coordinate, with a synchronous speed that may change in time (frequency inverter).

use super::{Eval, ForceElement, Resolver};
use crate::{ModelError, TimeFunction};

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
        }
    }

    /// Synchronous speed and stall speed at time `t`, rad/s.
    pub fn speeds(&self, t: f64) -> (f64, f64) {
        let w_ss = self.synchronous_rad_s.value(t);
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
