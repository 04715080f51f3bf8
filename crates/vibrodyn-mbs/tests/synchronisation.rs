//! Blekhman self-synchronisation of two counter-rotating unbalanced rotors, each with its own
//! coordinate and its own induction motor, on a soft-mounted rigid body.
//!
//! # Configuration
//!
//! A body (mass `M_B`, inertia `I_B`) is free in the plane on springs to the ground: one
//! horizontal spring at its centre of mass and two vertical springs at `(+-A, 0)`, so the
//! translational stiffness is the same in x and y (`K_T`) and the rotational one is `K_T A^2`;
//! light viscous damping. Rotor 1 is mounted at `(+D, 0)` and turns counter-clockwise, rotor 2 at
//! `(-D, 0)` and turns clockwise (its joint has its own coordinate with ratio -1, so its coordinate
//! and its motor's speed are positive clockwise). Each rotor has mass `m`, inertia `J_R` about its
//! centre of mass and eccentricity `e`. The motors run well above the body's natural frequencies
//! (about 104.7 rad/s against 7 rad/s in translation and 8.7 rad/s in rotation). No gravity
//! (it would not change the prediction: it is mirror-symmetric too).
//!
//! # Prediction
//!
//! Let `alpha_i` be the angle of unbalance `i` in the body frame (`alpha_1 = phi_1`,
//! `alpha_2 = -phi_2`, from the coordinates) and `sigma = alpha_1 + alpha_2` the *phase sum*. With
//! the rotors at the common speed `w` (`alpha_1 = w t + b_1`, `alpha_2 = -w t + b_2`), the
//! unbalances put the centrifugal forces `F_i = m e w^2 u_i`, `u_i = (cos alpha_i, sin alpha_i)`,
//! on the body. Far above resonance the springs hardly act, and the body responds as a free body:
//! `M_t a_c = sum F_i` and `I_t th'' = sum r_i x F_i = m e w^2 D (sin alpha_1 - sin alpha_2)`,
//! with `M_t` the total mass and `I_t = I_B + 2 (J_R + m D^2 + m e^2)` the total inertia about the
//! centre of mass. The body's vibration acts back on rotor `i` with the torque
//! `V_i = -m e t_i . a_{J_i}` (counter-clockwise; `t_i` the unit tangent, `a_{J_i}` the acceleration
//! of its axis). Averaged over a revolution, the translational part vanishes: it contains
//! `sin(alpha_2 - alpha_1)`, which turns at `2 w` because the rotors counter-rotate, and the x and y
//! stiffnesses are equal. The rotational part leaves
//!
//! ```text
//! <V_1> = <V_2> = K sin(sigma),    K = m^2 e^2 w^2 D^2 / (2 I_t)   (times w^2 / (w^2 - w_th^2)).
//! ```
//!
//! In coordinates (rotor 2's generalized torque is `-V_2`), with both motors alike and
//! `D_m = dT/ds + c_drag` the slope of the drive characteristic at the operating speed, the
//! difference of the two rotor equations gives
//!
//! ```text
//! J' sigma'' + D_m sigma' = 2 K sin(sigma),   J' = J_R + m e^2,
//! ```
//!
//! whose equilibria are `sigma = 0` and `sigma = pi`; `sigma = pi` is the stable one
//! (`2 K cos(pi) < 0`). At `sigma = pi`, `alpha_2 = pi - alpha_1`: the x components of the two
//! forces cancel, the y components add, and their moments cancel — the resultant force is
//! rectilinear along the symmetry axis (y, perpendicular to the line of the rotor axes) and the body
//! vibrates in translation along y without rocking. This is the classical result (Blekhman) for two
//! identical counter-rotating exciters symmetric about the centre of mass above resonance. It is
//! more than an averaged statement here: the model is symmetric under the mirror x -> -x (which
//! swaps the rotors and reverses their senses), and `sigma = pi` with equal speeds is the mirror-
//! symmetric motion, an exact invariant set of the full equations (and of RK4, which commutes with
//! the symmetry). So the settled phase sum must equal pi to the integration's rounding, and the
//! force ellipse must degenerate to a line.
//!
//! The linearized equation about `pi` also predicts the rate at which the phase sum approaches pi:
//! the slower root `mu` of `J' mu^2 + D_m mu + 2 K = 0` (real here). The test compares the measured
//! rate with it, within 20 %: the averaging neglects the damping's effect on the body's rotational
//! response (about 1 %), the mass-matrix coupling of the rotors through the body in `J'` (a few %),
//! and the change of the motors' mean torque slope by the 2 w speed ripple (below 10 %). It also
//! assumes that the body's vibration follows the slowly changing phase at once, i.e. that the phase
//! moves slowly compared with the body's natural frequencies: with the 300 N m motors here the
//! rate is 0.63 1/s against 7 rad/s. (With a 25 N m motor the phase moves at about 8 1/s, the
//! body's free vibrations take part, and the measured rate was 26 % below `mu`; that case is not
//! used for the rate.)
//!
//! # Controls
//!
//! The same rotors and motors on a body fixed to the ground: nothing couples the rotors, and the
//! phase sum stays where it started. On springs so stiff that the body is excited below its
//! resonances, the body's response to the moment changes sign, `K < 0`, and the phase sum settles
//! at 0 instead of pi: the phase is selected by the body's vibration.

use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;
use std::ops::ControlFlow;
use vibrodyn_integrate::{integrate, Scheme, State};
use vibrodyn_mbs::{Dynamics, MachineSystem, Model};

#[path = "common/sync_machine.rs"]
mod sync_machine;
use sync_machine::*;

/// A simulated run, one sample per step.
#[derive(Debug, Default)]
struct Run {
    /// Rotor speed against the bearing drag alone (the initial speed), rad/s.
    w0: f64,
    t: Vec<f64>,
    /// Phase sum alpha_1 + alpha_2 (body frame), rad.
    sigma: Vec<f64>,
    w1: Vec<f64>,
    w2: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    theta: Vec<f64>,
    /// Resultant centrifugal force of the unbalances, body frame, N.
    force: Vec<[f64; 2]>,
}

/// Simulates `model` from phase sum `SIGMA_0` (rotor 1 at 0, rotor 2 at `SIGMA_0`), both rotors at
/// the operating speed and the body with zero total momentum and angular momentum (as in steady
/// operation: otherwise the rotors' momentum would set the whole machine swinging on its springs).
fn simulate(model: &Model, t_ut: f64, t_end: f64) -> Run {
    let n = model.dof();
    let i1 = model.coordinate_index("rotor_1.phi").unwrap();
    let i2 = model.coordinate_index("rotor_2.phi").unwrap();
    let body: Vec<usize> = ["body.x", "body.y", "body.theta"]
        .iter()
        .filter_map(|c| model.coordinate_index(c))
        .collect();
    let w0 = operating_speed(t_ut);
    let mut q = vec![0.0; n];
    let mut v = vec![0.0; n];
    q[i2] = -SIGMA_0;
    v[i1] = w0;
    v[i2] = w0;
    if !body.is_empty() {
        // Momenta conjugate to x, y, theta are zero: M_bb v_b = -M_br v_r.
        let m = Dynamics::new(model).mass_matrix(model, 0.0, &q, &v);
        let nb = body.len();
        let mbb = DMatrix::from_fn(nb, nb, |r, c| m[(body[r], body[c])]);
        let rhs = DVector::from_fn(nb, |r, _| {
            -(m[(body[r], i1)] * v[i1] + m[(body[r], i2)] * v[i2])
        });
        let vb = mbb.lu().solve(&rhs).unwrap();
        for (k, &i) in body.iter().enumerate() {
            v[i] = vb[k];
        }
    }
    let idx = |c: &str| model.coordinate_index(c);
    let (ix, iy, ith) = (idx("body.x"), idx("body.y"), idx("body.theta"));
    let get = |q: &[f64], i: Option<usize>| i.map_or(0.0, |i| q[i]);
    let scheme: Scheme = format!("rk4:step_s={H}").parse().unwrap();
    let mut system = MachineSystem::new(model);
    let mut state = State::new(q, v);
    let mut run = Run {
        w0,
        ..Run::default()
    };
    integrate(
        &mut system,
        &scheme,
        0.0,
        t_end,
        &mut state,
        &mut |t: f64, q: &[f64], v: &[f64]| {
            let (a1, a2) = (q[i1], -q[i2]);
            let (w1, w2) = (v[i1], v[i2]);
            run.t.push(t);
            run.sigma.push(a1 + a2);
            run.w1.push(w1);
            run.w2.push(w2);
            run.x.push(get(q, ix));
            run.y.push(get(q, iy));
            run.theta.push(get(q, ith));
            let me = M_R * E;
            run.force.push([
                me * (w1 * w1 * a1.cos() + w2 * w2 * a2.cos()),
                me * (w1 * w1 * a1.sin() + w2 * w2 * a2.sin()),
            ]);
            ControlFlow::Continue(())
        },
    )
    .unwrap();
    assert!(system.last_error.is_none());
    run
}

/// `x` wrapped into (-pi, pi].
fn wrap(x: f64) -> f64 {
    let y = x.rem_euclid(2.0 * PI);
    if y > PI {
        y - 2.0 * PI
    } else {
        y
    }
}

/// Means of the phase sum over consecutive blocks of one revolution (removes the 2 w ripple); returns
/// (block mid times, block means).
fn revolution_means(run: &Run) -> (Vec<f64>, Vec<f64>) {
    let n = (2.0 * PI / run.w0 / H).round() as usize;
    run.t
        .chunks_exact(n)
        .zip(run.sigma.chunks_exact(n))
        .map(|(tc, xc)| (tc[n / 2], xc.iter().sum::<f64>() / n as f64))
        .unzip()
}

/// Ellipse traced by a 2-vector series (mean removed): (minor / major semi-axis, major axis angle
/// in (-pi/2, pi/2]). From the covariance matrix, whose eigenvalues are a^2/2 and b^2/2 for a
/// harmonic ellipse of semi-axes a, b.
fn ellipse(p: &[[f64; 2]]) -> (f64, f64) {
    let n = p.len() as f64;
    let mx = p.iter().map(|v| v[0]).sum::<f64>() / n;
    let my = p.iter().map(|v| v[1]).sum::<f64>() / n;
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for v in p {
        let (dx, dy) = (v[0] - mx, v[1] - my);
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    let (sxx, syy, sxy) = (sxx / n, syy / n, sxy / n);
    let mean = 0.5 * (sxx + syy);
    let dev = (0.25 * (sxx - syy).powi(2) + sxy * sxy).sqrt();
    let (l_max, l_min) = (mean + dev, (mean - dev).max(0.0));
    let mut angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    if angle <= -PI / 2.0 {
        angle += PI;
    }
    ((l_min / l_max).sqrt(), angle)
}

/// The averaged (Blekhman) phase equation for springs giving the translational natural frequency
/// `w_0`, at rotor speed `w`: (`K`, N m, negative below resonance; the drive slope `D_m`, N m s;
/// the slower decay rate `mu` of the phase sum about its stable value, 1/s).
fn blekhman(w_0: f64, w: f64, t_ut: f64) -> (f64, f64, f64) {
    let i_t = total_inertia();
    let k_theta = total_mass() * w_0 * w_0 * A * A;
    let w_theta2 = k_theta / i_t;
    let k_v = (M_R * E).powi(2) * w * w * D * D / (2.0 * i_t) * w * w / (w * w - w_theta2);
    let s_k = W_SS - W_UT;
    let x = (W_SS - w) / s_k;
    let d_m = 2.0 * t_ut / s_k * (1.0 - x * x) / (1.0 + x * x).powi(2) + C_DRAG;
    let j_eff = J_R + M_R * E * E;
    let disc = d_m * d_m - 8.0 * k_v.abs() * j_eff;
    assert!(
        disc > 0.0,
        "the linearized phase equation is overdamped here"
    );
    (k_v, d_m, (d_m - disc.sqrt()) / (2.0 * j_eff))
}

/// The measured decay rate (1/s) of the phase sum towards `target`: least-squares slope of
/// `ln tan(|delta| / 2)` (linear in time for the overdamped averaged equation) while
/// `lo < |delta| < hi`, `delta = sigma - target`, with sigma averaged over a sliding revolution.
fn decay_rate(run: &Run, target: f64, lo: f64, hi: f64) -> f64 {
    let n = (2.0 * PI / run.w0 / H).round() as usize;
    let mut prefix = vec![0.0];
    for s in &run.sigma {
        prefix.push(prefix.last().unwrap() + s);
    }
    let pts: Vec<(f64, f64)> = (0..run.sigma.len() - n)
        .step_by(10)
        .map(|k| {
            (
                run.t[k + n / 2],
                wrap((prefix[k + n] - prefix[k]) / n as f64 - target),
            )
        })
        .filter(|(_, d)| d.abs() > lo && d.abs() < hi)
        .map(|(t, d)| (t, (d.abs() / 2.0).tan().ln()))
        .collect();
    assert!(pts.len() > 100, "{} points for the rate fit", pts.len());
    let np = pts.len() as f64;
    let mt = pts.iter().map(|p| p.0).sum::<f64>() / np;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / np;
    let slope = pts.iter().map(|(t, y)| (t - mt) * (y - my)).sum::<f64>()
        / pts.iter().map(|(t, _)| (t - mt).powi(2)).sum::<f64>();
    -slope
}

/// Samples of the last `seconds` of a run.
fn last<T: Copy>(run: &Run, x: &[T], seconds: f64) -> Vec<T> {
    let t_end = *run.t.last().unwrap();
    run.t
        .iter()
        .zip(x)
        .filter(|(t, _)| **t >= t_end - seconds)
        .map(|(_, v)| *v)
        .collect()
}

/// Revolution means of the phase sum minus `target`, wrapped: (times, deviations).
fn phase_deviation(run: &Run, target: f64) -> (Vec<f64>, Vec<f64>) {
    let (tm, sm) = revolution_means(run);
    (tm, sm.iter().map(|s| wrap(s - target)).collect())
}

/// The time after which `|delta - delta_end|` stays below `band`.
fn settling_time(tm: &[f64], delta: &[f64], band: f64) -> f64 {
    let end = *delta.last().unwrap();
    let k = delta
        .iter()
        .rposition(|d| (d - end).abs() > band)
        .map_or(0, |k| k + 1);
    tm[k.min(tm.len() - 1)]
}

fn spread(x: &[f64]) -> f64 {
    x.iter().cloned().fold(f64::MIN, f64::max) - x.iter().cloned().fold(f64::MAX, f64::min)
}

/// Above resonance: the phase sum goes from 1.5 rad to pi (the mirror-symmetric motion), at the
/// rate the averaged equation predicts; the resultant force and the body's vibration become
/// rectilinear along y, with the free-body amplitude and no rocking.
///
/// Tolerances: the settled phase sum and its variation over the last second must be below
/// 1e-4 rad. The symmetric motion is exact, so the only residue is the decaying free vibration of
/// the body on its springs (excited while the phase sum moved; 25 s leave it far below 1e-4) — an
/// offset of the size a damped, averaged approximation would allow (`2 zeta w_th / w ~ 8e-3 rad`)
/// would fail. The ellipse ratios must be below 0.05 and their major axes within 0.01 rad of y.
/// The y amplitude must be within 1 % of the free-body value `2 m e / M_t * w^2 / (w^2 - w_0^2)`
/// (damping changes it by `(2 zeta w_0 / w)^2 ~ 5e-5`), and the rocking amplitude below 1e-3 of
/// the one at the initial phase sum, `2 m e D |cos(sigma_0 / 2)| / I_t`.
#[test]
fn counter_rotating_rotors_synchronise_to_rectilinear_vertical_force() {
    let t_end = 25.0;
    let model = machine(Mount::Springs { w_0: W_0 }, T_UT).unwrap();
    let run = simulate(&model, T_UT, t_end);
    let w = run.w0;
    let (k_v, d_m, mu) = blekhman(W_0, w, T_UT);
    assert!(k_v > 0.0, "above resonance");

    let (tm, delta) = phase_deviation(&run, PI);
    let delta_end = *delta.last().unwrap();
    let tail: Vec<f64> = tm
        .iter()
        .zip(&delta)
        .filter(|(t, _)| **t >= t_end - 1.0)
        .map(|(_, d)| *d)
        .collect();
    // The raw samples too (the 2 w ripple vanishes on the symmetric motion).
    let raw_spread = spread(&last(&run, &run.sigma, 1.0));
    let t_settle = settling_time(&tm, &delta, 0.01);
    let t_settle_fine = settling_time(&tm, &delta, 1e-4);
    // The averaged equation's time to come within 0.01 rad, from the initial phase sum.
    let t_settle_averaged =
        ((wrap(SIGMA_0 - PI) / 2.0).tan().abs() / (0.01f64 / 2.0).tan()).ln() / mu;
    let rate = decay_rate(&run, PI, 0.01, 0.3);

    // The resultant force and the body's motion over the last 10 revolutions.
    let window = 10.0 * 2.0 * PI / w;
    let (force_ratio, force_angle) = ellipse(&last(&run, &run.force, window));
    let xs = last(&run, &run.x, window);
    let ys = last(&run, &run.y, window);
    let body_path: Vec<[f64; 2]> = xs.iter().zip(&ys).map(|(x, y)| [*x, *y]).collect();
    let (body_ratio, body_angle) = ellipse(&body_path);
    let theta_amp = 0.5 * spread(&last(&run, &run.theta, window));
    let y_amp = 0.5 * spread(&ys);
    let y_amp_free = 2.0 * M_R * E / total_mass() * w * w / (w * w - W_0 * W_0);
    let theta_amp_initial = 2.0 * M_R * E * D * (SIGMA_0 / 2.0).cos().abs() / total_inertia();
    let w_tail = last(&run, &run.w1, 1.0);
    let w1_end = w_tail.iter().sum::<f64>() / w_tail.len() as f64;

    println!(
        "settled phase sum {:.9} rad (pi {:+.3e}); variation over the last 1 s: revolution \
         means {:.3e} rad, raw samples {raw_spread:.3e} rad",
        PI + delta_end,
        delta_end,
        spread(&tail)
    );
    println!(
        "settling time: within 0.01 rad {t_settle:.3} s (averaged theory {t_settle_averaged:.3} s), \
         within 1e-4 rad {t_settle_fine:.3} s; rate {rate:.3} 1/s, predicted {mu:.3} 1/s \
         (K = {k_v:.2} N m, D_m = {d_m:.2} N m s)"
    );
    println!(
        "force ellipse minor/major {force_ratio:.3e}, major axis at {:.6} deg; body path \
         minor/major {body_ratio:.3e} at {:.4} deg, y amplitude {:.4} mm (free body {:.4} mm), \
         rocking {theta_amp:.3e} rad (at sigma_0 {theta_amp_initial:.3e} rad); rotor speed \
         {w1_end:.4} rad/s (against drag alone {w:.4})",
        force_angle.to_degrees(),
        body_angle.to_degrees(),
        1e3 * y_amp,
        1e3 * y_amp_free
    );

    // The symmetric motion is reached: phase sum pi, not moving.
    assert!(delta_end.abs() < 1e-4, "settled at pi {delta_end:+e}");
    assert!(spread(&tail) < 1e-4, "variation {}", spread(&tail));
    assert!(raw_spread < 1e-4, "raw variation {raw_spread}");
    // It started 1.64 rad away and took time to get there ...
    assert!(t_settle > 0.1, "settled at {t_settle} s");
    assert!(t_settle_fine < t_end - 1.0, "settled at {t_settle_fine} s");
    // ... at the rate the averaged (Blekhman) equation predicts.
    assert!(
        (rate / mu - 1.0).abs() < 0.2,
        "rate {rate} vs predicted {mu}"
    );
    // Rectilinear resultant force along the symmetry axis (y).
    assert!(force_ratio < 0.05, "force ellipse ratio {force_ratio}");
    assert!(
        (force_angle.abs() - PI / 2.0).abs() < 0.01,
        "force direction {force_angle}"
    );
    // The body vibrates along y, with the free-body amplitude, without rocking.
    assert!(body_ratio < 0.05, "body path ratio {body_ratio}");
    assert!(
        (body_angle.abs() - PI / 2.0).abs() < 0.01,
        "body path direction {body_angle}"
    );
    assert!(
        (y_amp / y_amp_free - 1.0).abs() < 0.01,
        "y amplitude {y_amp} vs free-body {y_amp_free}"
    );
    assert!(
        theta_amp < 1e-3 * theta_amp_initial,
        "rocking {theta_amp} rad"
    );
}

/// The coupling reverses below resonance: on springs so stiff that the body's natural frequencies
/// are above the rotor speed (`w_0 = 3 w`, rocking at 3.7 w), the body's rotational response to a
/// moment changes sign, `K` becomes negative (`w^2 / (w^2 - w_th^2) = -0.077`), and the stable
/// phase sum is 0 instead of pi: the resultant force is horizontal, along the line of the axes,
/// and rocks the body. This is not an exact invariant (unlike pi above resonance), so the settled
/// value is only compared with 0 within 0.05 rad (the averaged theory neglects the phase lag of the
/// damped response, `2 zeta (w / w_th) / (1 - (w / w_th)^2) ~ 0.03 rad` for the rocking mode), and
/// the rate with `mu` within 20 % as above. The coupling is 13 times weaker than above resonance,
/// so this test uses the small 25 N m motors (a 300 N m motor's slope would make the phase move at
/// 0.05 1/s).
#[test]
fn below_resonance_the_stable_phase_sum_is_zero_instead_of_pi() {
    let t_end = 25.0;
    let w = operating_speed(T_UT_SMALL);
    let w_0 = 3.0 * w;
    let model = machine(Mount::Springs { w_0 }, T_UT_SMALL).unwrap();
    let run = simulate(&model, T_UT_SMALL, t_end);
    let (k_v, d_m, mu) = blekhman(w_0, w, T_UT_SMALL);
    assert!(k_v < 0.0, "below resonance");
    let (tm, delta) = phase_deviation(&run, 0.0);
    let delta_end = *delta.last().unwrap();
    let tail: Vec<f64> = tm
        .iter()
        .zip(&delta)
        .filter(|(t, _)| **t >= t_end - 1.0)
        .map(|(_, d)| *d)
        .collect();
    let t_settle = settling_time(&tm, &delta, 0.01);
    let rate = decay_rate(&run, delta_end, 0.01, 0.3);
    let window = 10.0 * 2.0 * PI / w;
    let (force_ratio, force_angle) = ellipse(&last(&run, &run.force, window));
    println!(
        "stiff springs: settled phase sum {delta_end:+.3e} rad, variation over the last 1 s \
         {:.3e} rad, within 0.01 rad after {t_settle:.3} s; rate {rate:.3} 1/s, predicted \
         {mu:.3} 1/s (K = {k_v:.3} N m, D_m = {d_m:.2} N m s); force ellipse {force_ratio:.3e} \
         at {:.4} deg",
        spread(&tail),
        force_angle.to_degrees()
    );
    assert!(delta_end.abs() < 0.05, "settled at {delta_end}");
    assert!(spread(&tail) < 1e-3, "variation {}", spread(&tail));
    assert!(
        (rate / mu - 1.0).abs() < 0.2,
        "rate {rate} vs predicted {mu}"
    );
    assert!(force_ratio < 0.05, "force ellipse ratio {force_ratio}");
    assert!(
        (force_angle - delta_end / 2.0).abs() < 0.01,
        "force direction {force_angle}"
    );
}

/// The control: the body fixed to the ground. Nothing couples the rotors, both run at the same
/// speed, and the phase sum stays at its initial 1.5 rad (the force stays rectilinear, as for any
/// two counter-rotating rotors at equal speeds, but along sigma_0 / 2 = 43 deg, not 90 deg).
#[test]
fn without_a_vibrating_body_the_phase_sum_does_not_move() {
    let t_end = 3.0;
    let model = machine(Mount::Fixed, T_UT).unwrap();
    assert_eq!(model.dof(), 2);
    let run = simulate(&model, T_UT, t_end);
    let (_, sm) = revolution_means(&run);
    let drift = sm.iter().map(|s| (s - SIGMA_0).abs()).fold(0.0, f64::max);
    let end = *sm.last().unwrap();
    let window = 10.0 * 2.0 * PI / run.w0;
    let (_, force_angle) = ellipse(&last(&run, &run.force, window));
    println!(
        "fixed body: phase sum {end:.9} rad after {t_end} s (largest departure {drift:.3e} rad), \
         force along {:.3} deg",
        force_angle.to_degrees()
    );
    assert!(drift < 1e-6, "phase sum moved by {drift} rad");
    assert!(wrap(end - PI).abs() > 1.0, "phase sum {end} near pi");
    assert!((force_angle - SIGMA_0 / 2.0).abs() < 0.01);
}
