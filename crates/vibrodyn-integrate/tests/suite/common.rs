//! Test systems and helpers.

use std::ops::ControlFlow;
use vibrodyn_integrate::{integrate, NoObserver, Outcome, Scheme, SecondOrderSystem, State};

/// Damped linear oscillator `q'' = -w^2 q - 2 zeta w q'` (underdamped).
#[derive(Clone, Copy)]
pub struct Oscillator {
    pub omega: f64,
    pub zeta: f64,
}

impl Oscillator {
    /// Exact solution for q(0) = 1, v(0) = 0.
    pub fn exact(&self, t: f64) -> (f64, f64) {
        let (w, z) = (self.omega, self.zeta);
        let wd = w * (1.0 - z * z).sqrt();
        let s = z * w;
        let e = (-s * t).exp();
        let (c, sn) = ((wd * t).cos(), (wd * t).sin());
        let q = e * (c + s / wd * sn);
        let v = e * (-s * (c + s / wd * sn) + (-wd * sn + s * c));
        (q, v)
    }
}

impl SecondOrderSystem for Oscillator {
    fn dof(&self) -> usize {
        1
    }
    fn acceleration(&mut self, _t: f64, q: &[f64], v: &[f64], a: &mut [f64]) {
        a[0] = -self.omega * self.omega * q[0] - 2.0 * self.zeta * self.omega * v[0];
    }
    fn coordinate_name(&self, _i: usize) -> Option<String> {
        Some("x".into())
    }
}

/// Undamped Duffing oscillator `q'' = -q - q^3`.
pub struct Duffing;

impl SecondOrderSystem for Duffing {
    fn dof(&self) -> usize {
        1
    }
    fn acceleration(&mut self, _t: f64, q: &[f64], _v: &[f64], a: &mut [f64]) {
        a[0] = -q[0] - q[0] * q[0] * q[0];
    }
}

/// Runs `scheme` from (q0, v0) over `[0, t_end]` and returns the final state.
pub fn run<S: SecondOrderSystem>(
    sys: &mut S,
    scheme: &str,
    t_end: f64,
    q0: &[f64],
    v0: &[f64],
) -> (State, Outcome) {
    let scheme: Scheme = scheme.parse().expect("valid scheme");
    let mut state = State::new(q0.to_vec(), v0.to_vec());
    let out = integrate(sys, &scheme, 0.0, t_end, &mut state, &mut NoObserver).expect("run");
    (state, out)
}

/// Least-squares slope of log(err) against log(h).
pub fn slope(hs: &[f64], errs: &[f64]) -> f64 {
    let xs: Vec<f64> = hs.iter().map(|h| h.ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

/// Observer that ignores outputs (closure form).
pub fn ignore(_t: f64, _q: &[f64], _v: &[f64]) -> ControlFlow<()> {
    ControlFlow::Continue(())
}

/// Formats numbers in scientific notation for test logs.
pub fn sci(xs: &[f64]) -> String {
    let v: Vec<String> = xs.iter().map(|x| format!("{x:.3e}")).collect();
    format!("[{}]", v.join(", "))
}
