//! Static stack: 4 equal masses stacked on a rigid floor under gravity, released touching at
//! zero overlap, settle to the analytic overlaps `(W_j / k)^(1/p)`, `W_j` the weight above
//! contact j.

mod common;

use common::{rk4_step_n, G};
use vibrodyn_contact::analytic::static_overlap;
use vibrodyn_contact::{
    HertzStajerman, HuntCrossley, LinearSpringDashpot, NormalContactLaw, NormalState,
};

const N: usize = 4;
const MASS: f64 = 1.0;
/// Height of each block [m]: positions are block bottoms, contact j is below block j.
const H: f64 = 0.1;

/// Overlap and overlap rate of contact j (j = 0: floor–block 0).
fn contact(x: &[f64; N], v: &[f64; N], j: usize) -> (f64, f64) {
    if j == 0 {
        (-x[0], -v[0])
    } else {
        (x[j - 1] + H - x[j], v[j - 1] - v[j])
    }
}

fn accelerations(law: &impl NormalContactLaw, x: &[f64; N], v: &[f64; N]) -> [f64; N] {
    let mut a = [-G; N];
    for j in 0..N {
        let (d, dd) = contact(x, v, j);
        let f = law.force(d, dd, &mut NormalState::default());
        a[j] += f / MASS;
        if j > 0 {
            a[j - 1] -= f / MASS;
        }
    }
    a
}

/// Simulate for `t_end` s with step `dt`; return final overlaps and max |v|.
fn settle(law: &impl NormalContactLaw, dt: f64, t_end: f64) -> ([f64; N], f64) {
    let mut x = [0.0; N];
    for (j, xj) in x.iter_mut().enumerate() {
        *xj = j as f64 * H;
    }
    let mut v = [0.0; N];
    let steps = (t_end / dt).round() as usize;
    for _ in 0..steps {
        rk4_step_n(&mut x, &mut v, dt, |x, v| accelerations(law, x, v));
    }
    let mut d = [0.0; N];
    for (j, dj) in d.iter_mut().enumerate() {
        *dj = contact(&x, &v, j).0;
    }
    (d, v.iter().fold(0.0f64, |m, vi| m.max(vi.abs())))
}

fn weight_above(j: usize) -> f64 {
    (N - j) as f64 * MASS * G
}

#[test]
fn hunt_crossley_stack_settles_to_hertz_overlaps() {
    let (k, p) = (1.0e5, 1.5);
    let law = HuntCrossley::new(k, p, 2.0).unwrap();
    let (d, vmax) = settle(&law, 2e-4, 4.0);
    for (j, dj) in d.iter().enumerate() {
        let expected = static_overlap(weight_above(j), k, p);
        let err = (dj / expected - 1.0).abs();
        println!("HC contact {j}: {dj:.6e} vs {expected:.6e} (rel err {err:.1e})");
        assert!(err < 1e-6, "contact {j}");
    }
    assert!(vmax < 1e-6, "still moving: {vmax}");
}

#[test]
fn linear_dashpot_stack_settles_to_w_over_k() {
    let k = 1.0e5;
    let law = LinearSpringDashpot::from_restitution(k, 0.3, MASS).unwrap();
    let (d, vmax) = settle(&law, 2e-4, 2.0);
    for (j, dj) in d.iter().enumerate() {
        let expected = weight_above(j) / k;
        let err = (dj / expected - 1.0).abs();
        println!("LSD contact {j}: {dj:.6e} vs {expected:.6e} (rel err {err:.1e})");
        assert!(err < 1e-6, "contact {j}");
    }
    assert!(vmax < 1e-6, "still moving: {vmax}");
}

/// Eq. (7) dissipates only by hysteresis, and a contact at rest may sit anywhere between the
/// loading branch `(W/k)^(1/p)` and the unloading branch `(W/(R² k))^(1/p)`: the settled
/// overlaps depend on history. We check they lie in that band and the stack has come to rest
/// (up to the sub-step chatter of the rate switch).
#[test]
fn hertz_stajerman_stack_rests_within_hysteresis_band() {
    let (k, p, r) = (1.0e5, 1.5, 0.5);
    let law = HertzStajerman::new(k, p, r).unwrap();
    let (d, vmax) = settle(&law, 1e-4, 3.0);
    for (j, dj) in d.iter().enumerate() {
        let lo = static_overlap(weight_above(j), k, p);
        let hi = static_overlap(weight_above(j), r * r * k, p);
        println!("HS contact {j}: {dj:.6e} in [{lo:.6e}, {hi:.6e}]");
        assert!(
            *dj > lo * (1.0 - 1e-3) && *dj < hi * (1.0 + 1e-3),
            "contact {j}"
        );
    }
    println!("HS max |v| = {vmax:.2e}");
    assert!(vmax < 1e-2, "still moving: {vmax}");
}
