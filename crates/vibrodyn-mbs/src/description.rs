//! Builds a multibody model from a machine description (`vibrodyn-description`).
//!
//! The mapping is one to one: a `[[body]]` becomes a [`BodySpec`] with its joint (a body without a
//! joint is a lumped mass on a prismatic joint along world x to the ground); a `[[spring]]` a
//! [`SpringDamper`] (along world x unless a geometry is given); a `[[rotor]]` a body of the
//! unbalance mass on a revolute joint at its axis, centre of mass `eccentricity_m` from the axis; a
//! `[[motor]]` a [`KlossMotor`]; a `[[drag]]` a [`BearingDrag`]; an `[[excitation]]` a
//! [`HarmonicForce`] along world x at the body's centre of mass, at the machine's fixed excitation
//! frequency; an added-mass `[[feed]]` a body on a prismatic joint along the host's surface (column
//! feeds are attached by `vibrodyn-feed`).

use crate::elements::{
    Attachment, BearingDrag, HarmonicForce, KlossMotor, SpringDamper, SpringGeometry, StallSpeed,
};
use crate::{BodySpec, JointMotion, JointSpec, Model, ModelBuilder, ModelError, Ref, TimeFunction};
use vibrodyn_description::{
    CoordinateSource, ExcitationFrequencyDescription, ExcitationKind, FeedDescription,
    JointDescription, JointKind, MachineDescription, SpringGeometryDescription, GROUND,
};
use vibrodyn_harmonic::AmplitudeLaw;

impl Model {
    /// Compiles a validated machine description into a model.
    pub fn from_description(machine: &MachineDescription) -> Result<Model, ModelError> {
        builder_from_description(machine)?.compile()
    }
}

/// The builder of a validated machine description (to add parts in Rust before compiling).
pub fn builder_from_description(machine: &MachineDescription) -> Result<ModelBuilder, ModelError> {
    let mut b = ModelBuilder::new().gravity(machine.machine.gravity_m_per_s2);
    for body in &machine.bodies {
        let joint = match &body.joint {
            Some(j) => joint_spec(j, &body.name)?,
            None => JointSpec::prismatic(GROUND, [1.0, 0.0]),
        };
        let mut spec = BodySpec::new(&body.name, body.mass_kg, joint).inertia(body.inertia_kg_m2);
        for (name, at) in &body.points {
            spec = spec.point(name, *at);
        }
        b = b.body(spec);
    }
    for rotor in &machine.rotors {
        let joint = JointSpec {
            parent: rotor.body.clone(),
            parent_point_m: rotor.at_m,
            child_point_m: [-rotor.eccentricity_m, 0.0],
            angle_offset_rad: rotor.angle_offset_rad,
            motion: JointMotion::Revolute {
                angle: reference(&rotor.coordinate),
            },
        };
        b = b.body(
            BodySpec::new(&rotor.name, rotor.mass_kg, joint).inertia(rotor.polar_inertia_kg_m2),
        );
    }
    for feed in &machine.feeds {
        // Added mass is a body (free along the surface, moving with the host normal to it); the
        // column feed has its own dynamics and is attached by `vibrodyn-feed`.
        if let FeedDescription::AddedMass {
            name,
            host,
            mass_kg,
            surface_angle_rad,
        } = feed
        {
            let axis = [surface_angle_rad.cos(), surface_angle_rad.sin()];
            b = b.body(BodySpec::new(
                name,
                *mass_kg,
                JointSpec::prismatic(host, axis),
            ));
        }
    }
    for s in &machine.springs {
        let geometry = match s.geometry {
            None => SpringGeometry::FixedDirection {
                direction: [1.0, 0.0],
            },
            Some(SpringGeometryDescription::FixedDirection {
                direction_angle_rad,
            }) => SpringGeometry::FixedDirection {
                direction: [direction_angle_rad.cos(), direction_angle_rad.sin()],
            },
            Some(SpringGeometryDescription::PointToPoint { free_length_m }) => {
                SpringGeometry::PointToPoint { free_length_m }
            }
        };
        b = b.element(
            SpringDamper::new(
                &s.name,
                Attachment::new(&s.from, s.from_point_m),
                Attachment::new(&s.to, s.to_point_m),
                geometry,
                s.stiffness_n_per_m,
            )
            .damping(s.damping),
        );
    }
    for m in &machine.motors {
        b = b.element(KlossMotor::new(
            &m.name,
            &format!("{}.phi", m.rotor),
            m.stall_torque_n_m,
            TimeFunction::Constant {
                value: m.synchronous_speed_rad_s,
            },
            StallSpeed::Fixed(m.stall_speed_rad_s),
        ));
    }
    for d in &machine.drags {
        b = b.element(BearingDrag::new(
            &d.name,
            &format!("{}.phi", d.rotor),
            d.viscous_n_m_s,
            d.quadratic_n_m_s2,
        ));
    }
    let fixed_omega = match &machine.machine.excitation_frequency {
        Some(ExcitationFrequencyDescription::Fixed { omega_rad_s }) => {
            b = b.excitation_frequency_fixed(*omega_rad_s);
            Some(*omega_rad_s)
        }
        Some(ExcitationFrequencyDescription::RotorSpeed { rotor, min_rad_s }) => {
            b = b.excitation_frequency_from(&format!("{rotor}.phi"), *min_rad_s);
            None
        }
        None => {
            if let Some(r) = machine.rotors.first() {
                b = b.excitation_frequency_from(&format!("{}.phi", r.name), 1.0);
            }
            None
        }
    };
    for e in &machine.excitations {
        let Some(omega) = fixed_omega else {
            return Err(ModelError::Invalid {
                key: format!("excitation[{}]", e.name),
                rule: "a prescribed harmonic force in the time domain needs \
                       `machine.excitation_frequency = { kind = \"fixed\", omega_rad_s = ... }`"
                    .into(),
            });
        };
        let amplitude = match e.force {
            ExcitationKind::ConstantAmplitude { amplitude_n } => {
                AmplitudeLaw::Constant { amplitude_n }
            }
            ExcitationKind::RotatingUnbalance { .. } => AmplitudeLaw::Unbalance {
                unbalance_kg_m: e.unbalance_kg_m().unwrap_or(0.0),
            },
        };
        b = b.element(HarmonicForce::new(
            &e.name,
            &e.body,
            [0.0, 0.0],
            [1.0, 0.0],
            amplitude,
            omega,
            e.phase_rad,
        ));
    }
    Ok(b)
}

fn reference(source: &CoordinateSource) -> Ref {
    match source {
        CoordinateSource::Own => Ref::own(),
        CoordinateSource::Shared { coordinate, ratio } => Ref::Shared {
            coordinate: coordinate.clone(),
            ratio: *ratio,
        },
        CoordinateSource::PrescribedRate { initial, rate } => {
            Ref::Prescribed(TimeFunction::Linear {
                initial: *initial,
                rate: *rate,
            })
        }
    }
}

fn joint_spec(j: &JointDescription, body: &str) -> Result<JointSpec, ModelError> {
    let motion = match j.kind {
        JointKind::Free => JointMotion::Free,
        JointKind::Fixed => JointMotion::Fixed,
        JointKind::Revolute => JointMotion::Revolute {
            angle: reference(&j.coordinate),
        },
        JointKind::Prismatic => {
            let Some(a) = j.axis_angle_rad else {
                return Err(ModelError::Invalid {
                    key: format!("body[{body}].joint.axis_angle_rad"),
                    rule: "a prismatic joint needs its axis".into(),
                });
            };
            JointMotion::Prismatic {
                axis: [a.cos(), a.sin()],
                along: reference(&j.coordinate),
            }
        }
    };
    Ok(JointSpec {
        parent: j.parent.clone(),
        parent_point_m: j.at_parent_m,
        child_point_m: j.at_child_m,
        angle_offset_rad: j.angle_offset_rad,
        motion,
    })
}
