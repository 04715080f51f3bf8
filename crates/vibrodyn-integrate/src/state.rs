//! The mechanical state (q, v) handed to and returned by the driver.

/// Positions `q` and velocities `v` of a second-order system (time is passed separately).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct State {
    /// Generalised positions.
    pub q: Vec<f64>,
    /// Generalised velocities (same length as `q`).
    pub v: Vec<f64>,
}

impl State {
    /// A state from positions and velocities.
    pub fn new(q: Vec<f64>, v: Vec<f64>) -> Self {
        Self { q, v }
    }

    /// The zero state of an `n`-DOF system.
    pub fn zeros(n: usize) -> Self {
        Self {
            q: vec![0.0; n],
            v: vec![0.0; n],
        }
    }

    /// Number of degrees of freedom (length of `q`).
    pub fn dof(&self) -> usize {
        self.q.len()
    }
}
