//! `vibrodyn sweep`: steady states over the cartesian product of supply speeds, throw targets,
//! feed masses and eccentricities, run in parallel, one CSV row per point appended as soon as the
//! point is done, so an interrupted sweep loses nothing and resumes where it stopped.
//!
//! Files: `<out>` (the CSV) and `<out>.sweep.json` (the sweep's definition: the grid, the model's
//! fingerprint, the steady-state options, the columns and the shard). A sweep resumes only a pair
//! whose definition is identical; a partial last line (a process killed mid-write) is dropped.
//! When every point of the sweep (or shard) is done the CSV is rewritten sorted by point, through
//! a temporary file and a rename. See docs/sweeps.md.

mod definition;
mod lock;
mod rows;

pub(crate) use definition::{differences, read_sidecar, sidecar_path, write_sidecar, Sidecar};
pub(crate) use lock::SweepLock;
pub(crate) use rows::{read_rows, sweep_provenance, tally, write_sorted};

use super::steady::{check_knobs, steady_options, strict_outcome, Knobs};
use crate::cli::{Shard, SweepArgs};
use crate::error::CliError;
use crate::model::Model;
use definition::{in_shard, Definition, PointSpec, Varied, FORMAT};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use rows::{columns, row};
use std::collections::BTreeMap;
use std::fs::{self, File, OpenOptions};
use std::io::{IsTerminal, Write};
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;
use vibrodyn_analysis::{Settings, SteadyStateOptions};

/// One point, as every sweep computes it (`vibrodyn_analysis::study_point`): the feed mass and
/// eccentricity in effect and the outcome.
fn compute(
    model: &Model,
    definition: &Definition,
    spec: &PointSpec,
    options: &SteadyStateOptions,
) -> vibrodyn_analysis::PointOutcome {
    let varied = &definition.varied;
    let settings = Settings {
        synchronous_speed_rad_s: Some(spec.synchronous_speed_rad_s),
        feed_mass_kg: spec.feed_mass_kg,
        eccentricity_m: spec.eccentricity_m,
        throw: spec.throw,
        throw_linear: definition.throw_linear,
        throw_tolerance: Some(definition.throw_tolerance),
    };
    let values: Vec<(String, f64)> = varied
        .iter()
        .zip(&spec.varied)
        .map(|(axis, &v)| (axis.path.clone(), v))
        .collect();
    vibrodyn_analysis::study_point(
        &model.source,
        &model.machine,
        &values,
        &settings,
        vibrodyn_build::Registry::standard(),
        options,
    )
}

/// Checks every value of every `--vary` axis on the model before the sweep starts.
fn check_varied(model: &Model, varied: &[Varied]) -> Result<(), CliError> {
    for axis in varied {
        for &v in &axis.values {
            let mut source = model.source.clone();
            source
                .set_number(&axis.path, v)
                .map_err(|e| CliError::Argument {
                    flag: "vary",
                    rule: format!("{}={v}: {e}", axis.path),
                })?;
        }
    }
    Ok(())
}

/// Opens `out` for appending: a new file (sidecar and header written), or an existing pair of
/// the same definition (its partial last line cut off). Returns the points already done.
fn open_or_resume(
    out: &Path,
    sidecar: &Sidecar,
) -> Result<(File, BTreeMap<usize, String>), CliError> {
    let side = sidecar_path(out);
    let resume_err = |reason: String| CliError::Resume {
        path: out.to_path_buf(),
        reason,
    };
    crate::files::check_target(out)?;
    crate::files::check_target(&side)?;
    let fresh = match fs::metadata(out) {
        Ok(m) => m.len() == 0,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => true,
        Err(e) => return Err(CliError::input(out, e)),
    };
    if fresh {
        write_sidecar(&side, sidecar)?;
        crate::files::write_atomically(
            out,
            format!(
                "{}\n{}\n",
                rows::csv_comment(&sidecar.provenance),
                sidecar.definition.header()
            )
            .as_bytes(),
        )?;
        let file = OpenOptions::new()
            .append(true)
            .open(out)
            .map_err(|e| CliError::output(out, e))?;
        return Ok((file, BTreeMap::new()));
    }
    if !side.exists() {
        return Err(resume_err(format!(
            "it exists but `{}` (its sweep definition) does not; remove the CSV or choose another --out",
            side.display()
        )));
    }
    let old = read_sidecar(&side).map_err(resume_err)?;
    if old.definition != sidecar.definition {
        return Err(resume_err(format!(
            "{}; remove `{}` and `{}` to start again, or choose another --out",
            differences(&old.definition, &sidecar.definition),
            out.display(),
            side.display()
        )));
    }
    if old.shard != sidecar.shard {
        let show = |s: Option<Shard>| {
            s.map_or("the whole sweep".into(), |s| {
                format!("shard {}/{}", s.index, s.count)
            })
        };
        return Err(resume_err(format!(
            "it holds {}, not {}",
            show(old.shard),
            show(sidecar.shard)
        )));
    }
    let rows = read_rows(out, &sidecar.definition, sidecar.shard).map_err(resume_err)?;
    if rows.partial {
        crate::note!(
            "note: dropping a partial last line of `{}` (an interrupted write)",
            out.display()
        );
    }
    let file = OpenOptions::new()
        .append(true)
        .open(out)
        .map_err(|e| CliError::output(out, e))?;
    file.set_len(rows.valid_len)
        .map_err(|e| CliError::output(out, e))?;
    Ok((file, rows.rows))
}

/// Runs the command.
pub fn run(args: &SweepArgs) -> Result<(), CliError> {
    let model = args.model.load()?;
    let machine = &model.machine;
    let top = args.omega.0.iter().copied().reduce(f64::max);
    let options = steady_options(&args.steady, machine, top)?;
    let origin = model.origin.clone();
    let varied: Vec<Varied> = args
        .vary
        .iter()
        .map(|v| Varied {
            path: v.path.clone(),
            values: v.values.clone(),
        })
        .collect();
    check_varied(&model, &varied)?;
    let list = |l: &Option<crate::cli::ValueList>| l.as_ref().map_or(Vec::new(), |l| l.0.clone());
    check_knobs(
        machine,
        &Knobs {
            speed_flag: "omega",
            speeds: &args.omega.0,
            feed_masses: &list(&args.feed_mass),
            throws: &list(&args.throw),
            eccentricities: &list(&args.eccentricity),
        },
    )?;
    let mut definition = Definition {
        format: FORMAT,
        machine: machine.machine.name.clone(),
        model_hash: model.source.fingerprint(),
        synchronous_speeds_rad_s: args.omega.0.clone(),
        eccentricities_m: args.eccentricity.as_ref().map(|l| l.0.clone()),
        throw_targets: args.throw.as_ref().map(|l| l.0.clone()),
        feed_masses_kg: args.feed_mass.as_ref().map(|l| l.0.clone()),
        varied: varied.clone(),
        scheme: options.scheme.clone(),
        max_time_s: options.max_s,
        min_time_s: options.settle_min_s,
        tolerance: options.tolerance,
        window_periods: options.periods_per_window,
        sample_every: options.sample_every,
        throw_linear: args.steady.throw_linear,
        throw_tolerance: args.steady.throw_tolerance,
        damp_slow_modes: options.damp_slow_modes,
        points: 0,
        columns: columns(&varied.iter().map(|v| v.path.clone()).collect::<Vec<_>>()),
    };
    let points = definition
        .counts()
        .iter()
        .try_fold(1usize, |a, &n| a.checked_mul(n))
        .filter(|&n| n <= 100_000_000)
        .ok_or(CliError::Argument {
            flag: "omega",
            rule: "the grid has more than 100000000 points".into(),
        })?;
    definition.points = points;
    let provenance = rows::sweep_provenance(&model.source.fingerprint());
    let sidecar = Sidecar {
        provenance: provenance.clone(),
        definition,
        shard: args.shard,
        model: origin.clone(),
    };
    let definition = &sidecar.definition;
    crate::files::use_output_folder_of(&args.out);
    let _lock = SweepLock::acquire(&args.out)?;
    let (file, done) = open_or_resume(&args.out, &sidecar)?;
    let mine = (0..points).filter(|&p| in_shard(p, args.shard)).count();
    let todo: Vec<usize> = (0..points)
        .filter(|&p| in_shard(p, args.shard) && !done.contains_key(&p))
        .collect();
    if !done.is_empty() {
        crate::note!(
            "resuming `{}`: {} of {mine} points already done",
            args.out.display(),
            done.len()
        );
    }
    let pool = super::workers::worker_pool(args.threads)?;
    let bar = if std::io::stderr().is_terminal() {
        let bar =
            ProgressBar::with_draw_target(Some(todo.len() as u64), ProgressDrawTarget::stderr());
        if let Ok(style) = ProgressStyle::with_template(
            "{bar:40} {pos}/{len} points  {elapsed_precise} elapsed  ETA {eta_precise}  {msg}",
        ) {
            bar.set_style(style);
        }
        bar
    } else {
        ProgressBar::hidden()
    };
    let sink = Mutex::new(file);
    let failure: Mutex<Option<CliError>> = Mutex::new(None);
    let stop = AtomicBool::new(false);
    let written = AtomicUsize::new(0);
    let started = std::time::Instant::now();
    pool.install(|| {
        todo.par_iter().with_max_len(1).for_each(|&id| {
            if stop.load(Ordering::SeqCst) {
                return;
            }
            let spec = definition.point(id);
            let point = compute(&model, definition, &spec, &options);
            let line = row(
                id,
                &spec,
                point.feed_mass_kg,
                point.eccentricity_m,
                &point.result,
            );
            let mut file = match sink.lock() {
                Ok(f) => f,
                Err(p) => p.into_inner(),
            };
            if stop.load(Ordering::SeqCst) {
                return;
            }
            if let Err(e) = file.write_all(&line).and_then(|_| file.sync_data()) {
                stop.store(true, Ordering::SeqCst);
                if let Ok(mut f) = failure.lock() {
                    f.get_or_insert(CliError::output(&args.out, e));
                }
                return;
            }
            let n = written.fetch_add(1, Ordering::SeqCst) + 1;
            if args.stop_after.is_some_and(|k| n >= k) {
                stop.store(true, Ordering::SeqCst);
            }
            bar.inc(1);
        });
    });
    bar.finish_and_clear();
    if let Some(e) = failure.into_inner().ok().flatten() {
        return Err(e);
    }
    let new = written.load(Ordering::SeqCst);
    let rows = read_rows(&args.out, definition, args.shard).map_err(|reason| CliError::Resume {
        path: args.out.clone(),
        reason,
    })?;
    if rows.rows.len() < mine {
        crate::say!(
            "{}: stopped with {} of {mine} points in {} ({new} new); run the same command again to resume",
            definition.machine,
            rows.rows.len(),
            args.out.display()
        )?;
        return Ok(());
    }
    write_sorted(&args.out, definition, &rows.rows, &provenance)?;
    let t = tally(&rows.rows, definition);
    crate::say!(
        "{}: {mine} points in {} ({new} new in {:.1} s; {})",
        definition.machine,
        args.out.display(),
        started.elapsed().as_secs_f64(),
        t.summary()
    )?;
    if t.warned > 0 {
        crate::note!(
            "warning: {} of {mine} points carry warnings (column `warnings`: {}); see docs/limits.md",
            t.warned,
            t.kinds.join(", ")
        );
    }
    strict_outcome(&args.steady, t.failed + t.warned)
}
