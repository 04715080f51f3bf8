//! Work-precision study of the integrators: the three studies of
//! `vibrodyn_benches::work_precision` (the two-mass machine, a block dropped on a stiff Hertz
//! contact, the loaded feeder), each a description run by the mechanism of
//! `vibrodyn work-precision`, written as CSV into the report directory and as log-log figures;
//! for the feeder, the cheapest scheme at each force accuracy.
//!
//! Run with `cargo run --release -p vibrodyn-validation -- work_precision`.

use crate::report::Table;
use std::path::Path;
use vibrodyn_benches::work_precision::{cheapest_at, plot_points, summary, write_csv, Study};

/// Timed runs per point (the median wall time is reported; the feeder's are capped at one).
const REPEATS: usize = 5;

/// Schemes whose work is not all in their evaluations (the splitting scheme's implicit
/// relaxations): ranked by wall time only.
const UNCOUNTED_WORK: [&str; 1] = ["split_rk4"];

/// The force accuracies of the feeder's table.
const FEEDER_TARGETS: [f64; 3] = [1e-2, 1e-3, 1e-4];

/// Runs the studies, writes `work_precision*.csv` with their figures (`*.png`,
/// `*_rhs_evals.png`) into `out`, and returns a Markdown summary.
pub fn run(out: &Path) -> Result<String, String> {
    let mut md = String::from("## Work-precision of the time integrators\n\n");
    for (study, stem) in [
        (Study::TwoMass, "work_precision"),
        (Study::HertzBounce, "work_precision_hertz_bounce"),
        (Study::Feeder, "work_precision_feeder"),
        (Study::FeederStiff, "work_precision_feeder_stiff"),
    ] {
        let (points, description) = study.run(REPEATS)?;
        write_csv(&points, &out.join(format!("{stem}.csv")))?;
        let png = out.join(format!("{stem}.png"));
        plot_points(
            &points,
            &format!("work-precision, {}", study.name()),
            study.error_label(),
            &png,
        )?;
        md.push_str(&format!(
            "### {}\n\n{description}\n\n```text\n{}```\n\n![error vs wall time]({stem}.png)\n![error vs evaluations]({stem}_rhs_evals.png)\n\n",
            study.name(),
            summary(&points)
        ));
        if matches!(study, Study::Feeder | Study::FeederStiff) {
            let mut table = Table::new(&[
                "relative force error at most",
                "cheapest scheme (fewest evaluations)",
                "its step or rtol",
                "evaluations",
                "wall time of the run [s]",
                "next cheapest",
            ]);
            for target in FEEDER_TARGETS {
                let mut rows = cheapest_at(&points, target);
                // Work the evaluation count does not see: left out of this ranking.
                rows.retain(|r| !UNCOUNTED_WORK.contains(&r.0.as_str()));
                rows.sort_by_key(|r| r.2);
                match rows.first() {
                    Some((label, x, evals, wall)) => table.row(vec![
                        format!("{target:e}"),
                        label.clone(),
                        format!("{x:.3e}"),
                        evals.to_string(),
                        format!("{wall:.3}"),
                        rows.get(1)
                            .map_or("-".into(), |r| format!("{} ({} evaluations)", r.0, r.2)),
                    ]),
                    None => table.row(vec![
                        format!("{target:e}"),
                        "no scheme of the study reaches it".into(),
                        String::new(),
                        String::new(),
                        String::new(),
                        String::new(),
                    ]),
                }
            }
            md.push_str(&format!(
                "Which scheme is cheapest on {} at each accuracy of the foundation force:\n\n",
                if study == Study::Feeder {
                    "the loaded feeder"
                } else {
                    "the loaded feeder with the tighter regularisations"
                }
            ));
            md.push_str(&table.markdown());
            md.push('\n');
            md.push_str(&format!(
                "{} left out of that ranking: besides its evaluations it solves the columns' \
                 rate-dependent forces implicitly twice per step, work the evaluation count does \
                 not see (so the figure of error against evaluations flatters it). By the wall \
                 time of the run (one timing per point, on a shared machine, so within tens of \
                 per cent):\n\n",
                UNCOUNTED_WORK.join(", ")
            ));
            let mut by_wall = Table::new(&[
                "relative force error at most",
                "fastest scheme",
                "its step or rtol",
                "wall time of the run [s]",
                "next fastest",
            ]);
            for target in FEEDER_TARGETS {
                let mut rows = cheapest_at(&points, target);
                rows.sort_by(|a, b| a.3.total_cmp(&b.3));
                let next = |i: usize| {
                    rows.get(i).map_or("-".into(), |r| {
                        format!("{} at {:.3e} ({:.3} s)", r.0, r.1, r.3)
                    })
                };
                match rows.first() {
                    Some((label, x, _, wall)) => by_wall.row(vec![
                        format!("{target:e}"),
                        label.clone(),
                        format!("{x:.3e}"),
                        format!("{wall:.3}"),
                        next(1),
                    ]),
                    None => by_wall.row(vec![
                        format!("{target:e}"),
                        "no scheme of the study reaches it".into(),
                        String::new(),
                        String::new(),
                        String::new(),
                    ]),
                }
            }
            md.push_str(&by_wall.markdown());
            md.push('\n');
        }
    }
    Ok(md)
}
