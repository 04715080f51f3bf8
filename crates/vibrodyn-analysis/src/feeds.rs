//! The feed models of a description, ready for a [`vibrodyn_feed::FedMachine`]: layered columns
//! (`vibrodyn-feed`) and DEM particle beds (`vibrodyn-dem`). Added-mass feeds are bodies of the
//! compiled machine and appear here as nothing.
//!
//! A particle bed is filled on a lattice and settled on its host at rest once: the settled bed
//! is cached in memory for the process under a key made of every parameter that shapes it (so
//! a sweep settles each distinct bed once), and, with `checkpoint_path`, in a checkpoint file
//! with a `.key` file beside it; the file is used only if its key equals the bed's.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

use vibrodyn_dem::{
    AreaLaw, Checkpoint, ContactModel, LammpsGranular, MassModel, ParticleBedFeed, ParticleBedSpec,
    RadiusDistribution, Trough, TroughEnds,
};
use vibrodyn_description::{
    BedEndsDescription, FeedDescription, MachineDescription, ParticleBedDescription,
    ParticleShapeDescription, RadiiDescription,
};
use vibrodyn_feed::{build_machine, FeedModel};
use vibrodyn_integrate::Scheme;

/// Version of the settled-bed cache key; bump when filling or settling changes.
const KEY_VERSION: &str = "vibrodyn particle bed v1";

/// Why the feeds of a description could not be built.
#[derive(Debug, thiserror::Error)]
pub enum BuildFeedsError {
    /// The machine (or a column feed) does not compile.
    #[error(transparent)]
    Machine(#[from] vibrodyn_feed::FeedError),
    /// A particle bed could not be made, settled, loaded or saved.
    #[error("feed `{feed}` (particle_bed): {message}")]
    ParticleBed {
        /// The feed's name.
        feed: String,
        /// What went wrong.
        message: String,
    },
    /// A rapier bed could not be made (or this build has no rapier).
    #[error("feed `{feed}` (rapier_bed): {message}")]
    RapierBed {
        /// The feed's name.
        feed: String,
        /// What went wrong.
        message: String,
    },
}

/// A feed model and the name of the body that carries it.
pub type HostedFeed = (String, Box<dyn FeedModel>);

/// Every non-added-mass feed of `machine` with its host's name, in description order.
pub fn build_feeds(machine: &MachineDescription) -> Result<Vec<HostedFeed>, BuildFeedsError> {
    let (_, columns) = build_machine(machine)?;
    let mut columns = columns.into_iter();
    let mut feeds: Vec<HostedFeed> = Vec::new();
    for feed in &machine.feeds {
        match feed {
            FeedDescription::AddedMass { .. } => {}
            FeedDescription::Columns(_) => {
                if let Some((host, c)) = columns.next() {
                    feeds.push((host, Box::new(c)));
                }
            }
            FeedDescription::ParticleBed(b) => {
                feeds.push((b.host.clone(), Box::new(particle_bed(machine, b)?)));
            }
            FeedDescription::RapierBed(b) => {
                feeds.push((b.host.clone(), crate::rapier_bed::build(machine, b)?));
            }
        }
    }
    Ok(feeds)
}

/// The radius distribution of a bed description (uniform draws from `seed`).
pub fn radius_distribution(radii: &RadiiDescription, seed: u64) -> RadiusDistribution {
    match radii {
        RadiiDescription::Uniform { min_m, max_m } => RadiusDistribution::Uniform {
            min_m: *min_m,
            max_m: *max_m,
            seed,
        },
        RadiiDescription::List { radii_m } => RadiusDistribution::List(radii_m.clone()),
    }
}

/// The mass model of a bed description's particle shape.
pub fn mass_model(particle: &ParticleShapeDescription) -> MassModel {
    match *particle {
        ParticleShapeDescription::Disc {
            density_kg_m3,
            thickness_m,
        } => MassModel::Disc {
            density_kg_m3,
            thickness_m,
        },
        ParticleShapeDescription::Sphere { density_kg_m3 } => MassModel::Sphere { density_kg_m3 },
        ParticleShapeDescription::Polygon {
            sides,
            density_kg_m3,
            thickness_m,
        } => MassModel::Polygon {
            sides,
            density_kg_m3,
            thickness_m,
        },
    }
}

/// The DEM specification of a `particle_bed` feed (gravity: the machine's, in the host's axes
/// with the host at angle 0).
/// Fails only for a bed without exactly one of `contact`, `lammps_granular` and `area_contact`, which the
/// description's validation refuses.
pub fn particle_bed_spec(
    machine: &MachineDescription,
    bed: &ParticleBedDescription,
) -> Result<ParticleBedSpec, BuildFeedsError> {
    let [x_min_m, x_max_m] = bed.surface_extent_m;
    let ends = match bed.ends {
        BedEndsDescription::Walls { height_m } => TroughEnds::Walls { height_m },
        BedEndsDescription::Periodic => TroughEnds::Periodic,
    };
    let radii = radius_distribution(&bed.radii, bed.seed);
    let mass_model = mass_model(&bed.particle);
    let (pair, wall) = match (&bed.contact, &bed.lammps_granular, &bed.area_contact) {
        (None, None, Some(a)) => {
            let law = ContactModel::Area(AreaLaw {
                area_stiffness_n_m3: a.area_stiffness_n_m3,
                restitution: a.restitution,
                friction_coefficient: a.friction_coefficient,
                tangential_stiffness_ratio: a.tangential_stiffness_ratio,
            });
            (law, law)
        }
        (None, Some(l), None) => {
            let law = ContactModel::Lammps(LammpsGranular {
                kn_pa: l.kn_pa,
                kt_pa: l.kt_pa,
                restitution: l.restitution,
                tangential_damping_ratio: l.tangential_damping_ratio,
                friction_coefficient: l.friction_coefficient,
            });
            (law, law)
        }
        (Some(c), None, None) => (
            ContactModel::Law(*c),
            ContactModel::Law(bed.wall_contact.unwrap_or(*c)),
        ),
        _ => {
            return Err(BuildFeedsError::ParticleBed {
                feed: bed.name.clone(),
                message: "key `contact`: give exactly one of `contact`, `lammps_granular` and \
                          `area_contact`"
                    .into(),
            })
        }
    };
    let trough = Trough {
        x_min_m,
        x_max_m,
        surface_y_m: bed.surface_y_m,
        ends,
    };
    let mut spec = ParticleBedSpec::new(trough, bed.mass_kg, radii, mass_model, pair);
    spec.wall_law = wall;
    spec.gravity_m_s2 = machine.machine.gravity_m_per_s2;
    spec.time_step_s = bed.time_step_s;
    if let Some(skin) = bed.skin_m {
        spec.skin_m = skin;
    }
    if let Some(e) = bed.settle_kinetic_energy_j_per_kg {
        spec.settle.kinetic_energy_per_mass_j_kg = e;
    }
    Ok(spec)
}

/// The cache key of a settled bed: every parameter that shapes it.
fn cache_key(spec: &ParticleBedSpec, seed: u64) -> String {
    format!("{KEY_VERSION}\nseed {seed}\n{spec:?}\n")
}

fn cache() -> &'static Mutex<HashMap<String, Checkpoint>> {
    static CACHE: OnceLock<Mutex<HashMap<String, Checkpoint>>> = OnceLock::new();
    CACHE.get_or_init(|| Mutex::new(HashMap::new()))
}

/// The `.key` file beside a checkpoint.
fn key_path(path: &Path) -> PathBuf {
    let mut p = path.as_os_str().to_owned();
    p.push(".key");
    PathBuf::from(p)
}

/// The settled feed of `bed`: from the process cache, else from its checkpoint file if that was
/// written for the same parameters, else filled and settled (and cached, and saved).
pub fn particle_bed(
    machine: &MachineDescription,
    bed: &ParticleBedDescription,
) -> Result<ParticleBedFeed, BuildFeedsError> {
    let fail = |message: String| BuildFeedsError::ParticleBed {
        feed: bed.name.clone(),
        message,
    };
    let spec = particle_bed_spec(machine, bed)?;
    let key = cache_key(&spec, bed.seed);
    // Held while settling, so that parallel runs of a sweep settle each bed once.
    let mut cached = cache().lock().unwrap_or_else(|e| e.into_inner());
    if let Some(cp) = cached.get(&key) {
        return ParticleBedFeed::from_checkpoint(&bed.name, &spec, cp.clone())
            .map_err(|e| fail(e.to_string()));
    }
    let path = bed.checkpoint_path.as_ref().map(PathBuf::from);
    if let Some(path) = &path {
        let same = std::fs::read_to_string(key_path(path)).is_ok_and(|k| k == key);
        if same && path.exists() {
            let feed = ParticleBedFeed::load(&bed.name, &spec, path).map_err(|e| {
                fail(format!(
                    "checkpoint_path `{}` cannot be loaded: {e}",
                    path.display()
                ))
            })?;
            cached.insert(key, feed.settled().clone());
            return Ok(feed);
        }
    }
    let feed =
        ParticleBedFeed::fill(&bed.name, &spec, bed.seed).map_err(|e| fail(e.to_string()))?;
    if let Some(path) = &path {
        feed.save(path)
            .and_then(|()| {
                std::fs::write(key_path(path), &key).map_err(|source| vibrodyn_dem::DemError::Io {
                    path: key_path(path).display().to_string(),
                    source,
                })
            })
            .map_err(|e| fail(format!("checkpoint_path: cannot write: {e}")))?;
    }
    cached.insert(key, feed.settled().clone());
    Ok(feed)
}

/// Checks that `scheme` steps with every particle bed's `time_step_s`: the bed advances its
/// tangential contact history by that step at every evaluation, so the integrator must take
/// exactly that fixed step.
pub fn check_history_steps(machine: &MachineDescription, scheme: &Scheme) -> Result<(), String> {
    for (i, feed) in machine.feeds.iter().enumerate() {
        if let FeedDescription::RapierBed(b) = feed {
            crate::rapier_bed::check_step(i, b, scheme)?;
            continue;
        }
        let FeedDescription::ParticleBed(b) = feed else {
            continue;
        };
        let step = match scheme.step_s() {
            Some(step) => step,
            None => {
                return Err(format!(
                    "feed[{i}] `{}` (particle_bed) advances its tangential contact history by \
                     time_step_s = {} s per step; the adaptive scheme `{scheme}` changes its \
                     step: use a fixed-step scheme with step_s = {} (e.g. `rk4:step_s={}`)",
                    b.name, b.time_step_s, b.time_step_s, b.time_step_s
                ))
            }
        };
        if (step - b.time_step_s).abs() > 1e-9 * b.time_step_s {
            return Err(format!(
                "feed[{i}] `{}` (particle_bed) advances its tangential contact history by \
                 time_step_s = {} s per step, but the integrator `{scheme}` steps {step} s: \
                 they must be equal (set the scheme's step_s = {} or the feed's \
                 time_step_s = {step})",
                b.name, b.time_step_s, b.time_step_s
            ));
        }
    }
    Ok(())
}
