//! Divergence detection: explicit schemes with far too large steps stop cleanly.

use crate::common::ignore;
use vibrodyn_integrate::{
    integrate, integrate_with, IntegrationError, NoObserver, RunOptions, Scheme, SecondOrderSystem,
    State, StateQuantity,
};

/// Mass on a stiff spring (k = 1e8 N/m, m = 1 kg), lightly coupled to a soft one.
struct StiffSpring {
    report_period: bool,
}

impl SecondOrderSystem for StiffSpring {
    fn dof(&self) -> usize {
        2
    }
    fn acceleration(&mut self, _t: f64, q: &[f64], _v: &[f64], a: &mut [f64]) {
        a[0] = -q[0] + 0.1 * (q[1] - q[0]);
        a[1] = -1e8 * q[1] - 0.1 * (q[1] - q[0]);
    }
    fn coordinate_name(&self, i: usize) -> Option<String> {
        Some(["x_table", "x_spring"][i].to_string())
    }
    fn fastest_period(&self) -> Option<f64> {
        self.report_period
            .then_some(2.0 * std::f64::consts::PI / 1e4)
    }
}

#[test]
fn explicit_schemes_report_divergence_with_coordinate_and_time() {
    for name in ["rk4", "symplectic_euler", "velocity_verlet"] {
        let scheme: Scheme = format!("{name}:step_s=1e-3").parse().unwrap();
        let mut state = State::new(vec![0.0, 1e-3], vec![0.0, 0.0]);
        let err = integrate(
            &mut StiffSpring {
                report_period: true,
            },
            &scheme,
            0.0,
            10.0,
            &mut state,
            &mut ignore,
        )
        .unwrap_err();
        eprintln!("{name}: {err}");
        match &err {
            IntegrationError::Diverged {
                time_s,
                coordinate,
                quantity,
                value,
                hint,
            } => {
                assert!(*time_s > 0.0 && *time_s < 1.0, "time {time_s}");
                assert_eq!(coordinate, "x_spring");
                assert!(matches!(
                    quantity,
                    StateQuantity::Position | StateQuantity::Velocity
                ));
                assert!(value.abs() > 1e3 || !value.is_finite());
                assert!(hint.contains("fastest period"), "{hint}");
                assert!(hint.contains("1e-3 s"), "{hint}");
                assert!(hint.contains("dopri5/hht_alpha"), "{hint}");
            }
            other => panic!("expected Diverged, got {other:?}"),
        }
        assert!(err.to_string().contains("x_spring"));
        assert!(state.q.iter().chain(&state.v).all(|x| x.is_finite()));
    }
}

#[test]
fn divergence_hint_without_reported_period_and_custom_factor() {
    let scheme: Scheme = "rk4:step_s=1e-3".parse().unwrap();
    let mut state = State::new(vec![0.0, 1e-3], vec![0.0, 0.0]);
    let options = RunOptions {
        divergence_factor: 10.0,
        ..RunOptions::default()
    };
    let err = integrate_with(
        &mut StiffSpring {
            report_period: false,
        },
        &scheme,
        &options,
        None,
        0.0,
        10.0,
        &mut state,
        &mut NoObserver,
    )
    .unwrap_err();
    let IntegrationError::Diverged { value, hint, .. } = &err else {
        panic!("expected Diverged, got {err:?}")
    };
    // Stopped as soon as the first limit (10 * (|x0| + 1)) was exceeded.
    assert!(value.is_finite() && value.abs() > 10.0 && value.abs() < 1e12);
    assert!(hint.contains("not reported"), "{hint}");
}

#[test]
fn implicit_scheme_survives_the_same_step() {
    let scheme: Scheme = "hht_alpha:step_s=1e-3,alpha=-0.2".parse().unwrap();
    let mut state = State::new(vec![0.0, 1e-3], vec![0.0, 0.0]);
    integrate(
        &mut StiffSpring {
            report_period: true,
        },
        &scheme,
        0.0,
        1.0,
        &mut state,
        &mut NoObserver,
    )
    .unwrap();
    assert!(state.q[1].abs() < 1e-3);
}

struct Guarded;

impl SecondOrderSystem for Guarded {
    fn dof(&self) -> usize {
        1
    }
    fn acceleration(&mut self, _t: f64, _q: &[f64], _v: &[f64], a: &mut [f64]) {
        a[0] = 1.0;
    }
    fn check_state(&self, _t: f64, q: &[f64], _v: &[f64]) -> Result<(), String> {
        if q[0] > 0.5 {
            Err(format!("penetration {} m exceeds 0.5 m", q[0]))
        } else {
            Ok(())
        }
    }
    fn position_scale(&self, _i: usize) -> Option<f64> {
        Some(1e9)
    }
}

#[test]
fn system_check_state_stops_the_run() {
    let scheme: Scheme = "velocity_verlet:step_s=0.01".parse().unwrap();
    let mut state = State::zeros(1);
    let err = integrate(&mut Guarded, &scheme, 0.0, 2.0, &mut state, &mut NoObserver).unwrap_err();
    let IntegrationError::InvalidState { time_s, reason } = &err else {
        panic!("{err:?}")
    };
    assert!((time_s - 1.0).abs() < 0.02, "{time_s}");
    assert!(reason.contains("penetration"));
    assert!(state.q[0] <= 0.5);
}

#[test]
fn bad_inputs_are_rejected_before_stepping() {
    let scheme: Scheme = "rk4".parse().unwrap();
    let mut state = State::new(vec![f64::NAN, 0.0], vec![0.0, 0.0]);
    let mut sys = StiffSpring {
        report_period: false,
    };
    let err = integrate(&mut sys, &scheme, 0.0, 1.0, &mut state, &mut NoObserver).unwrap_err();
    assert!(
        matches!(err, IntegrationError::NonFiniteInitialState { .. }),
        "{err:?}"
    );
    let mut state = State::zeros(3);
    let err = integrate(&mut sys, &scheme, 0.0, 1.0, &mut state, &mut NoObserver).unwrap_err();
    assert!(
        matches!(err, IntegrationError::DimensionMismatch { .. }),
        "{err:?}"
    );
    let mut state = State::zeros(2);
    let err = integrate(&mut sys, &scheme, 1.0, 0.0, &mut state, &mut NoObserver).unwrap_err();
    assert!(
        matches!(err, IntegrationError::InvalidTimeSpan { .. }),
        "{err:?}"
    );
}

/// A 1 kg mass dropped from 10 mm under gravity onto a one-sided penalty contact
/// `F = 1e9 N/m * max(0, -x)` (contact period `2 pi sqrt(m/k)` = 0.199 ms). With `scales` it
/// reports the machine's scales (1 m, 10 m/s); without, the driver's defaults apply.
struct PenaltyDrop {
    scales: bool,
}

const PENALTY_K: f64 = 1e9;

impl SecondOrderSystem for PenaltyDrop {
    fn dof(&self) -> usize {
        1
    }
    fn acceleration(&mut self, _t: f64, q: &[f64], _v: &[f64], a: &mut [f64]) {
        a[0] = -9.81 + PENALTY_K * (-q[0]).max(0.0);
    }
    fn coordinate_name(&self, _i: usize) -> Option<String> {
        Some("mass_height".into())
    }
    fn fastest_period(&self) -> Option<f64> {
        Some(2.0 * std::f64::consts::PI * (1.0 / PENALTY_K).sqrt())
    }
    fn position_scale(&self, _i: usize) -> Option<f64> {
        self.scales.then_some(1.0)
    }
    fn velocity_scale(&self, _i: usize) -> Option<f64> {
        self.scales.then_some(10.0)
    }
}

fn penalty_energy(q: f64, v: f64) -> f64 {
    0.5 * v * v + 9.81 * q + 0.5 * PENALTY_K * (-q).max(0.0).powi(2)
}

#[test]
fn rk4_on_a_stiff_one_sided_contact_stops_with_a_clear_error() {
    let scheme: Scheme = "rk4:step_s=1e-3".parse().unwrap();
    let mut state = State::new(vec![0.01], vec![0.0]);
    let mut sys = PenaltyDrop { scales: true };
    let err = integrate(&mut sys, &scheme, 0.0, 1.0, &mut state, &mut NoObserver).unwrap_err();
    let text = err.to_string();
    eprintln!("{text}");
    let IntegrationError::Diverged {
        time_s,
        coordinate,
        quantity,
        value,
        hint,
    } = &err
    else {
        panic!("expected Diverged, got {err:?}")
    };
    // Free fall reaches the contact at sqrt(2 * 0.01 / 9.81) = 45.2 ms; the first step inside
    // the contact ejects the mass far beyond 10 m/s.
    assert!((0.045..=0.047).contains(time_s), "time {time_s}");
    assert_eq!(coordinate, "mass_height");
    assert_eq!(*quantity, StateQuantity::Velocity);
    assert!(value.abs() > 10.0, "{value}");
    assert!(
        hint.contains("rk4 step_s = 1e-3 s is 5.033 x the fastest period"),
        "{hint}"
    );
    assert!(hint.contains("reduce step_s"), "{hint}");
    assert!(
        text.contains("t = 0.046 s") && text.contains("`mass_height`"),
        "{text}"
    );
    // The returned state is the last good one: before the contact step, finite, in free fall.
    assert!(
        state.q[0] > 0.0 && state.v[0] < 0.0 && state.v[0] > -0.45,
        "{state:?}"
    );

    // dopri5 resolves the same contact and conserves the energy.
    let scheme: Scheme = "dopri5:rtol=1e-8,atol=1e-12".parse().unwrap();
    let mut state = State::new(vec![0.01], vec![0.0]);
    integrate(&mut sys, &scheme, 0.0, 1.0, &mut state, &mut NoObserver).unwrap();
    let e = penalty_energy(state.q[0], state.v[0]) / penalty_energy(0.01, 0.0);
    assert!((e - 1.0).abs() < 1e-4, "dopri5 energy ratio {e}");
}

/// Documents a limitation: with the driver's default scales (`1e6 * (|x0| + 1)`) the same
/// instability is *not* detected, because the one-sided contact ejects the mass at a finite
/// ~100 m/s instead of growing without bound. Systems must report their scales.
#[test]
fn default_scales_do_not_catch_an_ejection() {
    let scheme: Scheme = "rk4:step_s=1e-3".parse().unwrap();
    let mut state = State::new(vec![0.01], vec![0.0]);
    let mut sys = PenaltyDrop { scales: false };
    integrate(&mut sys, &scheme, 0.0, 1.0, &mut state, &mut NoObserver).unwrap();
    let e = penalty_energy(state.q[0], state.v[0]) / penalty_energy(0.01, 0.0);
    eprintln!("rk4 default scales: energy gained x{e:.3e}, final {state:?}");
    assert!(e > 1e3, "energy ratio {e}");
}
