//! One module per subcommand.

mod animate;
mod control;
mod draw;
mod harmonic;
mod merge;
mod modes;
mod picture;
mod run;
mod steady;
mod sweep;
mod tune;
mod work_precision;
mod workers;

use crate::cli::{Cli, Command};
use crate::error::CliError;

/// Runs the subcommand of `args`.
pub fn run(args: Cli) -> Result<(), CliError> {
    match args.command {
        Command::Harmonic(a) => harmonic::run(&a),
        Command::Modes(a) => modes::run(&a),
        Command::Run(a) => run::run(&a),
        Command::Sweep(a) => sweep::run(&a),
        Command::Tune(a) => tune::run(&a),
        Command::Merge(a) => merge::run(&a),
        Command::Control(a) => control::run(&a),
        Command::Draw(a) => draw::run(&a),
        Command::Animate(a) => animate::run(&a),
        Command::WorkPrecision(a) => work_precision::run(&a),
    }
}
