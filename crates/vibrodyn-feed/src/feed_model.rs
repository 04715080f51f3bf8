//! The interface between a feed and the body that carries it.

use crate::MassProfile;

/// Whether a coordinate is a length or an angle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoordinateKind {
    /// Metres.
    Translation,
    /// Radians.
    Rotation,
}

/// A piece of a feed as drawn, world frame, m.
#[derive(Debug, Clone, PartialEq)]
pub enum FeedShape {
    /// A disc (a particle, a ball).
    Disc {
        /// Centre.
        centre_m: [f64; 2],
        /// Radius.
        radius_m: f64,
    },
    /// A convex polygon (a polygonal particle).
    Polygon {
        /// The vertices in order.
        vertices_m: Vec<[f64; 2]>,
    },
    /// A point mass (a layer of the column model, a lumped feed).
    Point {
        /// Where it is.
        at_m: [f64; 2],
    },
}

/// Pose and velocity of the host body (its centre of mass), world frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HostState {
    /// Position of the centre of mass, m.
    pub position_m: [f64; 2],
    /// Angle, rad.
    pub angle_rad: f64,
    /// Velocity of the centre of mass, m/s.
    pub velocity_m_s: [f64; 2],
    /// Angular velocity, rad/s.
    pub angular_velocity_rad_s: f64,
}

impl HostState {
    /// World position and velocity of the host point `local` (host frame, from the centre of mass).
    pub fn point(&self, local: [f64; 2]) -> ([f64; 2], [f64; 2]) {
        let (s, c) = self.angle_rad.sin_cos();
        self.point_with_sin_cos(s, c, local)
    }

    /// [`HostState::point`] with `sin` and `cos` of the host's angle given (for loops over many
    /// points).
    pub fn point_with_sin_cos(&self, s: f64, c: f64, local: [f64; 2]) -> ([f64; 2], [f64; 2]) {
        let d = [c * local[0] - s * local[1], s * local[0] + c * local[1]];
        let w = self.angular_velocity_rad_s;
        (
            [self.position_m[0] + d[0], self.position_m[1] + d[1]],
            [
                self.velocity_m_s[0] - w * d[1],
                self.velocity_m_s[1] + w * d[0],
            ],
        )
    }
}

/// What a feed exerts on its host: a world force at the centre of mass and a torque about it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HostLoad {
    /// Force, N (world frame).
    pub force_n: [f64; 2],
    /// Torque about the host's centre of mass, N m.
    pub torque_n_m: f64,
}

impl HostLoad {
    /// Adds a world force `f` acting at world point `at`, for a host whose centre is `centre`.
    pub fn add_force_at(&mut self, centre: [f64; 2], at: [f64; 2], f: [f64; 2]) {
        self.force_n[0] += f[0];
        self.force_n[1] += f[1];
        self.torque_n_m += (at[0] - centre[0]) * f[1] - (at[1] - centre[1]) * f[0];
    }
}

/// Power flows inside a feed, W (positive numbers are energy taken from the mechanical system).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FeedPower {
    /// `sum F delta'` over the normal contacts: energy going into the contacts (their hysteresis
    /// dissipates its cycle average; the rest is elastic and returns).
    pub contact_w: f64,
    /// `sum -T u` over the tangential contacts (`u` the slip velocity): friction dissipation.
    pub friction_w: f64,
}

/// A feed model on a host body. Implementations must be deterministic and must not allocate in
/// [`FeedModel::evaluate`], which runs at every right-hand-side evaluation.
///
/// Besides its dynamics, a model states its capabilities here, so that the code that runs it
/// never asks which model it is: whether it keeps a history between steps
/// ([`FeedModel::keeps_history`]), what its coordinates are ([`FeedModel::coordinate_kind`]),
/// whether its mass may follow a profile in time ([`FeedModel::set_mass_profile`]) and the step
/// the integrator takes ([`FeedModel::begin_step`]).
pub trait FeedModel: std::fmt::Debug + Send {
    /// Unique name (coordinate names start with it).
    fn name(&self) -> &str;

    /// Number of coordinates of the feed.
    fn dof(&self) -> usize;

    /// Name of coordinate `i`.
    fn coordinate_name(&self, i: usize) -> String;

    /// Whether coordinate `i` is a length (m) or an angle (rad): lengths get the machine's
    /// divergence limits on position and speed, angles (a particle's spin) the integrator's
    /// default.
    fn coordinate_kind(&self, i: usize) -> CoordinateKind;

    /// A boxed copy of the feed in its current state (for a measuring copy that follows the
    /// integrated one, and for fresh runs from one compiled machine).
    fn clone_box(&self) -> Box<dyn FeedModel>;

    /// Initial coordinates and velocities for a host at `host`, at rest on the surface under
    /// gravity `gravity_m_per_s2` (the feed's own static state).
    fn initial_state(&self, host: &HostState, gravity_m_per_s2: [f64; 2]) -> (Vec<f64>, Vec<f64>);

    /// Writes the feed's accelerations into `a` and returns its load on the host.
    fn evaluate(
        &mut self,
        t: f64,
        host: &HostState,
        gravity_m_per_s2: [f64; 2],
        q: &[f64],
        v: &[f64],
        a: &mut [f64],
    ) -> HostLoad;

    /// Power flows at `(t, q, v)` (for energy and power balances).
    fn power(&mut self, host: &HostState, q: &[f64], v: &[f64]) -> FeedPower;

    /// The load on the host at `(t, q, v)`, as [`FeedModel::evaluate`] returns it, for measuring
    /// (its accelerations are not wanted). Default: an evaluation into `scratch` (resized to
    /// [`FeedModel::dof`]); a feed whose load needs only part of its evaluation (a particle bed:
    /// its wall contacts) computes just that part.
    fn load(
        &mut self,
        t: f64,
        host: &HostState,
        gravity_m_per_s2: [f64; 2],
        q: &[f64],
        v: &[f64],
        scratch: &mut Vec<f64>,
    ) -> HostLoad {
        scratch.resize(self.dof(), 0.0);
        self.evaluate(t, host, gravity_m_per_s2, q, v, scratch)
    }

    /// True if the feed carries state from one accepted step to the next that its coordinates do
    /// not hold (tangential contact springs, a world stepped in its own time). A measuring copy
    /// of such a feed must be told every accepted step ([`FeedModel::accept_step`]) to follow
    /// the integrated one. Default: false.
    fn keeps_history(&self) -> bool {
        false
    }

    /// Called before every step attempt with its start `t` and length `h`, s: a feed whose
    /// history advances with the step (the slip of a tangential spring is `h` times the slip
    /// rate) takes `h` from here. Default: nothing.
    fn begin_step(&mut self, t: f64, h: f64) {
        let _ = (t, h);
    }

    /// Called once after every accepted integration step, at the accepted time `t` (s), with the
    /// host's state and the feed's accepted coordinates, for feeds with history to commit it (or
    /// to advance a world that steps in its own time). A machine calls it only on feeds whose
    /// [`FeedModel::keeps_history`] is true. Default: nothing.
    fn accept_step(&mut self, t: f64, host: &HostState, q: &[f64], v: &[f64]) {
        let _ = (t, host, q, v);
    }

    /// Whether the model splits its stiff rate-dependent contact forces from the rest, for the
    /// splitting scheme `split_rk4` (docs/integrators.md): `Ok` if
    /// [`FeedModel::set_rate_forces`] and [`FeedModel::relax_rate_forces`] do so, `Err(why not)`
    /// otherwise. Default: `Err`.
    fn splits_rate_forces(&self) -> Result<(), String> {
        Err(format!(
            "feed `{}` offers no split of its rate-dependent contact forces",
            self.name()
        ))
    }

    /// Leaves the rate-dependent contact forces out of [`FeedModel::evaluate`] (`false`) or puts
    /// them back (`true`, the default state). Default: nothing.
    fn set_rate_forces(&mut self, included: bool) {
        let _ = included;
    }

    /// Advances the feed's velocities `v` by the rate-dependent contact forces over `h`
    /// seconds, positions and host motion frozen at `t` (an implicit solve: these forces are
    /// stiff), and returns the impulse the host receives meanwhile (`force_n` in N s,
    /// `torque_n_m` in N m s). A model may carry an estimate of these forces, applied in
    /// [`FeedModel::evaluate`] while they are left out and subtracted here; it may renew it
    /// only when `closes_step` (the contract of
    /// `vibrodyn_integrate::SecondOrderSystem::relax_rate_forces`). Default: nothing, no
    /// impulse.
    fn relax_rate_forces(
        &mut self,
        t: f64,
        host: &HostState,
        q: &[f64],
        v: &mut [f64],
        h: f64,
        closes_step: bool,
    ) -> Result<HostLoad, String> {
        let _ = (t, host, q, v, h, closes_step);
        Ok(HostLoad::default())
    }

    /// Forgets the estimate [`FeedModel::relax_rate_forces`] carries (at the start of a run).
    /// Default: nothing.
    fn forget_rate_estimate(&mut self) {}

    /// Takes over the history `leader` carries between steps (its committed state, before the
    /// step being accepted is committed), without evaluating anything: for a measuring copy of
    /// a run, which then measures the accepted state exactly as the run's own feed would. Returns
    /// false if this model cannot (e.g. `leader` is another model); the copy then follows the
    /// run with [`FeedModel::accept_step`] instead, at the cost of one evaluation per step.
    /// Default: false.
    fn follow(&mut self, leader: &dyn FeedModel) -> bool {
        let _ = leader;
        false
    }

    /// The feed as [`std::any::Any`], for [`FeedModel::follow`] to recognise a leader of its own
    /// model. Default: None.
    fn as_any(&self) -> Option<&dyn std::any::Any> {
        None
    }

    /// Kinetic plus gravitational energy of the feed, J (contact energy is not a state function
    /// with hysteretic laws and is left out).
    fn energy(&self, gravity_m_per_s2: [f64; 2], q: &[f64], v: &[f64]) -> f64;

    /// Total mass, kg.
    fn mass_kg(&self) -> f64;

    /// Lets the feed's mass follow `profile` in time (material poured in and discharged), or
    /// refuses with the reason. Default: refused.
    fn set_mass_profile(&mut self, profile: MassProfile) -> Result<(), String> {
        let _ = profile;
        Err(format!(
            "feed `{}` cannot change its mass during a run",
            self.name()
        ))
    }

    /// Centre of mass of the feed, m (world), if the model has positions.
    fn centre_of_mass(&self, q: &[f64]) -> Option<[f64; 2]> {
        let _ = q;
        None
    }

    /// The feed's pieces at `q` for pictures (world frame). Default: its centre of mass as a
    /// point, if it has one.
    fn shapes(&self, q: &[f64]) -> Vec<FeedShape> {
        self.centre_of_mass(q)
            .map(|at_m| vec![FeedShape::Point { at_m }])
            .unwrap_or_default()
    }

    /// Shortest natural period of the feed's contacts near rest, s (for step-size hints).
    fn fastest_period_s(&self, gravity_m_per_s2: [f64; 2]) -> Option<f64> {
        let _ = gravity_m_per_s2;
        None
    }

    /// The shortest period the explicit part of the splitting scheme `split_rk4` sees: that of
    /// [`FeedModel::fastest_period_s`] without the rates of the forces the model splits off
    /// ([`FeedModel::splits_rate_forces`]). Default: [`FeedModel::fastest_period_s`].
    fn fastest_period_without_rate_forces_s(&self, gravity_m_per_s2: [f64; 2]) -> Option<f64> {
        self.fastest_period_s(gravity_m_per_s2)
    }
}

impl Clone for Box<dyn FeedModel> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}
