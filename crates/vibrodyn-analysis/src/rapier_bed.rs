//! `model = "rapier_bed"` feeds (`vibrodyn-rapier`, behind the cargo feature `rapier`): the
//! settled bed is cached in memory for the process, under every parameter that shapes it, so a
//! sweep (and the steady-state engine's probe copy) settles each distinct bed once.

use vibrodyn_description::{MachineDescription, RapierBedDescription};
use vibrodyn_feed::FeedModel;
use vibrodyn_integrate::Scheme;

use crate::feeds::BuildFeedsError;

/// Checks that `scheme` takes a fixed step that divides the bed's `time_step_s`: rapier steps
/// when the machine has advanced by exactly that much.
pub fn check_step(i: usize, bed: &RapierBedDescription, scheme: &Scheme) -> Result<(), String> {
    let Some(step) = scheme.step_s() else {
        return Err(format!(
            "feed[{i}] `{}` (rapier_bed) steps rapier every time_step_s = {} s of machine time; \
             the adaptive scheme `{scheme}` has no fixed step: use a fixed-step scheme whose \
             step divides it (e.g. `rk4:step_s={}`)",
            bed.name, bed.time_step_s, bed.time_step_s
        ));
    };
    let ratio = bed.time_step_s / step;
    if ratio < 1.0 - 1e-9 || (ratio - ratio.round()).abs() > 1e-6 * ratio {
        return Err(format!(
            "feed[{i}] `{}` (rapier_bed): time_step_s = {} s must be a whole multiple of the \
             integrator's step {step} s (`{scheme}`)",
            bed.name, bed.time_step_s
        ));
    }
    Ok(())
}

#[cfg(feature = "rapier")]
mod enabled {
    use std::collections::HashMap;
    use std::sync::{Mutex, OnceLock};

    use vibrodyn_dem::{
        FillAmount, LatticeFill, Trough, TroughEnds, FILL_GAP_FRACTION, FILL_JITTER_FRACTION,
    };
    use vibrodyn_description::{BedEndsDescription, MachineDescription, RapierBedDescription};
    use vibrodyn_rapier::{RapierBed, RapierBedFeed, RapierBedSpec};

    use crate::feeds::{mass_model, radius_distribution, BuildFeedsError};

    /// The rapier specification of a `rapier_bed` feed.
    pub fn spec(machine: &MachineDescription, bed: &RapierBedDescription) -> RapierBedSpec {
        let [x_min_m, x_max_m] = bed.surface_extent_m;
        let ends = match bed.ends {
            BedEndsDescription::Walls { height_m } => TroughEnds::Walls { height_m },
            BedEndsDescription::Periodic => TroughEnds::Periodic,
        };
        RapierBedSpec {
            trough: Trough {
                x_min_m,
                x_max_m,
                surface_y_m: bed.surface_y_m,
                ends,
            },
            fill: LatticeFill {
                amount: FillAmount::MassKg(bed.mass_kg),
                radii: radius_distribution(&bed.radii, bed.seed),
                mass_model: mass_model(&bed.particle),
                x_min_m,
                x_max_m,
                y_min_m: bed.surface_y_m,
                gap_fraction: FILL_GAP_FRACTION,
                jitter_fraction: FILL_JITTER_FRACTION,
                speed_m_s: 0.0,
                seed: bed.seed,
            },
            gravity_m_s2: machine.machine.gravity_m_per_s2,
            time_step_s: bed.time_step_s,
            restitution: bed.restitution,
            friction_coefficient: bed.friction_coefficient,
            contact_natural_frequency_hz: bed.contact_natural_frequency_hz.unwrap_or(250.0),
            contact_damping_ratio: bed.contact_damping_ratio.unwrap_or(1.0),
            solver_iterations: bed.solver_iterations.unwrap_or(4),
            settle_s: bed.settle_s.unwrap_or(1.0),
        }
    }

    fn cache() -> &'static Mutex<HashMap<String, RapierBed>> {
        static CACHE: OnceLock<Mutex<HashMap<String, RapierBed>>> = OnceLock::new();
        CACHE.get_or_init(|| Mutex::new(HashMap::new()))
    }

    /// The settled rapier bed of `bed` (from the process cache, else filled and settled).
    pub fn settled(
        machine: &MachineDescription,
        bed: &RapierBedDescription,
    ) -> Result<RapierBed, BuildFeedsError> {
        let spec = spec(machine, bed);
        let key = format!("vibrodyn rapier bed v1\n{spec:?}\n");
        // Held while settling, so that parallel runs of a sweep settle each bed once.
        let mut cached = cache().lock().unwrap_or_else(|e| e.into_inner());
        if let Some(b) = cached.get(&key) {
            return Ok(b.clone());
        }
        let settled =
            RapierBed::fill_and_settle(&spec).map_err(|e| BuildFeedsError::RapierBed {
                feed: bed.name.clone(),
                message: e.to_string(),
            })?;
        cached.insert(key, settled.clone());
        Ok(settled)
    }

    /// The feed of a `rapier_bed` description.
    pub fn feed(
        machine: &MachineDescription,
        bed: &RapierBedDescription,
    ) -> Result<RapierBedFeed, BuildFeedsError> {
        Ok(RapierBedFeed::new(&bed.name, settled(machine, bed)?))
    }
}

#[cfg(feature = "rapier")]
pub use enabled::{feed, settled, spec};

/// The feed model of a `rapier_bed` description; without the cargo feature `rapier` an error
/// that says how to build with it.
pub fn build(
    machine: &MachineDescription,
    bed: &RapierBedDescription,
) -> Result<Box<dyn FeedModel>, BuildFeedsError> {
    #[cfg(feature = "rapier")]
    {
        Ok(Box::new(feed(machine, bed)?))
    }
    #[cfg(not(feature = "rapier"))]
    {
        let _ = machine;
        Err(BuildFeedsError::RapierBed {
            feed: bed.name.clone(),
            message: "this build has no rapier2d: build with the cargo feature `rapier` \
                      (e.g. `cargo run --release --features vibrodyn-cli/rapier -p vibrodyn-cli`)"
                .into(),
        })
    }
}
