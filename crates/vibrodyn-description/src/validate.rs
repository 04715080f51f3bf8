//! The rules a machine description must satisfy, each reported with the key it concerns.

use crate::{DampingDescription, DescriptionError, ExcitationKind, MachineDescription, GROUND};
use std::collections::HashSet;

struct Checker<'a> {
    origin: &'a str,
}

impl Checker<'_> {
    fn fail(&self, key: String, rule: impl Into<String>) -> DescriptionError {
        DescriptionError::Invalid {
            origin: self.origin.to_string(),
            key,
            rule: rule.into(),
        }
    }

    fn positive(&self, key: String, value: f64) -> Result<(), DescriptionError> {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(self.fail(key, format!("must be positive and finite (got {value})")))
        }
    }

    fn non_negative(&self, key: String, value: f64) -> Result<(), DescriptionError> {
        if value.is_finite() && value >= 0.0 {
            Ok(())
        } else {
            Err(self.fail(
                key,
                format!("must be non-negative and finite (got {value})"),
            ))
        }
    }

    fn finite(&self, key: String, value: f64) -> Result<(), DescriptionError> {
        if value.is_finite() {
            Ok(())
        } else {
            Err(self.fail(key, format!("must be finite (got {value})")))
        }
    }

    fn name(
        &self,
        key: String,
        name: &str,
        seen: &mut HashSet<String>,
    ) -> Result<(), DescriptionError> {
        if name.trim().is_empty() {
            return Err(self.fail(key, "must not be empty"));
        }
        if !seen.insert(name.to_string()) {
            return Err(self.fail(key, format!("name `{name}` is used twice")));
        }
        Ok(())
    }
}

/// Validates `machine`; `origin` labels the errors.
pub(crate) fn validate(machine: &MachineDescription, origin: &str) -> Result<(), DescriptionError> {
    let c = Checker { origin };
    if machine.machine.name.trim().is_empty() {
        return Err(c.fail("machine.name".into(), "must not be empty"));
    }
    if machine.bodies.is_empty() {
        return Err(c.fail("body".into(), "a machine needs at least one [[body]]"));
    }
    let mut body_names = HashSet::new();
    for (i, body) in machine.bodies.iter().enumerate() {
        c.name(format!("body[{i}].name"), &body.name, &mut body_names)?;
        if body.name == GROUND {
            return Err(c.fail(
                format!("body[{i}].name"),
                format!("`{GROUND}` is reserved for the foundation"),
            ));
        }
        c.positive(format!("body[{i}].mass_kg"), body.mass_kg)?;
    }
    let end_exists = |name: &str| name == GROUND || body_names.contains(name);
    let mut spring_names = HashSet::new();
    for (i, spring) in machine.springs.iter().enumerate() {
        c.name(format!("spring[{i}].name"), &spring.name, &mut spring_names)?;
        for (end, value) in [("from", &spring.from), ("to", &spring.to)] {
            if !end_exists(value) {
                return Err(c.fail(
                    format!("spring[{i}].{end}"),
                    format!(
                        "refers to unknown body `{value}` (known: {}, {GROUND})",
                        known(machine)
                    ),
                ));
            }
        }
        if spring.from == spring.to {
            return Err(c.fail(
                format!("spring[{i}].to"),
                format!(
                    "a spring must connect two different ends (both are `{}`)",
                    spring.to
                ),
            ));
        }
        c.non_negative(
            format!("spring[{i}].stiffness_n_per_m"),
            spring.stiffness_n_per_m,
        )?;
        match spring.damping {
            DampingDescription::None => {}
            DampingDescription::Viscous {
                coefficient_n_s_per_m,
            } => c.non_negative(
                format!("spring[{i}].damping.coefficient_n_s_per_m"),
                coefficient_n_s_per_m,
            )?,
            DampingDescription::Hysteretic { loss_factor_psi } => c.non_negative(
                format!("spring[{i}].damping.loss_factor_psi"),
                loss_factor_psi,
            )?,
        }
    }
    let mut excitation_names = HashSet::new();
    for (i, exc) in machine.excitations.iter().enumerate() {
        c.name(
            format!("excitation[{i}].name"),
            &exc.name,
            &mut excitation_names,
        )?;
        if !body_names.contains(&exc.body) {
            return Err(c.fail(
                format!("excitation[{i}].body"),
                format!(
                    "refers to unknown body `{}` (known: {})",
                    exc.body,
                    known(machine)
                ),
            ));
        }
        c.finite(format!("excitation[{i}].phase_rad"), exc.phase_rad)?;
        let key = |k: &str| format!("excitation[{i}].force.{k}");
        match exc.force {
            ExcitationKind::ConstantAmplitude { amplitude_n } => {
                c.non_negative(key("amplitude_n"), amplitude_n)?
            }
            ExcitationKind::RotatingUnbalance {
                unbalance_kg_m,
                rated_force_n,
                rated_omega_rad_s,
            } => match (unbalance_kg_m, rated_force_n, rated_omega_rad_s) {
                (Some(me), None, None) => c.non_negative(key("unbalance_kg_m"), me)?,
                (None, Some(p0), Some(w0)) => {
                    c.non_negative(key("rated_force_n"), p0)?;
                    c.positive(key("rated_omega_rad_s"), w0)?;
                }
                _ => {
                    return Err(c.fail(
                        format!("excitation[{i}].force"),
                        "a rotating unbalance needs either `unbalance_kg_m` alone, or \
                         `rated_force_n` together with `rated_omega_rad_s`",
                    ))
                }
            },
        }
    }
    Ok(())
}

fn known(machine: &MachineDescription) -> String {
    machine
        .bodies
        .iter()
        .map(|b| format!("`{}`", b.name))
        .collect::<Vec<_>>()
        .join(", ")
}
