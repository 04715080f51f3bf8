//! The linear steady state of a description at one frequency, as a starting state for time runs.
//!
//! A time run of a lightly damped machine started from rest spends most of its time on the
//! transient (the bounce mode on the coil springs has a damping ratio near 0.002 in the time
//! domain); started on the linear steady state it has only the nonlinear part of the response left
//! to settle.

use num_complex::Complex64;
use vibrodyn_description::{ExcitationFrequencyDescription, MachineDescription};
use vibrodyn_harmonic::{HarmonicResponse, HarmonicSolver};
use vibrodyn_mbs::{linearize_description, AnalysisError, Model};

/// The static equilibrium and the frequency response of a description at `omega`, with its
/// own-coordinate rotors turning at `omega` (column feeds as added mass).
#[derive(Debug)]
pub struct LinearStart {
    /// The model that was linearized (rotors own their angles, column feeds as added mass).
    pub model: Model,
    /// Static equilibrium, rotor angles held at 0.
    pub q_eq: Vec<f64>,
    /// Indices of the linearized (kept) coordinates in `model`.
    pub kept: Vec<usize>,
    /// The drive coordinates (index in `model`, speed ratio).
    pub drives: Vec<(usize, f64)>,
    /// Excitation frequency, rad/s.
    pub omega_rad_s: f64,
    /// The frequency response at `omega_rad_s` (phasors of the kept coordinates).
    pub response: HarmonicResponse,
}

/// Builds the [`LinearStart`] of `machine` at `omega_rad_s`.
pub fn linear_start(
    machine: &MachineDescription,
    omega_rad_s: f64,
) -> Result<LinearStart, AnalysisError> {
    let mut d = machine.clone();
    d.machine.excitation_frequency = Some(ExcitationFrequencyDescription::Fixed { omega_rad_s });
    let lin = linearize_description(&d)?;
    let response = HarmonicSolver::new(&lin.linearization.linear)
        .solve(omega_rad_s)
        .map_err(|e| AnalysisError::Unsupported {
            key: "frequency response".into(),
            rule: e.to_string(),
        })?;
    let (model, q_eq, drives, kept) = (lin.model, lin.q_eq, lin.drives, lin.linearization.kept);
    Ok(LinearStart {
        model,
        q_eq,
        kept,
        drives,
        omega_rad_s,
        response,
    })
}

impl LinearStart {
    /// Value and rate of the coordinate called `name` at time `t` of the linear steady state
    /// (drives turning at `omega`, the rest `q_eq + Re(X e^{i w t})`); None if `name` is not a
    /// coordinate of the linearized model.
    pub fn coordinate_at(&self, name: &str, t: f64) -> Option<(f64, f64)> {
        let i = self.model.coordinate_index(name)?;
        let w = self.omega_rad_s;
        if let Some(&(_, ratio)) = self.drives.iter().find(|d| d.0 == i) {
            return Some((self.q_eq[i] + ratio * w * t, ratio * w));
        }
        let k = self.kept.iter().position(|&j| j == i)?;
        let x = self.response.displacement[k] * Complex64::from_polar(1.0, w * t);
        Some((self.q_eq[i] + x.re, (Complex64::i() * w * x).re))
    }

    /// The state of `target` (matched by coordinate names; others left at zero) at time `t`.
    pub fn state_for(&self, target: &Model, t: f64) -> (Vec<f64>, Vec<f64>) {
        let n = target.dof();
        let (mut q, mut v) = (vec![0.0; n], vec![0.0; n]);
        for (j, c) in target.coordinates().iter().enumerate() {
            if let Some((x, xd)) = self.coordinate_at(&c.name, t) {
                q[j] = x;
                v[j] = xd;
            }
        }
        (q, v)
    }
}
