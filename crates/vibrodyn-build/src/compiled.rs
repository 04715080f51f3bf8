//! A description compiled once into what every analysis runs: the multibody model, the feeds with
//! their own dynamics, the roles the analyses measure, the motors' supply channels, and the
//! linear model of the machine with its feeds as added mass.

use crate::machine::{assemble, FeedPass, HostedFeed};
use crate::{BuildError, Registry, Rules};
use std::cell::Cell;
use vibrodyn_description::{CoordinateSource, ExcitationFrequencyDescription, MachineDescription};
use vibrodyn_feed::FeedModel;
use vibrodyn_integrate::State;
use vibrodyn_mbs::FedMachine;
use vibrodyn_mbs::{Model, TimeFunction};

/// The values of a point that change the machine's parts: given at compile time.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Inputs {
    /// Mass of every feed, kg (default: each feed's `mass_kg`).
    pub feed_mass_kg: Option<f64>,
    /// Eccentricity of every rotor, m (default: each rotor's `eccentricity_m`).
    pub eccentricity_m: Option<f64>,
}

/// The parts the analyses measure, resolved in the compiled model.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Roles {
    /// The trough: its body index.
    pub trough: Option<usize>,
    /// The coordinate whose angle and speed are the excitation's phase and frequency.
    pub excitation_rotor: Option<usize>,
    /// The elements (indices into [`Model::elements`]) that make the foundation force (`None`:
    /// every element attached to the ground).
    pub foundation: Option<Vec<usize>>,
}

/// A motor of the machine and its supply channel.
#[derive(Debug, Clone, PartialEq)]
pub struct Motor {
    /// Its name.
    pub name: String,
    /// Its control channel (the synchronous speed), an index into [`Model::controls`].
    pub control: usize,
    /// The coordinate it drives.
    pub coordinate: usize,
    /// Breakdown torque, N m.
    pub stall_torque_n_m: f64,
    /// Slip at stall, rad/s.
    pub stall_slip_rad_s: f64,
}

/// A rotor of the machine.
#[derive(Debug, Clone, PartialEq)]
struct Rotor {
    /// Body index in the time-domain model.
    body: usize,
    /// Body index in the linear model.
    linear_body: Option<usize>,
    /// Eccentricity, m.
    eccentricity_m: f64,
}

thread_local! {
    static COMPILES: Cell<(usize, usize)> = const { Cell::new((0, 0)) };
}

/// How many machines and how many multibody models this thread has compiled: `(machines,
/// models)`. A point of a study compiles one machine; its model is compiled once for the time
/// domain and, when a feed has dynamics of its own, once more with the feed as added mass.
pub fn compile_count() -> (usize, usize) {
    COMPILES.with(Cell::get)
}

fn count(machines: usize, models: usize) {
    COMPILES.with(|c| {
        let (a, b) = c.get();
        c.set((a + machines, b + models));
    });
}

/// A machine description compiled for the analyses (see the module notes).
#[derive(Debug)]
pub struct CompiledMachine {
    description: MachineDescription,
    origin: String,
    inputs: Inputs,
    model: Model,
    linear: Option<Model>,
    feeds: Vec<HostedFeed>,
    roles: Roles,
    motors: Vec<Motor>,
    rotors: Vec<Rotor>,
    controls: Vec<TimeFunction>,
}

impl CompiledMachine {
    /// Compiles `description` (from `origin`, which labels errors) with the built-in registry.
    pub fn compile(description: &MachineDescription, origin: &str) -> Result<Self, BuildError> {
        Self::compile_with(
            description,
            origin,
            Registry::standard(),
            &Inputs::default(),
        )
    }

    /// Compiles `description` with the feed models and elements of `registry` and the build
    /// values `inputs`.
    pub fn compile_with(
        description: &MachineDescription,
        origin: &str,
        registry: &Registry,
        inputs: &Inputs,
    ) -> Result<Self, BuildError> {
        let rules = Rules {
            origin,
            prefix: "inputs",
        };
        if let Some(m) = inputs.feed_mass_kg {
            rules.positive("feed_mass_kg", m)?;
            if description.feeds.is_empty() {
                return Err(rules.fail("feed_mass_kg", "the description has no [[feed]]"));
            }
        }
        if let Some(e) = inputs.eccentricity_m {
            rules.non_negative("eccentricity_m", e)?;
            if description.rotors.is_empty() {
                return Err(rules.fail("eccentricity_m", "the description has no [[rotor]]"));
            }
        }
        let compile = |b: vibrodyn_mbs::ModelBuilder| {
            b.compile().map_err(|source| BuildError::Model {
                origin: origin.to_string(),
                source,
            })
        };
        let (builder, feeds, parts) = assemble(
            description,
            origin,
            registry,
            inputs,
            FeedPass::Dynamic,
            &[],
        )?;
        let model = compile(builder)?;
        let linear = if feeds.is_empty() {
            None
        } else {
            let (builder, _, _) = assemble(
                description,
                origin,
                registry,
                inputs,
                FeedPass::Linear,
                &parts,
            )?;
            Some(compile(builder)?)
        };
        count(1, 1 + usize::from(linear.is_some()));
        for (host, feed) in &feeds {
            if model.body_index(host).is_none() {
                return Err(BuildError::invalid(
                    origin,
                    format!("feed.{}.host", feed.name()),
                    format!("no body named `{host}`"),
                ));
            }
        }
        let mut machine = CompiledMachine {
            description: description.clone(),
            origin: origin.to_string(),
            inputs: *inputs,
            controls: model.default_controls(),
            roles: Roles::default(),
            motors: Vec::new(),
            rotors: Vec::new(),
            model,
            linear,
            feeds,
        };
        machine.resolve_parts()?;
        Ok(machine)
    }

    /// Finds the roles, motors and rotors in the compiled models.
    fn resolve_parts(&mut self) -> Result<(), BuildError> {
        let d = &self.description;
        let model = &self.model;
        let fail = |key: &str, rule: String| BuildError::invalid(&self.origin, key, rule);
        let roles = &d.machine.roles;
        let trough = match &roles.trough {
            Some(name) => model.body_index(name),
            None => {
                let mut hosts: Vec<&str> = d.feeds.iter().map(|f| f.host.as_str()).collect();
                hosts.dedup();
                match hosts.as_slice() {
                    [one] => model.body_index(one),
                    _ => None,
                }
            }
        };
        let rotor_name =
            roles
                .excitation_rotor
                .clone()
                .or_else(|| match &d.machine.excitation_frequency {
                    Some(ExcitationFrequencyDescription::RotorSpeed { rotor, .. }) => {
                        Some(rotor.clone())
                    }
                    _ => {
                        let own: Vec<&str> = d
                            .rotors
                            .iter()
                            .filter(|r| r.coordinate == CoordinateSource::Own)
                            .map(|r| r.name.as_str())
                            .collect();
                        (own.len() == 1).then(|| own[0].to_string())
                    }
                });
        // A rotor without a coordinate of its own (prescribed, in a driven variant) gives no
        // excitation phase; an analysis that needs one says so (`excitation_rotor()`).
        let excitation_rotor = rotor_name.and_then(|r| model.coordinate_index(&format!("{r}.phi")));
        let foundation = match &roles.foundation {
            None => None,
            Some(names) => Some(
                names
                    .iter()
                    .enumerate()
                    .map(|(k, n)| {
                        model
                            .elements()
                            .iter()
                            .position(|e| e.name() == n)
                            .ok_or_else(|| {
                                fail(
                                    &format!("machine.roles.foundation[{k}]"),
                                    format!("no element named `{n}`"),
                                )
                            })
                    })
                    .collect::<Result<Vec<_>, _>>()?,
            ),
        };
        self.roles = Roles {
            trough,
            excitation_rotor,
            foundation,
        };
        self.motors = model
            .elements()
            .iter()
            .filter_map(|e| e.as_motor())
            .map(|m| Motor {
                name: m.name().to_string(),
                control: model
                    .control_index(&vibrodyn_mbs::elements::KlossMotor::control_name(m.name()))
                    .unwrap_or(0),
                coordinate: m.coordinate_index(),
                stall_torque_n_m: m.stall_torque_n_m(),
                stall_slip_rad_s: m.stall_slip_rad_s(),
            })
            .collect();
        use vibrodyn_mbs::ForceElement;
        let linear = self.linear.as_ref();
        self.rotors = d
            .rotors
            .iter()
            .filter_map(|r| {
                let body = model.body_index(&r.name)?;
                Some(Rotor {
                    body,
                    linear_body: linear.and_then(|l| l.body_index(&r.name)),
                    eccentricity_m: -model.child_point_m(body)[0],
                })
            })
            .collect();
        Ok(())
    }

    /// The description as compiled (after `extends`).
    pub fn description(&self) -> &MachineDescription {
        &self.description
    }

    /// The machine's name.
    pub fn name(&self) -> &str {
        &self.description.machine.name
    }

    /// Where the description came from.
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// The build values it was compiled with.
    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    /// The time-domain multibody model (feeds with dynamics of their own are not in it).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The time-domain model, owned (the rest of the compiled machine dropped).
    pub fn into_model(self) -> Model {
        self.model
    }

    /// The model the linear analyses use: the machine with every feed as a part of it (feeds with
    /// dynamics of their own as added masses).
    pub fn linear_model_source(&self) -> &Model {
        self.linear.as_ref().unwrap_or(&self.model)
    }

    /// The feeds with dynamics of their own and their hosts' names, in description order.
    pub fn feeds(&self) -> impl Iterator<Item = (&str, &dyn FeedModel)> {
        self.feeds.iter().map(|(h, f)| (h.as_str(), f.as_ref()))
    }

    /// The roles, resolved.
    pub fn roles(&self) -> &Roles {
        &self.roles
    }

    /// The trough's body index, or an error that says how to declare it.
    pub fn trough(&self) -> Result<usize, BuildError> {
        self.roles.trough.ok_or_else(|| {
            BuildError::invalid(
                &self.origin,
                "machine.roles.trough",
                "this analysis measures the trough: name its body in `[machine.roles] trough = \
                 \"...\"` (needed unless every feed stands on one host)",
            )
        })
    }

    /// The excitation rotor's coordinate, or an error that says how to declare it.
    pub fn excitation_rotor(&self) -> Result<usize, BuildError> {
        self.roles.excitation_rotor.ok_or_else(|| {
            BuildError::invalid(
                &self.origin,
                "machine.roles.excitation_rotor",
                "this analysis needs the rotor whose speed is the excitation frequency: name it \
                 in `[machine.roles] excitation_rotor = \"...\"` (a rotor that owns its angle)",
            )
        })
    }

    /// The motors.
    pub fn motors(&self) -> &[Motor] {
        &self.motors
    }

    /// The values the control channels start a run with.
    pub fn controls(&self) -> &[TimeFunction] {
        &self.controls
    }

    /// Feeds every motor from a supply of synchronous speed `w` (a frequency inverter's set
    /// point; the slip at stall is kept). `Err` names the rule for a speed that is not positive
    /// and finite, or a machine without motors.
    pub fn set_supply(&mut self, w_rad_s: f64) -> Result<(), BuildError> {
        let r = Rules {
            origin: &self.origin,
            prefix: "inputs",
        };
        r.positive("synchronous_speed_rad_s", w_rad_s)?;
        if self.motors.is_empty() {
            return Err(r.fail(
                "synchronous_speed_rad_s",
                "sets the motors' synchronous speed, but the description has no [[motor]]",
            ));
        }
        for m in &self.motors {
            self.controls[m.control] = TimeFunction::Constant { value: w_rad_s };
        }
        Ok(())
    }

    /// The motors' common supply at the start (None without motors or with motors on supplies
    /// of different speeds), rad/s.
    pub fn supply_rad_s(&self) -> Option<f64> {
        let mut speeds = self
            .motors
            .iter()
            .map(|m| self.controls[m.control].value(0.0));
        let first = speeds.next()?;
        speeds.all(|w| w == first).then_some(first)
    }

    /// The highest excitation frequency the machine starts with, rad/s: its fixed excitation
    /// frequency, else the fastest of its motors' supplies and its rotors' prescribed speeds
    /// (None without any).
    pub fn excitation_top_rad_s(&self) -> Option<f64> {
        use vibrodyn_description::{CoordinateSource, ExcitationFrequencyDescription};
        if let Some(ExcitationFrequencyDescription::Fixed { omega_rad_s }) =
            &self.description().machine.excitation_frequency
        {
            return Some(*omega_rad_s);
        }
        let supplies = self
            .motors
            .iter()
            .map(|m| self.controls[m.control].value(0.0));
        let prescribed = self
            .description()
            .rotors
            .iter()
            .filter_map(|r| match r.coordinate {
                CoordinateSource::PrescribedRate { rate, .. } => Some(rate.abs()),
                _ => None,
            });
        supplies
            .chain(prescribed)
            .filter(|w| w.is_finite())
            .reduce(f64::max)
    }

    /// The first rotor's eccentricity, m.
    pub fn eccentricity_m(&self) -> Option<f64> {
        self.rotors.first().map(|r| r.eccentricity_m)
    }

    /// Multiplies every rotor's eccentricity by `factor` (a model parameter, changed without
    /// compiling again).
    pub fn scale_eccentricity(&mut self, factor: f64) -> Result<(), BuildError> {
        let r = Rules {
            origin: &self.origin,
            prefix: "inputs",
        };
        for rotor in &mut self.rotors {
            let e = rotor.eccentricity_m * factor;
            r.non_negative("eccentricity_m", e)?;
            let point = [-e, 0.0];
            self.model
                .set_child_point_m(rotor.body, point)
                .map_err(|rule| r.fail("eccentricity_m", rule))?;
            if let (Some(l), Some(b)) = (self.linear.as_mut(), rotor.linear_body) {
                l.set_child_point_m(b, point)
                    .map_err(|rule| r.fail("eccentricity_m", rule))?;
            }
            rotor.eccentricity_m = e;
        }
        Ok(())
    }

    /// Scales the rotors' eccentricity so that the linear response (feeds as added mass) at the
    /// supply speed has the throw coefficient `k = A_n w^2 / g`; returns the linear throw before.
    pub fn aim_linear_throw(&mut self, k: f64) -> Result<f64, BuildError> {
        let r = Rules {
            origin: &self.origin,
            prefix: "inputs",
        };
        r.positive("throw", k)?;
        if self.rotors.is_empty() {
            return Err(r.fail("throw", "the description has no [[rotor]]"));
        }
        let omega = self.supply_rad_s().ok_or_else(|| {
            r.fail(
                "throw",
                "needs motors on one supply (its synchronous speed is the frequency)",
            )
        })?;
        let g = self.model.gravity();
        let g = g[0].hypot(g[1]);
        if g <= 0.0 {
            return Err(r.fail("throw", "needs gravity"));
        }
        let amplitude = self.linear_normal_amplitude(omega)?;
        let k_now = amplitude * omega * omega / g;
        if k_now.is_nan() || k_now <= 0.0 {
            return Err(r.fail("throw", "the trough does not move normal to its surface"));
        }
        self.scale_eccentricity(k / k_now)?;
        Ok(k_now)
    }

    /// Sets the mass of every feed with dynamics of its own in the linear model (where it is an
    /// added mass) to `mass_kg`: the linear start of a run whose feed mass varies in time.
    pub fn set_linear_feed_mass(&mut self, mass_kg: f64) -> Result<(), BuildError> {
        let r = Rules {
            origin: &self.origin,
            prefix: "inputs",
        };
        let Some(linear) = self.linear.as_mut() else {
            return Ok(());
        };
        for (_, feed) in &self.feeds {
            if let Some(b) = linear.body_index(feed.name()) {
                linear
                    .set_body_mass_kg(b, mass_kg)
                    .map_err(|rule| r.fail("feed_mass_kg", rule))?;
            }
        }
        Ok(())
    }

    /// A fresh run started on the linear steady state at `omega_rad_s` (feeds at rest on their
    /// hosts): the system and its initial state.
    pub fn start_at(&self, omega_rad_s: f64) -> Result<(FedMachine<'_>, State), BuildError> {
        let start = self.linear_start(omega_rad_s)?;
        let (qm, vm) = start.state_for(&self.model, 0.0);
        let mut system = self.system();
        let (q, v) = system.initial_state(&qm, &vm);
        Ok((system, State::new(q, v)))
    }

    /// The machine at rest: its static equilibrium under gravity (rotor angles at 0), the feeds at
    /// rest on their hosts; `offset` (coordinate name, displacement) is added to the machine's
    /// coordinates first (a mode shape to draw). Returns the full state `(q, v)` of
    /// [`Self::system`].
    pub fn rest_state(&self, offset: &[(String, f64)]) -> Result<(Vec<f64>, Vec<f64>), BuildError> {
        let linearized = self.linearize()?;
        let mut qm = vec![0.0; self.model.dof()];
        for (j, c) in self.model.coordinates().iter().enumerate() {
            if let Some(i) = linearized.names.iter().position(|n| *n == c.name) {
                qm[j] = linearized.q_eq[i];
            }
            qm[j] += offset
                .iter()
                .filter(|(n, _)| *n == c.name)
                .map(|(_, x)| x)
                .sum::<f64>();
        }
        let vm = vec![0.0; qm.len()];
        Ok(self.system().initial_state(&qm, &vm))
    }

    /// A fresh run of the machine: the model's mutable data with the controls as set, and a copy
    /// of every feed in its compiled state on its host.
    pub fn system(&self) -> FedMachine<'_> {
        let mut system =
            FedMachine::new(&self.model).with_foundation(self.roles.foundation.clone());
        for (host, feed) in &self.feeds {
            // Hosts were checked when the machine was compiled.
            if let Ok(s) = system.clone().with_feed(host, feed.clone_box()) {
                system = s;
            }
        }
        for (i, c) in self.controls.iter().enumerate() {
            let _ = system.set_control(i, *c);
        }
        system
    }
}
