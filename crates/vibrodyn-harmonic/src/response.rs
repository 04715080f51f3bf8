//! The steady state at one frequency: coordinate phasors and forces passed to the ground.

use num_complex::Complex64;

/// The force one grounded element passes to the foundation, as a phasor per plane axis.
#[derive(Debug, Clone, PartialEq)]
pub struct GroundForce {
    /// Element name.
    pub name: String,
    /// Force phasors `(F_x, F_y)` in N: `F(t) = Re(F e^{i w t})`.
    pub phasor_n: [Complex64; 2],
}

impl GroundForce {
    /// Peak magnitude of the force over a period, in N.
    pub fn amplitude_n(&self) -> f64 {
        peak_magnitude(self.phasor_n)
    }
}

/// Peak over a period of `|Re(F e^{i w t})|` for a planar phasor `F = a + i b`: the major
/// semi-axis of the force ellipse,
/// `sqrt((|a|^2 + |b|^2) / 2 + sqrt(((|a|^2 - |b|^2) / 2)^2 + (a . b)^2))`.
/// For a rectilinear force it is simply the modulus of the phasor.
pub fn peak_magnitude(f: [Complex64; 2]) -> f64 {
    let a2 = f[0].re * f[0].re + f[1].re * f[1].re;
    let b2 = f[0].im * f[0].im + f[1].im * f[1].im;
    let ab = f[0].re * f[0].im + f[1].re * f[1].im;
    let half_diff = 0.5 * (a2 - b2);
    (0.5 * (a2 + b2) + (half_diff * half_diff + ab * ab).sqrt()).sqrt()
}

/// The steady-state response at one circular frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicResponse {
    /// Circular frequency in rad/s.
    pub omega_rad_s: f64,
    /// Coordinate phasors `X` (m for translations): `x(t) = Re(X e^{i w t})`.
    pub displacement: Vec<Complex64>,
    /// Force passed to the ground by each grounded element, in model order.
    pub ground_forces: Vec<GroundForce>,
    /// Phasor sum of the ground forces, `(F_x, F_y)` in N.
    pub foundation_force_n: [Complex64; 2],
}

impl HarmonicResponse {
    /// Amplitude of coordinate `i` (m for translations).
    pub fn amplitude_m(&self, i: usize) -> f64 {
        self.displacement[i].norm()
    }

    /// Phase of coordinate `i` in rad, relative to `cos(w t)`, in (-pi, pi].
    pub fn phase_rad(&self, i: usize) -> f64 {
        self.displacement[i].arg()
    }

    /// Peak magnitude over a period of the total force on the foundation, in N.
    pub fn foundation_force_amplitude_n(&self) -> f64 {
        peak_magnitude(self.foundation_force_n)
    }
}
