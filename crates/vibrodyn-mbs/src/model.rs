//! The compiled, immutable model.

use crate::elements::ForceElement;
use crate::joint::{CompiledJoint, CoordinateKind};

/// A reference frame: the ground or a body (by index).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Frame {
    /// The immovable foundation.
    Ground,
    /// Body number `i` of the model.
    Body(usize),
}

/// A rigid body: mass and inertia about its centre of mass, which is its frame's origin.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Unique name.
    pub name: String,
    /// Mass, kg (> 0).
    pub mass_kg: f64,
    /// Moment of inertia about the centre of mass, kg m^2 (>= 0; 0 for a point mass).
    pub inertia_kg_m2: f64,
    /// Named points in the body frame, m.
    pub points: Vec<(String, [f64; 2])>,
}

/// A generalized coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinateInfo {
    /// Name, `<body>.<x|y|theta|s|phi>`.
    pub name: String,
    /// Length or angle.
    pub kind: CoordinateKind,
}

/// Where the excitation frequency used by frequency-dependent elements (the paper's hysteretic
/// damping `b = psi k / (2 pi w)`) comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ExcitationFrequency {
    /// A fixed value, rad/s.
    Fixed(f64),
    /// The speed of a coordinate (a rotor), rad/s, taken in absolute value and never below
    /// `min_rad_s` (the loss factor form is singular at rest).
    CoordinateSpeed {
        /// Coordinate index.
        index: usize,
        /// Floor, rad/s.
        min_rad_s: f64,
    },
}

/// A compiled machine: bodies in a kinematic tree, coordinates, force elements, gravity.
#[derive(Debug)]
pub struct Model {
    pub(crate) bodies: Vec<Body>,
    pub(crate) joints: Vec<CompiledJoint>,
    /// Body indices with every parent before its children.
    pub(crate) order: Vec<usize>,
    pub(crate) coordinates: Vec<CoordinateInfo>,
    pub(crate) elements: Vec<Box<dyn ForceElement>>,
    pub(crate) gravity: [f64; 2],
    pub(crate) excitation_frequency: ExcitationFrequency,
}

impl Model {
    /// Number of generalized coordinates.
    pub fn dof(&self) -> usize {
        self.coordinates.len()
    }

    /// The bodies.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The coordinates.
    pub fn coordinates(&self) -> &[CoordinateInfo] {
        &self.coordinates
    }

    /// The force elements.
    pub fn elements(&self) -> &[Box<dyn ForceElement>] {
        &self.elements
    }

    /// Gravity acceleration vector, m/s^2.
    pub fn gravity(&self) -> [f64; 2] {
        self.gravity
    }

    /// Index of the body called `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Index of the coordinate called `name`.
    pub fn coordinate_index(&self, name: &str) -> Option<usize> {
        self.coordinates.iter().position(|c| c.name == name)
    }

    /// The excitation frequency (rad/s) at velocities `v`.
    pub fn excitation_frequency(&self, v: &[f64]) -> f64 {
        match self.excitation_frequency {
            ExcitationFrequency::Fixed(w) => w,
            ExcitationFrequency::CoordinateSpeed { index, min_rad_s } => {
                v[index].abs().max(min_rad_s)
            }
        }
    }
}
