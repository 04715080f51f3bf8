//! The rapier bed as a feed model: no coordinates in the machine's state; rapier steps in its own
//! time, once the machine has advanced by rapier's time step (at the first accepted step at or
//! past each multiple of it). A measuring copy of a run follows the run's feed
//! ([`FeedModel::follow`]): it takes over the last step's load and the bed's energy and centre of
//! mass instead of stepping a world of its own.

use vibrodyn_feed::{CoordinateKind, FeedModel, FeedPower, HostLoad, HostState};

use crate::bed::RapierBed;
use crate::world::{RapierWorld, StepLoad};

/// A settled rapier bed on a host body. Its load on the host is constant between rapier steps:
/// the mean of the last step (the settled weight before the first).
#[derive(Debug, Clone)]
pub struct RapierBedFeed {
    name: String,
    bed: RapierBed,
    world: Option<RapierWorld>,
    load: StepLoad,
    /// Time of the last rapier step (or of the placement), s.
    last_step_t: f64,
    /// What the bed's world was after the last rapier step (or the placement).
    after_step: WorldSummary,
    /// True once this feed follows a leader's ([`FeedModel::follow`]): it has no world of its
    /// own and reports the leader's last step.
    following: bool,
}

/// The measures of a world that a following copy needs: its energy and centre of mass.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct WorldSummary {
    energy_j: f64,
    centre_of_mass_m: [f64; 2],
}

impl WorldSummary {
    fn of(world: &RapierWorld) -> Self {
        WorldSummary {
            energy_j: world.energy_j(),
            centre_of_mass_m: world.centre_of_mass_m(),
        }
    }
}

impl RapierBedFeed {
    /// The feed `name` that starts from the settled `bed`.
    pub fn new(name: &str, bed: RapierBed) -> Self {
        RapierBedFeed {
            name: name.to_string(),
            bed,
            world: None,
            load: StepLoad::default(),
            last_step_t: 0.0,
            after_step: WorldSummary::default(),
            following: false,
        }
    }

    /// The settled bed.
    pub fn bed(&self) -> &RapierBed {
        &self.bed
    }

    /// The world, once placed on the host (by the first evaluation); None for a feed that
    /// follows another's ([`FeedModel::follow`]).
    pub fn world(&self) -> Option<&RapierWorld> {
        self.world.as_ref()
    }

    /// Places the settled bed on the host at `host` (time `t`), with the settled weight as load.
    fn place(&mut self, t: f64, host: &HostState) {
        let world = self.bed.world_at(host);
        let c = world.centre_of_mass_m();
        let g = self.bed.spec.gravity_m_per_s2;
        let m = world.mass_kg();
        let f = [m * g[0], m * g[1]];
        let arm = [c[0] - host.position_m[0], c[1] - host.position_m[1]];
        self.load = StepLoad {
            force_n: f,
            torque_n_m: arm[0] * f[1] - arm[1] * f[0],
            dissipation_w: 0.0,
        };
        self.last_step_t = t;
        self.after_step = WorldSummary::of(&world);
        self.world = Some(world);
    }

    fn host_load(&self) -> HostLoad {
        HostLoad {
            force_n: self.load.force_n,
            torque_n_m: self.load.torque_n_m,
        }
    }
}

impl FeedModel for RapierBedFeed {
    fn name(&self) -> &str {
        &self.name
    }

    /// None: the balls live in rapier's world, not in the machine's state.
    fn dof(&self) -> usize {
        0
    }

    fn coordinate_name(&self, i: usize) -> String {
        format!("{}.none{i}", self.name)
    }

    fn coordinate_kind(&self, _i: usize) -> CoordinateKind {
        CoordinateKind::Translation
    }

    fn clone_box(&self) -> Box<dyn FeedModel> {
        Box::new(self.clone())
    }

    /// Its world steps in its own time between the machine's steps.
    fn keeps_history(&self) -> bool {
        true
    }

    fn initial_state(
        &self,
        _host: &HostState,
        _gravity_m_per_s2: [f64; 2],
    ) -> (Vec<f64>, Vec<f64>) {
        (Vec::new(), Vec::new())
    }

    /// The load of the last rapier step (held over the machine's stages and steps).
    fn evaluate(
        &mut self,
        t: f64,
        host: &HostState,
        _gravity_m_per_s2: [f64; 2],
        _q: &[f64],
        _v: &[f64],
        _a: &mut [f64],
    ) -> HostLoad {
        if self.world.is_none() && !self.following {
            self.place(t, host);
        }
        self.host_load()
    }

    /// `contact_w`: the power the bed dissipated in its last rapier step (rapier's contacts
    /// keep no elastic energy worth counting).
    fn power(&mut self, _host: &HostState, _q: &[f64], _v: &[f64]) -> FeedPower {
        FeedPower {
            contact_w: self.load.dissipation_w,
            friction_w: 0.0,
        }
    }

    /// Takes over a rapier bed's last step (its load, time, energy and centre of mass) and
    /// drops this feed's own world: a measuring copy then reports exactly what the run's bed
    /// would, without stepping rapier a second time. False for another model, another bed size or
    /// a leader not yet placed on its host.
    fn follow(&mut self, leader: &dyn FeedModel) -> bool {
        let Some(leader) = leader
            .as_any()
            .and_then(|a| a.downcast_ref::<RapierBedFeed>())
        else {
            return false;
        };
        if leader.bed.len() != self.bed.len() || leader.following || leader.world.is_none() {
            return false;
        }
        self.load = leader.load;
        self.last_step_t = leader.last_step_t;
        self.after_step = leader.after_step;
        self.world = None;
        self.following = true;
        true
    }

    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }

    /// Steps rapier once for every whole rapier step the machine has passed (nothing for a
    /// feed that follows another's: [`FeedModel::follow`] brought its state).
    fn accept_step(&mut self, t: f64, host: &HostState, _q: &[f64], _v: &[f64]) {
        if self.following {
            return;
        }
        if self.world.is_none() {
            self.place(t, host);
            return;
        }
        // One rapier step per whole step of its own that the machine has passed (none while a
        // machine step is shorter than rapier's; several when it is longer).
        let dt = self.bed.spec.time_step_s;
        let Some(world) = self.world.as_mut() else {
            return;
        };
        let mut stepped = false;
        while t - self.last_step_t >= dt * (1.0 - 1e-6) {
            self.load = world.step(host);
            self.last_step_t += dt;
            stepped = true;
        }
        if stepped {
            self.after_step = WorldSummary::of(world);
        }
    }

    fn energy(&self, _gravity_m_per_s2: [f64; 2], _q: &[f64], _v: &[f64]) -> f64 {
        self.after_step.energy_j
    }

    fn mass_kg(&self) -> f64 {
        self.bed.mass_kg()
    }

    fn centre_of_mass(&self, _q: &[f64]) -> Option<[f64; 2]> {
        (self.world.is_some() || self.following).then_some(self.after_step.centre_of_mass_m)
    }
}
