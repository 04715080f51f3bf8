//! The mutable part of a simulation: time, coordinates, velocities.

/// Time, generalized coordinates and velocities of a [`crate::Model`].
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Time, s.
    pub t: f64,
    /// Generalized coordinates (m or rad, see [`crate::CoordinateInfo`]).
    pub q: Vec<f64>,
    /// Generalized velocities (m/s or rad/s).
    pub v: Vec<f64>,
}

impl State {
    /// All coordinates and velocities zero at t = 0.
    pub fn zeros(dof: usize) -> Self {
        State {
            t: 0.0,
            q: vec![0.0; dof],
            v: vec![0.0; dof],
        }
    }
}
