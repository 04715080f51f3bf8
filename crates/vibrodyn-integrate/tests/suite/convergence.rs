//! Measured convergence orders of the fixed-step schemes.

use crate::common::{run, sci, slope, Duffing, Oscillator};

fn with_step(name: &str, h: f64) -> String {
    let sep = if name.contains(':') { ',' } else { ':' };
    format!("{name}{sep}step_s={h}")
}

fn order_on_oscillator(name: &str, hs: &[f64]) -> f64 {
    let osc = Oscillator {
        omega: 1.0,
        zeta: 0.05,
    };
    let t_end = 5.0;
    let (qe, ve) = osc.exact(t_end);
    let errs: Vec<f64> = hs
        .iter()
        .map(|h| {
            let (s, _) = run(
                &mut osc.clone(),
                &with_step(name, *h),
                t_end,
                &[1.0],
                &[0.0],
            );
            ((s.q[0] - qe).powi(2) + (s.v[0] - ve).powi(2)).sqrt()
        })
        .collect();
    let p = slope(hs, &errs);
    eprintln!(
        "damped oscillator {name}: h = {hs:?}, errors = {}, order = {p:.3}",
        sci(&errs)
    );
    p
}

fn order_on_duffing(name: &str, hs: &[f64]) -> f64 {
    let t_end = 5.0;
    let (reference, _) = run(&mut Duffing, "rk4:step_s=1e-4", t_end, &[1.0], &[0.0]);
    let errs: Vec<f64> = hs
        .iter()
        .map(|h| {
            let (s, _) = run(&mut Duffing, &with_step(name, *h), t_end, &[1.0], &[0.0]);
            ((s.q[0] - reference.q[0]).powi(2) + (s.v[0] - reference.v[0]).powi(2)).sqrt()
        })
        .collect();
    let p = slope(hs, &errs);
    eprintln!(
        "duffing {name}: h = {hs:?}, errors = {}, order = {p:.3}",
        sci(&errs)
    );
    p
}

#[test]
fn rk4_is_fourth_order() {
    let p = order_on_oscillator("rk4", &[0.2, 0.1, 0.05, 0.025]);
    assert!((p - 4.0).abs() < 0.2, "order {p}");
    let p = order_on_duffing("rk4", &[0.2, 0.1, 0.05, 0.025]);
    assert!((p - 4.0).abs() < 0.2, "order {p}");
}

#[test]
fn velocity_verlet_is_second_order_even_with_damping() {
    let p = order_on_oscillator("velocity_verlet", &[0.1, 0.05, 0.025, 0.0125]);
    assert!((p - 2.0).abs() < 0.2, "order {p}");
    let p = order_on_duffing("velocity_verlet", &[0.1, 0.05, 0.025, 0.0125]);
    assert!((p - 2.0).abs() < 0.2, "order {p}");
}

#[test]
fn symplectic_euler_is_first_order() {
    let p = order_on_oscillator("symplectic_euler", &[0.02, 0.01, 0.005, 0.0025]);
    assert!((p - 1.0).abs() < 0.2, "order {p}");
    let p = order_on_duffing("symplectic_euler", &[0.02, 0.01, 0.005, 0.0025]);
    assert!((p - 1.0).abs() < 0.2, "order {p}");
}

#[test]
fn hht_alpha_is_second_order() {
    for alpha in [0.0, -0.1, -0.3] {
        let name = format!("hht_alpha:alpha={alpha},newton_tol=1e-13");
        let p = order_on_oscillator(&name, &[0.1, 0.05, 0.025, 0.0125]);
        assert!((p - 2.0).abs() < 0.2, "alpha {alpha}: order {p}");
        let p = order_on_duffing(&name, &[0.1, 0.05, 0.025, 0.0125]);
        assert!((p - 2.0).abs() < 0.2, "alpha {alpha}: order {p}");
    }
}

#[test]
fn rkc_is_second_order_for_any_number_of_stages() {
    for stages in [2, 3, 5] {
        let name = format!("rkc:stages={stages}");
        let p = order_on_oscillator(&name, &[0.1, 0.05, 0.025, 0.0125]);
        assert!((p - 2.0).abs() < 0.2, "{stages} stages: order {p}");
        let p = order_on_duffing(&name, &[0.1, 0.05, 0.025, 0.0125]);
        assert!((p - 2.0).abs() < 0.2, "{stages} stages: order {p}");
    }
}

/// A stiff damped mode, `x'' = -c x'` with `c h = 5`: RK4 (stable to `c h` = 2.79) blows up,
/// three RKC stages (stable to 6.18) decay.
#[test]
fn rkc_takes_a_stiff_damped_mode_that_rk4_cannot() {
    let osc = Oscillator {
        omega: 1.0,
        zeta: 5000.0,
    };
    // c = 2 zeta omega = 1e4 1/s; h = 5e-4 s gives c h = 5.
    let (s, _) = run(
        &mut osc.clone(),
        "rkc:step_s=5e-4,stages=3",
        0.5,
        &[0.0],
        &[1.0],
    );
    assert!(s.v[0].abs() < 1e-3, "RKC velocity {}", s.v[0]);
    let mut blown = osc;
    let rk4 = vibrodyn_integrate::integrate(
        &mut blown,
        &"rk4:step_s=5e-4".parse().unwrap(),
        0.0,
        0.5,
        &mut vibrodyn_integrate::State::new(vec![0.0], vec![1.0]),
        &mut vibrodyn_integrate::NoObserver,
    );
    assert!(rk4.is_err(), "RK4 at c h = 5 must diverge");
}

/// A forced oscillator `x'' = -x - 0.1 x' + cos(3 t)`: the forcing enters at the stages' times,
/// so the order checks RKC's stage-time recursion `c_j` too.
struct Forced;

impl vibrodyn_integrate::SecondOrderSystem for Forced {
    fn dof(&self) -> usize {
        1
    }
    fn acceleration(&mut self, t: f64, q: &[f64], v: &[f64], a: &mut [f64]) {
        a[0] = -q[0] - 0.1 * v[0] + (3.0 * t).cos();
    }
}

#[test]
fn rkc_is_second_order_with_time_dependent_forcing() {
    let t_end = 4.0;
    let (reference, _) = run(&mut Forced, "rk4:step_s=1e-4", t_end, &[0.0], &[0.0]);
    for stages in [3, 6] {
        let hs = [0.04, 0.02, 0.01, 0.005];
        let errs: Vec<f64> = hs
            .iter()
            .map(|h| {
                let name = format!("rkc:step_s={h},stages={stages}");
                let (s, _) = run(&mut Forced, &name, t_end, &[0.0], &[0.0]);
                ((s.q[0] - reference.q[0]).powi(2) + (s.v[0] - reference.v[0]).powi(2)).sqrt()
            })
            .collect();
        let p = slope(&hs, &errs);
        eprintln!(
            "forced oscillator rkc({stages}): errors {}, order {p:.3}",
            sci(&errs)
        );
        assert!((p - 2.0).abs() < 0.2, "{stages} stages: order {p}");
    }
}
