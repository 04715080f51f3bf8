//! The frequency inverter: a rate-limited, bounded set point for the motors' synchronous speed.

use vibrodyn_mbs::elements::SpeedCommand;

/// The inverter's limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InverterLimits {
    /// Lowest supply frequency, rad/s (above the suspension's resonances).
    pub min_rad_s: f64,
    /// Highest supply frequency, rad/s.
    pub max_rad_s: f64,
    /// Largest rate of change of the supply frequency, rad/s per s.
    pub rate_rad_s2: f64,
    /// Stall guard: the set point is not raised while the measured slip (supply minus rotor
    /// speed) exceeds this fraction of the motors' slip at stall.
    pub max_slip_fraction: f64,
}

/// A frequency inverter feeding the motors that hold clones of its [`SpeedCommand`].
#[derive(Debug, Clone)]
pub struct Inverter {
    command: SpeedCommand,
    limits: InverterLimits,
    stall_slip_rad_s: f64,
    guard_trips: usize,
}

impl Inverter {
    /// An inverter driving `command`, for motors whose slip at stall is `stall_slip_rad_s`.
    pub fn new(command: SpeedCommand, limits: InverterLimits, stall_slip_rad_s: f64) -> Self {
        Inverter {
            command,
            limits,
            stall_slip_rad_s,
            guard_trips: 0,
        }
    }

    /// The limits.
    pub fn limits(&self) -> &InverterLimits {
        &self.limits
    }

    /// The set point at `t`, rad/s.
    pub fn supply_rad_s(&self, t: f64) -> f64 {
        self.command.value(t)
    }

    /// How many times the stall guard held the set point.
    pub fn guard_trips(&self) -> usize {
        self.guard_trips
    }

    /// From `t` on, move towards `target_rad_s` within the limits, at the rate limit; with a
    /// measured slip above the guard, a rise is refused (the set point holds). Returns the
    /// target actually applied.
    pub fn command(&mut self, t: f64, target_rad_s: f64, measured_slip_rad_s: f64) -> f64 {
        let l = &self.limits;
        let now = self.command.value(t);
        let mut target = if target_rad_s.is_finite() {
            target_rad_s.clamp(l.min_rad_s, l.max_rad_s)
        } else {
            now
        };
        if target > now && measured_slip_rad_s > l.max_slip_fraction * self.stall_slip_rad_s {
            target = now;
            self.guard_trips += 1;
        }
        self.command.ramp_to(t, target, l.rate_rad_s2);
        target
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inverter() -> (Inverter, SpeedCommand) {
        let c = SpeedCommand::new(105.0);
        let limits = InverterLimits {
            min_rad_s: 100.0,
            max_rad_s: 110.0,
            rate_rad_s2: 2.0,
            max_slip_fraction: 0.5,
        };
        (Inverter::new(c.clone(), limits, 6.0), c)
    }

    #[test]
    fn the_set_point_stays_within_the_limits_and_moves_at_the_rate() {
        let (mut inv, c) = inverter();
        assert_eq!(inv.command(0.0, 50.0, 0.2), 100.0);
        assert!((c.value(1.0) - 103.0).abs() < 1e-12, "rate limited");
        assert_eq!(c.value(2.5), 100.0);
        assert_eq!(c.value(100.0), 100.0, "never below the minimum");
        assert_eq!(inv.command(3.0, 1e6, 0.2), 110.0);
        assert!((c.value(4.0) - 102.0).abs() < 1e-12);
        assert_eq!(c.value(1e3), 110.0, "never above the maximum");
        assert_eq!(inv.command(1e3, f64::NAN, 0.2), 110.0, "a NaN target holds");
    }

    #[test]
    fn the_stall_guard_refuses_a_rise_but_allows_a_fall() {
        let (mut inv, c) = inverter();
        assert_eq!(inv.command(0.0, 108.0, 3.5), 105.0);
        assert_eq!(c.value(10.0), 105.0);
        assert_eq!(inv.guard_trips(), 1);
        assert_eq!(inv.command(10.0, 102.0, 3.5), 102.0);
        assert_eq!(c.value(20.0), 102.0);
        assert_eq!(inv.command(20.0, 108.0, 2.9), 108.0);
    }
}
