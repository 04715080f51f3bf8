//! The command line: subcommands and their arguments.

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use vibrodyn_harmonic::OmegaRange;

/// vibrodyn: planar multibody and DEM models of vibratory machines.
#[derive(Debug, Parser)]
#[command(name = "vibrodyn", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The analyses.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Linear frequency response: amplitudes, phases and the force sent to the foundation.
    Harmonic(HarmonicArgs),
}

/// Arguments of `vibrodyn harmonic`.
#[derive(Debug, clap::Args)]
pub struct HarmonicArgs {
    /// Machine description (TOML).
    pub model: PathBuf,
    /// Excitation frequencies `start:stop:step` in rad/s, e.g. `10:200:0.1`.
    #[arg(long, value_parser = parse_range, allow_hyphen_values = true)]
    pub omega: OmegaRange,
    /// CSV file to write (one row per frequency; SI units in the header).
    #[arg(long)]
    pub out: PathBuf,
    /// Optional PNG figure of the foundation force (log scale) versus frequency.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

fn parse_range(text: &str) -> Result<OmegaRange, String> {
    text.parse::<OmegaRange>().map_err(|e| e.to_string())
}
