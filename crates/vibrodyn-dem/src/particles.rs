//! Particle properties: radius, mass and moment of inertia, from a radius list and a mass model.

use crate::error::{positive, DemError};

/// How mass and moment of inertia follow from the radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MassModel {
    /// Disc (cylinder of `thickness_m`): `m = ρ π r² t`, `I = ½ m r²`.
    Disc {
        /// Material density \[kg/m³\].
        density_kg_m3: f64,
        /// Disc thickness \[m\].
        thickness_m: f64,
    },
    /// Sphere whose centre is confined to the plane (LAMMPS `dimension 2`, `atom_style sphere`):
    /// `m = ρ 4/3 π r³`, `I = 2/5 m r²`.
    Sphere {
        /// Material density \[kg/m³\].
        density_kg_m3: f64,
    },
}

impl MassModel {
    /// Mass \[kg\] of a particle of radius `r_m`.
    pub fn mass_kg(&self, r_m: f64) -> f64 {
        match *self {
            Self::Disc {
                density_kg_m3,
                thickness_m,
            } => density_kg_m3 * std::f64::consts::PI * r_m * r_m * thickness_m,
            // Same operation order as LAMMPS' atom_vec_sphere: 4π/3 r³ ρ.
            Self::Sphere { density_kg_m3 } => {
                4.0 * std::f64::consts::PI / 3.0 * r_m * r_m * r_m * density_kg_m3
            }
        }
    }

    /// Moment of inertia \[kg·m²\] about the axis normal to the plane.
    pub fn inertia_kg_m2(&self, r_m: f64) -> f64 {
        let m = self.mass_kg(r_m);
        match self {
            Self::Disc { .. } => 0.5 * m * r_m * r_m,
            Self::Sphere { .. } => 0.4 * m * r_m * r_m,
        }
    }

    fn validate(&self) -> Result<(), DemError> {
        match *self {
            Self::Disc {
                density_kg_m3,
                thickness_m,
            } => {
                positive("mass_model.disc.density_kg_m3", density_kg_m3)?;
                positive("mass_model.disc.thickness_m", thickness_m)
            }
            Self::Sphere { density_kg_m3 } => {
                positive("mass_model.sphere.density_kg_m3", density_kg_m3)
            }
        }
    }
}

/// Radii, masses and moments of inertia of all particles (structure of arrays).
#[derive(Debug, Clone, PartialEq)]
pub struct Particles {
    /// Radii \[m\].
    pub radius_m: Vec<f64>,
    /// Masses \[kg\].
    pub mass_kg: Vec<f64>,
    /// Moments of inertia about the plane normal \[kg·m²\].
    pub inertia_kg_m2: Vec<f64>,
}

impl Particles {
    /// Particles of the given radii under `model`.
    pub fn from_radii(radius_m: Vec<f64>, model: MassModel) -> Result<Self, DemError> {
        model.validate()?;
        let mass_kg = radius_m.iter().map(|&r| model.mass_kg(r)).collect();
        let inertia_kg_m2 = radius_m.iter().map(|&r| model.inertia_kg_m2(r)).collect();
        Self::from_parts(radius_m, mass_kg, inertia_kg_m2)
    }

    /// Particles with explicit properties (all positive and finite, equal lengths).
    pub fn from_parts(
        radius_m: Vec<f64>,
        mass_kg: Vec<f64>,
        inertia_kg_m2: Vec<f64>,
    ) -> Result<Self, DemError> {
        if radius_m.is_empty() {
            return Err(DemError::config(
                "particles",
                "at least one particle is needed",
            ));
        }
        if mass_kg.len() != radius_m.len() || inertia_kg_m2.len() != radius_m.len() {
            return Err(DemError::config(
                "particles",
                format!(
                    "radius/mass/inertia lengths differ: {}/{}/{}",
                    radius_m.len(),
                    mass_kg.len(),
                    inertia_kg_m2.len()
                ),
            ));
        }
        for i in 0..radius_m.len() {
            positive("particles.radius_m", radius_m[i])?;
            positive("particles.mass_kg", mass_kg[i])?;
            positive("particles.inertia_kg_m2", inertia_kg_m2[i])?;
        }
        Ok(Self {
            radius_m,
            mass_kg,
            inertia_kg_m2,
        })
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.radius_m.len()
    }

    /// Always false (construction rejects an empty set); here for the `len` convention.
    pub fn is_empty(&self) -> bool {
        self.radius_m.is_empty()
    }

    /// Largest radius \[m\].
    pub fn max_radius_m(&self) -> f64 {
        self.radius_m.iter().fold(0.0, |a, &b| a.max(b))
    }

    /// Total mass \[kg\].
    pub fn total_mass_kg(&self) -> f64 {
        self.mass_kg.iter().sum()
    }
}
