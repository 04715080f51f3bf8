//! `model = "particle_bed"`: a DEM particle bed (`vibrodyn-dem`) of discs, in-plane spheres or
//! convex polygons, filled on a lattice over the host's surface and settled under gravity before
//! the run, then integrated with the machine.
//!
//! A bed is filled and settled once per process and parameter set (a sweep settles each distinct
//! bed once): it is cached in memory under every parameter that shapes it and, with
//! `checkpoint_path`, in a checkpoint file with a `.key` file beside it that is used only if its
//! key equals the bed's. The path is confined to the output folder (`crate::files`).

use super::bed_geometry::{split, BedGeometry};
use crate::{BuildError, BuiltFeed, FeedBuilder, FeedContext, Rules, SchemeAdvice};
use vibrodyn_description::FeedDescription;
use serde::Deserialize;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};
use vibrodyn_contact::ContactParameters;
use vibrodyn_dem::{
    AreaLaw, Checkpoint, ContactModel, LammpsGranular, ParticleBedFeed, ParticleBedSpec,
};

/// Version of the settled-bed cache key; bump when filling or settling changes.
const KEY_VERSION: &str = "vibrodyn particle bed v1";
/// Signature of a key file (every version).
const KEY_SIGNATURE: &str = "vibrodyn particle bed v";

/// The model's own keys (the geometry is [`BedGeometry`]).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {
    /// `vibrodyn-contact` laws for pairs (and walls unless `wall_contact` is given).
    #[serde(default)]
    contact: Option<ContactParameters>,
    /// Laws for particle-wall contacts (default: `contact`); only with `contact`.
    #[serde(default)]
    wall_contact: Option<ContactParameters>,
    /// The LAMMPS `pair granular` law for pairs and walls.
    #[serde(default)]
    lammps_granular: Option<LammpsGranularParams>,
    /// The area-potential law of polygons for pairs and walls.
    #[serde(default)]
    area_contact: Option<AreaContactParams>,
    /// Step of the settling run and of the contact history before the machine's integrator
    /// announces its own, s.
    time_step_s: f64,
    /// Neighbour-list skin, m (default: 20 % of the largest radius).
    #[serde(default)]
    skin_m: Option<f64>,
    /// Settling stops when the kinetic energy per mass is below this, J/kg (default 1e-7).
    #[serde(default)]
    settle_kinetic_energy_j_per_kg: Option<f64>,
    /// File that caches the settled bed.
    #[serde(default)]
    checkpoint_path: Option<String>,
}

/// `lammps_granular = { ... }`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
struct LammpsGranularParams {
    kn_pa: f64,
    kt_pa: f64,
    restitution: f64,
    tangential_damping_ratio: f64,
    friction_coefficient: f64,
}

/// `area_contact = { ... }`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
struct AreaContactParams {
    #[serde(alias = "area_stiffness_n_m3")]
    area_stiffness_n_per_m3: f64,
    restitution: f64,
    friction_coefficient: f64,
    #[serde(default = "default_tangential_stiffness_ratio")]
    tangential_stiffness_ratio: f64,
}

fn default_tangential_stiffness_ratio() -> f64 {
    0.5
}

/// The builder of `particle_bed` feeds.
#[derive(Debug, Clone, Copy)]
pub struct ParticleBed;

impl FeedBuilder for ParticleBed {
    fn model(&self) -> &'static str {
        "particle_bed"
    }

    fn build(&self, c: &FeedContext<'_>) -> Result<BuiltFeed, BuildError> {
        let (feed, _) = settled_bed(c)?;
        Ok(BuiltFeed::Model(Box::new(feed)))
    }

    /// Velocity Verlet at the bed's `time_step_s`: one evaluation of the bed per step against
    /// RK4's five; the contacts set the step, not the scheme's order (docs/dem.md, "Which
    /// scheme"; the fidelity study checks it against RK4 at the same step).
    fn advised_scheme(&self, feed: &FeedDescription) -> Option<SchemeAdvice> {
        let step_s = feed.parameters.get("time_step_s").and_then(|v| match v {
            toml::Value::Float(x) => Some(*x),
            toml::Value::Integer(i) => Some(*i as f64),
            _ => None,
        });
        match step_s {
            Some(h) if h.is_finite() && h > 0.0 => Some(SchemeAdvice {
                scheme: format!("velocity_verlet:step_s={h:e}"),
                reason: "particle bed: one evaluation of the bed per step, at its time_step_s"
                    .into(),
                alongside: None,
            }),
            _ => Some(SchemeAdvice::unmeasured(self.model())),
        }
    }
}

/// The settled bed of a particle-bed table (checked, from the cache or settled) and its
/// geometry: for this model and for models that take the same table (`lammps_bed`).
pub(super) fn settled_bed(c: &FeedContext<'_>) -> Result<(ParticleBedFeed, BedGeometry), BuildError> {
    let r = &c.rules;
    let (geometry, own) = split(r, &c.feed.parameters)?;
    let p: Params = r.parse(&own)?;
    r.positive("mass_kg", c.mass_kg)?;
    geometry.check(r, p.skin_m.unwrap_or(0.2 * geometry.max_radius_m()))?;
    let spec = spec(r, c, &geometry, &p)?;
    let feed = settled(r, &c.feed.name, &spec, geometry.seed, p.checkpoint_path.as_deref())?;
    Ok((feed, geometry))
}

/// The pair and wall laws of the table, checked.
fn laws(r: &Rules, geometry: &BedGeometry, p: &Params) -> Result<(ContactModel, ContactModel), BuildError> {
    let polygons = geometry.polygons();
    // A law's own rule names its parameter: `lammps.kn_pa` is `lammps_granular.kn_pa` here.
    let dem = |table: &str, e: vibrodyn_dem::DemError| match e {
        vibrodyn_dem::DemError::Config { key, rule } => {
            let field = key.split_once('.').map_or(key, |(_, f)| f);
            r.fail(&format!("{table}.{field}"), rule)
        }
        other => r.fail(table, other.to_string()),
    };
    match (&p.contact, &p.lammps_granular, &p.area_contact) {
        (Some(_), None, None) | (None, Some(_), None) if polygons => Err(r.fail(
            "area_contact",
            "polygon particles need `area_contact` (and neither `contact` nor `lammps_granular`)",
        )),
        (None, None, Some(_)) if !polygons => Err(r.fail(
            "area_contact",
            "only with `particle.shape = \"polygon\"`; round particles take `contact` or `lammps_granular`",
        )),
        (Some(law), None, None) => {
            law.validate().map_err(|e| r.fail("contact", e.to_string()))?;
            let wall = match &p.wall_contact {
                Some(w) => {
                    w.validate().map_err(|e| r.fail("wall_contact", e.to_string()))?;
                    *w
                }
                None => *law,
            };
            Ok((ContactModel::Law(*law), ContactModel::Law(wall)))
        }
        (None, Some(l), None) => {
            if p.wall_contact.is_some() {
                return Err(r.fail(
                    "wall_contact",
                    "only with `contact`: `lammps_granular` serves pairs and walls",
                ));
            }
            let law = LammpsGranular {
                kn_pa: l.kn_pa,
                kt_pa: l.kt_pa,
                restitution: l.restitution,
                tangential_damping_ratio: l.tangential_damping_ratio,
                friction_coefficient: l.friction_coefficient,
            };
            law.validate().map_err(|e| dem("lammps_granular", e))?;
            Ok((ContactModel::Lammps(law), ContactModel::Lammps(law)))
        }
        (None, None, Some(a)) => {
            if p.wall_contact.is_some() {
                return Err(r.fail(
                    "wall_contact",
                    "only with `contact`: `area_contact` serves pairs and walls",
                ));
            }
            let law = AreaLaw {
                area_stiffness_n_per_m3: a.area_stiffness_n_per_m3,
                restitution: a.restitution,
                friction_coefficient: a.friction_coefficient,
                tangential_stiffness_ratio: a.tangential_stiffness_ratio,
            };
            law.validate().map_err(|e| dem("area_contact", e))?;
            Ok((ContactModel::Area(law), ContactModel::Area(law)))
        }
        _ => Err(r.fail(
            "contact",
            "give exactly one of `contact` (vibrodyn-contact laws), `lammps_granular` and \
             `area_contact` (polygons)",
        )),
    }
}

/// The DEM specification of the bed (gravity: the machine's, in the host's axes with the host at
/// angle 0).
fn spec(
    r: &Rules,
    c: &FeedContext<'_>,
    geometry: &BedGeometry,
    p: &Params,
) -> Result<ParticleBedSpec, BuildError> {
    r.positive("time_step_s", p.time_step_s)?;
    if let Some(skin) = p.skin_m {
        r.non_negative("skin_m", skin)?;
    }
    if let Some(e) = p.settle_kinetic_energy_j_per_kg {
        r.positive("settle_kinetic_energy_j_per_kg", e)?;
    }
    let (pair, wall) = laws(r, geometry, p)?;
    let mut spec = ParticleBedSpec::new(
        geometry.trough(),
        c.mass_kg,
        geometry.radius_distribution(),
        geometry.mass_model(),
        pair,
    );
    spec.wall_law = wall;
    spec.gravity_m_per_s2 = c.gravity_m_per_s2;
    spec.time_step_s = p.time_step_s;
    if let Some(skin) = p.skin_m {
        spec.skin_m = skin;
    }
    if let Some(e) = p.settle_kinetic_energy_j_per_kg {
        spec.settle.kinetic_energy_per_mass_j_per_kg = e;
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

/// Signature of a checkpoint file (every version).
const CHECKPOINT_SIGNATURE: &str = "vibrodyn-dem checkpoint";

/// Refuses a checkpoint or key file that exists and is of another kind.
fn check_kinds(path: &Path) -> Result<(), String> {
    let key = key_path(path);
    crate::files::check_same_kind(path, CHECKPOINT_SIGNATURE).map_err(|e| named(path, e))?;
    crate::files::check_same_kind(&key, KEY_SIGNATURE).map_err(|e| named(&key, e))
}

/// `` `path`: message ``.
fn named(path: &Path, message: String) -> String {
    format!("`{}`: {message}", path.display())
}

/// Writes the settled bed and its key, overwriting only files of the same kinds.
fn save(path: &Path, feed: &ParticleBedFeed, key: &str) -> Result<(), String> {
    let key_file = key_path(path);
    check_kinds(path)?;
    if let Some(folder) = path.parent() {
        std::fs::create_dir_all(folder)
            .map_err(|e| format!("cannot create `{}`: {e}", folder.display()))?;
    }
    crate::files::write_atomically(path, feed.settled().to_text().as_bytes())
        .map_err(|e| named(path, e))?;
    crate::files::write_atomically(&key_file, key.as_bytes()).map_err(|e| named(&key_file, e))
}

/// The settled feed: from the process cache, else from its checkpoint file if that was written
/// for the same parameters, else filled and settled (and cached, and saved).
fn settled(
    r: &Rules,
    name: &str,
    spec: &ParticleBedSpec,
    seed: u64,
    checkpoint: Option<&str>,
) -> Result<ParticleBedFeed, BuildError> {
    let fail = |key: &str, e: String| r.fail(key, e);
    let path = match checkpoint {
        Some(p) => {
            let path = crate::files::confined(p).map_err(|e| fail("checkpoint_path", e))?;
            check_kinds(&path).map_err(|e| fail("checkpoint_path", e))?;
            Some(path)
        }
        None => None,
    };
    let key = cache_key(spec, seed);
    // Held while settling, so that parallel runs of a sweep settle each bed once.
    let mut cached = cache().lock().unwrap_or_else(|e| e.into_inner());
    if let Some(cp) = cached.get(&key) {
        let feed = ParticleBedFeed::from_checkpoint(name, spec, cp.clone())
            .map_err(|e| fail("", e.to_string()))?;
        // A bed settled earlier in this process is still written where this description asks
        // for it, unless that file already holds it.
        if let Some(path) = &path {
            let same = std::fs::read_to_string(key_path(path)).is_ok_and(|k| k == key);
            if !(same && path.exists()) {
                save(path, &feed, &key).map_err(|e| fail("checkpoint_path", e))?;
            }
        }
        return Ok(feed);
    }
    if let Some(path) = &path {
        let same = std::fs::read_to_string(key_path(path)).is_ok_and(|k| k == key);
        if same && path.exists() {
            let feed = ParticleBedFeed::load(name, spec, path).map_err(|e| {
                fail(
                    "checkpoint_path",
                    format!("`{}` cannot be loaded: {e}", path.display()),
                )
            })?;
            cached.insert(key, feed.settled().clone());
            return Ok(feed);
        }
    }
    let feed = ParticleBedFeed::fill(name, spec, seed).map_err(|e| fail("", e.to_string()))?;
    if let Some(path) = &path {
        save(path, &feed, &key).map_err(|e| fail("checkpoint_path", e))?;
    }
    cached.insert(key, feed.settled().clone());
    Ok(feed)
}
