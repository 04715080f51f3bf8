//! `vibrodyn`: the command-line front end. Reads TOML machine descriptions and writes CSV and PNG
//! results. Every failure is one clear message on stderr and a non-zero exit code: 2 for a bad
//! command line (clap's convention), 1 for a bad description or a failed analysis.

mod cli;
mod commands;
mod error;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match commands::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
