//! The particle beds' scheme checked: the DEM beds of this study are integrated by velocity
//! Verlet (one evaluation of the bed per step); each bed's points at [`CHECK_SUPPLY`] are run
//! again by RK4 at the same step (five evaluations per step: four stages and the commit of the
//! tangential history), the scheme of every other model. The two must agree within the scatter
//! of the measure itself, and the cost of each is timed alone.

use super::{settings, Point, Variant, COST_POINT, THROWS};
use crate::progress::Progress;
use crate::report::{StudyResult, Table};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::time::Instant;
use vibrodyn_analysis::{run_point, SteadyState, SteadyStateOptions};

/// The supply speed of the checked points, rad/s (the cost point's).
pub(super) const CHECK_SUPPLY: f64 = COST_POINT.1;
/// The scheme the check runs beside the beds' own.
pub(super) const REFERENCE_SCHEME: &str = "rk4:step_s=2.5e-5";
/// Largest relative difference of the transport velocity between the schemes.
const TRANSPORT_TOLERANCE: f64 = 0.10;

/// One bed's point run by the reference scheme.
pub(super) struct Check {
    variant: usize,
    throw: f64,
    reference: SteadyState,
    /// Wall time, s (timed alone for the cost point, on a thread beside another check otherwise).
    wall_s: f64,
    alone: bool,
}

/// Runs the reference scheme at both throws for every variant in `beds`: the cost point alone
/// (timed), the others two at a time.
pub(super) fn run(vs: &[Variant], beds: &[usize]) -> StudyResult<Vec<Check>> {
    let reference = |v: usize, throw: f64| -> StudyResult<(SteadyState, f64)> {
        let options = SteadyStateOptions {
            scheme: REFERENCE_SCHEME.into(),
            ..vs[v].options.clone()
        };
        let t = Instant::now();
        let r = run_point(
            &vs[v].machine,
            &vs[v].origin,
            &settings(&vs[v], throw, CHECK_SUPPLY),
            &options,
        )?;
        Ok((r, t.elapsed().as_secs_f64()))
    };
    let side: Vec<(usize, f64)> = beds
        .iter()
        .flat_map(|&v| {
            THROWS
                .iter()
                .filter(|&&k| k != COST_POINT.0)
                .map(move |&k| (v, k))
        })
        .collect();
    let progress = Progress::new(
        "fidelity: the particle beds by RK4",
        side.len() + beds.len(),
    );
    let parallel: Vec<Result<Check, String>> = side
        .par_iter()
        .map(|&(v, throw)| {
            let (r, wall_s) = reference(v, throw).map_err(|e| e.to_string())?;
            progress.tick();
            Ok(Check {
                variant: v,
                throw,
                reference: r,
                wall_s,
                alone: false,
            })
        })
        .collect();
    let mut checks = Vec::new();
    for c in parallel {
        checks.push(c?);
    }
    for &v in beds {
        let (r, wall_s) = reference(v, COST_POINT.0)?;
        progress.tick();
        checks.push(Check {
            variant: v,
            throw: COST_POINT.0,
            reference: r,
            wall_s,
            alone: true,
        });
    }
    Ok(checks)
}

/// The largest relative change between the last two windows' force over the sweep's points of
/// `beds` (the scatter of the measure itself).
fn window_scatter(points: &[Point], beds: &[usize]) -> f64 {
    points
        .iter()
        .filter(|p| beds.contains(&p.variant))
        .filter_map(|p| p.result.as_ref().ok())
        .filter_map(|(r, _)| {
            let h = &r.history;
            (h.len() >= 2).then(|| {
                let (a, b) = (h[h.len() - 2].1, h[h.len() - 1].1);
                (a - b).abs() / a.abs().max(b.abs()).max(f64::MIN_POSITIVE)
            })
        })
        .fold(0.0, f64::max)
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b) / b.abs().max(f64::MIN_POSITIVE)
}

/// The section: both schemes at every checked point, with a verdict on each, and the cost of
/// each scheme at the cost point (`costs`: the study's `(wall s, simulated s)` per variant,
/// timed alone with the variant's own scheme).
pub(super) fn section(
    vs: &[Variant],
    points: &[Point],
    beds: &[usize],
    checks: &[Check],
    costs: &[(f64, f64)],
) -> String {
    let tolerance = window_scatter(points, beds);
    let mut md = String::new();
    let _ = writeln!(md, "## The particle beds' scheme\n");
    let scheme = beds
        .first()
        .map_or("-".to_string(), |&v| vs[v].options.scheme.clone());
    let _ = writeln!(
        md,
        "The DEM beds are integrated by `{scheme}`: one evaluation of the bed per step, where \
         `{REFERENCE_SCHEME}` (every other model's scheme) takes five (four stages and the commit \
         of the tangential history at the accepted state). Each bed's points at {CHECK_SUPPLY} \
         rad/s were run again with `{REFERENCE_SCHEME}` and the same options. Tolerance on the \
         force: the largest relative change between the last two windows over every DEM-bed \
         point of the sweep, {:.2} % (the scatter of the measure itself); on the transport \
         velocity {:.0} %; the same for every row.\n",
        100.0 * tolerance,
        100.0 * TRANSPORT_TOLERANCE
    );
    let mut t = Table::new(&[
        "model",
        "K",
        &format!("force, {scheme} [N]"),
        &format!("force, {REFERENCE_SCHEME} [N]"),
        "force difference [%]",
        &format!("transport, {scheme} [m/s]"),
        &format!("transport, {REFERENCE_SCHEME} [m/s]"),
        "transport difference [%]",
        "schemes agree",
    ]);
    let mut agreeing = 0;
    for c in checks {
        let own = points
            .iter()
            .filter(|p| p.variant == c.variant && p.throw == c.throw)
            .find(|p| p.supply == CHECK_SUPPLY)
            .and_then(|p| p.result.as_ref().ok());
        let Some((own, _)) = own else {
            t.row(vec![
                vs[c.variant].name.into(),
                format!("{}", c.throw),
                "failed".into(),
                format!("{:.1}", c.reference.foundation_force_n),
                "-".into(),
                "-".into(),
                "-".into(),
                "-".into(),
                "no".into(),
            ]);
            continue;
        };
        let r = &c.reference;
        let df = relative(own.foundation_force_n, r.foundation_force_n);
        let dv = match (own.transport_velocity_m_s, r.transport_velocity_m_s) {
            (Some(a), Some(b)) => Some(relative(a, b)),
            _ => None,
        };
        let agree = df.abs() <= tolerance && dv.is_some_and(|d| d.abs() <= TRANSPORT_TOLERANCE);
        agreeing += usize::from(agree);
        let speed = |x: Option<f64>| x.map_or("-".into(), |v| format!("{v:.4}"));
        t.row(vec![
            vs[c.variant].name.into(),
            format!("{}", c.throw),
            format!("{:.1}", own.foundation_force_n),
            format!("{:.1}", r.foundation_force_n),
            format!("{:+.2}", 100.0 * df),
            speed(own.transport_velocity_m_s),
            speed(r.transport_velocity_m_s),
            dv.map_or("-".into(), |d| format!("{:+.1}", 100.0 * d)),
            if agree { "yes" } else { "no" }.into(),
        ]);
    }
    let _ = writeln!(
        md,
        "{}\nThe schemes agree at {agreeing} of {} points.\n",
        t.markdown(),
        checks.len()
    );
    let mut cost = Table::new(&[
        "model",
        &format!("{scheme}: wall s per simulated s"),
        &format!("{REFERENCE_SCHEME}: wall s per simulated s"),
        "ratio",
    ]);
    for c in checks.iter().filter(|c| c.alone) {
        let (wall, sim) = costs[c.variant];
        let own = wall / sim.max(f64::MIN_POSITIVE);
        let reference = c.wall_s / c.reference.simulated_s.max(f64::MIN_POSITIVE);
        cost.row(vec![
            vs[c.variant].name.into(),
            format!("{own:.3}"),
            format!("{reference:.3}"),
            format!("{:.2}", reference / own),
        ]);
    }
    let _ = writeln!(
        md,
        "Cost at K = {}, {CHECK_SUPPLY} rad/s, each run alone in this process (the bed's scheme in \
         the cost section above, the reference here):\n\n{}",
        COST_POINT.0,
        cost.markdown()
    );
    md
}
