//! Feed models on a working surface: `[[feed]]` tables.

use serde::{Deserialize, Serialize};
use vibrodyn_contact::ContactParameters;

/// A feed on a host body's working surface, selected by `model = "..."`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum FeedDescription {
    /// The feed moves with the host normal to its surface and is free along it (no friction): a
    /// point mass on a prismatic joint along the surface. The lowest-fidelity reference; in the
    /// linear analysis it gives the paper's eq. (11).
    AddedMass {
        /// Unique name (its coordinate is `<name>.s`).
        name: String,
        /// The body carrying the feed (the trough).
        host: String,
        /// Feed mass, kg (> 0).
        mass_kg: f64,
        /// Direction of the working surface in the host frame, rad (default 0: the host's x axis).
        #[serde(default)]
        surface_angle_rad: f64,
    },
    /// The paper's layered column model (section 4, eqs. 7-9).
    Columns(ColumnsDescription),
    /// A DEM particle bed (`vibrodyn-dem`).
    ParticleBed(Box<ParticleBedDescription>),
    /// A bed of rigid balls stepped by rapier2d (`vibrodyn-rapier`, cargo feature `rapier`).
    RapierBed(Box<RapierBedDescription>),
}

impl FeedDescription {
    /// The feed's name.
    pub fn name(&self) -> &str {
        match self {
            FeedDescription::AddedMass { name, .. } => name,
            FeedDescription::Columns(c) => &c.name,
            FeedDescription::ParticleBed(b) => &b.name,
            FeedDescription::RapierBed(b) => &b.name,
        }
    }

    /// The host body's name.
    pub fn host(&self) -> &str {
        match self {
            FeedDescription::AddedMass { host, .. } => host,
            FeedDescription::Columns(c) => &c.host,
            FeedDescription::ParticleBed(b) => &b.host,
            FeedDescription::RapierBed(b) => &b.host,
        }
    }

    /// Total feed mass, kg.
    pub fn mass_kg(&self) -> f64 {
        match self {
            FeedDescription::AddedMass { mass_kg, .. } => *mass_kg,
            FeedDescription::Columns(c) => c.mass_kg,
            FeedDescription::ParticleBed(b) => b.mass_kg,
            FeedDescription::RapierBed(b) => b.mass_kg,
        }
    }
}

/// Columns of stacked layers at fixed places of a horizontal working surface. Each layer is a
/// point mass with a tangential and a normal coordinate; it touches the layer below (the bottom
/// one the host's surface at the column's place) through a normal law and a tangential law.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ColumnsDescription {
    /// Unique name (coordinates `<name>.c<k>l<j>.xi` and `.eta`).
    pub name: String,
    /// The body carrying the feed (the trough).
    pub host: String,
    /// Total feed mass, kg (> 0), split over the layers by `mass_split`.
    pub mass_kg: f64,
    /// Places of the columns along the host's x axis, m (the paper: -2d ... 2d with d = 0.8 m).
    pub columns_x_m: Vec<f64>,
    /// Height of the working surface in the host frame, m (the paper's `H_r`).
    #[serde(default)]
    pub surface_y_m: f64,
    /// Extent of the working surface along the host's x axis, `[start, end]` m: every column must
    /// lie on it.
    pub surface_extent_m: [f64; 2],
    /// Layers per column (the paper: 4).
    pub layers: usize,
    /// How the feed mass is split over the layers.
    #[serde(default)]
    pub mass_split: MassSplit,
    /// Contact laws between layers and between the bottom layer and the surface.
    pub contact: ContactParameters,
}

/// The rule that splits the feed mass over columns and layers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum MassSplit {
    /// Every layer of every column gets `mass / (columns * layers)`: a bed of uniform depth.
    #[default]
    Equal,
}

/// A DEM particle bed on a host's working surface (`model = "particle_bed"`): discs or in-plane
/// spheres filled on a lattice over the surface and settled under gravity before the run, then
/// integrated with the machine (`vibrodyn-dem`). Built by `vibrodyn_analysis::build_feeds`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleBedDescription {
    /// Unique name (coordinates `<name>.p<k>.x`, `.y`, `.theta`).
    pub name: String,
    /// The body carrying the feed (the trough).
    pub host: String,
    /// Total feed mass, kg (> 0): the fewest particles whose masses reach it.
    pub mass_kg: f64,
    /// Extent of the working surface along the host's x axis, `[start, end]` m.
    pub surface_extent_m: [f64; 2],
    /// Height of the working surface (the floor) in the host frame, m.
    #[serde(default)]
    pub surface_y_m: f64,
    /// End walls at both ends of the extent, or a periodic boundary of period `end - start`.
    pub ends: BedEndsDescription,
    /// Particle radii.
    pub radii: RadiiDescription,
    /// Shape, and so the mass and moment of inertia of a particle of a given radius.
    pub particle: ParticleShapeDescription,
    /// Contact laws of `vibrodyn-contact` for particle pairs (and the walls unless
    /// `wall_contact` is given). Exactly one of `contact`, `lammps_granular` and
    /// `area_contact`.
    #[serde(default)]
    pub contact: Option<ContactParameters>,
    /// Contact laws for particle-wall contacts (default: `contact`); only with `contact`.
    #[serde(default)]
    pub wall_contact: Option<ContactParameters>,
    /// The LAMMPS `pair granular` law (Hertz, Mindlin, Tsuji damping) for pairs and walls.
    #[serde(default)]
    pub lammps_granular: Option<LammpsGranularDescription>,
    /// The area-potential law of polygons for pairs and walls; needed by, and only allowed
    /// with, `particle.shape = "polygon"`.
    #[serde(default)]
    pub area_contact: Option<AreaContactDescription>,
    /// Seed of the radii and of the fill's lattice jitter (default 1).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Time step, s, over which every evaluation advances the tangential contact history: the
    /// machine integrator must take exactly this fixed step (the steady-state engine checks it).
    pub time_step_s: f64,
    /// Neighbour-list skin, m (default: 20 % of the largest radius).
    #[serde(default)]
    pub skin_m: Option<f64>,
    /// Settling stops when the kinetic energy per mass is below this, J/kg (default 1e-7).
    #[serde(default)]
    pub settle_kinetic_energy_j_per_kg: Option<f64>,
    /// File that caches the settled bed (relative paths from the working directory): it is
    /// loaded if it was written for the same bed parameters, else the bed is filled, settled
    /// and written there. Without it the settled bed is cached in memory for the process.
    #[serde(default)]
    pub checkpoint_path: Option<String>,
}

fn default_seed() -> u64 {
    1
}

/// A bed of rigid balls stepped by rapier2d (`model = "rapier_bed"`, needs the cargo feature
/// `rapier`): the same geometry, radii and particle shapes as a particle bed, contacts resolved by
/// rapier's impulse solver (restitution and Coulomb friction per impact, soft position correction)
/// instead of a smooth force law. The trough is a kinematic body that follows the host; the bed's
/// load on the host is the impulse rapier's contacts passed in its last step, held over the
/// machine's steps until the next one (see docs/dem.md, "The rapier2d bed").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RapierBedDescription {
    /// Unique name.
    pub name: String,
    /// The body carrying the feed (the trough).
    pub host: String,
    /// Total feed mass, kg (> 0): the fewest particles whose masses reach it.
    pub mass_kg: f64,
    /// Extent of the working surface along the host's x axis, `[start, end]` m.
    pub surface_extent_m: [f64; 2],
    /// Height of the working surface (the floor) in the host frame, m.
    #[serde(default)]
    pub surface_y_m: f64,
    /// End walls at both ends of the extent, or periodic (particles leaving one end are moved
    /// to the other; rapier has no periodic images, so contacts across the seam are missed).
    pub ends: BedEndsDescription,
    /// Particle radii.
    pub radii: RadiiDescription,
    /// Shape, and so the mass and moment of inertia of a particle of a given radius.
    pub particle: ParticleShapeDescription,
    /// Seed of the radii and of the fill's lattice jitter (default 1).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Rapier's time step, s: a whole multiple of the machine integrator's fixed step.
    pub time_step_s: f64,
    /// Restitution of every contact, in [0, 1].
    pub restitution: f64,
    /// Coulomb friction coefficient of every contact (>= 0).
    pub friction_coefficient: f64,
    /// Natural frequency of rapier's soft contact correction, Hz (default 250, about the
    /// Hertz contact of the columns; rapier's own default, 30 Hz, is meant for games).
    #[serde(default)]
    pub contact_natural_frequency_hz: Option<f64>,
    /// Damping ratio of rapier's soft contact correction (default 1).
    #[serde(default)]
    pub contact_damping_ratio: Option<f64>,
    /// Velocity iterations of rapier's solver per step (default 4).
    #[serde(default)]
    pub solver_iterations: Option<usize>,
    /// Settling time on the trough at rest before the run, s (default 1).
    #[serde(default)]
    pub settle_s: Option<f64>,
}

/// How a particle bed is closed along the trough.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum BedEndsDescription {
    /// Vertical end walls at both ends of `surface_extent_m`.
    Walls {
        /// Height of the end walls above the surface, m (> 0).
        height_m: f64,
    },
    /// Periodic along the trough: material leaving at one end enters at the other (an endless
    /// trough; exact while the trough does not rotate).
    Periodic,
}

/// Particle radii of a bed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "distribution", rename_all = "snake_case", deny_unknown_fields)]
pub enum RadiiDescription {
    /// Uniform in `[min_m, max_m]` (drawn from the bed's `seed`).
    Uniform {
        /// Smallest radius, m (> 0).
        min_m: f64,
        /// Largest radius, m (>= min_m).
        max_m: f64,
    },
    /// An explicit list, cycled.
    List {
        /// Radii, m (each > 0).
        radii_m: Vec<f64>,
    },
}

impl RadiiDescription {
    /// The largest radius, m (NaN for an empty list).
    pub fn max_radius_m(&self) -> f64 {
        match self {
            RadiiDescription::Uniform { max_m, .. } => *max_m,
            RadiiDescription::List { radii_m } => radii_m.iter().copied().fold(f64::NAN, f64::max),
        }
    }
}

/// Particle shape: how mass and moment of inertia follow from the radius.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum ParticleShapeDescription {
    /// A disc (cylinder) of `thickness_m` across the trough: `m = rho pi r^2 t`, `I = m r^2/2`.
    Disc {
        /// Material density, kg/m^3 (> 0).
        density_kg_m3: f64,
        /// Thickness, m (> 0): the trough's width for a bed that fills it.
        thickness_m: f64,
    },
    /// A sphere whose centre stays in the plane: `m = rho 4/3 pi r^3`, `I = 2/5 m r^2`.
    Sphere {
        /// Material density, kg/m^3 (> 0).
        density_kg_m3: f64,
    },
    /// A regular convex polygon (prism of `thickness_m`) with `sides` vertices on the circle of
    /// the radius, at a random angle: `m = rho t (n/2) r^2 sin(2 pi/n)`,
    /// `I = m (r^2/6)(1 + 2 cos^2(pi/n))`. Particle beds only, with `area_contact`.
    Polygon {
        /// Number of vertices, 3 to 16.
        sides: usize,
        /// Material density, kg/m^3 (> 0).
        density_kg_m3: f64,
        /// Thickness, m (> 0).
        thickness_m: f64,
    },
}

/// The area-potential contact of convex polygons (Feng, Han & Owen 2012): elastic energy
/// `k_a A^2 / 2` of the overlap area `A`, a dashpot along the normal set for `restitution`,
/// and a Coulomb-limited tangential spring (docs/dem.md, "Convex polygons").
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AreaContactDescription {
    /// `k_a`, N/m^3 (> 0): a flat face of length `L` pressed in by `d` pushes back with
    /// `k_a L^2 d`.
    pub area_stiffness_n_m3: f64,
    /// Restitution of a flat-face impact, in (0, 1].
    pub restitution: f64,
    /// Coulomb friction coefficient (>= 0).
    pub friction_coefficient: f64,
    /// Tangential over normal contact stiffness (>= 0, default 0.5).
    #[serde(default = "default_tangential_stiffness_ratio")]
    pub tangential_stiffness_ratio: f64,
}

fn default_tangential_stiffness_ratio() -> f64 {
    0.5
}

/// LAMMPS `pair_style granular hertz kn e tangential mindlin kt xgt mu damping tsuji`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LammpsGranularDescription {
    /// Hertz coefficient `kn`, Pa (> 0).
    pub kn_pa: f64,
    /// Mindlin tangential coefficient `kt`, Pa (>= 0).
    pub kt_pa: f64,
    /// Restitution `e` of the Tsuji damping, in (0, 1].
    pub restitution: f64,
    /// Tangential damping as a multiple of the normal one (`xgt`, >= 0).
    pub tangential_damping_ratio: f64,
    /// Coulomb friction coefficient (>= 0).
    pub friction_coefficient: f64,
}
