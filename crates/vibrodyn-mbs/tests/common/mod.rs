//! Shared test models.
#![allow(dead_code)]

use vibrodyn_mbs::{BodySpec, JointSpec, Model, ModelBuilder, TimeFunction};

/// A tree with every joint kind: free base, prismatic slider, geared counter-rotating rotors
/// (one own coordinate, one shared with ratio -1), a revolute arm on the slider, a fixed tool.
pub fn tree_builder() -> ModelBuilder {
    ModelBuilder::new()
        .gravity([0.0, -9.81])
        .body(BodySpec::new("base", 5.0, JointSpec::free("ground")).inertia(2.0))
        .body(
            BodySpec::new(
                "slider",
                2.0,
                JointSpec::prismatic("base", [0.3f64.cos(), 0.3f64.sin()])
                    .at_parent([0.5, 0.2])
                    .at_child([0.1, -0.05])
                    .angle_offset(0.2),
            )
            .inertia(0.3),
        )
        .body(
            BodySpec::new(
                "rotor_a",
                1.0,
                JointSpec::revolute("base")
                    .at_parent([-0.4, 0.3])
                    .at_child([0.05, 0.0]),
            )
            .inertia(0.01),
        )
        .body(
            BodySpec::new(
                "rotor_b",
                1.0,
                JointSpec::revolute_shared("base", "rotor_a.phi", -1.0)
                    .at_parent([0.4, 0.3])
                    .at_child([0.05, 0.0]),
            )
            .inertia(0.01),
        )
        .body(
            BodySpec::new(
                "arm",
                0.5,
                JointSpec::revolute("slider")
                    .at_parent([0.2, 0.0])
                    .at_child([-0.3, 0.0]),
            )
            .inertia(0.02),
        )
        .body(
            BodySpec::new(
                "tool",
                0.2,
                JointSpec::fixed("arm")
                    .at_parent([0.3, 0.1])
                    .angle_offset(0.4),
            )
            .inertia(0.001),
        )
}

pub fn tree() -> Model {
    tree_builder().compile().unwrap()
}

/// A body on a prescribed revolute joint plus a free body hanging from it by a revolute joint.
pub fn prescribed() -> Model {
    ModelBuilder::new()
        .body(
            BodySpec::new(
                "crank",
                1.0,
                JointSpec::revolute_prescribed(
                    "ground",
                    TimeFunction::Harmonic {
                        offset: 0.3,
                        amplitude: 0.7,
                        omega: 3.0,
                        phase: 0.1,
                    },
                )
                .at_child([-0.2, 0.0]),
            )
            .inertia(0.1),
        )
        .body(
            BodySpec::new(
                "link",
                0.5,
                JointSpec::revolute("crank")
                    .at_parent([0.2, 0.0])
                    .at_child([-0.1, 0.0]),
            )
            .inertia(0.01),
        )
        .compile()
        .unwrap()
}

/// Planar double pendulum of two rods (mass m, length l, inertia m l^2 / 12) under gravity.
pub fn double_pendulum() -> Model {
    let (m, l) = (1.0, 0.6);
    ModelBuilder::new()
        .gravity([0.0, -9.81])
        .body(
            BodySpec::new(
                "rod_1",
                m,
                JointSpec::revolute("ground").at_child([-l / 2.0, 0.0]),
            )
            .inertia(m * l * l / 12.0),
        )
        .body(
            BodySpec::new(
                "rod_2",
                m,
                JointSpec::revolute("rod_1")
                    .at_parent([l / 2.0, 0.0])
                    .at_child([-l / 2.0, 0.0]),
            )
            .inertia(m * l * l / 12.0),
        )
        .compile()
        .unwrap()
}

/// Pseudo-random numbers in [-1, 1) (deterministic, no dependency).
pub struct Lcg(pub u64);

impl Lcg {
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    pub fn vec(&mut self, n: usize, scale: f64) -> Vec<f64> {
        (0..n).map(|_| scale * self.next()).collect()
    }
}
