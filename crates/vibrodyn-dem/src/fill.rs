//! Filling: a bed of a given particle count or mass on a square lattice with jitter, above the
//! floor.

use crate::error::{non_negative, positive, DemError};
use crate::particles::{MassModel, Particles};
use crate::radii::RadiusDistribution;
use crate::rng::SplitMix64;

/// How many particles, and which.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FillAmount {
    /// Exactly this many particles.
    Count(usize),
    /// The fewest particles whose total mass reaches this \[kg\].
    MassKg(f64),
}

/// A lattice fill: rows of `floor((x_max − x_min)/spacing)` sites from `y_min_m` upward,
/// spacing `2 r_max (1 + gap_fraction)`; each particle sits at its site moved by a uniform
/// jitter of up to `jitter_fraction` of the free space (so particles never overlap), with a
/// random velocity of up to `speed_m_s` per component; polygons at a random angle.
#[derive(Debug, Clone, PartialEq)]
pub struct LatticeFill {
    /// Amount of material.
    pub amount: FillAmount,
    /// Radius distribution.
    pub radii: RadiusDistribution,
    /// Mass model.
    pub mass_model: MassModel,
    /// Left end of the fill region \[m\].
    pub x_min_m: f64,
    /// Right end of the fill region \[m\].
    pub x_max_m: f64,
    /// Height of the lowest particle surfaces \[m\] (bottom of the first row of sites).
    pub y_min_m: f64,
    /// Extra lattice spacing as a fraction of the largest diameter (≥ 0).
    pub gap_fraction: f64,
    /// Jitter as a fraction of the free space around a particle, in `[0, 1]`.
    pub jitter_fraction: f64,
    /// Largest initial velocity component \[m/s\].
    pub speed_m_s: f64,
    /// Seed of the jitter and velocity generator.
    pub seed: u64,
}

/// A filled bed: particles and packed state.
#[derive(Debug, Clone, PartialEq)]
pub struct Filled {
    /// Particle properties.
    pub particles: Particles,
    /// Packed positions.
    pub q: Vec<f64>,
    /// Packed velocities.
    pub v: Vec<f64>,
}

impl LatticeFill {
    /// Generate the bed.
    pub fn generate(&self) -> Result<Filled, DemError> {
        self.radii.validate()?;
        non_negative("fill.gap_fraction", self.gap_fraction)?;
        non_negative("fill.speed_m_s", self.speed_m_s)?;
        if !(0.0..=1.0).contains(&self.jitter_fraction) {
            return Err(DemError::config(
                "fill.jitter_fraction",
                format!("must be in [0, 1], got {}", self.jitter_fraction),
            ));
        }
        if !(self.x_min_m.is_finite() && self.x_max_m.is_finite() && self.y_min_m.is_finite()) {
            return Err(DemError::config("fill.region", "bounds must be finite"));
        }
        let r_max = self.radii.max_radius_m();
        let spacing = 2.0 * r_max * (1.0 + self.gap_fraction);
        let width = self.x_max_m - self.x_min_m;
        let ncol = (width / spacing).floor();
        if ncol.is_nan() || ncol < 1.0 {
            return Err(DemError::config(
                "fill.x_max_m",
                format!("region {width} m is narrower than one lattice spacing {spacing} m"),
            ));
        }
        let ncol = ncol as usize;
        let radii: Vec<f64> = match self.amount {
            FillAmount::Count(n) => {
                if n == 0 {
                    return Err(DemError::config("fill.amount", "count must be >= 1"));
                }
                self.radii.generate(n)?
            }
            FillAmount::MassKg(target) => {
                positive("fill.amount.mass_kg", target)?;
                let mut out = Vec::new();
                let mut total = 0.0;
                for r in self.radii.stream()? {
                    if total >= target {
                        break;
                    }
                    total += self.mass_model.mass_kg(r);
                    out.push(r);
                    if out.len() > 100_000_000 {
                        return Err(DemError::config(
                            "fill.amount.mass_kg",
                            "needs > 1e8 particles",
                        ));
                    }
                }
                out
            }
        };
        let particles = Particles::from_radii(radii, self.mass_model)?;
        let n = particles.len();
        let mut rng = SplitMix64::new(self.seed);
        let mut q = Vec::with_capacity(3 * n);
        let mut v = Vec::with_capacity(3 * n);
        for k in 0..n {
            let (col, row) = (k % ncol, k / ncol);
            let free = 0.5 * spacing - particles.radius_m[k];
            let jx = self.jitter_fraction * free * (2.0 * rng.next_f64() - 1.0);
            let jy = self.jitter_fraction * free * (2.0 * rng.next_f64() - 1.0);
            let x = self.x_min_m + (col as f64 + 0.5) * spacing + jx;
            let y = self.y_min_m + (row as f64 + 0.5) * spacing + jy;
            // Polygons start at a random orientation (round particles keep θ = 0, and the same
            // random sequence as before polygons existed).
            let theta = if self.mass_model.is_polygon() {
                std::f64::consts::TAU * rng.next_f64()
            } else {
                0.0
            };
            q.extend_from_slice(&[x, y, theta]);
            let vx = self.speed_m_s * (2.0 * rng.next_f64() - 1.0);
            let vy = self.speed_m_s * (2.0 * rng.next_f64() - 1.0);
            v.extend_from_slice(&[vx, vy, 0.0]);
        }
        Ok(Filled { particles, q, v })
    }
}
