//! The rapier world of a bed: balls, a kinematic trough, and one step with its load.

use rapier2d_f64::prelude::*;
use vibrodyn_dem::{Particles, TroughEnds};
use vibrodyn_feed::HostState;

use crate::spec::RapierBedSpec;

/// Thickness of the floor and wall slabs, in largest radii.
const SLAB_RADII: f64 = 2.0;

/// What the bed exerted on the trough over one rapier step, and the energy it dissipated.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepLoad {
    /// Mean force of the bed on the trough over the step, N (world).
    pub force_n: [f64; 2],
    /// Mean torque of the bed on the trough about the host's centre of mass, N m.
    pub torque_n_m: f64,
    /// Mean power the bed dissipated over the step (work received minus the change of its
    /// kinetic and gravitational energy, per second), W.
    pub dissipation_w: f64,
}

/// Rapier's sets for one bed: the balls (dynamic, never sleeping) and the trough (kinematic,
/// position based, its colliders fixed in the host frame).
pub struct RapierWorld {
    pipeline: PhysicsPipeline,
    params: IntegrationParameters,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
    trough: RigidBodyHandle,
    balls: Vec<RigidBodyHandle>,
    mass_kg: Vec<f64>,
    inertia_kg_m2: Vec<f64>,
    gravity_m_per_s2: [f64; 2],
    /// Periodic trough: `(x_min, period)` in the host frame.
    periodic: Option<(f64, f64)>,
    /// Per ball, what to add to its world position to undo the periodic moves, m.
    unwrap_m: Vec<[f64; 2]>,
}

impl Clone for RapierWorld {
    /// A copy of every set (bodies, colliders, contacts with their warm-start impulses, islands,
    /// broad phase) with a new pipeline: the pipeline holds only scratch buffers, so the copy
    /// steps bit for bit as the original does.
    fn clone(&self) -> Self {
        RapierWorld {
            pipeline: PhysicsPipeline::new(),
            params: self.params,
            islands: self.islands.clone(),
            broad_phase: self.broad_phase.clone(),
            narrow_phase: self.narrow_phase.clone(),
            bodies: self.bodies.clone(),
            colliders: self.colliders.clone(),
            impulse_joints: self.impulse_joints.clone(),
            multibody_joints: self.multibody_joints.clone(),
            soft_bodies: self.soft_bodies.clone(),
            ccd: self.ccd.clone(),
            trough: self.trough,
            balls: self.balls.clone(),
            mass_kg: self.mass_kg.clone(),
            inertia_kg_m2: self.inertia_kg_m2.clone(),
            gravity_m_per_s2: self.gravity_m_per_s2,
            periodic: self.periodic,
            unwrap_m: self.unwrap_m.clone(),
        }
    }
}

impl std::fmt::Debug for RapierWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RapierWorld")
            .field("balls", &self.balls.len())
            .field("time_step_s", &self.params.dt)
            .finish()
    }
}

fn pose_of(host: &HostState) -> Pose {
    Pose::new(
        Vector::new(host.position_m[0], host.position_m[1]),
        host.angle_rad,
    )
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

impl RapierWorld {
    /// A world with the trough at `host` and the balls of `particles` at host-frame states
    /// `(x, y, theta)` in `q_local` with host-frame velocities `v_local` (added to the host's
    /// own motion at each point).
    pub fn new(
        spec: &RapierBedSpec,
        particles: &Particles,
        q_local: &[f64],
        v_local: &[f64],
        host: &HostState,
    ) -> Self {
        let r_max = particles.max_radius_m();
        let mut params = IntegrationParameters {
            dt: spec.time_step_s,
            length_unit: r_max,
            num_solver_iterations: spec.solver_iterations,
            ..IntegrationParameters::default()
        };
        let softness = SpringCoefficients {
            natural_frequency: spec.contact_natural_frequency_hz,
            damping_ratio: spec.contact_damping_ratio,
        };
        params.contact_softness = softness;
        params.static_contact_softness = softness;
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let trough = bodies.insert(
            RigidBodyBuilder::kinematic_position_based()
                .pose(pose_of(host))
                .build(),
        );
        let t = &spec.trough;
        let slab = SLAB_RADII * r_max;
        let (x_mid, half) = (0.5 * (t.x_min_m + t.x_max_m), 0.5 * (t.x_max_m - t.x_min_m));
        let (floor_half, periodic) = match t.ends {
            // Past the seam the floor goes on, so that balls being moved across it stay supported.
            TroughEnds::Periodic => (half + 4.0 * r_max, Some((t.x_min_m, t.x_max_m - t.x_min_m))),
            TroughEnds::Walls { .. } => (half + slab, None),
        };
        let material = |b: ColliderBuilder| {
            b.restitution(spec.restitution)
                .friction(spec.friction_coefficient)
                .restitution_combine_rule(CoefficientCombineRule::Max)
                .friction_combine_rule(CoefficientCombineRule::Max)
        };
        colliders.insert_with_parent(
            material(ColliderBuilder::cuboid(floor_half, 0.5 * slab))
                .translation(Vector::new(x_mid, t.surface_y_m - 0.5 * slab)),
            trough,
            &mut bodies,
        );
        if let TroughEnds::Walls { height_m } = t.ends {
            for x in [t.x_min_m - 0.5 * slab, t.x_max_m + 0.5 * slab] {
                colliders.insert_with_parent(
                    material(ColliderBuilder::cuboid(
                        0.5 * slab,
                        0.5 * height_m + 0.5 * slab,
                    ))
                    .translation(Vector::new(x, t.surface_y_m + 0.5 * height_m - 0.5 * slab)),
                    trough,
                    &mut bodies,
                );
            }
        }
        let (s, c) = host.angle_rad.sin_cos();
        let mut balls = Vec::with_capacity(particles.len());
        for k in 0..particles.len() {
            let local = [q_local[3 * k], q_local[3 * k + 1]];
            let (p, pv) = host.point_with_sin_cos(s, c, local);
            let vl = [v_local[3 * k], v_local[3 * k + 1]];
            let vel = [pv[0] + c * vl[0] - s * vl[1], pv[1] + s * vl[0] + c * vl[1]];
            let h = bodies.insert(
                RigidBodyBuilder::dynamic()
                    .pose(Pose::new(
                        Vector::new(p[0], p[1]),
                        host.angle_rad + q_local[3 * k + 2],
                    ))
                    .linvel(Vector::new(vel[0], vel[1]))
                    .angvel(host.angular_velocity_rad_s + v_local[3 * k + 2])
                    .can_sleep(false)
                    .build(),
            );
            colliders.insert_with_parent(
                // The particle's own mass and moment of inertia (a disc's m r^2 / 2 or an in-plane
                // sphere's 2/5 m r^2), not rapier's default from the shape.
                material(ColliderBuilder::ball(particles.radius_m[k])).mass_properties(
                    MassProperties::new(
                        Vector::ZERO,
                        particles.mass_kg[k],
                        particles.inertia_kg_m2[k],
                    ),
                ),
                h,
                &mut bodies,
            );
            balls.push(h);
        }
        RapierWorld {
            pipeline: PhysicsPipeline::new(),
            params,
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders,
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            trough,
            balls,
            mass_kg: particles.mass_kg.clone(),
            inertia_kg_m2: particles.inertia_kg_m2.clone(),
            gravity_m_per_s2: spec.gravity_m_per_s2,
            periodic,
            unwrap_m: vec![[0.0; 2]; particles.len()],
        }
    }

    /// Number of balls.
    pub fn len(&self) -> usize {
        self.balls.len()
    }

    /// `true` without balls.
    pub fn is_empty(&self) -> bool {
        self.balls.is_empty()
    }

    /// Rapier's time step, s.
    pub fn time_step_s(&self) -> f64 {
        self.params.dt
    }

    /// World position, velocity, angle and angular velocity of ball `k`.
    pub fn ball(&self, k: usize) -> ([f64; 2], [f64; 2], f64, f64) {
        let b = &self.bodies[self.balls[k]];
        let (t, v) = (b.translation(), b.linvel());
        (
            [t.x, t.y],
            [v.x, v.y],
            b.position().rotation.angle(),
            b.angvel(),
        )
    }

    /// World position, velocity and angular velocity of ball `k` (no angle: that takes an
    /// arctangent).
    fn ball_motion(&self, k: usize) -> ([f64; 2], [f64; 2], f64) {
        let b = &self.bodies[self.balls[k]];
        let (t, v) = (b.translation(), b.linvel());
        ([t.x, t.y], [v.x, v.y], b.angvel())
    }

    /// Total mass, kg.
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg.iter().sum()
    }

    /// Linear momentum and angular momentum about `c` (orbital plus spin), SI.
    fn momenta(&self, c: [f64; 2]) -> ([f64; 2], f64) {
        let (mut p, mut l) = ([0.0; 2], 0.0);
        for k in 0..self.balls.len() {
            let (r, v, w) = self.ball_motion(k);
            let m = self.mass_kg[k];
            p[0] += m * v[0];
            p[1] += m * v[1];
            l += m * cross([r[0] - c[0], r[1] - c[1]], v) + self.inertia_kg_m2[k] * w;
        }
        (p, l)
    }

    /// Kinetic plus gravitational energy, J (gravitational from the unwrapped positions).
    pub fn energy_j(&self) -> f64 {
        let g = self.gravity_m_per_s2;
        (0..self.balls.len())
            .map(|k| {
                let (r, v, w) = self.ball_motion(k);
                let u = self.unwrap_m[k];
                let m = self.mass_kg[k];
                0.5 * m * (v[0] * v[0] + v[1] * v[1]) + 0.5 * self.inertia_kg_m2[k] * w * w
                    - m * (g[0] * (r[0] + u[0]) + g[1] * (r[1] + u[1]))
            })
            .sum()
    }

    /// Centre of mass of the unwrapped positions, m (world).
    pub fn centre_of_mass_m(&self) -> [f64; 2] {
        let mut c = [0.0; 2];
        for k in 0..self.balls.len() {
            let (r, _, _) = self.ball_motion(k);
            let (u, m) = (self.unwrap_m[k], self.mass_kg[k]);
            c[0] += m * (r[0] + u[0]);
            c[1] += m * (r[1] + u[1]);
        }
        let m = self.mass_kg();
        [c[0] / m, c[1] / m]
    }

    /// Moment of the bed's weight about `c`, N m.
    fn gravity_moment(&self, c: [f64; 2]) -> f64 {
        let g = self.gravity_m_per_s2;
        (0..self.balls.len())
            .map(|k| {
                let (r, _, _) = self.ball_motion(k);
                let m = self.mass_kg[k];
                cross([r[0] - c[0], r[1] - c[1]], [m * g[0], m * g[1]])
            })
            .sum()
    }

    /// One rapier step that moves the trough to `host` (rapier gives it the velocity of that
    /// move), then the periodic moves. The load follows from the change of the bed's momentum
    /// and angular momentum about the host's centre (exact impulses for the force; the torque
    /// is exact where rapier moves a ball by its end-of-step velocity).
    pub fn step(&mut self, host: &HostState) -> StepLoad {
        let dt = self.params.dt;
        let c = host.position_m;
        let g = self.gravity_m_per_s2;
        let m = self.mass_kg();
        let (p0, l0) = self.momenta(c);
        let e0 = self.energy_j();
        let gravity_moment = self.gravity_moment(c);
        self.bodies[self.trough].set_next_kinematic_position(pose_of(host));
        self.pipeline.step(
            Vector::new(g[0], g[1]),
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
        let (p1, l1) = self.momenta(c);
        let e1 = self.energy_j();
        // Force and torque of the trough on the bed.
        let f = [
            (p1[0] - p0[0]) / dt - m * g[0],
            (p1[1] - p0[1]) / dt - m * g[1],
        ];
        let tau = (l1 - l0) / dt - gravity_moment;
        let power_in = f[0] * host.velocity_m_s[0]
            + f[1] * host.velocity_m_s[1]
            + tau * host.angular_velocity_rad_s;
        self.wrap(host);
        StepLoad {
            force_n: [-f[0], -f[1]],
            torque_n_m: -tau,
            dissipation_w: power_in - (e1 - e0) / dt,
        }
    }

    /// Moves every ball that left a periodic trough by one period along the host's x axis.
    fn wrap(&mut self, host: &HostState) {
        let Some((x_min, period)) = self.periodic else {
            return;
        };
        let (s, c) = host.angle_rad.sin_cos();
        for k in 0..self.balls.len() {
            let (r, _, _) = self.ball_motion(k);
            let d = [r[0] - host.position_m[0], r[1] - host.position_m[1]];
            let x_local = c * d[0] + s * d[1];
            let shift = if x_local >= x_min + period {
                -period
            } else if x_local < x_min {
                period
            } else {
                continue;
            };
            let move_m = [shift * c, shift * s];
            let body = &mut self.bodies[self.balls[k]];
            body.set_translation(Vector::new(r[0] + move_m[0], r[1] + move_m[1]), true);
            self.unwrap_m[k][0] -= move_m[0];
            self.unwrap_m[k][1] -= move_m[1];
        }
    }

    /// The balls' states in the frame of `host` (positions, angles relative to it; velocities
    /// relative to the host's motion at each point, in its axes), packed `(x, y, theta)`.
    pub fn local_state(&self, host: &HostState) -> (Vec<f64>, Vec<f64>) {
        let (s, c) = host.angle_rad.sin_cos();
        let mut q = Vec::with_capacity(3 * self.len());
        let mut v = Vec::with_capacity(3 * self.len());
        for k in 0..self.len() {
            let (r, vel, th, w) = self.ball(k);
            let d = [r[0] - host.position_m[0], r[1] - host.position_m[1]];
            let local = [c * d[0] + s * d[1], -s * d[0] + c * d[1]];
            let (_, pv) = host.point_with_sin_cos(s, c, local);
            let dv = [vel[0] - pv[0], vel[1] - pv[1]];
            q.extend_from_slice(&[local[0], local[1], th - host.angle_rad]);
            v.extend_from_slice(&[
                c * dv[0] + s * dv[1],
                -s * dv[0] + c * dv[1],
                w - host.angular_velocity_rad_s,
            ]);
        }
        (q, v)
    }
}
