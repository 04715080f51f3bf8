//! Event location: bouncing ball impacts, oscillator zero crossings, fixed-step detection.

use crate::common::Oscillator;
use vibrodyn_integrate::{
    integrate_with, Direction, RunOptions, ScalarEvent, Scheme, SecondOrderSystem, State,
    Trajectory,
};

const G: f64 = 9.81;

struct Ball;

impl SecondOrderSystem for Ball {
    fn dof(&self) -> usize {
        1
    }
    fn acceleration(&mut self, _t: f64, _q: &[f64], _v: &[f64], a: &mut [f64]) {
        a[0] = -G;
    }
    fn coordinate_name(&self, _i: usize) -> Option<String> {
        Some("height".into())
    }
}

/// Runs until the next impact; returns the event and the state at it.
fn next_impact(
    scheme: &Scheme,
    direction: Direction,
    t0: f64,
    state: &mut State,
) -> (f64, bool, (f64, f64)) {
    let mut traj = Trajectory {
        stop_at_event: true,
        ..Trajectory::default()
    };
    let mut ground = ScalarEvent::new(direction, |_t: f64, q: &[f64], _v: &[f64]| q[0]);
    let out = integrate_with(
        &mut Ball,
        scheme,
        &RunOptions::default(),
        Some(&mut ground),
        t0,
        t0 + 10.0,
        state,
        &mut traj,
    )
    .unwrap();
    assert!(out.stopped_early);
    assert_eq!(traj.events.len(), 1);
    let ev = traj.events[0];
    assert!(!ev.rising);
    assert_eq!(
        out.t_final,
        if ev.located {
            ev.time_s
        } else {
            ev.step_bracket.1
        }
    );
    (ev.time_s, ev.located, ev.step_bracket)
}

#[test]
fn bouncing_ball_impacts_located_to_1e_9_s() {
    // `Both` also checks that the restart right after an impact (state just
    // below ground, velocity reversed) does not re-trigger the event.
    for direction in [Direction::Falling, Direction::Both] {
        bouncing_ball(direction);
    }
}

fn bouncing_ball(direction: Direction) {
    let scheme: Scheme = "dopri5:rtol=1e-10,atol=1e-12".parse().unwrap();
    let e = 0.8;
    let mut state = State::new(vec![1.0], vec![0.0]);
    let mut t = 0.0;
    let mut t_exact = (2.0 * 1.0 / G).sqrt();
    let mut v_impact = G * t_exact;
    let mut worst: f64 = 0.0;
    for bounce in 0..6 {
        let (te, located, _) = next_impact(&scheme, direction, t, &mut state);
        assert!(located);
        let err = (te - t_exact).abs();
        worst = worst.max(err);
        assert!(
            err < 1e-9,
            "bounce {bounce}: {te} vs {t_exact} (err {err:e})"
        );
        assert!(state.q[0].abs() < 1e-9, "height at impact {}", state.q[0]);
        assert!((state.v[0] + v_impact).abs() < 1e-8);
        // Impact law, then restart from the event.
        state.v[0] *= -e;
        t = te;
        v_impact *= e;
        t_exact += 2.0 * v_impact / G;
    }
    eprintln!("dopri5 bouncing ball ({direction:?}): worst impact-time error over 6 bounces {worst:.3e} s");
}

#[test]
fn fixed_step_detects_impact_within_one_step() {
    let h = 1e-3;
    let scheme: Scheme = format!("rk4:step_s={h}").parse().unwrap();
    let mut state = State::new(vec![1.0], vec![0.0]);
    let (te, located, (ta, tb)) = next_impact(&scheme, Direction::Falling, 0.0, &mut state);
    let t_exact = (2.0 / G).sqrt();
    assert!(!located);
    assert!(ta <= t_exact && t_exact <= tb, "{ta} {t_exact} {tb}");
    assert!((tb - ta - h).abs() < 1e-12);
    assert!((te - t_exact).abs() < h);
    eprintln!(
        "rk4 h=1e-3 impact estimate error {:.3e} s",
        (te - t_exact).abs()
    );
    // The state handed back is the step end (just below ground).
    assert!(state.q[0] <= 0.0 && state.q[0] > -G * h);
}

#[test]
fn oscillator_zero_crossings_on_dense_output() {
    let mut osc = Oscillator {
        omega: 1.0,
        zeta: 0.0,
    };
    let scheme: Scheme = "dopri5:rtol=1e-12,atol=1e-12".parse().unwrap();
    let mut traj = Trajectory::default();
    let mut zero = ScalarEvent::new(Direction::Both, |_t: f64, q: &[f64], _v: &[f64]| q[0]);
    let mut state = State::new(vec![1.0], vec![0.0]);
    let out = integrate_with(
        &mut osc,
        &scheme,
        &RunOptions::default(),
        Some(&mut zero),
        0.0,
        10.0,
        &mut state,
        &mut traj,
    )
    .unwrap();
    assert!(!out.stopped_early);
    assert_eq!(out.stats.events, 3);
    let mut worst: f64 = 0.0;
    for (k, ev) in traj.events.iter().enumerate() {
        let exact = std::f64::consts::PI * (k as f64 + 0.5);
        worst = worst.max((ev.time_s - exact).abs());
        assert_eq!(ev.rising, k % 2 == 1);
    }
    eprintln!("dopri5 oscillator zero crossings: worst time error {worst:.3e} s");
    assert!(worst < 1e-9, "{worst}");
    // Outputs are still monotone in time and end at t_end.
    assert!(traj.t.windows(2).all(|w| w[1] > w[0]));
    assert_eq!(*traj.t.last().unwrap(), 10.0);
}
