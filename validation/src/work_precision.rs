//! Work-precision study of the integrators (issue 4): both studies of
//! `vibrodyn_benches::work_precision` (the two-mass machine and the bouncing mass on a stiff
//! Hertz contact), written as CSV into the report directory and as log-log figures.
//!
//! Run with `cargo run --release -p vibrodyn-validation -- work_precision`.

use std::path::Path;
use vibrodyn_benches::work_precision::{plot_points, summary, write_csv, Study};

/// Timed runs per point (the median wall time is reported).
const REPEATS: usize = 5;

/// Runs both studies, writes `work_precision.csv` and `work_precision_hertz_bounce.csv` with
/// their figures (`*.png`, `*_rhs_evals.png`) into `out`, and returns a Markdown summary.
pub fn run(out: &Path) -> Result<String, String> {
    let mut md = String::from("## Work-precision of the time integrators\n\n");
    for (study, stem) in [
        (Study::TwoMass, "work_precision"),
        (Study::HertzBounce, "work_precision_hertz_bounce"),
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
    }
    Ok(md)
}
