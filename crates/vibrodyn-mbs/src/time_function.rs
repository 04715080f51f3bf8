//! Functions of time with their first two derivatives, for prescribed motion and drives.

/// A scalar function of time `f(t)` with exact derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeFunction {
    /// `f = value`.
    Constant {
        /// The value.
        value: f64,
    },
    /// `f = initial + rate t` (e.g. a rotor at constant speed).
    Linear {
        /// Value at t = 0.
        initial: f64,
        /// Rate of change per second.
        rate: f64,
    },
    /// `f = offset + amplitude sin(omega t + phase)`.
    Harmonic {
        /// Mean value.
        offset: f64,
        /// Amplitude.
        amplitude: f64,
        /// Circular frequency, rad/s.
        omega: f64,
        /// Phase, rad.
        phase: f64,
    },
    /// Rises linearly from `from` to `to` between `t_start` and `t_end`, constant outside (a
    /// frequency-inverter ramp, for instance). Its derivative jumps at the ends.
    Ramp {
        /// Value before `t_start`.
        from: f64,
        /// Value after `t_end`.
        to: f64,
        /// Start of the ramp, s.
        t_start: f64,
        /// End of the ramp, s (> t_start).
        t_end: f64,
    },
}

impl TimeFunction {
    /// `(f, f', f'')` at `t`.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        match *self {
            TimeFunction::Constant { value } => (value, 0.0, 0.0),
            TimeFunction::Linear { initial, rate } => (initial + rate * t, rate, 0.0),
            TimeFunction::Harmonic {
                offset,
                amplitude,
                omega,
                phase,
            } => {
                let (s, c) = (omega * t + phase).sin_cos();
                (
                    offset + amplitude * s,
                    amplitude * omega * c,
                    -amplitude * omega * omega * s,
                )
            }
            TimeFunction::Ramp {
                from,
                to,
                t_start,
                t_end,
            } => {
                if t <= t_start {
                    (from, 0.0, 0.0)
                } else if t >= t_end {
                    (to, 0.0, 0.0)
                } else {
                    let rate = (to - from) / (t_end - t_start);
                    (from + rate * (t - t_start), rate, 0.0)
                }
            }
        }
    }

    /// The value at `t`.
    pub fn value(&self, t: f64) -> f64 {
        self.eval(t).0
    }
}
