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

/// Kepler problem `q'' = -q / |q|^3` (planar, mu = 1), eccentricity 0.6, period 2 pi.
pub struct Kepler;

impl SecondOrderSystem for Kepler {
    fn dof(&self) -> usize {
        2
    }
    fn acceleration(&mut self, _t: f64, q: &[f64], _v: &[f64], a: &mut [f64]) {
        let r2 = q[0] * q[0] + q[1] * q[1];
        let r3 = r2 * r2.sqrt();
        a[0] = -q[0] / r3;
        a[1] = -q[1] / r3;
    }
}

const KEPLER_E: f64 = 0.6;

fn kepler_energy(q: &[f64], v: &[f64]) -> f64 {
    0.5 * (v[0] * v[0] + v[1] * v[1]) - 1.0 / (q[0] * q[0] + q[1] * q[1]).sqrt()
}

/// Max |dE/E0| in each tenth of `[0, 4000]` (about 637 orbits) from periapsis, and the signed
/// relative error at the end. Equal work: `steps` steps of `4000 / steps`.
fn kepler_energy_tenths(scheme: &str, steps: u64) -> ([f64; 10], f64) {
    let t_end = 4000.0;
    let h = t_end / steps as f64;
    let scheme: Scheme = format!("{scheme}:step_s={h}").parse().unwrap();
    let q0 = vec![1.0 - KEPLER_E, 0.0];
    let v0 = vec![0.0, ((1.0 + KEPLER_E) / (1.0 - KEPLER_E)).sqrt()];
    let e0 = kepler_energy(&q0, &v0);
    let mut tenths = [0.0f64; 10];
    let mut obs = |t: f64, q: &[f64], v: &[f64]| {
        let de = ((kepler_energy(q, v) - e0) / e0).abs();
        let k = ((t / t_end * 10.0) as usize).min(9);
        tenths[k] = tenths[k].max(de);
        ControlFlow::Continue(())
    };
    let mut state = State::new(q0, v0);
    let out = integrate(&mut Kepler, &scheme, 0.0, t_end, &mut state, &mut obs).unwrap();
    assert_eq!(out.stats.steps, steps);
    let end = (kepler_energy(&state.q, &state.v) - e0) / e0;
    (tenths, end)
}

/// Same work (4e5 acceleration evaluations) for every scheme over 637 orbits of an e = 0.6
/// orbit: symplectic Euler and velocity Verlet take 4e5 steps of 0.01, RK4 1e5 steps of 0.04.
#[test]
fn kepler_symplectic_bounded_rk4_drifts() {
    for (name, steps) in [
        ("symplectic_euler", 400_000),
        ("velocity_verlet", 400_000),
        ("rk4", 100_000),
    ] {
        let (tenths, end) = kepler_energy_tenths(name, steps);
        let ratio = tenths[9] / tenths[0];
        eprintln!(
            "kepler e={KEPLER_E} {name} {steps} steps: max |dE/E| per tenth {}, last/first {ratio:.3}, final dE/E {end:.3e}",
            crate::common::sci(&tenths)
        );
        if name == "rk4" {
            // Drift: the error grows from each tenth to the next and ends well above the start.
            assert!(tenths.windows(2).all(|w| w[1] > w[0]), "{tenths:?}");
            assert!(ratio > 5.0, "ratio {ratio}");
            assert!(end.abs() > 0.9 * tenths[9], "{end} vs {}", tenths[9]);
        } else {
            // Bounded: every tenth has the same maximum to 5 %, and the end is no worse.
            for t in tenths {
                assert!((t / tenths[0] - 1.0).abs() < 0.05, "{name}: {tenths:?}");
            }
            assert!(end.abs() <= 1.05 * tenths[0], "{name}: {end}");
        }
    }
}
