//! DOPRI5: tolerance proportionality, dense output, work accounting.

use crate::common::{sci, Oscillator};
use vibrodyn_integrate::{integrate_with, NoObserver, RunOptions, Scheme, State, Trajectory};

fn final_error(tol: f64) -> (f64, u64) {
    let mut osc = Oscillator {
        omega: 1.0,
        zeta: 0.05,
    };
    let scheme: Scheme = format!("dopri5:rtol={tol},atol={tol}").parse().unwrap();
    let mut state = State::new(vec![1.0], vec![0.0]);
    let out = integrate_with(
        &mut osc,
        &scheme,
        &RunOptions::default(),
        None,
        0.0,
        10.0,
        &mut state,
        &mut NoObserver,
    )
    .unwrap();
    let (qe, ve) = osc.exact(10.0);
    let err = ((state.q[0] - qe).powi(2) + (state.v[0] - ve).powi(2)).sqrt();
    (err, out.stats.rhs_evals)
}

/// Documented band: a decade of tolerance changes the global error by a factor 2..30.
#[test]
fn global_error_is_roughly_proportional_to_tolerance() {
    let tols = [1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10];
    let (errs, evals): (Vec<f64>, Vec<u64>) = tols.iter().map(|&t| final_error(t)).unzip();
    let ratios: Vec<f64> = errs.windows(2).map(|w| w[0] / w[1]).collect();
    eprintln!(
        "dopri5 tol = {}, errors = {}, rhs evals = {evals:?}, error ratios per decade = {}",
        sci(&tols),
        sci(&errs),
        sci(&ratios)
    );
    for (i, r) in ratios.iter().enumerate() {
        assert!((2.0..=30.0).contains(r), "ratio {i}: {r}");
    }
    for (e, t) in errs.iter().zip(&tols) {
        assert!(*e < 100.0 * t, "error {e} for tol {t}");
    }
}

#[test]
fn dense_output_is_accurate_between_steps() {
    let mut osc = Oscillator {
        omega: 3.0,
        zeta: 0.02,
    };
    let scheme: Scheme = "dopri5:rtol=1e-8,atol=1e-10".parse().unwrap();
    let options = RunOptions {
        output_interval_s: Some(0.0137),
        ..RunOptions::default()
    };
    let mut state = State::new(vec![1.0], vec![0.0]);
    let mut traj = Trajectory::default();
    let out = integrate_with(
        &mut osc, &scheme, &options, None, 0.0, 4.0, &mut state, &mut traj,
    )
    .unwrap();
    // Outputs are at exact multiples, much denser than the steps.
    assert!(traj.t.len() as u64 > out.stats.steps);
    assert_eq!(traj.t.len(), 1 + (4.0f64 / 0.0137).floor() as usize + 1);
    assert_eq!(*traj.t.last().unwrap(), 4.0);
    let mut max_err: f64 = 0.0;
    for (k, t) in traj.t.iter().enumerate() {
        if k > 0 && k + 1 < traj.t.len() {
            assert!((t - 0.0137 * k as f64).abs() < 1e-12);
        }
        let (qe, ve) = osc.exact(*t);
        max_err = max_err
            .max((traj.q[k][0] - qe).abs())
            .max((traj.v[k][0] - ve).abs() / 3.0);
    }
    eprintln!(
        "dopri5 dense output: {} outputs over {} steps, max error {max_err:.3e}",
        traj.t.len(),
        out.stats.steps
    );
    assert!(max_err < 1e-6, "dense output error {max_err}");
}

#[test]
fn work_is_six_evaluations_per_attempted_step() {
    let mut osc = Oscillator {
        omega: 1.0,
        zeta: 0.0,
    };
    let scheme: Scheme = "dopri5:rtol=1e-7,atol=1e-9".parse().unwrap();
    let mut state = State::new(vec![1.0], vec![0.0]);
    let out = integrate_with(
        &mut osc,
        &scheme,
        &RunOptions::default(),
        None,
        0.0,
        20.0,
        &mut state,
        &mut NoObserver,
    )
    .unwrap();
    let s = out.stats;
    // 1 initial stage + 1 for the initial-step guess + 6 per attempt (FSAL).
    assert_eq!(s.rhs_evals, 2 + 6 * (s.steps + s.rejected_steps));
    assert!(s.steps > 10);
}

#[test]
fn step_bounds_are_respected() {
    let mut osc = Oscillator {
        omega: 1.0,
        zeta: 0.0,
    };
    let scheme: Scheme = "dopri5:rtol=1e-3,atol=1e-3,max_step_s=0.01"
        .parse()
        .unwrap();
    let mut state = State::new(vec![1.0], vec![0.0]);
    let mut traj = Trajectory::default();
    integrate_with(
        &mut osc,
        &scheme,
        &RunOptions::default(),
        None,
        0.0,
        1.0,
        &mut state,
        &mut traj,
    )
    .unwrap();
    for w in traj.t.windows(2) {
        assert!(w[1] - w[0] <= 0.01 + 1e-15);
    }
    // A stiff problem with a large min_step fails cleanly.
    let mut stiff = Oscillator {
        omega: 1e5,
        zeta: 0.0,
    };
    let scheme: Scheme = "dopri5:rtol=1e-10,atol=1e-12,min_step_s=1e-3"
        .parse()
        .unwrap();
    let mut state = State::new(vec![1.0], vec![0.0]);
    let err = integrate_with(
        &mut stiff,
        &scheme,
        &RunOptions::default(),
        None,
        0.0,
        1.0,
        &mut state,
        &mut NoObserver,
    )
    .unwrap_err();
    assert!(err.to_string().contains("min_step_s"), "{err}");
    assert!(state.q[0].is_finite());
}

/// Nonlinear pendulum `q'' = -sin q`, amplitude 1 rad.
struct Pendulum;

impl vibrodyn_integrate::SecondOrderSystem for Pendulum {
    fn dof(&self) -> usize {
        1
    }
    fn acceleration(&mut self, _t: f64, q: &[f64], _v: &[f64], a: &mut [f64]) {
        a[0] = -q[0].sin();
    }
}

/// The global error is proportional to the tolerance: the least-squares slope of log(error)
/// against log(tol) is 1 within 0.1, on the damped oscillator (closed form, tol 1e-5..1e-10)
/// and on the nonlinear pendulum over [0, 10] (reference: dopri5 at tol = 1e-14,
/// tol 1e-6..1e-11).
#[test]
fn error_versus_tolerance_has_slope_one() {
    let tols = [1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10];
    let errs: Vec<f64> = tols.iter().map(|&t| final_error(t).0).collect();
    let s = vibrodyn_integrate::work_precision::log_log_slope(&tols, &errs);
    eprintln!("dopri5 damped oscillator: slope of log error vs log tol = {s:.4}");
    assert!((s - 1.0).abs() < 0.1, "slope {s}");

    let pendulum = |tol: f64| {
        let scheme: Scheme = format!("dopri5:rtol={tol},atol={tol}").parse().unwrap();
        let mut state = State::new(vec![1.0], vec![0.0]);
        vibrodyn_integrate::integrate(
            &mut Pendulum,
            &scheme,
            0.0,
            10.0,
            &mut state,
            &mut NoObserver,
        )
        .unwrap();
        state
    };
    let reference = pendulum(1e-14);
    let tols = [1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11];
    let errs: Vec<f64> = tols
        .iter()
        .map(|&t| {
            let s = pendulum(t);
            ((s.q[0] - reference.q[0]).powi(2) + (s.v[0] - reference.v[0]).powi(2)).sqrt()
        })
        .collect();
    let s = vibrodyn_integrate::work_precision::log_log_slope(&tols, &errs);
    eprintln!(
        "dopri5 pendulum: tol {}, errors {}, slope = {s:.4}",
        crate::common::sci(&tols),
        crate::common::sci(&errs)
    );
    assert!((s - 1.0).abs() < 0.1, "slope {s}");
}
