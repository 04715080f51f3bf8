//! `BedParticle`: one sphere of the bed as it is handed to LAMMPS.

use vibrodyn_dem::LammpsData;

use crate::error::{finite, positive, LammpsError};

/// One particle: a sphere whose centre moves in the x–y plane (LAMMPS `atom_style sphere`
/// with `fix enforce2d`), mass `4/3 π r³ ρ`, moment of inertia `2/5 m r²`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BedParticle {
    /// Radius \[m\].
    pub radius_m: f64,
    /// Density \[kg/m³\] (of the sphere volume).
    pub density_kg_per_m3: f64,
    /// Centre position (x, y) \[m\].
    pub position_m: [f64; 2],
    /// Centre velocity (vx, vy) \[m/s\].
    pub velocity_m_s: [f64; 2],
    /// Angular velocity about z \[rad/s\] (counter-clockwise positive).
    pub angular_velocity_rad_s: f64,
}

impl BedParticle {
    /// Mass \[kg\] as LAMMPS computes it from radius and density: `4/3 π r³ ρ`.
    pub fn mass_kg(&self) -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * self.radius_m.powi(3) * self.density_kg_per_m3
    }

    /// The particles of a LAMMPS data file read by `vibrodyn_dem::LammpsData`, in its order
    /// (ascending atom id).
    pub fn from_lammps_data(data: &LammpsData) -> Vec<Self> {
        (0..data.radius_m.len())
            .map(|i| Self {
                radius_m: data.radius_m[i],
                density_kg_per_m3: data.density_kg_per_m3[i],
                position_m: [data.q[3 * i], data.q[3 * i + 1]],
                velocity_m_s: [data.v[3 * i], data.v[3 * i + 1]],
                angular_velocity_rad_s: data.v[3 * i + 2],
            })
            .collect()
    }

    /// Check the values of particle `index` (radius and density > 0, all finite).
    pub fn validate(&self, index: usize) -> Result<(), LammpsError> {
        positive(&format!("particles[{index}].radius_m"), self.radius_m)?;
        positive(
            &format!("particles[{index}].density_kg_per_m3"),
            self.density_kg_per_m3,
        )?;
        for (k, x) in self.position_m.iter().enumerate() {
            finite(&format!("particles[{index}].position_m[{k}]"), *x)?;
        }
        for (k, x) in self.velocity_m_s.iter().enumerate() {
            finite(&format!("particles[{index}].velocity_m_s[{k}]"), *x)?;
        }
        finite(
            &format!("particles[{index}].angular_velocity_rad_s"),
            self.angular_velocity_rad_s,
        )
    }
}
