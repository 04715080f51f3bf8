//! One description, both analyses: the linear frequency-response model of any machine
//! description (lumped directly; multibody by static equilibrium and linearization).

use crate::{EquilibriumOptions, Linearization, Model, ModelError, SimulationError};
use vibrodyn_description::{CoordinateSource, FeedDescription, MachineDescription};
use vibrodyn_harmonic::LinearModel;

/// Why a description has no linear model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The description does not compile to a model.
    #[error("the machine does not compile: {0}")]
    Model(#[from] ModelError),
    /// The static equilibrium was not found.
    #[error(transparent)]
    Simulation(#[from] SimulationError),
    /// The machine cannot be linearized as described.
    #[error("{key}: {rule}")]
    Unsupported {
        /// The key concerned.
        key: String,
        /// Why.
        rule: String,
    },
}

/// The linear model of `machine` for the frequency-response solver.
///
/// A lumped description maps directly ([`LinearModel::from_description`]). A multibody one is
/// compiled, its static equilibrium found under gravity with the rotor angles held, and it is
/// linearized about it with every rotor that owns its angle turning at the analysis frequency
/// (geared rotors follow through their ratio); motors and drag do not enter. Column feeds enter as
/// added mass on their host.
pub fn linear_model(machine: &MachineDescription) -> Result<LinearModel, AnalysisError> {
    if !machine.is_multibody() {
        return Ok(LinearModel::from_description(machine));
    }
    for (i, r) in machine.rotors.iter().enumerate() {
        if matches!(r.coordinate, CoordinateSource::PrescribedRate { .. }) {
            return Err(AnalysisError::Unsupported {
                key: format!("rotor[{i}].coordinate"),
                rule: format!(
                    "rotor `{}` has a prescribed motion; give it its own coordinate to compute a \
                     frequency response (the analysis turns it at each frequency)",
                    r.name
                ),
            });
        }
    }
    Ok(linearize_description(machine)?.linearization.linear)
}

/// A multibody description linearized about its static equilibrium.
#[derive(Debug)]
pub struct LinearizedDescription {
    /// The compiled model (feeds other than added mass replaced by added mass).
    pub model: Model,
    /// Static equilibrium, rotor angles held at 0.
    pub q_eq: Vec<f64>,
    /// Drive coordinates (index, speed ratio): every rotor that owns its angle.
    pub drives: Vec<(usize, f64)>,
    /// The linearization about `q_eq` with the drives turning.
    pub linearization: Linearization,
}

/// Compiles `machine` with every feed as added mass on its host (the linear limit of a feed
/// that stays in contact and slides freely along the surface), finds its static equilibrium with
/// the rotor angles held, and linearizes it with the own-coordinate rotors turning.
pub fn linearize_description(
    machine: &MachineDescription,
) -> Result<LinearizedDescription, AnalysisError> {
    let mut machine = machine.clone();
    for feed in &mut machine.feeds {
        if !matches!(feed, FeedDescription::AddedMass { .. }) {
            *feed = FeedDescription::AddedMass {
                name: feed.name().to_string(),
                host: feed.host().to_string(),
                mass_kg: feed.mass_kg(),
                surface_angle_rad: 0.0,
            };
        }
    }
    let model = Model::from_description(&machine)?;
    let drives: Vec<(usize, f64)> = machine
        .rotors
        .iter()
        .filter(|r| r.coordinate == CoordinateSource::Own)
        .filter_map(|r| model.coordinate_index(&format!("{}.phi", r.name)))
        .map(|i| (i, 1.0))
        .collect();
    let options = EquilibriumOptions {
        held: drives.iter().map(|d| d.0).collect(),
        ..Default::default()
    };
    let q_eq = model.static_equilibrium(0.0, &vec![0.0; model.dof()], &options)?;
    let linearization = model.linearize(0.0, &q_eq, &drives);
    Ok(LinearizedDescription {
        model,
        q_eq,
        drives,
        linearization,
    })
}
