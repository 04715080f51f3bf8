//! The rules a machine description must satisfy, each reported with the key it concerns.

use crate::{
    BedEndsDescription, CoordinateSource, DampingDescription, DescriptionError,
    ExcitationFrequencyDescription, ExcitationKind, FeedDescription, JointKind, MachineDescription,
    ParticleBedDescription, ParticleShapeDescription, RadiiDescription, RapierBedDescription,
    SpringGeometryDescription, GROUND,
};
use std::collections::HashSet;
use vibrodyn_contact::TangentialLaw;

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

    fn finite_pair(&self, key: String, value: [f64; 2]) -> Result<(), DescriptionError> {
        if value.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(self.fail(key, format!("must be finite (got {value:?})")))
        }
    }

    fn parent(
        &self,
        key: String,
        parent: &str,
        child: &str,
        machine: &MachineDescription,
    ) -> Result<(), DescriptionError> {
        if parent == child {
            return Err(self.fail(key, format!("body `{child}` cannot be its own parent")));
        }
        if parent != GROUND && machine.body_index(parent).is_none() {
            return Err(self.fail(
                key,
                format!(
                    "refers to unknown body `{parent}` (known: {}, {GROUND})",
                    known(machine)
                ),
            ));
        }
        Ok(())
    }

    fn coordinate(&self, key: String, source: &CoordinateSource) -> Result<(), DescriptionError> {
        match source {
            CoordinateSource::Own => Ok(()),
            CoordinateSource::Shared { coordinate, ratio } => {
                if coordinate.trim().is_empty() {
                    return Err(self.fail(format!("{key}.coordinate"), "must not be empty"));
                }
                if !(ratio.is_finite() && *ratio != 0.0) {
                    return Err(self.fail(
                        format!("{key}.ratio"),
                        format!("must be finite and non-zero (got {ratio})"),
                    ));
                }
                Ok(())
            }
            CoordinateSource::PrescribedRate { initial, rate } => {
                self.finite(format!("{key}.initial"), *initial)?;
                self.finite(format!("{key}.rate"), *rate)
            }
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
        c.non_negative(format!("body[{i}].inertia_kg_m2"), body.inertia_kg_m2)?;
        for (point, at) in &body.points {
            c.finite_pair(format!("body[{i}].points.{point}"), *at)?;
        }
    }
    for (i, rotor) in machine.rotors.iter().enumerate() {
        c.name(format!("rotor[{i}].name"), &rotor.name, &mut body_names)?;
    }
    for (i, body) in machine.bodies.iter().enumerate() {
        if let Some(joint) = &body.joint {
            let key = |k: &str| format!("body[{i}].joint.{k}");
            c.parent(key("parent"), &joint.parent, &body.name, machine)?;
            c.finite_pair(key("at_parent_m"), joint.at_parent_m)?;
            c.finite_pair(key("at_child_m"), joint.at_child_m)?;
            c.finite(key("angle_offset_rad"), joint.angle_offset_rad)?;
            match (joint.kind, joint.axis_angle_rad) {
                (JointKind::Prismatic, None) => {
                    return Err(c.fail(key("axis_angle_rad"), "a prismatic joint needs its axis"))
                }
                (JointKind::Prismatic, Some(a)) => c.finite(key("axis_angle_rad"), a)?,
                (_, Some(_)) => {
                    return Err(c.fail(key("axis_angle_rad"), "only a prismatic joint has an axis"))
                }
                _ => {}
            }
            let single = matches!(joint.kind, JointKind::Prismatic | JointKind::Revolute);
            if !single && joint.coordinate != CoordinateSource::Own {
                return Err(c.fail(
                    key("coordinate"),
                    "only prismatic and revolute joints take a shared or prescribed coordinate",
                ));
            }
            c.coordinate(key("coordinate"), &joint.coordinate)?;
        }
    }
    for (i, rotor) in machine.rotors.iter().enumerate() {
        let key = |k: &str| format!("rotor[{i}].{k}");
        if machine.body_index(&rotor.body).is_none() {
            return Err(c.fail(
                key("body"),
                format!(
                    "refers to unknown body `{}` (known: {})",
                    rotor.body,
                    known(machine)
                ),
            ));
        }
        c.finite_pair(key("at_m"), rotor.at_m)?;
        c.positive(key("mass_kg"), rotor.mass_kg)?;
        c.non_negative(key("eccentricity_m"), rotor.eccentricity_m)?;
        c.non_negative(key("polar_inertia_kg_m2"), rotor.polar_inertia_kg_m2)?;
        c.finite(key("angle_offset_rad"), rotor.angle_offset_rad)?;
        c.coordinate(key("coordinate"), &rotor.coordinate)?;
    }
    let rotor_exists = |name: &str| machine.rotors.iter().any(|r| r.name == name);
    let mut drive_names = HashSet::new();
    for (i, motor) in machine.motors.iter().enumerate() {
        let key = |k: &str| format!("motor[{i}].{k}");
        c.name(key("name"), &motor.name, &mut drive_names)?;
        if !rotor_exists(&motor.rotor) {
            return Err(c.fail(
                key("rotor"),
                format!("refers to unknown rotor `{}`", motor.rotor),
            ));
        }
        c.positive(key("stall_torque_n_m"), motor.stall_torque_n_m)?;
        c.finite(
            key("synchronous_speed_rad_s"),
            motor.synchronous_speed_rad_s,
        )?;
        c.finite(key("stall_speed_rad_s"), motor.stall_speed_rad_s)?;
        if motor.stall_speed_rad_s >= motor.synchronous_speed_rad_s {
            return Err(c.fail(
                key("stall_speed_rad_s"),
                format!(
                    "must be below the synchronous speed ({} >= {})",
                    motor.stall_speed_rad_s, motor.synchronous_speed_rad_s
                ),
            ));
        }
    }
    for (i, drag) in machine.drags.iter().enumerate() {
        let key = |k: &str| format!("drag[{i}].{k}");
        c.name(key("name"), &drag.name, &mut drive_names)?;
        if !rotor_exists(&drag.rotor) {
            return Err(c.fail(
                key("rotor"),
                format!("refers to unknown rotor `{}`", drag.rotor),
            ));
        }
        c.non_negative(key("viscous_n_m_s"), drag.viscous_n_m_s)?;
        c.non_negative(key("quadratic_n_m_s2"), drag.quadratic_n_m_s2)?;
    }
    for (k, g) in machine.machine.gravity_m_per_s2.iter().enumerate() {
        c.finite(format!("machine.gravity_m_per_s2[{k}]"), *g)?;
    }
    match &machine.machine.excitation_frequency {
        Some(ExcitationFrequencyDescription::Fixed { omega_rad_s }) => c.positive(
            "machine.excitation_frequency.omega_rad_s".into(),
            *omega_rad_s,
        )?,
        Some(ExcitationFrequencyDescription::RotorSpeed { rotor, min_rad_s }) => {
            if !rotor_exists(rotor) {
                return Err(c.fail(
                    "machine.excitation_frequency.rotor".into(),
                    format!("refers to unknown rotor `{rotor}`"),
                ));
            }
            c.positive("machine.excitation_frequency.min_rad_s".into(), *min_rad_s)?
        }
        None => {}
    }
    let mut feed_names = HashSet::new();
    for (i, feed) in machine.feeds.iter().enumerate() {
        let key = |k: &str| format!("feed[{i}].{k}");
        c.name(key("name"), feed.name(), &mut feed_names)?;
        if machine.body_index(feed.host()).is_none() {
            return Err(c.fail(
                key("host"),
                format!(
                    "refers to unknown body `{}` (known: {})",
                    feed.host(),
                    known(machine)
                ),
            ));
        }
        c.positive(key("mass_kg"), feed.mass_kg())?;
        match feed {
            FeedDescription::AddedMass {
                surface_angle_rad, ..
            } => c.finite(key("surface_angle_rad"), *surface_angle_rad)?,
            FeedDescription::Columns(col) => {
                c.finite(key("surface_y_m"), col.surface_y_m)?;
                c.finite_pair(key("surface_extent_m"), col.surface_extent_m)?;
                let [a, b] = col.surface_extent_m;
                if a >= b {
                    return Err(c.fail(
                        key("surface_extent_m"),
                        format!("must be [start, end] with start < end (got [{a}, {b}])"),
                    ));
                }
                if col.columns_x_m.is_empty() {
                    return Err(c.fail(key("columns_x_m"), "needs at least one column"));
                }
                for (k, x) in col.columns_x_m.iter().enumerate() {
                    if !(x.is_finite() && *x >= a && *x <= b) {
                        return Err(c.fail(
                            format!("feed[{i}].columns_x_m[{k}]"),
                            format!(
                                "column at {x} m lies outside the working surface [{a}, {b}] m"
                            ),
                        ));
                    }
                }
                if col.layers == 0 {
                    return Err(c.fail(key("layers"), "a column needs at least one layer"));
                }
                if let Err(e) = col.contact.validate() {
                    return Err(c.fail(key("contact"), e.to_string()));
                }
                if matches!(col.contact.tangential, TangentialLaw::CundallStrack(_)) {
                    return Err(c.fail(
                        key("contact.tangential.law"),
                        "the column model needs a history-free tangential law \
                         (`regularised_coulomb` or `frictionless`): its forces are evaluated at \
                         every stage of a multi-stage integrator",
                    ));
                }
            }
            FeedDescription::ParticleBed(bed) => particle_bed(&c, i, bed)?,
            FeedDescription::RapierBed(bed) => rapier_bed(&c, i, bed)?,
        }
    }
    let end_exists = |name: &str| name == GROUND || machine.body_index(name).is_some();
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
        c.finite_pair(format!("spring[{i}].from_point_m"), spring.from_point_m)?;
        c.finite_pair(format!("spring[{i}].to_point_m"), spring.to_point_m)?;
        match spring.geometry {
            Some(SpringGeometryDescription::FixedDirection {
                direction_angle_rad,
            }) => c.finite(
                format!("spring[{i}].geometry.direction_angle_rad"),
                direction_angle_rad,
            )?,
            Some(SpringGeometryDescription::PointToPoint { free_length_m }) => {
                c.positive(format!("spring[{i}].geometry.free_length_m"), free_length_m)?
            }
            None => {}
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
        if machine.body_index(&exc.body).is_none() {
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

/// The rules of a `[[feed]] model = "particle_bed"` table.
/// The keys every bed model shares: surface extent and height, radii, particle shape, ends.
type Geometry<'a> = (
    [f64; 2],
    f64,
    &'a RadiiDescription,
    &'a ParticleShapeDescription,
    &'a BedEndsDescription,
);

/// A bed description with the shared geometry keys.
trait BedGeometry {
    fn geometry(&self) -> Geometry<'_>;
}

macro_rules! bed_geometry_of {
    ($($t:ty),*) => {$(
        impl BedGeometry for $t {
            fn geometry(&self) -> Geometry<'_> {
                (self.surface_extent_m, self.surface_y_m, &self.radii, &self.particle, &self.ends)
            }
        }
    )*};
}
bed_geometry_of!(ParticleBedDescription, RapierBedDescription);

/// The geometry and particles every bed model shares: the surface, the radii, the particle
/// shape and the ends (`skin` widens a periodic bed's minimum length).
fn bed_geometry(
    c: &Checker,
    i: usize,
    bed: &dyn BedGeometry,
    skin_m: Option<f64>,
) -> Result<(), DescriptionError> {
    let key = |k: &str| format!("feed[{i}].{k}");
    let (surface_extent_m, surface_y_m, radii, particle, ends) = bed.geometry();
    c.finite(key("surface_y_m"), surface_y_m)?;
    c.finite_pair(key("surface_extent_m"), surface_extent_m)?;
    let [a, b] = surface_extent_m;
    if a >= b {
        return Err(c.fail(
            key("surface_extent_m"),
            format!("must be [start, end] with start < end (got [{a}, {b}])"),
        ));
    }
    match radii {
        RadiiDescription::Uniform { min_m, max_m } => {
            c.positive(key("radii.min_m"), *min_m)?;
            c.positive(key("radii.max_m"), *max_m)?;
            if max_m < min_m {
                return Err(c.fail(
                    key("radii.max_m"),
                    format!("must be at least radii.min_m = {min_m} (got {max_m})"),
                ));
            }
        }
        RadiiDescription::List { radii_m } => {
            if radii_m.is_empty() {
                return Err(c.fail(key("radii.radii_m"), "needs at least one radius"));
            }
            for (k, r) in radii_m.iter().enumerate() {
                c.positive(format!("feed[{i}].radii.radii_m[{k}]"), *r)?;
            }
        }
    }
    match *particle {
        ParticleShapeDescription::Disc {
            density_kg_m3,
            thickness_m,
        } => {
            c.positive(key("particle.density_kg_m3"), density_kg_m3)?;
            c.positive(key("particle.thickness_m"), thickness_m)?;
        }
        ParticleShapeDescription::Sphere { density_kg_m3 } => {
            c.positive(key("particle.density_kg_m3"), density_kg_m3)?
        }
        ParticleShapeDescription::Polygon {
            sides,
            density_kg_m3,
            thickness_m,
        } => {
            if !(3..=16).contains(&sides) {
                return Err(c.fail(
                    key("particle.sides"),
                    format!("must be in 3..=16 (got {sides})"),
                ));
            }
            c.positive(key("particle.density_kg_m3"), density_kg_m3)?;
            c.positive(key("particle.thickness_m"), thickness_m)?;
        }
    }
    let r_max = radii.max_radius_m();
    let skin = skin_m.unwrap_or(0.2 * r_max);
    let length = b - a;
    match *ends {
        BedEndsDescription::Walls { height_m } => {
            c.positive(key("ends.height_m"), height_m)?;
            if length <= 2.0 * r_max {
                return Err(c.fail(
                    key("surface_extent_m"),
                    format!(
                        "the surface ({length} m) must be longer than the largest particle \
                         diameter ({} m)",
                        2.0 * r_max
                    ),
                ));
            }
        }
        BedEndsDescription::Periodic => {
            let min = 2.0 * (2.0 * r_max + skin);
            if length <= min {
                return Err(c.fail(
                    key("surface_extent_m"),
                    format!(
                        "a periodic bed must be longer ({length} m) than twice the neighbour \
                         cutoff 2 (2 r_max + skin) = {min} m"
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// A rapier bed: the shared geometry, then rapier's own parameters.
fn rapier_bed(c: &Checker, i: usize, bed: &RapierBedDescription) -> Result<(), DescriptionError> {
    let key = |k: &str| format!("feed[{i}].{k}");
    bed_geometry(c, i, bed, Some(0.0))?;
    if matches!(bed.particle, ParticleShapeDescription::Polygon { .. }) {
        return Err(c.fail(
            key("particle.shape"),
            "a rapier bed has balls only (`disc` or `sphere`); polygons need `model = \"particle_bed\"`",
        ));
    }
    c.positive(key("time_step_s"), bed.time_step_s)?;
    if !(0.0..=1.0).contains(&bed.restitution) {
        return Err(c.fail(
            key("restitution"),
            format!("must be in [0, 1] (got {})", bed.restitution),
        ));
    }
    c.non_negative(key("friction_coefficient"), bed.friction_coefficient)?;
    if let Some(f) = bed.contact_natural_frequency_hz {
        c.positive(key("contact_natural_frequency_hz"), f)?;
    }
    if let Some(z) = bed.contact_damping_ratio {
        c.non_negative(key("contact_damping_ratio"), z)?;
    }
    if bed.solver_iterations == Some(0) {
        return Err(c.fail(key("solver_iterations"), "must be at least 1"));
    }
    if let Some(t) = bed.settle_s {
        c.non_negative(key("settle_s"), t)?;
    }
    Ok(())
}

fn particle_bed(
    c: &Checker,
    i: usize,
    bed: &ParticleBedDescription,
) -> Result<(), DescriptionError> {
    let key = |k: &str| format!("feed[{i}].{k}");
    bed_geometry(c, i, bed, bed.skin_m)?;
    c.positive(key("time_step_s"), bed.time_step_s)?;
    if let Some(skin) = bed.skin_m {
        c.non_negative(key("skin_m"), skin)?;
    }
    if let Some(e) = bed.settle_kinetic_energy_j_per_kg {
        c.positive(key("settle_kinetic_energy_j_per_kg"), e)?;
    }
    if let Some(path) = &bed.checkpoint_path {
        if path.trim().is_empty() {
            return Err(c.fail(key("checkpoint_path"), "must not be empty"));
        }
    }
    let polygons = matches!(bed.particle, ParticleShapeDescription::Polygon { .. });
    match (&bed.contact, &bed.lammps_granular, &bed.area_contact) {
        (Some(_), None, None) | (None, Some(_), None) if polygons => {
            return Err(c.fail(
                key("area_contact"),
                "polygon particles need `area_contact` (and neither `contact` nor `lammps_granular`)",
            ))
        }
        (None, None, Some(_)) if !polygons => {
            return Err(c.fail(
                key("area_contact"),
                "only with `particle.shape = \"polygon\"`; round particles take `contact` or `lammps_granular`",
            ))
        }
        (Some(law), None, None) => {
            if let Err(e) = law.validate() {
                return Err(c.fail(key("contact"), e.to_string()));
            }
        }
        (None, Some(l), None) => {
            if bed.wall_contact.is_some() {
                return Err(c.fail(
                    key("wall_contact"),
                    "only with `contact`: `lammps_granular` serves pairs and walls",
                ));
            }
            c.positive(key("lammps_granular.kn_pa"), l.kn_pa)?;
            c.non_negative(key("lammps_granular.kt_pa"), l.kt_pa)?;
            if !(l.restitution > 0.0 && l.restitution <= 1.0) {
                return Err(c.fail(
                    key("lammps_granular.restitution"),
                    format!("must be in (0, 1] (got {})", l.restitution),
                ));
            }
            c.non_negative(
                key("lammps_granular.tangential_damping_ratio"),
                l.tangential_damping_ratio,
            )?;
            c.non_negative(
                key("lammps_granular.friction_coefficient"),
                l.friction_coefficient,
            )?;
        }
        (None, None, Some(a)) => {
            if bed.wall_contact.is_some() {
                return Err(c.fail(
                    key("wall_contact"),
                    "only with `contact`: `area_contact` serves pairs and walls",
                ));
            }
            c.positive(key("area_contact.area_stiffness_n_m3"), a.area_stiffness_n_m3)?;
            if !(a.restitution > 0.0 && a.restitution <= 1.0) {
                return Err(c.fail(
                    key("area_contact.restitution"),
                    format!("must be in (0, 1] (got {})", a.restitution),
                ));
            }
            c.non_negative(
                key("area_contact.friction_coefficient"),
                a.friction_coefficient,
            )?;
            c.non_negative(
                key("area_contact.tangential_stiffness_ratio"),
                a.tangential_stiffness_ratio,
            )?;
        }
        _ => {
            return Err(c.fail(
                key("contact"),
                "give exactly one of `contact` (vibrodyn-contact laws), `lammps_granular` and \
                 `area_contact` (polygons)",
            ))
        }
    }
    if let Some(law) = &bed.wall_contact {
        if let Err(e) = law.validate() {
            return Err(c.fail(key("wall_contact"), e.to_string()));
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
