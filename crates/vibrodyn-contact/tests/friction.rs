//! Block on an incline (1 DOF along the slope, normal force m g cos θ), integrated with
//! semi-implicit Euler; the tangential law is evaluated (and its state advanced) once per step.

mod common;

use common::G;
use vibrodyn_contact::{CundallStrack, RegularisedCoulomb, TangentialContactLaw, TangentialState};

const MASS: f64 = 1.0;
const MU: f64 = 0.4;

struct Run {
    /// Position at t_end and at t_end / 2.
    x_end: f64,
    x_half: f64,
    /// Velocity at t_end and at t_end / 2.
    v_end: f64,
    v_half: f64,
    /// Largest |x| seen.
    x_max: f64,
    /// Actual times of the two samples (whole steps).
    t_half: f64,
    t_end: f64,
}

impl Run {
    /// Mean velocity over the second half.
    fn drift_rate(&self) -> f64 {
        (self.x_end - self.x_half) / (self.t_end - self.t_half)
    }
    /// Mean acceleration over the second half.
    fn late_acceleration(&self) -> f64 {
        (self.v_end - self.v_half) / (self.t_end - self.t_half)
    }
}

fn slide(law: &impl TangentialContactLaw, theta: f64, dt: f64, t_end: f64) -> Run {
    let n = MASS * G * theta.cos();
    let drive = MASS * G * theta.sin();
    let steps = (t_end / dt).round() as usize;
    let mut state = TangentialState::default();
    let (mut x, mut v) = (0.0f64, 0.0f64);
    let (mut x_half, mut v_half, mut x_max) = (0.0, 0.0, 0.0f64);
    for i in 0..steps {
        let t = law.force(n, v, dt, &mut state);
        v += dt * (drive + t) / MASS;
        x += dt * v;
        x_max = x_max.max(x.abs());
        if i + 1 == steps / 2 {
            (x_half, v_half) = (x, v);
        }
    }
    Run {
        x_end: x,
        x_half,
        v_end: v,
        v_half,
        x_max,
        t_half: (steps / 2) as f64 * dt,
        t_end: steps as f64 * dt,
    }
}

/// tan θ = 0.3 < μ = 0.4.
fn stick_angle() -> f64 {
    0.3f64.atan()
}

#[test]
fn regularised_coulomb_stick_drift_vanishes_with_v_eps() {
    let theta = stick_angle();
    let n = MASS * G * theta.cos();
    let t_end = 1.0;
    let mut drifts = Vec::new();
    for v_eps in [1e-2, 1e-3, 1e-4] {
        let law = RegularisedCoulomb::new(MU, v_eps).unwrap();
        let dt = 0.1 * law.stable_time_step(n, MASS);
        let run = slide(&law, theta, dt, t_end);
        // Creep speed v_eps · tanθ / μ = 0.75 v_eps after a short transient.
        let creep = law.creep_velocity(n, MASS * G * theta.sin());
        let drift_rate = run.drift_rate();
        println!(
            "v_eps={v_eps:.0e}: drift {:.3e} m in {t_end} s, rate {drift_rate:.4e} vs creep {creep:.4e}",
            run.x_end
        );
        assert!((drift_rate / creep - 1.0).abs() < 1e-6);
        drifts.push(run.x_end);
    }
    for w in drifts.windows(2) {
        assert!(
            w[1] < 0.2 * w[0],
            "drift does not shrink with v_eps: {drifts:?}"
        );
    }
}

#[test]
fn cundall_strack_sticks_exactly() {
    let theta = stick_angle();
    let k_t = 1.0e4;
    let c_t = CundallStrack::critical_fraction_damping(k_t, 1.0, MASS);
    let law = CundallStrack::new(k_t, c_t, MU).unwrap();
    let dt = 0.05 * law.stable_time_step(0.0, MASS);
    let run = slide(&law, theta, dt, 2.0);
    let expected = MASS * G * theta.sin() / k_t; // spring deflection, not sliding
    println!(
        "CS stick: x = {:.9e} (expected {expected:.9e}), drift over last second {:.1e}, max {:.3e} <= {:.3e}",
        run.x_end,
        run.x_end - run.x_half,
        run.x_max,
        law.slip_elongation(MASS * G * theta.cos())
    );
    assert!((run.x_end / expected - 1.0).abs() < 1e-9);
    assert!((run.x_end - run.x_half).abs() < 1e-12);
    assert!(run.x_max <= law.slip_elongation(MASS * G * theta.cos()));
    assert!(run.v_end.abs() < 1e-12);
}

#[test]
fn sliding_acceleration_matches_coulomb() {
    let theta = 30f64.to_radians(); // tan 30° = 0.577 > μ
    let a_exact = G * (theta.sin() - MU * theta.cos());
    let n = MASS * G * theta.cos();
    let t_end = 0.5;

    // Regularised: late acceleration exact; velocity error from the start-up band shrinks with v_eps.
    let mut errors = Vec::new();
    for v_eps in [1e-2, 1e-3, 1e-4] {
        let law = RegularisedCoulomb::new(MU, v_eps).unwrap();
        let dt = 0.1 * law.stable_time_step(n, MASS);
        let run = slide(&law, theta, dt, t_end);
        let a_late = run.late_acceleration();
        let v_err = (run.v_end - a_exact * run.t_end).abs();
        println!(
            "RC v_eps={v_eps:.0e}: a_late {a_late:.9} vs {a_exact:.9}, |v(T) - aT| = {v_err:.3e}"
        );
        assert!((a_late / a_exact - 1.0).abs() < 1e-9);
        errors.push(v_err);
    }
    for w in errors.windows(2) {
        assert!(
            w[1] < 0.2 * w[0],
            "error does not shrink with v_eps: {errors:?}"
        );
    }

    // Cundall–Strack: slides with the Coulomb acceleration once the spring saturates.
    let k_t = 1.0e4;
    let law = CundallStrack::new(
        k_t,
        CundallStrack::critical_fraction_damping(k_t, 0.5, MASS),
        MU,
    )
    .unwrap();
    let dt = 0.05 * law.stable_time_step(n, MASS);
    let run = slide(&law, theta, dt, t_end);
    let a_late = run.late_acceleration();
    println!(
        "CS: a_late {a_late:.9} vs {a_exact:.9}, v(T) {:.6} vs aT {:.6}",
        run.v_end,
        a_exact * run.t_end
    );
    assert!((a_late / a_exact - 1.0).abs() < 1e-9);
    // Before the spring saturates (~1/ω) friction is below μF, so the block gains a small
    // extra velocity, bounded by the full friction impulse over 2/ω.
    let excess = run.v_end - a_exact * run.t_end;
    let omega = (k_t / MASS).sqrt();
    assert!(
        excess > 0.0 && excess < 2.0 * MU * G * theta.cos() / omega,
        "{excess}"
    );
}
