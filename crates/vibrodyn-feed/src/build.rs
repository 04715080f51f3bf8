//! A machine and its feeds from a machine description.

use crate::LayeredColumns;
use vibrodyn_description::{FeedDescription, MachineDescription, MassSplit};
use vibrodyn_mbs::{Model, ModelError};

/// Why a fed machine could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FeedError {
    /// The machine does not compile.
    #[error("the machine does not compile: {0}")]
    Model(#[from] ModelError),
}

/// The compiled machine (added-mass feeds are bodies of it) and the column feeds with their host
/// names, ready for [`crate::FedMachine::with_feed`].
pub fn build_machine(
    machine: &MachineDescription,
) -> Result<(Model, Vec<(String, LayeredColumns)>), FeedError> {
    let model = Model::from_description(machine)?;
    let mut columns = Vec::new();
    for feed in &machine.feeds {
        if let FeedDescription::Columns(c) = feed {
            let masses = match c.mass_split {
                MassSplit::Equal => {
                    LayeredColumns::equal_split(c.mass_kg, c.columns_x_m.len(), c.layers)
                }
            };
            columns.push((
                c.host.clone(),
                LayeredColumns::new(
                    &c.name,
                    c.columns_x_m.clone(),
                    c.surface_y_m,
                    c.layers,
                    masses,
                    c.contact,
                ),
            ));
        }
    }
    Ok((model, columns))
}
