//! Event functions `g(t, q, v)` and root location of their sign changes.
//!
//! dopri5 locates roots on its dense output with the Illinois (modified
//! regula falsi) method to `event_time_tol_s`; fixed-step schemes detect the
//! sign change between two step ends and report a secant estimate, i.e. to
//! within one step.

/// Which sign changes of `g` count as events.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Direction {
    /// `g` goes from negative to non-negative.
    Rising,
    /// `g` goes from positive to non-positive.
    Falling,
    /// Either.
    #[default]
    Both,
}

/// A set of scalar event functions `g_i(t, q, v)`; an event is a sign change.
pub trait EventFunction {
    /// Number of event functions.
    fn count(&self) -> usize;
    /// Writes `g_i(t, q, v)` for all `i` into `g_out`.
    fn evaluate(&mut self, t: f64, q: &[f64], v: &[f64], g_out: &mut [f64]);
    /// Which crossings of `g_i` are reported (default both).
    fn direction(&self, i: usize) -> Direction {
        let _ = i;
        Direction::Both
    }
}

/// A single event function from a closure.
pub struct ScalarEvent<F> {
    /// The function `g(t, q, v)`.
    pub g: F,
    /// Which crossings count.
    pub direction: Direction,
}

impl<F: FnMut(f64, &[f64], &[f64]) -> f64> ScalarEvent<F> {
    /// Wraps `g` with the given direction.
    pub fn new(direction: Direction, g: F) -> Self {
        Self { g, direction }
    }
}

impl<F: FnMut(f64, &[f64], &[f64]) -> f64> EventFunction for ScalarEvent<F> {
    fn count(&self) -> usize {
        1
    }
    fn evaluate(&mut self, t: f64, q: &[f64], v: &[f64], g_out: &mut [f64]) {
        g_out[0] = (self.g)(t, q, v);
    }
    fn direction(&self, _i: usize) -> Direction {
        self.direction
    }
}

/// A detected event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event {
    /// Index of the event function.
    pub index: usize,
    /// Event time: located root (dopri5) or secant estimate (fixed step).
    pub time_s: f64,
    /// `true` if `g` went from negative to non-negative.
    pub rising: bool,
    /// Start and end of the step in which the crossing occurred.
    pub step_bracket: (f64, f64),
    /// `true` if located on the dense output to `event_time_tol_s`; `false`
    /// if only detected within the step (state given is the step end).
    pub located: bool,
}

/// Whether the change `g0 -> g1` is an event for direction `d`; returns `Some(rising)`.
pub(crate) fn crossing(d: Direction, g0: f64, g1: f64) -> Option<bool> {
    let rising = g0 < 0.0 && g1 >= 0.0;
    let falling = g0 > 0.0 && g1 <= 0.0;
    match d {
        Direction::Rising if rising => Some(true),
        Direction::Falling if falling => Some(false),
        Direction::Both if rising || falling => Some(rising),
        _ => None,
    }
}

/// Secant estimate of the root of a linear interpolant between `(ta, ga)` and `(tb, gb)`.
pub(crate) fn secant(ta: f64, ga: f64, tb: f64, gb: f64) -> f64 {
    if ga == gb {
        tb
    } else {
        (ta - ga * (tb - ta) / (gb - ga)).clamp(ta, tb)
    }
}

/// Illinois root finder on `[ta, tb]` with `g(ta) = ga`, `g(tb) = gb` of
/// opposite sign (or `gb == 0`). Returns a time within `tol` of the root,
/// on the side where `g` has changed sign (the right end of the bracket).
pub(crate) fn illinois(
    mut ta: f64,
    mut ga: f64,
    mut tb: f64,
    mut gb: f64,
    tol: f64,
    mut g: impl FnMut(f64) -> f64,
) -> f64 {
    let mut side = 0i8;
    for _ in 0..200 {
        if (tb - ta).abs() <= tol || gb == 0.0 {
            break;
        }
        let mut tc = ta - ga * (tb - ta) / (gb - ga);
        if !tc.is_finite() || tc <= ta.min(tb) || tc >= ta.max(tb) {
            tc = 0.5 * (ta + tb);
        }
        let gc = g(tc);
        if gc == 0.0 {
            return tc;
        }
        if (gc > 0.0) == (gb > 0.0) {
            // root in [ta, tc]
            tb = tc;
            gb = gc;
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        } else {
            ta = tc;
            ga = gc;
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        }
    }
    tb
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn illinois_finds_cubic_root() {
        let f = |t: f64| t * t * t - 2.0;
        let r = illinois(0.0, f(0.0), 2.0, f(2.0), 1e-14, f);
        assert!((r - 2f64.cbrt()).abs() < 1e-13);
    }

    #[test]
    fn crossing_respects_direction() {
        assert_eq!(crossing(Direction::Falling, 1.0, -1.0), Some(false));
        assert_eq!(crossing(Direction::Falling, -1.0, 1.0), None);
        assert_eq!(crossing(Direction::Both, -1.0, 0.0), Some(true));
        assert_eq!(crossing(Direction::Both, 0.0, 1.0), None);
    }
}
