//! `vibrodyn-bench`: benchmark ratios against baselines run in the same process, the
//! work-precision studies and the energy figure. See `vibrodyn-bench --help` and
//! `docs/integrators.md`.

use std::process::ExitCode;
use vibrodyn_benches::cli::{parse, Command, USAGE};
use vibrodyn_benches::{energy, feeder, ratios, work_precision};

fn run(command: Command) -> Result<(), String> {
    match command {
        Command::Help => println!("{USAGE}"),
        Command::Ratios { repeats } => print!("{}", ratios::report(repeats)?),
        Command::WorkPrecision {
            study,
            out,
            plot,
            repeats,
        } => {
            let (points, description) = study.run(repeats)?;
            println!("work-precision, {}: {description}", study.name());
            print!("{}", work_precision::summary(&points));
            if let Some(path) = &out {
                work_precision::write_csv(&points, path)?;
                println!("CSV written to {}", path.display());
            }
            if let Some(path) = &plot {
                let second = work_precision::plot_points(
                    &points,
                    &format!("work-precision, {}", study.name()),
                    study.error_label(),
                    path,
                )?;
                println!(
                    "figures written to {} and {}",
                    path.display(),
                    second.display()
                );
            }
        }
        Command::Feeder {
            model,
            repeats,
            speed_only,
        } => print!("{}", feeder::report(&model, repeats, speed_only)?),
        Command::Energy { plot, out } => {
            print!("{}", energy::study(plot.as_deref(), out.as_deref())?)
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let command = match parse(&args) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}\n\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run(command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
