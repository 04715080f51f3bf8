//! Long-run energy behaviour over 1e5 steps.

use std::ops::ControlFlow;
use vibrodyn_integrate::{integrate, Scheme, SecondOrderSystem, State};

struct Pendulum;

impl SecondOrderSystem for Pendulum {
    fn dof(&self) -> usize {
        1
    }
    fn acceleration(&mut self, _t: f64, q: &[f64], _v: &[f64], a: &mut [f64]) {
        a[0] = -q[0].sin();
    }
}

fn pendulum_energy(q: f64, v: f64) -> f64 {
    0.5 * v * v + (1.0 - q.cos())
}

/// Max |E - E0| in the first and the last tenth of 1e5 steps.
fn energy_error_tenths(scheme: &str, h: f64) -> (f64, f64) {
    let steps = 100_000.0;
    let t_end = steps * h;
    let scheme: Scheme = format!("{scheme}:step_s={h}").parse().unwrap();
    let (q0, v0) = (1.0, 0.0);
    let e0 = pendulum_energy(q0, v0);
    let (mut first, mut last) = (0.0f64, 0.0f64);
    let mut obs = |t: f64, q: &[f64], v: &[f64]| {
        let de = (pendulum_energy(q[0], v[0]) - e0).abs();
        if t <= 0.1 * t_end {
            first = first.max(de);
        } else if t >= 0.9 * t_end {
            last = last.max(de);
        }
        ControlFlow::Continue(())
    };
    let mut state = State::new(vec![q0], vec![v0]);
    let out = integrate(&mut Pendulum, &scheme, 0.0, t_end, &mut state, &mut obs).unwrap();
    assert_eq!(out.stats.steps, 100_000);
    (first, last)
}

#[test]
fn symplectic_schemes_have_bounded_energy_error() {
    for (name, h) in [("symplectic_euler", 0.05), ("velocity_verlet", 0.05)] {
        let (first, last) = energy_error_tenths(name, h);
        eprintln!(
            "{name} pendulum h={h}: max |dE| first tenth {first:.3e}, last tenth {last:.3e}, ratio {:.3}",
            last / first
        );
        assert!(
            last / first < 1.2 && last / first > 0.8,
            "{name}: {first} -> {last}"
        );
    }
}

struct Harmonic;

impl SecondOrderSystem for Harmonic {
    fn dof(&self) -> usize {
        1
    }
    fn acceleration(&mut self, _t: f64, q: &[f64], _v: &[f64], a: &mut [f64]) {
        a[0] = -q[0];
    }
}

#[test]
fn rk4_energy_drifts_monotonically() {
    let h = 0.1;
    let scheme: Scheme = format!("rk4:step_s={h}").parse().unwrap();
    let mut prev = f64::INFINITY;
    let mut monotone = true;
    let mut obs = |_t: f64, q: &[f64], v: &[f64]| {
        let e = 0.5 * (q[0] * q[0] + v[0] * v[0]);
        monotone &= e < prev;
        prev = e;
        ControlFlow::Continue(())
    };
    let mut state = State::new(vec![1.0], vec![0.0]);
    integrate(&mut Harmonic, &scheme, 0.0, 1e5 * h, &mut state, &mut obs).unwrap();
    let e_end = 0.5 * (state.q[0].powi(2) + state.v[0].powi(2));
    let drift = (e_end - 0.5) / 0.5;
    eprintln!("rk4 harmonic h={h}, 1e5 steps: relative energy drift {drift:.3e}");
    assert!(monotone, "energy not strictly decreasing");
    // Theory: |R(ih)|^2 = 1 - h^6/72 + h^8/576 per step (exact for RK4).
    let expected = (1.0 - h.powi(6) / 72.0 + h.powi(8) / 576.0).powf(1e5) - 1.0;
    assert!(
        (drift - expected).abs() < 0.05 * expected.abs(),
        "{drift} vs {expected}"
    );
}
