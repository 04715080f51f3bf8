//! Cost of the native DEM bed against N and threads, beside LAMMPS on the same workload (the
//! peer workload shipped in `benches/peers/lammps-bed`): the table of `dem-bench`, a
//! cost-versus-N figure, and the speed targets checked from the numbers of this run.
//!
//! Run with `cargo run --release -p vibrodyn-validation -- dem_scaling`.

use std::path::Path;

use vibrodyn_benches::dem_bed::default_bench_dir;
use vibrodyn_benches::dem_scaling::{
    lammps_available, run as run_table, superlinear, write_csv, ScalingOptions, ScalingRow,
    SUPERLINEAR_MARGIN,
};
use vibrodyn_plot::{LegendPosition, LinePlot, Series};

use crate::report::Table;

/// Timed steps per run (the bench's default is 20000; 5000 keep the study short and are well
/// above the 1000-step thermo interval).
const STEPS: u64 = 5000;
/// Particle counts of both series.
const SIZES: [usize; 4] = [500, 2000, 8000, 32000];
/// Linear cost: particle-steps per second at the largest N over the smallest, at least.
const LINEAR_RATIO: f64 = 0.8;
/// Lead over LAMMPS per core at N >= 2000, at least.
const LAMMPS_RATIO: f64 = 3.0;
/// Two threads over one at N >= 8000, at least.
const THREAD_SPEEDUP: f64 = 1.8;

/// Runs the table, writes `dem_scaling.csv` and `dem_scaling.png` into `out`, returns the
/// Markdown section.
pub fn run(out: &Path, progress: &mut dyn FnMut(&str)) -> Result<String, String> {
    let scratch = std::env::temp_dir().join("vibrodyn-dem-scaling");
    let ranks = vec![1];
    let lammps = lammps_available(&ranks);
    let opts = ScalingOptions {
        peer_n: SIZES.to_vec(),
        constant_depth_n: SIZES.to_vec(),
        threads: vec![1, 2],
        steps: STEPS,
        thermo: 1000,
        bench_dir: default_bench_dir(),
        out: scratch,
        lammps_ranks: if lammps { ranks } else { Vec::new() },
    };
    let rows = run_table(&opts, progress)?;
    write_csv(&out.join("dem_scaling.csv"), &rows)?;
    plot(&rows, &out.join("dem_scaling.png"))?;
    Ok(markdown(&rows, lammps))
}

fn plot(rows: &[ScalingRow], png: &Path) -> Result<(), String> {
    let pick = |series: &str, threads: usize| -> Vec<(f64, f64)> {
        rows.iter()
            .filter(|r| r.series == series && r.threads == threads)
            .map(|r| (r.n as f64, r.per_thread))
            .collect()
    };
    let mut p = LinePlot::new(
        "2D vibrated bed: cost against N",
        "particles N",
        "particle-steps per second per thread (or rank)",
    )
    .log_x(true)
    .legend(LegendPosition::LowerLeft);
    for (series, label) in [("peer", "peer beds"), ("constant_depth", "constant depth")] {
        for threads in [1, 2] {
            let pts = pick(series, threads);
            if !pts.is_empty() {
                p = p.series(
                    Series::new(format!("vibrodyn, {label}, {threads} thread(s)"), pts)
                        .with_line_and_markers(),
                );
            }
        }
    }
    let lammps: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.series == "peer" && r.threads == 1)
        .filter_map(|r| {
            r.lammps
                .iter()
                .find(|l| l.0 == 1)
                .map(|l| (r.n as f64, l.1))
        })
        .collect();
    if !lammps.is_empty() {
        p = p.series(Series::new("LAMMPS, peer beds, 1 rank", lammps).with_line_and_markers());
    }
    let ymax = rows.iter().map(|r| r.per_thread).fold(0.0, f64::max) * 1.3;
    p.y_range(0.0, ymax)
        .render_png(png, (900, 560))
        .map_err(|e| e.to_string())
}

/// Outcome of a speed target when the run's timings are inconsistent.
const NOT_MEASURED: &str = "not measured (timings inconsistent, see above)";

/// "met" / "not met" for a value against a lower bound.
fn outcome(value: f64, at_least: f64) -> &'static str {
    if value >= at_least {
        "met"
    } else {
        "not met"
    }
}

fn markdown(rows: &[ScalingRow], lammps: bool) -> String {
    let mut md = String::from("## Particle beds: cost against N, threads, LAMMPS\n\n");
    md.push_str(&format!(
        "The LAMMPS vibrated bed of `benches/peers/lammps-bed` ({STEPS} timed steps of 1e-5 s \
         per run, one run per row; the same table as \
         `cargo run --release -p vibrodyn-benches --bin dem-bench`). *Peer beds* are the beds \
         LAMMPS settled in its 1 m box, deeper with N (80 particles a row), so their contacts \
         per particle grow with N; *constant depth* repeats the 500-particle bed side by side \
         along the periodic x axis, so every particle sees the same bed at every N and the cost \
         per particle-step is the code's own. `same bits`: the final positions and velocities \
         of 2 threads equal those of 1 thread bit for bit. Ratio per core: vibrodyn's \
         particle-steps per second per thread over LAMMPS's with one rank (same machine, same \
         run). KE ratio and COM difference: means over the last 80 % of the thermo series, \
         vibrodyn against LAMMPS (1 thread), a statistical check that both ran the same \
         physics.\n\n"
    ));
    if !lammps {
        md.push_str("LAMMPS (`lmp`) was not on PATH for this run: its columns are empty.\n\n");
    }
    let mut t = Table::new(&[
        "series",
        "N",
        "threads",
        "particle-steps/s",
        "per thread",
        "speed-up over 1 thread",
        "same bits",
        "LAMMPS 1 rank",
        "ratio per core",
        "KE ratio",
        "COM difference [m]",
    ]);
    let opt = |x: Option<f64>, f: &dyn Fn(f64) -> String| x.map_or("-".to_string(), f);
    for r in rows {
        t.row(vec![
            r.series.replace('_', " "),
            r.n.to_string(),
            r.threads.to_string(),
            format!("{:.3e}", r.particle_steps_per_s),
            format!("{:.3e}", r.per_thread),
            format!("{:.2}", r.speedup),
            r.same_bits.to_string(),
            opt(r.lammps.iter().find(|l| l.0 == 1).map(|l| l.1), &|v| {
                format!("{v:.3e}")
            }),
            opt(r.ratio_per_core(), &|v| format!("{v:.2}")),
            opt(r.ke_ratio, &|v| format!("{v:.3}")),
            opt(r.com_difference_m, &|v| format!("{v:.1e}")),
        ]);
    }
    md.push_str(&t.markdown());
    md.push_str("\n![cost against N](dem_scaling.png)\n\n");
    md.push_str(&targets(rows));
    md
}

/// The speed targets, each computed from this run's rows.
fn targets(rows: &[ScalingRow]) -> String {
    let mut t = Table::new(&["target", "bound", "measured", "outcome"]);
    let one = |series: &str, n: usize, threads: usize| {
        rows.iter()
            .find(|r| r.series == series && r.n == n && r.threads == threads)
    };
    let suspect = superlinear(rows);
    let timed = |o: &'static str| if suspect.is_empty() { o } else { NOT_MEASURED };
    let (lo, hi) = (SIZES[0], SIZES[SIZES.len() - 1]);
    for series in ["constant_depth", "peer"] {
        if let (Some(a), Some(b)) = (one(series, lo, 1), one(series, hi, 1)) {
            let ratio = b.particle_steps_per_s / a.particle_steps_per_s;
            t.row(vec![
                format!(
                    "cost linear in N ({} beds, 1 thread): particle-steps/s at N = {hi} over N = {lo}",
                    series.replace('_', " ")
                ),
                format!(">= {LINEAR_RATIO}"),
                format!("{ratio:.2}"),
                timed(outcome(ratio, LINEAR_RATIO)).into(),
            ]);
        }
    }
    for &n in &SIZES[1..] {
        for threads in [1, 2] {
            if let Some(ratio) = one("peer", n, threads).and_then(|r| r.ratio_per_core()) {
                t.row(vec![
                    format!("ahead of LAMMPS per core, peer bed N = {n}, {threads} thread(s)"),
                    format!(">= {LAMMPS_RATIO}x"),
                    format!("{ratio:.2}x"),
                    timed(outcome(ratio, LAMMPS_RATIO)).into(),
                ]);
            }
        }
    }
    for series in ["peer", "constant_depth"] {
        for &n in SIZES.iter().filter(|&&n| n >= 8000) {
            if let Some(r) = one(series, n, 2) {
                let verdict = if !r.same_bits {
                    "not met"
                } else {
                    timed(outcome(r.speedup, THREAD_SPEEDUP))
                };
                t.row(vec![
                    format!(
                        "2 threads over 1, {} bed N = {n}, same bits",
                        series.replace('_', " ")
                    ),
                    format!(">= {THREAD_SPEEDUP}x, bits equal"),
                    format!("{:.2}x, bits equal: {}", r.speedup, r.same_bits),
                    verdict.into(),
                ]);
            }
        }
    }
    let mut md = String::new();
    if !suspect.is_empty() {
        let list: Vec<String> = suspect
            .iter()
            .map(|r| {
                format!(
                    "{} N = {}: {} threads {:.2}x one thread",
                    r.series.replace('_', " "),
                    r.n,
                    r.threads,
                    r.speedup
                )
            })
            .collect();
        md.push_str(&format!(
            "**Timings inconsistent.** Speed-up above the thread count (by more than {:.0} %) in \
             {}: the machine ran at another speed during one of the runs compared, so no speed \
             target of this run is judged. Run the study again on a quieter machine.\n\n",
            SUPERLINEAR_MARGIN * 100.0,
            list.join("; ")
        ));
    }
    md.push_str(&format!(
        "Speed targets, computed from the rows above (one run each; on a shared virtual machine \
         repeated runs scatter by about 10-20 %):\n\n{}\n",
        t.markdown()
    ));
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(series: &'static str, n: usize, threads: usize, rate: f64, speedup: f64) -> ScalingRow {
        ScalingRow {
            series,
            n,
            threads,
            particle_steps_per_s: rate,
            per_thread: rate / threads as f64,
            speedup,
            same_bits: true,
            lammps: vec![(1, 1e6)],
            ke_ratio: Some(1.0),
            com_difference_m: Some(0.0),
        }
    }

    fn rows(speedup_8000: f64) -> Vec<ScalingRow> {
        let mut rows = Vec::new();
        for series in ["peer", "constant_depth"] {
            for n in SIZES {
                let s = if n == 8000 { speedup_8000 } else { 1.9 };
                rows.push(row(series, n, 1, 2e7, 1.0));
                rows.push(row(series, n, 2, 2e7 * s, s));
            }
        }
        rows
    }

    #[test]
    fn a_speed_up_above_the_thread_count_withholds_the_speed_verdicts() {
        let md = targets(&rows(1.9));
        assert!(!md.contains("inconsistent"), "{md}");
        assert!(md.contains("| met |"), "{md}");
        let md = targets(&rows(2.3));
        assert!(md.contains("**Timings inconsistent.**"), "{md}");
        assert!(md.contains("peer N = 8000: 2 threads 2.30x"), "{md}");
        assert!(
            !md.contains("| met |") && !md.contains("| not met |"),
            "{md}"
        );
        // Within the margin (2 threads at 2.08x) the run is still judged.
        assert!(!targets(&rows(2.08)).contains("inconsistent"));
    }

    #[test]
    fn different_bits_fail_whatever_the_timings() {
        let mut r = rows(2.3);
        r.iter_mut()
            .filter(|r| r.threads == 2 && r.n == 32000)
            .for_each(|r| r.same_bits = false);
        let md = targets(&r);
        assert!(md.contains("bits equal: false | not met |"), "{md}");
    }
}
