//! One module per subcommand.

mod harmonic;

use crate::cli::{Cli, Command};
use crate::error::CliError;

/// Runs the subcommand of `args`.
pub fn run(args: Cli) -> Result<(), CliError> {
    match args.command {
        Command::Harmonic(a) => harmonic::run(&a),
    }
}
