//! A user-defined scheme (explicit Euler) run through the common driver:
//! the worked example of docs/integrators.md.

use crate::common::{slope, Oscillator};
use vibrodyn_integrate::{
    integrate_custom, FixedStepRun, FixedStepScheme, NoObserver, RunOptions, SecondOrderSystem,
    State, Stats, StepFailure,
};

/// Forward Euler: `q1 = q + h v`, `v1 = v + h a(t, q, v)`. Order 1, 1 evaluation.
struct ExplicitEuler {
    a: Vec<f64>,
}

impl ExplicitEuler {
    fn new(n: usize) -> Self {
        Self { a: vec![0.0; n] }
    }
}

impl FixedStepScheme for ExplicitEuler {
    fn step<S: SecondOrderSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t: f64,
        h: f64,
        q: &mut [f64],
        v: &mut [f64],
        stats: &mut Stats,
    ) -> Result<(), StepFailure> {
        system.acceleration(t, q, v, &mut self.a);
        stats.rhs_evals += 1;
        for i in 0..q.len() {
            q[i] += h * v[i];
            v[i] += h * self.a[i];
        }
        Ok(())
    }
}

#[test]
fn custom_scheme_runs_through_the_driver() {
    let osc = Oscillator {
        omega: 1.0,
        zeta: 0.05,
    };
    let hs = [0.004, 0.002, 0.001, 0.0005];
    let (qe, ve) = osc.exact(2.0);
    let errs: Vec<f64> = hs
        .iter()
        .map(|&h| {
            let mut state = State::new(vec![1.0], vec![0.0]);
            let run = FixedStepRun {
                name: "explicit_euler",
                step_s: h,
                explicit: true,
            };
            let out = integrate_custom(
                &mut osc.clone(),
                &mut ExplicitEuler::new(1),
                &run,
                &RunOptions::default(),
                None,
                0.0,
                2.0,
                &mut state,
                &mut NoObserver,
            )
            .unwrap();
            assert_eq!(out.stats.rhs_evals, out.stats.steps);
            ((state.q[0] - qe).powi(2) + (state.v[0] - ve).powi(2)).sqrt()
        })
        .collect();
    let p = slope(&hs, &errs);
    eprintln!("custom explicit Euler order {p:.3}");
    assert!((p - 1.0).abs() < 0.2);

    // Undamped oscillator: explicit Euler gains energy and the guard trips.
    let mut osc = Oscillator {
        omega: 1.0,
        zeta: 0.0,
    };
    let mut state = State::new(vec![1.0], vec![0.0]);
    let run = FixedStepRun {
        name: "explicit_euler",
        step_s: 0.5,
        explicit: true,
    };
    let options = RunOptions {
        divergence_factor: 100.0,
        ..RunOptions::default()
    };
    let err = integrate_custom(
        &mut osc,
        &mut ExplicitEuler::new(1),
        &run,
        &options,
        None,
        0.0,
        1e3,
        &mut state,
        &mut NoObserver,
    )
    .unwrap_err();
    assert!(
        err.to_string().contains("explicit_euler step_s = 5e-1 s"),
        "{err}"
    );
}
