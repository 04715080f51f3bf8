//! `SecondOrderSystem::accept_step` is called exactly once per accepted step, with the accepted
//! state, by every built-in scheme (never for stages or rejected attempts).

use std::ops::ControlFlow;
use vibrodyn_integrate::{integrate, Scheme, SecondOrderSystem, State};

/// A stiff-ish damped oscillator that records every `accept_step` call.
struct Counting {
    calls: Vec<(f64, f64, f64)>,
}

impl SecondOrderSystem for Counting {
    fn dof(&self) -> usize {
        1
    }
    fn acceleration(&mut self, _t: f64, q: &[f64], v: &[f64], a: &mut [f64]) {
        a[0] = -400.0 * q[0] - 0.4 * v[0];
    }
    fn accept_step(&mut self, t: f64, q: &[f64], v: &[f64]) {
        self.calls.push((t, q[0], v[0]));
    }
}

#[test]
fn accept_step_is_called_once_per_accepted_step_by_every_scheme() {
    for scheme in [
        "rk4:step_s=1e-3",
        "symplectic_euler:step_s=1e-3",
        "velocity_verlet:step_s=1e-3",
        "hht_alpha:step_s=1e-3,alpha=-0.1",
        // A large first step forces rejections: they must not be reported.
        "dopri5:rtol=1e-9,atol=1e-12,initial_step_s=0.2",
    ] {
        let parsed: Scheme = scheme.parse().unwrap();
        let mut sys = Counting { calls: Vec::new() };
        let mut state = State::new(vec![1.0], vec![0.0]);
        let mut outputs = Vec::new();
        let out = integrate(
            &mut sys,
            &parsed,
            0.0,
            0.5,
            &mut state,
            &mut |t: f64, q: &[f64], v: &[f64]| {
                outputs.push((t, q[0], v[0]));
                ControlFlow::Continue(())
            },
        )
        .unwrap();
        let s = out.stats;
        assert!(s.steps >= 100, "{scheme}: only {} steps", s.steps);
        assert_eq!(sys.calls.len() as u64, s.steps, "{scheme}: calls vs steps");
        if scheme.starts_with("dopri5") {
            assert!(s.rejected_steps > 0, "{scheme}: no rejection to test");
        }
        // Without an output interval the observer sees every accepted state after t0: the
        // calls must carry exactly those states, in order.
        assert_eq!(&outputs[1..], &sys.calls[..], "{scheme}: accepted states");
        assert_eq!(
            sys.calls.last().unwrap().0,
            0.5,
            "{scheme}: last call at t_end"
        );
    }
}
