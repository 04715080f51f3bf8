//! A rapier bed filled on a lattice and settled on the trough at rest.

use vibrodyn_dem::Particles;
use vibrodyn_feed::HostState;

use crate::error::RapierError;
use crate::spec::RapierBedSpec;
use crate::world::RapierWorld;

/// A settled rapier bed: its particles and their state in the host frame.
#[derive(Debug, Clone, PartialEq)]
pub struct RapierBed {
    /// What it was made from.
    pub spec: RapierBedSpec,
    /// Radii, masses, moments of inertia.
    pub particles: Particles,
    /// Host-frame positions `(x, y, theta)`, packed.
    pub q_local: Vec<f64>,
    /// Host-frame velocities, packed (relative to the trough).
    pub v_local: Vec<f64>,
    /// Mean force of the bed on the resting trough over the last tenth of the settling, N.
    pub settled_force_n: [f64; 2],
}

/// The host at rest at the origin.
pub(crate) fn rest() -> HostState {
    HostState::default()
}

impl RapierBed {
    /// Fills the trough with the lattice of `spec.fill` and lets rapier settle it for
    /// `spec.settle_s` on the trough at rest.
    pub fn fill_and_settle(spec: &RapierBedSpec) -> Result<Self, RapierError> {
        spec.validate()?;
        let filled = spec.fill.generate()?;
        let mut world = RapierWorld::new(spec, &filled.particles, &filled.q, &filled.v, &rest());
        let steps = (spec.settle_s / spec.time_step_s).ceil() as usize;
        let tail = (steps / 10).max(1);
        let mut force = [0.0; 2];
        for k in 0..steps {
            let load = world.step(&rest());
            if k + tail >= steps {
                force[0] += load.force_n[0] / tail as f64;
                force[1] += load.force_n[1] / tail as f64;
            }
        }
        let (q_local, v_local) = world.local_state(&rest());
        Ok(RapierBed {
            spec: spec.clone(),
            particles: filled.particles,
            q_local,
            v_local,
            settled_force_n: force,
        })
    }

    /// Number of balls.
    pub fn len(&self) -> usize {
        self.particles.len()
    }

    /// `true` without balls.
    pub fn is_empty(&self) -> bool {
        self.particles.is_empty()
    }

    /// Total mass, kg.
    pub fn mass_kg(&self) -> f64 {
        self.particles.total_mass_kg()
    }

    /// A rapier world of this bed with the trough at `host`.
    pub fn world_at(&self, host: &HostState) -> RapierWorld {
        RapierWorld::new(
            &self.spec,
            &self.particles,
            &self.q_local,
            &self.v_local,
            host,
        )
    }
}
