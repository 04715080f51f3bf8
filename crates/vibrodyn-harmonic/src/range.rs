//! Frequency ranges written `start:stop:step` (rad/s).

use crate::HarmonicError;
use std::str::FromStr;

/// The largest number of points a range may hold (keeps a typo from exhausting memory).
pub const MAX_POINTS: usize = 10_000_000;

/// An inclusive range of circular frequencies `start, start + step, ..., <= stop` in rad/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OmegaRange {
    /// First frequency, rad/s (>= 0).
    pub start_rad_s: f64,
    /// Last frequency, rad/s (> start); included when it lies on the grid.
    pub stop_rad_s: f64,
    /// Spacing, rad/s (> 0).
    pub step_rad_s: f64,
}

impl OmegaRange {
    /// Checks the rules of a range; `text` labels the error.
    pub fn new(start: f64, stop: f64, step: f64, text: &str) -> Result<Self, HarmonicError> {
        let fail = |rule: String| HarmonicError::BadRange {
            text: text.to_string(),
            rule,
        };
        if !(start.is_finite() && stop.is_finite() && step.is_finite()) {
            return Err(fail("start, stop and step must be finite numbers".into()));
        }
        if start < 0.0 {
            return Err(fail(format!("start must be >= 0 rad/s (got {start})")));
        }
        if stop <= start {
            return Err(fail(format!(
                "the range is empty or inverted: stop ({stop}) must be greater than start ({start})"
            )));
        }
        if step <= 0.0 {
            return Err(fail(format!("step must be positive (got {step})")));
        }
        let count = ((stop - start) / step * (1.0 + 1e-12)).floor() + 1.0;
        if count > MAX_POINTS as f64 {
            return Err(fail(format!(
                "{count} points is more than the limit of {MAX_POINTS}; use a larger step"
            )));
        }
        Ok(OmegaRange {
            start_rad_s: start,
            stop_rad_s: stop,
            step_rad_s: step,
        })
    }

    /// The frequencies of the range (the end point is included when it lies on the grid, up to
    /// rounding).
    pub fn points(&self) -> Vec<f64> {
        let span = self.stop_rad_s - self.start_rad_s;
        let count = (span / self.step_rad_s * (1.0 + 1e-12)).floor() as usize + 1;
        (0..count)
            .map(|i| (self.start_rad_s + i as f64 * self.step_rad_s).min(self.stop_rad_s))
            .collect()
    }
}

impl FromStr for OmegaRange {
    type Err = HarmonicError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            return Err(HarmonicError::BadRange {
                text: text.to_string(),
                rule: "expected start:stop:step in rad/s, e.g. 10:200:0.5".into(),
            });
        }
        let mut values = [0.0; 3];
        for (value, (part, what)) in values
            .iter_mut()
            .zip(parts.iter().zip(["start", "stop", "step"]))
        {
            *value = part
                .trim()
                .parse::<f64>()
                .map_err(|_| HarmonicError::BadRange {
                    text: text.to_string(),
                    rule: format!("{what} `{part}` is not a number"),
                })?;
        }
        OmegaRange::new(values[0], values[1], values[2], text)
    }
}
