//! Mechanical energy and power, for energy and work–energy balance checks on any machine.

use crate::{Dynamics, Model};

/// Energies (J) and non-conservative power (W) at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyReport {
    /// Kinetic energy `sum_b (m |v|^2 + I w^2) / 2`, J.
    pub kinetic_j: f64,
    /// Gravity potential `-sum_b m g . r`, J.
    pub gravity_j: f64,
    /// Potential energy stored in the elements, J.
    pub elements_j: f64,
    /// Power of the elements' non-conservative parts (dampers, drag, motors, prescribed forces), W.
    pub nonconservative_power_w: f64,
}

impl EnergyReport {
    /// Kinetic plus potential energy, J.
    pub fn mechanical_j(&self) -> f64 {
        self.kinetic_j + self.gravity_j + self.elements_j
    }
}

impl Dynamics {
    /// Energies and non-conservative power at `(t, q, v)`.
    pub fn energy(&mut self, model: &Model, t: f64, q: &[f64], v: &[f64]) -> EnergyReport {
        self.update(model, t, q, v);
        let g = model.gravity;
        let (mut kinetic_j, mut gravity_j) = (0.0, 0.0);
        for (b, k) in model.bodies.iter().zip(&self.kinematics().bodies) {
            kinetic_j += 0.5 * b.mass_kg * (k.v[0] * k.v[0] + k.v[1] * k.v[1])
                + 0.5 * b.inertia_kg_m2 * k.omega * k.omega;
            gravity_j -= b.mass_kg * (g[0] * k.r[0] + g[1] * k.r[1]);
        }
        let e = self.eval(model, t, q, v);
        let elements_j = model
            .elements
            .iter()
            .map(|el| el.potential_energy(&e))
            .sum();
        let nonconservative_power_w = model
            .elements
            .iter()
            .map(|el| el.nonconservative_power(&e))
            .sum();
        EnergyReport {
            kinetic_j,
            gravity_j,
            elements_j,
            nonconservative_power_w,
        }
    }
}
