//! The linear analyses of a compiled machine: its linearization about the static equilibrium with
//! the rotors turning, the frequency response at one frequency as the starting state of a time
//! run, and the trough's amplitude normal to its surface in that response.
//!
//! A time run of a lightly damped machine started from rest spends most of its time on the
//! transient (the bounce mode on the coil springs has a damping ratio near 0.002 in the time
//! domain); started on the linear steady state it has only the nonlinear part of the response left
//! to settle.

use crate::{BuildError, CompiledMachine};
use num_complex::Complex64;
use vibrodyn_description::CoordinateSource;
use vibrodyn_harmonic::{HarmonicResponse, HarmonicSolver};
use vibrodyn_mbs::{Dynamics, EquilibriumOptions, Frame, Linearization, Model};

/// The static equilibrium and the linearization of a machine (its feeds as added mass).
#[derive(Debug, Clone)]
pub struct Linearized {
    /// Static equilibrium, rotor angles held at 0 (the linear model's coordinates).
    pub q_eq: Vec<f64>,
    /// Drive coordinates (index, speed ratio): every rotor that owns its angle.
    pub drives: Vec<(usize, f64)>,
    /// The linearization about `q_eq` with the drives turning.
    pub linearization: Linearization,
    /// Names of the linear model's coordinates.
    pub names: Vec<String>,
}

/// The static equilibrium and the frequency response of a machine at `omega`, with its
/// own-coordinate rotors turning at `omega` (feeds as added mass).
#[derive(Debug, Clone)]
pub struct LinearStart {
    /// The linearization.
    pub linearized: Linearized,
    /// Excitation frequency, rad/s.
    pub omega_rad_s: f64,
    /// The frequency response at `omega_rad_s` (phasors of the kept coordinates).
    pub response: HarmonicResponse,
}

impl CompiledMachine {
    /// Linearizes the machine (feeds as added mass) about its static equilibrium under gravity
    /// with the rotor angles held, every rotor that owns its angle turning.
    pub fn linearize(&self) -> Result<Linearized, BuildError> {
        let model = self.linear_model_source();
        let drives: Vec<(usize, f64)> = self
            .description()
            .rotors
            .iter()
            .filter(|r| r.coordinate == CoordinateSource::Own)
            .filter_map(|r| model.coordinate_index(&format!("{}.phi", r.name)))
            .map(|i| (i, 1.0))
            .collect();
        let options = EquilibriumOptions {
            held: drives.iter().map(|d| d.0).collect(),
            ..Default::default()
        };
        let q_eq = model
            .static_equilibrium(0.0, &vec![0.0; model.dof()], &options)
            .map_err(|source| BuildError::Equilibrium {
                machine: self.name().to_string(),
                source,
            })?;
        let linearization = model.linearize(0.0, &q_eq, &drives);
        Ok(Linearized {
            q_eq,
            drives,
            linearization,
            names: model.coordinates().iter().map(|c| c.name.clone()).collect(),
        })
    }

    /// The highest undamped natural frequency of the linearized machine (feeds as added mass,
    /// rotors turning), rad/s; None when the machine cannot be linearized or has no elastic mode.
    pub fn fastest_natural_frequency_rad_s(&self) -> Option<f64> {
        let linear = self.linearize().ok()?.linearization.linear;
        let w = linear
            .natural_frequencies_rad_s()?
            .into_iter()
            .fold(0.0, f64::max);
        (w > 0.0 && w.is_finite()).then_some(w)
    }

    /// The [`LinearStart`] of the machine at `omega_rad_s`.
    pub fn linear_start(&self, omega_rad_s: f64) -> Result<LinearStart, BuildError> {
        let linearized = self.linearize()?;
        let response = HarmonicSolver::new(&linearized.linearization.linear)
            .solve(omega_rad_s)
            .map_err(|source| BuildError::Harmonic {
                machine: self.name().to_string(),
                source,
            })?;
        Ok(LinearStart {
            linearized,
            omega_rad_s,
            response,
        })
    }

    /// The trough's amplitude normal to its surface (m) in the linear steady state at `omega`
    /// (feeds as added mass): half the range of the world y of its centre over a period.
    pub fn linear_normal_amplitude(&self, omega_rad_s: f64) -> Result<f64, BuildError> {
        let start = self.linear_start(omega_rad_s)?;
        let trough = self.trough()?;
        let model = self.linear_model_source();
        let body = model
            .body_index(&self.model().bodies()[trough].name)
            .unwrap_or(trough);
        let mut dynamics = Dynamics::new(model);
        let period = 2.0 * std::f64::consts::PI / omega_rad_s;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..64 {
            let (q, v) = start.state_for(model, period * k as f64 / 64.0);
            dynamics.update(model, 0.0, &q, &v);
            let y = dynamics.kinematics().frame(Frame::Body(body)).r[1];
            lo = lo.min(y);
            hi = hi.max(y);
        }
        Ok(0.5 * (hi - lo))
    }
}

impl LinearStart {
    /// Value and rate of the coordinate called `name` at time `t` of the linear steady state
    /// (drives turning at `omega`, the rest `q_eq + Re(X e^{i w t})`); None if `name` is not a
    /// coordinate of the linear model.
    pub fn coordinate_at(&self, name: &str, t: f64) -> Option<(f64, f64)> {
        let lin = &self.linearized;
        let i = lin.names.iter().position(|n| n == name)?;
        let w = self.omega_rad_s;
        if let Some(&(_, ratio)) = lin.drives.iter().find(|d| d.0 == i) {
            return Some((lin.q_eq[i] + ratio * w * t, ratio * w));
        }
        let k = lin.linearization.kept.iter().position(|&j| j == i)?;
        let x = self.response.displacement[k] * Complex64::from_polar(1.0, w * t);
        Some((lin.q_eq[i] + x.re, (Complex64::i() * w * x).re))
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
