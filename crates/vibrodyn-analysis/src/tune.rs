//! Tuning: the synchronous (supply) speed of the motors that minimises the force sent to the
//! foundation, by a coarse scan of a bracket followed by Brent's minimisation (parabolic steps
//! through the three best points, golden-section steps where a parabola cannot be trusted), and
//! the paper's closed-form estimates of that speed (eqs. 11 and 13) read from the description.

use crate::{run_point, Settings, SteadyStateError, SteadyStateOptions};
use rayon::prelude::*;
use vibrodyn_build::CompiledMachine;
use vibrodyn_description::{JointKind, MachineDescription};

/// Number of points of the coarse scan over the bracket (ends included).
pub const TUNE_SCAN_POINTS: usize = 7;

/// Which stage of the search evaluated a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TuneStage {
    /// The coarse scan over the whole bracket.
    Scan,
    /// The refinement around the best scan point (Brent's method; `golden` in files written
    /// before it replaced a plain golden-section search).
    #[serde(alias = "golden")]
    Refine,
}

/// One evaluated steady state of the search.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TunePoint {
    /// Stage that asked for it.
    pub stage: TuneStage,
    /// Synchronous speed of the motors, rad/s.
    pub synchronous_speed_rad_s: f64,
    /// Mean rotor speed in the steady state, rad/s.
    pub omega_rad_s: f64,
    /// Foundation force (major semi-axis of its first-harmonic ellipse), N.
    pub foundation_force_n: f64,
    /// Throw coefficient of the steady state.
    pub throw: f64,
    /// True if the steady-state engine converged at this point.
    pub converged: bool,
    /// The steady state's warnings.
    #[serde(default)]
    pub warnings: Vec<crate::Warning>,
}

/// The outcome of [`tune`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TuneResult {
    /// The evaluated point with the smallest foundation force.
    pub best: TunePoint,
    /// Final interval of the refinement, rad/s (its width is at most the tolerance).
    pub final_interval_rad_s: (f64, f64),
    /// True if the smallest force of the coarse scan lay at an end of the bracket: the true
    /// minimum may then lie outside it (widen the bracket).
    pub at_bracket_end: bool,
    /// Every evaluated point, in evaluation order.
    pub evaluations: Vec<TunePoint>,
}

/// Why a tuning search could not be done.
#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    /// The bracket or the tolerance breaks a rule.
    #[error("{what}: {rule}")]
    Invalid {
        /// The argument.
        what: &'static str,
        /// The rule.
        rule: String,
    },
    /// A steady state of the search failed.
    #[error("steady state at synchronous speed {synchronous_speed_rad_s} rad/s: {source}")]
    Point {
        /// Where it failed, rad/s.
        synchronous_speed_rad_s: f64,
        /// Why.
        source: Box<SteadyStateError>,
    },
}

/// The synchronous speed in `bracket` (rad/s) that minimises the foundation force of the steady
/// state, with `base` applied to `machine` at every point (its synchronous speed is replaced).
///
/// A scan of [`TUNE_SCAN_POINTS`] points over the bracket (run in parallel on rayon's pool; the
/// result does not depend on the number of threads) picks the best point; Brent's method
/// ([`refine`]) then narrows the interval between its neighbours until it is at most
/// `tolerance_rad_s` wide. The result is the best evaluated point; `at_bracket_end` flags a scan
/// minimum at an end.
pub fn tune(
    machine: &MachineDescription,
    origin: &str,
    base: &Settings,
    options: &SteadyStateOptions,
    bracket: (f64, f64),
    tolerance_rad_s: f64,
) -> Result<TuneResult, TuneError> {
    let (lo, hi) = bracket;
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
        return Err(TuneError::Invalid {
            what: "bracket",
            rule: format!("needs 0 < low < high, finite (got {lo}:{hi})"),
        });
    }
    if !(tolerance_rad_s.is_finite() && tolerance_rad_s > 0.0) {
        return Err(TuneError::Invalid {
            what: "tolerance",
            rule: format!("must be positive (got {tolerance_rad_s})"),
        });
    }
    let point = |w: f64, stage: TuneStage| -> Result<TunePoint, TuneError> {
        let settings = Settings {
            synchronous_speed_rad_s: Some(w),
            ..*base
        };
        let s =
            run_point(machine, origin, &settings, options).map_err(|source| TuneError::Point {
                synchronous_speed_rad_s: w,
                source: Box::new(source),
            })?;
        Ok(TunePoint {
            stage,
            synchronous_speed_rad_s: w,
            omega_rad_s: s.omega_rad_s,
            foundation_force_n: s.foundation_force_n,
            throw: s.throw,
            converged: s.converged,
            warnings: s.warnings,
        })
    };
    let n = TUNE_SCAN_POINTS;
    let xs: Vec<f64> = (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect();
    // The scan's points are independent steady states: they run in parallel (rayon's pool), each
    // computed exactly as alone, and are kept in bracket order; the first failure in that order
    // is the error, as in a serial scan.
    let scanned: Vec<Result<TunePoint, TuneError>> = xs
        .par_iter()
        .with_max_len(1)
        .map(|&x| point(x, TuneStage::Scan))
        .collect();
    let mut evaluations: Vec<TunePoint> = Vec::new();
    for p in scanned {
        evaluations.push(p?);
    }
    let fs: Vec<f64> = evaluations.iter().map(|p| p.foundation_force_n).collect();
    let mut eval = |w: f64, stage: TuneStage| -> Result<f64, TuneError> {
        let p = point(w, stage)?;
        let f = p.foundation_force_n;
        evaluations.push(p);
        Ok(f)
    };
    let i_best = (0..n).min_by(|&a, &b| fs[a].total_cmp(&fs[b])).unwrap_or(0);
    let at_bracket_end = i_best == 0 || i_best == n - 1;
    let (lo_i, hi_i) = (i_best.saturating_sub(1), (i_best + 1).min(n - 1));
    // The scan's best point and its neighbours start the refinement: the better neighbour is the
    // second-best point, the other the third.
    let (second, third) = if fs[lo_i] <= fs[hi_i] {
        (lo_i, hi_i)
    } else {
        (hi_i, lo_i)
    };
    let start = Bracket {
        a: xs[lo_i],
        b: xs[hi_i],
        best: (xs[i_best], fs[i_best]),
        second: (xs[second], fs[second]),
        third: (xs[third], fs[third]),
    };
    let (a, b) = refine(start, tolerance_rad_s, |x| eval(x, TuneStage::Refine))?;
    let best = evaluations
        .iter()
        .min_by(|p, q| p.foundation_force_n.total_cmp(&q.foundation_force_n))
        .cloned()
        .ok_or(TuneError::Invalid {
            what: "bracket",
            rule: "no point evaluated".into(),
        })?;
    Ok(TuneResult {
        best,
        final_interval_rad_s: (a, b),
        at_bracket_end,
        evaluations,
    })
}

/// An interval `[a, b]` around a minimum and the three lowest points known in it, `(x, f)`.
#[derive(Debug, Clone, Copy)]
struct Bracket {
    a: f64,
    b: f64,
    best: (f64, f64),
    second: (f64, f64),
    third: (f64, f64),
}

/// Brent's minimisation of `f` on `start` (Brent 1973, "Algorithms for minimization without
/// derivatives", ch. 5; the form of Press et al., "Numerical Recipes", 10.3): each step fits a
/// parabola through the three lowest points and evaluates its vertex if it lies inside the
/// interval and the step is less than half the step before last, else a golden-section step into
/// the larger part; the interval shrinks around the lowest point. Stops when the interval is at
/// most `tolerance` wide and returns it. A step is at least a quarter of `tolerance`, so two
/// evaluations are never closer than that.
fn refine<E>(
    start: Bracket,
    tolerance: f64,
    mut f: impl FnMut(f64) -> Result<f64, E>,
) -> Result<(f64, f64), E> {
    const GOLDEN: f64 = 0.381_966_011_250_105_1; // (3 - sqrt 5) / 2
    let Bracket { mut a, mut b, .. } = start;
    let ((mut x, mut fx), (mut w, mut fw), (mut v, mut fv)) =
        (start.best, start.second, start.third);
    let tol1 = 0.25 * tolerance;
    let tol2 = 2.0 * tol1;
    // The step before last; its length starts at the interval so that a first parabola is tried.
    let (mut d, mut e) = (0.0_f64, b - a);
    loop {
        let xm = 0.5 * (a + b);
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            return Ok((a, b));
        }
        let golden = |x: f64| if x >= xm { a - x } else { b - x };
        let mut parabolic = None;
        if e.abs() > tol1 {
            let r = (x - w) * (fx - fv);
            let q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            let mut q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            if p.abs() < (0.5 * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                let step = p / q;
                let u = x + step;
                parabolic = Some(if u - a < tol2 || b - u < tol2 {
                    tol1.copysign(xm - x)
                } else {
                    step
                });
            }
        }
        match parabolic {
            Some(step) => {
                e = d;
                d = step;
            }
            None => {
                e = golden(x);
                d = GOLDEN * e;
            }
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = f(u)?;
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
}

/// The paper's closed-form tuning speeds of a Frahm-eliminator feeder, with the numbers they use.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FrahmEstimates {
    /// Stiffness sum `k_s` of the springs between the trough and its parent, N/m.
    pub spring_stiffness_n_per_m: f64,
    /// Trough mass `M_r`, kg.
    pub trough_mass_kg: f64,
    /// Feed mass `m_n` on the trough, kg (0 without feed).
    pub feed_mass_kg: f64,
    /// Angle `beta` of the trough's prismatic joint axis, rad.
    pub beta_rad: f64,
    /// Eq. (11): `sqrt(k_s / (M_r + m_n sin^2 beta))`, rad/s (feed as mass moving with the
    /// trough normal to its surface).
    pub eq11_rad_s: f64,
    /// Eq. (13): `sqrt(k_s / M_r)`, rad/s (the feed ignored).
    pub eq13_rad_s: f64,
}

/// Eqs. (11) and (13) for `machine`, read generically: the trough is its trough role
/// ([`CompiledMachine::trough`]), `beta` its prismatic joint's axis angle, `M_r` its mass, `k_s`
/// the stiffness sum of the springs between it and its parent, and `m_n` the total mass of the
/// feeds it hosts (every feed's mass replaced by `feed_mass_kg` when given). `Err` says why the
/// machine does not have that shape.
pub fn frahm_estimates(
    compiled: &CompiledMachine,
    feed_mass_kg: Option<f64>,
) -> Result<FrahmEstimates, String> {
    let machine: &MachineDescription = compiled.description();
    let index = compiled.trough().map_err(|e| e.to_string())?;
    let trough_name = compiled.model().bodies()[index].name.clone();
    let trough = machine
        .bodies
        .iter()
        .find(|b| b.name == trough_name)
        .ok_or_else(|| format!("the trough `{trough_name}` is not a [[body]]"))?;
    let joint = trough
        .joint
        .as_ref()
        .ok_or_else(|| format!("the trough `{trough_name}` has no joint"))?;
    if joint.kind != JointKind::Prismatic {
        return Err(format!(
            "the trough `{trough_name}` is not on a prismatic joint (the eliminator's trough slides along beta)"
        ));
    }
    let beta = joint
        .axis_angle_rad
        .ok_or_else(|| format!("the trough `{trough_name}`'s prismatic joint has no axis angle"))?;
    let parent = &joint.parent;
    if parent == "ground" {
        return Err(format!(
            "the trough `{trough_name}` hangs from the ground, not from a frame"
        ));
    }
    let k_s: f64 = machine
        .springs
        .iter()
        .filter(|s| {
            (s.from == trough_name && &s.to == parent) || (&s.from == parent && s.to == trough_name)
        })
        .map(|s| s.stiffness_n_per_m)
        .fold(0.0, |a, k| a + k);
    if k_s <= 0.0 {
        return Err(format!(
            "no spring between the trough `{trough_name}` and its parent `{parent}`"
        ));
    }
    let m_r = trough.mass_kg;
    let m_n: f64 = machine
        .feeds
        .iter()
        .filter(|f| f.host == trough_name)
        .map(|f| feed_mass_kg.unwrap_or(f.mass_kg))
        .fold(0.0, |a, m| a + m);
    let s = beta.sin();
    Ok(FrahmEstimates {
        spring_stiffness_n_per_m: k_s,
        trough_mass_kg: m_r,
        feed_mass_kg: m_n,
        beta_rad: beta,
        eq11_rad_s: (k_s / (m_r + m_n * s * s)).sqrt(),
        eq13_rad_s: (k_s / m_r).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn feeder() -> MachineDescription {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../examples/feeder_frahm.toml"
        );
        MachineDescription::from_path(path).expect("the example loads")
    }

    fn compiled(m: &MachineDescription) -> CompiledMachine {
        CompiledMachine::compile(m, "feeder").expect("the example compiles")
    }

    #[test]
    fn estimates_of_the_paper_feeder() {
        let e = frahm_estimates(&compiled(&feeder()), None).unwrap();
        assert_eq!(e.trough_mass_kg, 3700.0);
        assert_eq!(e.feed_mass_kg, 800.0);
        assert!((e.beta_rad - 30f64.to_radians()).abs() < 1e-12);
        assert!((e.eq13_rad_s - (42171481.0f64 / 3700.0).sqrt()).abs() < 1e-9);
        let eq11 = (42171481.0f64 / (3700.0 + 800.0 * 0.25)).sqrt();
        assert!((e.eq11_rad_s - eq11).abs() < 1e-9, "{}", e.eq11_rad_s);
        let e4 = frahm_estimates(&compiled(&feeder()), Some(400.0)).unwrap();
        assert_eq!(e4.feed_mass_kg, 400.0);
    }

    #[test]
    fn estimates_refuse_other_shapes() {
        let mut m = feeder();
        m.bodies.iter_mut().for_each(|b| {
            if b.name == "trough" {
                b.joint.as_mut().unwrap().kind = JointKind::Free;
            }
        });
        let reason = frahm_estimates(&compiled(&m), None).unwrap_err();
        assert!(reason.contains("prismatic"), "{reason}");
        let mut m = feeder();
        m.springs.retain(|s| s.name != "leaf");
        assert!(frahm_estimates(&compiled(&m), None)
            .unwrap_err()
            .contains("no spring"));
    }

    /// Runs [`refine`] on `f` over the scan-like start `(a, x, b)`; returns the final interval
    /// and the evaluated abscissae.
    fn refined(f: impl Fn(f64) -> f64, a: f64, x: f64, b: f64, tol: f64) -> ((f64, f64), Vec<f64>) {
        let (second, third) = if f(a) <= f(b) { (a, b) } else { (b, a) };
        let start = Bracket {
            a,
            b,
            best: (x, f(x)),
            second: (second, f(second)),
            third: (third, f(third)),
        };
        let mut at = Vec::new();
        let interval = refine::<()>(start, tol, |u| {
            at.push(u);
            Ok(f(u))
        })
        .unwrap();
        (interval, at)
    }

    #[test]
    fn brent_lands_on_a_parabola_at_once_and_keeps_the_tolerance() {
        let ((a, b), at) = refined(|x| 3.0 + (x - 104.3).powi(2), 100.0, 103.3, 106.7, 0.05);
        assert!(b - a <= 0.05 && a <= 104.3 && 104.3 <= b, "{a}..{b}");
        // The first parabola through three points of a parabola is its vertex.
        assert!((at[0] - 104.3).abs() < 1e-9, "{at:?}");
        // Two evaluations are never closer than a quarter of the tolerance.
        for (i, u) in at.iter().enumerate() {
            for w in &at[..i] {
                assert!((u - w).abs() >= 0.25 * 0.05 * (1.0 - 1e-12), "{at:?}");
            }
        }
    }

    #[test]
    fn brent_brackets_the_minimum_of_other_shapes_within_the_tolerance() {
        // Each: the function, its minimiser (to 1e-6, by a search on a grid) and a scan's best
        // point with its neighbours.
        type Shape<'a> = (&'a dyn Fn(f64) -> f64, f64, [f64; 3]);
        let shapes: [Shape; 3] = [
            // A resonance-like curve: the force of an eliminator near its tuning.
            (
                &|x: f64| ((x - 104.7).powi(2) + 0.3).sqrt() * (1.0 + 0.1 * (x - 100.0)),
                f64::NAN,
                [100.0, 103.3, 106.7],
            ),
            // Not smooth at the minimum.
            (
                &|x: f64| (x - 105.9).abs().powf(1.5),
                105.9,
                [103.3, 106.7, 110.0],
            ),
            // Flat (quartic) at the minimum, near the interval's end.
            (&|x: f64| (x - 106.6).powi(4), 106.6, [103.3, 106.7, 110.0]),
        ];
        let tol = 0.05;
        for (f, x_min, [a, x, b]) in shapes {
            assert!(f(x) < f(a) && f(x) < f(b), "a scan bracket");
            let x_min = if x_min.is_nan() {
                let grid = (0..=((b - a) * 1e6) as usize).map(|i| a + i as f64 * 1e-6);
                grid.fold(a, |p, u| if f(u) < f(p) { u } else { p })
            } else {
                x_min
            };
            let ((lo, hi), at) = refined(f, a, x, b, tol);
            assert!(
                hi - lo <= tol && lo <= x_min && x_min <= hi,
                "{lo}..{hi} for {x_min}"
            );
            // No more than twice the steps of a golden-section search to the same width.
            let golden = ((tol / (b - a)).ln() / 0.618_034_f64.ln()).ceil() as usize + 1;
            assert!(at.len() <= 2 * golden, "{} evaluations", at.len());
        }
    }

    #[test]
    fn bad_brackets_are_refused() {
        let m = feeder();
        let o = SteadyStateOptions::default();
        for (b, tol) in [
            ((110.0, 100.0), 0.05),
            ((0.0, 10.0), 0.05),
            ((95.0, 115.0), 0.0),
        ] {
            assert!(matches!(
                tune(&m, "feeder", &Settings::default(), &o, b, tol),
                Err(TuneError::Invalid { .. })
            ));
        }
    }
}
