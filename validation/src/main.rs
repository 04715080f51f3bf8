//! Regenerates vibrodyn's validation report (`validation/report/`) with one command:
//!
//! ```text
//! cargo run --release -p vibrodyn-validation [--out DIR] [STUDY ...]
//! ```
//!
//! `--out DIR` writes the report elsewhere than `validation/report/`; progress (each study, each
//! batch of points with the time left) goes to standard error, and the last lines sum up every
//! verdict.
//!
//! Each study compares the model with an independent number (the paper, a closed form) and writes
//! its figures, CSV data and a Markdown section; the numbers in the Markdown are computed in the
//! same run, never typed in.

mod beta;
mod control;
mod dem_scaling;
mod feeder;
mod fidelity;
mod fig4;
mod fig5;
mod job_timing;
mod lammps_bed;
mod progress;
mod report;
mod snapshots;
mod verdict;
mod work_precision;

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut out = root.join("report");
    let examples = root.join("../examples");
    let mut studies: Vec<String> = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--out" {
            match args.next() {
                Some(dir) if !dir.is_empty() => out = PathBuf::from(dir),
                _ => {
                    eprintln!("error: --out needs a folder (--out DIR)");
                    return ExitCode::from(2);
                }
            }
        } else if let Some(dir) = a.strip_prefix("--out=") {
            out = PathBuf::from(dir);
        } else if a.starts_with('-') {
            eprintln!("error: unknown option `{a}` (known: --out DIR)");
            return ExitCode::from(2);
        } else {
            studies.push(a);
        }
    }
    let started = std::time::Instant::now();
    let mut verdicts: Vec<(String, verdict::Verdict)> = Vec::new();
    // (study, seconds into the job at its start), for the job's timing page.
    let mut marks: Vec<(String, f64)> = Vec::new();
    let wanted = |name: &str| studies.is_empty() || studies.iter().any(|s| s == name || s == "all");
    if let Some(bad) = studies.iter().find(|s| {
        ![
            "all",
            "fig4",
            "fig5",
            "feeder",
            "beta",
            "feeder_quick",
            "work_precision",
            "fidelity",
            "control",
            "snapshots",
            "dem_scaling",
            "lammps_bed",
        ]
        .contains(&s.as_str())
    }) {
        eprintln!("error: unknown study `{bad}` (known: fig4, fig5, feeder, feeder_quick, beta, work_precision, fidelity, control, snapshots, dem_scaling, lammps_bed, all)");
        return ExitCode::from(2);
    }
    if let Err(e) = std::fs::create_dir_all(&out) {
        eprintln!("error: cannot create {}: {e}", out.display());
        return ExitCode::FAILURE;
    }
    if wanted("fig4") {
        eprintln!(
            "[fig4] starting ({:.0} s into the job)",
            started.elapsed().as_secs_f64()
        );
        marks.push(("fig4".to_string(), started.elapsed().as_secs_f64()));
        match fig4::run(&examples.join("fig4"), &out) {
            Ok(summary) => println!("{summary}"),
            Err(e) => {
                eprintln!("error: fig4 study failed: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    if wanted("fig5") {
        eprintln!(
            "[fig5] starting ({:.0} s into the job)",
            started.elapsed().as_secs_f64()
        );
        marks.push(("fig5".to_string(), started.elapsed().as_secs_f64()));
        match fig5::run(&examples.join("fig5"), &out) {
            Ok(summary) => println!("{summary}"),
            Err(e) => {
                eprintln!("error: fig5 study failed: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    for (name, full) in [("feeder", true), ("feeder_quick", false)] {
        let selected = if full {
            wanted(name)
        } else {
            studies.iter().any(|s| s == name)
        };
        if selected {
            eprintln!(
                "[{name}] starting ({:.0} s into the job)",
                started.elapsed().as_secs_f64()
            );
            marks.push((name.to_string(), started.elapsed().as_secs_f64()));
            match feeder::run(&examples, &out, full) {
                Ok(outcome) => {
                    println!("{}", outcome.summary);
                    verdicts.extend(outcome.verdicts);
                }
                Err(e) => {
                    eprintln!("error: feeder study failed: {e}");
                    return ExitCode::FAILURE;
                }
            }
        }
    }
    if wanted("beta") {
        eprintln!(
            "[beta] starting ({:.0} s into the job)",
            started.elapsed().as_secs_f64()
        );
        marks.push(("beta".to_string(), started.elapsed().as_secs_f64()));
        match beta::run(&examples, &out) {
            Ok(summary) => println!("{summary}"),
            Err(e) => {
                eprintln!("error: beta study failed: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    if wanted("work_precision") {
        eprintln!(
            "[work_precision] starting ({:.0} s into the job)",
            started.elapsed().as_secs_f64()
        );
        marks.push((
            "work_precision".to_string(),
            started.elapsed().as_secs_f64(),
        ));
        match work_precision::run(&out) {
            Ok(md) => {
                if let Err(e) = std::fs::write(out.join("work_precision.md"), md) {
                    eprintln!("error: cannot write work_precision.md: {e}");
                    return ExitCode::FAILURE;
                }
                println!("work_precision: written");
            }
            Err(e) => {
                eprintln!("error: work_precision study failed: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    if wanted("fidelity") {
        eprintln!(
            "[fidelity] starting ({:.0} s into the job)",
            started.elapsed().as_secs_f64()
        );
        marks.push(("fidelity".to_string(), started.elapsed().as_secs_f64()));
        match fidelity::run(&examples, &out) {
            Ok(summary) => println!("{summary}"),
            Err(e) => {
                eprintln!("error: fidelity study failed: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    if wanted("control") {
        eprintln!(
            "[control] starting ({:.0} s into the job)",
            started.elapsed().as_secs_f64()
        );
        marks.push(("control".to_string(), started.elapsed().as_secs_f64()));
        match control::run(&examples, &out) {
            Ok(summary) => println!("{summary}"),
            Err(e) => {
                eprintln!("error: control study failed: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    if wanted("snapshots") {
        eprintln!(
            "[snapshots] starting ({:.0} s into the job)",
            started.elapsed().as_secs_f64()
        );
        marks.push(("snapshots".to_string(), started.elapsed().as_secs_f64()));
        match snapshots::run(&out) {
            Ok(summary) => println!("{summary}"),
            Err(e) => {
                eprintln!("error: snapshots study failed: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    if wanted("dem_scaling") {
        eprintln!(
            "[dem_scaling] starting ({:.0} s into the job)",
            started.elapsed().as_secs_f64()
        );
        marks.push(("dem_scaling".to_string(), started.elapsed().as_secs_f64()));
        let t0 = std::time::Instant::now();
        let mut tell = |what: &str| {
            eprintln!(
                "[dem_scaling] {what} ({:.0} s into the study)",
                t0.elapsed().as_secs_f64()
            )
        };
        match dem_scaling::run(&out, &mut tell) {
            Ok(md) => {
                if let Err(e) = std::fs::write(out.join("dem_scaling.md"), md) {
                    eprintln!("error: cannot write dem_scaling.md: {e}");
                    return ExitCode::FAILURE;
                }
                println!("dem_scaling: written");
            }
            Err(e) => {
                eprintln!("error: dem_scaling study failed: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    if wanted("lammps_bed") {
        eprintln!(
            "[lammps_bed] starting ({:.0} s into the job)",
            started.elapsed().as_secs_f64()
        );
        marks.push(("lammps_bed".to_string(), started.elapsed().as_secs_f64()));
        match lammps_bed::run_study(&examples) {
            Ok(md) => {
                if let Err(e) = std::fs::write(out.join("lammps_bed.md"), md) {
                    eprintln!("error: cannot write lammps_bed.md: {e}");
                    return ExitCode::FAILURE;
                }
                println!("lammps_bed: written");
            }
            Err(e) => {
                eprintln!("error: lammps_bed study failed: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    let pages: [(&str, &str, &[&str]); 9] = [
        (
            "fig4",
            "fig4.md",
            &[
                "fig4/frahm_conveyor.toml",
                "fig4/vibroinsulated_conveyor.toml",
                "fig4/plain_conveyor.toml",
            ],
        ),
        ("fig5", "fig5.md", &["fig5/feeder_no_feed.toml"]),
        ("beta", "beta.md", &["beta/feeder_frahm_beta.toml"]),
        (
            "work_precision",
            "work_precision.md",
            &[
                "work_precision/two_mass.toml",
                "work_precision/hertz_bounce.toml",
                "feeder_frahm.toml",
            ],
        ),
        (
            "fidelity",
            "fidelity.md",
            &[
                "feeder_frahm.toml",
                "feeder_frahm_particle_bed.toml",
                "feeder_frahm_rapier_bed.toml",
                "feeder_frahm_polygon_bed.toml",
            ],
        ),
        (
            "control",
            "control.md",
            &["feeder_frahm.toml", "fig5/feeder_no_feed.toml"],
        ),
        ("snapshots", "snapshots.md", &[]),
        ("dem_scaling", "dem_scaling.md", &[]),
        (
            "lammps_bed",
            "lammps_bed.md",
            &[
                "feeder_frahm_sphere_bed.toml",
                "feeder_frahm_lammps_bed.toml",
            ],
        ),
    ];
    // The feeder study writes its own provenance (with the description as it ran).
    for (study, file, descriptions) in pages {
        if wanted(study) {
            if let Err(e) = report::stamp_provenance(&out, file, study, &examples, descriptions) {
                eprintln!("error: cannot stamp {file}: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    if !verdicts.is_empty() {
        println!("verdicts of the feeder study:");
        for (claim, v) in &verdicts {
            println!("  {:<15} {claim}", v.text());
        }
    }
    let total_s = started.elapsed().as_secs_f64();
    if studies.is_empty() || studies.iter().any(|s| s == "all") {
        if let Err(e) = job_timing::write(&out, &marks, total_s) {
            eprintln!("error: cannot write job.md: {e}");
            return ExitCode::FAILURE;
        }
    }
    println!("report written to {} in {total_s:.0} s", out.display());
    ExitCode::SUCCESS
}
