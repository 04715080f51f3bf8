//! HHT-alpha on stiff problems: stability with dt >> period and numerical damping.

use crate::common::ignore;
use nalgebra::DMatrix;
use vibrodyn_integrate::{integrate, FdJacobian, Scheme, SecondOrderSystem, State, Trajectory};

/// Two uncoupled modes: slow (w = 1) and stiff (w = 1e4).
struct TwoModes;

const W_FAST: f64 = 1e4;

impl SecondOrderSystem for TwoModes {
    fn dof(&self) -> usize {
        2
    }
    fn acceleration(&mut self, _t: f64, q: &[f64], _v: &[f64], a: &mut [f64]) {
        a[0] = -q[0];
        a[1] = -W_FAST * W_FAST * q[1];
    }
}

fn fast_energy(q: &[f64], v: &[f64]) -> f64 {
    0.5 * (v[1] * v[1] + W_FAST * W_FAST * q[1] * q[1])
}

/// Returns the final state, final and maximum fast-mode energy ratios.
fn run_two_modes(alpha: f64) -> (State, f64, f64) {
    let h = 0.01; // 16 x the fast period 6.3e-4 s
    let scheme: Scheme = format!("hht_alpha:step_s={h},alpha={alpha}")
        .parse()
        .unwrap();
    let mut state = State::new(vec![1.0, 1e-4], vec![0.0, 0.0]);
    let e0 = fast_energy(&state.q, &state.v);
    let mut traj = Trajectory::default();
    let out = integrate(&mut TwoModes, &scheme, 0.0, 5.0, &mut state, &mut traj).unwrap();
    assert_eq!(out.stats.steps, 500);
    // Linear problem: Newton converges in about one iteration.
    assert!(out.stats.newton_iterations <= 3 * out.stats.steps);
    let e_max = traj
        .q
        .iter()
        .zip(&traj.v)
        .map(|(q, v)| fast_energy(q, v))
        .fold(0.0, f64::max);
    let ratio = fast_energy(&state.q, &state.v) / e0;
    (state, ratio, e_max / e0)
}

#[test]
fn stable_with_step_far_above_fast_period() {
    // alpha = 0: trapezoidal, conserves the stiff mode's energy (no damping).
    let (s0, r0, m0) = run_two_modes(0.0);
    // alpha = -0.3: rho_inf = 0.7 / 1.3, stiff mode is damped out (after
    // HHT's known transient velocity overshoot at omega h >> 1).
    let (s3, r3, m3) = run_two_modes(-0.3);
    let slow_err0 = (s0.q[0] - 5f64.cos()).abs();
    let slow_err3 = (s3.q[0] - 5f64.cos()).abs();
    eprintln!(
        "hht dt=0.01 (16 fast periods): fast-mode energy ratio alpha=0: {r0:.6}, alpha=-0.3: {r3:.3e}; slow-mode error {slow_err0:.2e} / {slow_err3:.2e}"
    );
    eprintln!("hht max fast-mode energy ratio: alpha=0: {m0:.9}, alpha=-0.3: {m3:.2} (overshoot)");
    assert!((r0 - 1.0).abs() < 1e-6, "alpha=0 ratio {r0}");
    assert!(m0 < 1.0 + 1e-6, "alpha=0 fast mode grew {m0}");
    assert!(m3 < 100.0, "alpha=-0.3 overshoot {m3}");
    assert!(r3 < 1e-12, "alpha=-0.3 ratio {r3}");
    assert!(slow_err0 < 1e-3 && slow_err3 < 1e-3);
}

#[test]
fn spectral_radius_matches_theory() {
    // One step of the stiff mode alone with w h -> large: amplitude ratio -> rho_inf.
    let alpha: f64 = -0.2;
    let rho_inf = (1.0 + alpha) / (1.0 - alpha);
    let scheme: Scheme = format!("hht_alpha:step_s=1.0,alpha={alpha}")
        .parse()
        .unwrap();
    let mut state = State::new(vec![0.0, 1e-4], vec![0.0, 0.0]);
    let mut traj = Trajectory::default();
    integrate(&mut TwoModes, &scheme, 0.0, 60.0, &mut state, &mut traj).unwrap();
    // The principal roots coincide at infinity (Jordan block), so the
    // amplitude decays like n rho_inf^n.
    let e: Vec<f64> = traj
        .q
        .iter()
        .zip(&traj.v)
        .map(|(q, v)| fast_energy(q, v))
        .collect();
    let (n1, n2) = (20usize, 50usize);
    let amp_ratio = (e[n2] / e[n1]).sqrt() * n1 as f64 / n2 as f64;
    let per_step = amp_ratio.powf(1.0 / (n2 - n1) as f64);
    eprintln!("hht alpha={alpha}: measured rho_inf {per_step:.4}, theory {rho_inf:.4}");
    assert!((per_step - rho_inf).abs() < 0.01, "{per_step} vs {rho_inf}");
}

/// Stiff nonlinear contact-like oscillator with an analytic Jacobian.
struct HertzBlock {
    analytic: bool,
}

const K_H: f64 = 1e9;

impl SecondOrderSystem for HertzBlock {
    fn dof(&self) -> usize {
        1
    }
    fn acceleration(&mut self, _t: f64, q: &[f64], v: &[f64], a: &mut [f64]) {
        let pen = (-q[0]).max(0.0);
        a[0] = -9.81 + K_H * pen.powf(1.5) - 5.0 * v[0];
    }
    fn acceleration_jacobian(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        work: &mut FdJacobian,
        da_dq: &mut DMatrix<f64>,
        da_dv: &mut DMatrix<f64>,
    ) -> u64 {
        if !self.analytic {
            return work.compute(self, t, q, v, a, da_dq, da_dv);
        }
        let pen = (-q[0]).max(0.0);
        da_dq[(0, 0)] = -1.5 * K_H * pen.sqrt();
        da_dv[(0, 0)] = -5.0;
        0
    }
}

#[test]
fn newton_handles_hertz_contact_with_fd_and_analytic_jacobians() {
    let scheme: Scheme = "hht_alpha:step_s=1e-3,alpha=-0.3".parse().unwrap();
    let mut results = Vec::new();
    for analytic in [false, true] {
        let mut state = State::new(vec![0.01], vec![0.0]);
        let out = integrate(
            &mut HertzBlock { analytic },
            &scheme,
            0.0,
            2.0,
            &mut state,
            &mut ignore,
        )
        .unwrap();
        // Settles at the static penetration (m g / k)^(2/3).
        let static_pen = (9.81 / K_H).powf(2.0 / 3.0);
        assert!(
            (-state.q[0] - static_pen).abs() < 1e-3 * static_pen,
            "{}",
            state.q[0]
        );
        eprintln!("hht hertz analytic={analytic}: {:?}", out.stats);
        results.push(out.stats);
    }
    assert!(results[1].rhs_evals < results[0].rhs_evals);
}
