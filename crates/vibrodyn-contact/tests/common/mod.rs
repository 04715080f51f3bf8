//! Tiny integrators shared by the integration tests (no dependency on other vibrodyn crates).
#![allow(dead_code)]

/// Standard gravity [m/s²].
pub const G: f64 = 9.81;

/// One classical RK4 step of `x'' = acc(x, v)` for a single degree of freedom.
pub fn rk4_step(x: f64, v: f64, dt: f64, acc: impl Fn(f64, f64) -> f64) -> (f64, f64) {
    let (k1x, k1v) = (v, acc(x, v));
    let (k2x, k2v) = (
        v + 0.5 * dt * k1v,
        acc(x + 0.5 * dt * k1x, v + 0.5 * dt * k1v),
    );
    let (k3x, k3v) = (
        v + 0.5 * dt * k2v,
        acc(x + 0.5 * dt * k2x, v + 0.5 * dt * k2v),
    );
    let (k4x, k4v) = (v + dt * k3v, acc(x + dt * k3x, v + dt * k3v));
    (
        x + dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
        v + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v),
    )
}

/// One RK4 step of an N-DOF system `x'' = acc(x, v)` (fixed size `N`, no allocation).
pub fn rk4_step_n<const N: usize>(
    x: &mut [f64; N],
    v: &mut [f64; N],
    dt: f64,
    acc: impl Fn(&[f64; N], &[f64; N]) -> [f64; N],
) {
    let add = |a: &[f64; N], b: &[f64; N], h: f64| -> [f64; N] {
        let mut r = *a;
        for i in 0..N {
            r[i] += h * b[i];
        }
        r
    };
    let k1x = *v;
    let k1v = acc(x, v);
    let (x2, v2) = (add(x, &k1x, 0.5 * dt), add(v, &k1v, 0.5 * dt));
    let k2x = v2;
    let k2v = acc(&x2, &v2);
    let (x3, v3) = (add(x, &k2x, 0.5 * dt), add(v, &k2v, 0.5 * dt));
    let k3x = v3;
    let k3v = acc(&x3, &v3);
    let (x4, v4) = (add(x, &k3x, dt), add(v, &k3v, dt));
    let k4x = v4;
    let k4v = acc(&x4, &v4);
    for i in 0..N {
        x[i] += dt / 6.0 * (k1x[i] + 2.0 * k2x[i] + 2.0 * k3x[i] + k4x[i]);
        v[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
    }
}
