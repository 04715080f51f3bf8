//! Jacobians, velocities and bias accelerations of the tree against finite differences, and the
//! mass matrix's symmetry and definiteness, on random configurations.

mod common;

use common::{prescribed, tree, Lcg};
use vibrodyn_mbs::{Dynamics, Model};

fn poses(model: &Model, dynamics: &mut Dynamics, t: f64, q: &[f64], v: &[f64]) -> Vec<[f64; 3]> {
    dynamics.update(model, t, q, v);
    dynamics
        .kinematics()
        .bodies
        .iter()
        .map(|b| [b.r[0], b.r[1], b.theta])
        .collect()
}

fn velocities(
    model: &Model,
    dynamics: &mut Dynamics,
    t: f64,
    q: &[f64],
    v: &[f64],
) -> Vec<[f64; 3]> {
    dynamics.update(model, t, q, v);
    dynamics
        .kinematics()
        .bodies
        .iter()
        .map(|b| [b.v[0], b.v[1], b.omega])
        .collect()
}

#[test]
fn jacobians_match_finite_differences() {
    let model = tree();
    let n = model.dof();
    assert_eq!(n, 6, "{:?}", model.coordinates());
    let mut dynamics = Dynamics::new(&model);
    let mut rng = Lcg(7);
    for _ in 0..20 {
        let q = rng.vec(n, 2.0);
        let v = rng.vec(n, 3.0);
        dynamics.update(&model, 0.0, &q, &v);
        let kin = dynamics.kinematics().clone();
        for i in 0..n {
            let h = 1e-6;
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[i] += h;
            qm[i] -= h;
            let pp = poses(&model, &mut dynamics, 0.0, &qp, &v);
            let pm = poses(&model, &mut dynamics, 0.0, &qm, &v);
            for (b, k) in kin.bodies.iter().enumerate() {
                for (c, j) in [k.jx[i], k.jy[i], k.jth[i]].iter().enumerate() {
                    let fd = (pp[b][c] - pm[b][c]) / (2.0 * h);
                    assert!(
                        (fd - j).abs() < 1e-7 * (1.0 + j.abs()),
                        "body {b} comp {c} coord {i}: {fd} vs {j}"
                    );
                }
            }
        }
        // v = J q' for a model without prescribed motion.
        for k in &kin.bodies {
            let dot = |j: &[f64]| j.iter().zip(&v).map(|(a, b)| a * b).sum::<f64>();
            assert!((dot(&k.jx) - k.v[0]).abs() < 1e-12 * (1.0 + k.v[0].abs()));
            assert!((dot(&k.jy) - k.v[1]).abs() < 1e-12 * (1.0 + k.v[1].abs()));
            assert!((dot(&k.jth) - k.omega).abs() < 1e-12 * (1.0 + k.omega.abs()));
        }
        // Bias acceleration = d/dt (J q') along q(t) = q + q' t with q'' = 0.
        let h = 1e-6;
        let qp: Vec<f64> = q.iter().zip(&v).map(|(a, b)| a + h * b).collect();
        let qm: Vec<f64> = q.iter().zip(&v).map(|(a, b)| a - h * b).collect();
        let vp = velocities(&model, &mut dynamics, 0.0, &qp, &v);
        let vm = velocities(&model, &mut dynamics, 0.0, &qm, &v);
        for (b, k) in kin.bodies.iter().enumerate() {
            for (c, a) in [k.a_bias[0], k.a_bias[1], k.alpha_bias].iter().enumerate() {
                let fd = (vp[b][c] - vm[b][c]) / (2.0 * h);
                assert!(
                    (fd - a).abs() < 1e-5 * (1.0 + a.abs()),
                    "bias body {b} comp {c}: {fd} vs {a}"
                );
            }
        }
    }
}

#[test]
fn prescribed_motion_velocity_and_bias_match_time_derivatives() {
    let model = prescribed();
    let mut dynamics = Dynamics::new(&model);
    let mut rng = Lcg(11);
    for _ in 0..10 {
        let t = 2.0 * rng.next().abs();
        let q = rng.vec(1, 2.0);
        let v = rng.vec(1, 2.0);
        dynamics.update(&model, t, &q, &v);
        let kin = dynamics.kinematics().clone();
        let h = 1e-6;
        // Advance time and the free coordinate together along q'' = 0.
        let at = |s: f64, d: &mut Dynamics| {
            let qs = vec![q[0] + s * v[0]];
            (
                poses(&model, d, t + s, &qs, &v),
                velocities(&model, d, t + s, &qs, &v),
            )
        };
        let (pp, vp) = at(h, &mut dynamics);
        let (pm, vm) = at(-h, &mut dynamics);
        for (b, k) in kin.bodies.iter().enumerate() {
            let vel = [k.v[0], k.v[1], k.omega];
            let acc = [k.a_bias[0], k.a_bias[1], k.alpha_bias];
            for c in 0..3 {
                let fdv = (pp[b][c] - pm[b][c]) / (2.0 * h);
                let fda = (vp[b][c] - vm[b][c]) / (2.0 * h);
                assert!(
                    (fdv - vel[c]).abs() < 1e-7 * (1.0 + vel[c].abs()),
                    "v body {b} {c}: {fdv} vs {}",
                    vel[c]
                );
                assert!(
                    (fda - acc[c]).abs() < 1e-5 * (1.0 + acc[c].abs()),
                    "a body {b} {c}: {fda} vs {}",
                    acc[c]
                );
            }
        }
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_and_gives_kinetic_energy() {
    let model = tree();
    let n = model.dof();
    let mut dynamics = Dynamics::new(&model);
    let mut rng = Lcg(3);
    for _ in 0..20 {
        let q = rng.vec(n, 3.0);
        let v = rng.vec(n, 2.0);
        let m = dynamics.mass_matrix(&model, 0.0, &q, &v);
        assert!((&m - m.transpose()).amax() < 1e-12 * m.amax());
        assert!(m.clone().cholesky().is_some());
        let vv = nalgebra::DVector::from_vec(v.clone());
        let t_matrix = 0.5 * (vv.transpose() * &m * &vv)[(0, 0)];
        let t_bodies = dynamics.energy(&model, 0.0, &q, &v).kinetic_j;
        assert!((t_matrix - t_bodies).abs() < 1e-12 * t_bodies.max(1.0));
    }
}

#[test]
fn geared_rotor_turns_opposite_to_its_master() {
    let model = tree();
    let mut dynamics = Dynamics::new(&model);
    let i = model.coordinate_index("rotor_a.phi").unwrap();
    let mut v = vec![0.0; model.dof()];
    v[i] = 5.0;
    dynamics.update(&model, 0.0, &vec![0.0; model.dof()], &v);
    let ka = &dynamics.kinematics().bodies[model.body_index("rotor_a").unwrap()];
    let kb = &dynamics.kinematics().bodies[model.body_index("rotor_b").unwrap()];
    assert_eq!(ka.omega, 5.0);
    assert_eq!(kb.omega, -5.0);
    assert!(
        model.coordinate_index("rotor_b.phi").is_none(),
        "a shared joint owns no coordinate"
    );
}

/// The translation joint (the worked example of docs/extending.md, "Adding a joint"): a plate
/// sliding in the plane of a free base without turning relative to it. Its Jacobians match finite
/// differences, it owns two coordinates, and it turns exactly with its parent.
#[test]
fn a_translation_joint_moves_in_its_parents_plane_without_turning() {
    use vibrodyn_mbs::{BodySpec, JointSpec, ModelBuilder};
    let model = ModelBuilder::new()
        .body(BodySpec::new("base", 5.0, JointSpec::free("ground")).inertia(2.0))
        .body(
            BodySpec::new(
                "plate",
                1.5,
                JointSpec::translation("base")
                    .at_parent([0.4, -0.2])
                    .at_child([0.1, 0.05])
                    .angle_offset(0.3),
            )
            .inertia(0.2),
        )
        .compile()
        .unwrap();
    let names: Vec<&str> = model
        .coordinates()
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(
        names,
        ["base.x", "base.y", "base.theta", "plate.x", "plate.y"]
    );
    let n = model.dof();
    let mut dynamics = Dynamics::new(&model);
    let mut rng = Lcg(11);
    for _ in 0..10 {
        let q = rng.vec(n, 1.0);
        let v = rng.vec(n, 2.0);
        dynamics.update(&model, 0.0, &q, &v);
        let kin = dynamics.kinematics().clone();
        assert!((kin.bodies[1].theta - kin.bodies[0].theta - 0.3).abs() < 1e-12);
        for i in 0..n {
            let h = 1e-6;
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[i] += h;
            qm[i] -= h;
            let pp = poses(&model, &mut dynamics, 0.0, &qp, &v);
            let pm = poses(&model, &mut dynamics, 0.0, &qm, &v);
            for (b, k) in kin.bodies.iter().enumerate() {
                for (c, j) in [k.jx[i], k.jy[i], k.jth[i]].iter().enumerate() {
                    let fd = (pp[b][c] - pm[b][c]) / (2.0 * h);
                    assert!(
                        (fd - j).abs() < 1e-7 * (1.0 + j.abs()),
                        "body {b} comp {c} coord {i}: {fd} vs {j}"
                    );
                }
            }
        }
    }
}

/// Every body's stored sine and cosine are exactly those of its stored angle, also after many
/// turns of the rotors, and no Jacobian entry outside a body's support is non-zero.
#[test]
fn stored_trigonometry_is_the_angles_and_jacobians_stay_in_their_support() {
    let model = tree();
    let n = model.dof();
    let mut dynamics = Dynamics::new(&model);
    let mut rng = Lcg(11);
    let phi = model.coordinate_index("rotor_a.phi").unwrap();
    for round in 0..50 {
        let mut q = rng.vec(n, 2.0);
        q[phi] += 1e3 * round as f64;
        let v = rng.vec(n, 3.0);
        dynamics.update(&model, 0.0, &q, &v);
        let kin = dynamics.kinematics();
        for (b, k) in kin.bodies.iter().enumerate() {
            assert_eq!(
                (k.sin_theta, k.cos_theta),
                k.theta.sin_cos(),
                "body {b} at theta {}",
                k.theta
            );
            let support = kin.support(b);
            for i in (0..n).filter(|i| !support.contains(i)) {
                assert_eq!(
                    [k.jx[i], k.jy[i], k.jth[i]],
                    [0.0; 3],
                    "body {b} coordinate {i} outside its support {support:?}"
                );
            }
        }
    }
    let base = model.body_index("base").unwrap();
    let rotor_b = model.body_index("rotor_b").unwrap();
    assert_eq!(dynamics.kinematics().support(base).len(), 3);
    assert!(dynamics.kinematics().support(rotor_b).contains(&phi));
}
