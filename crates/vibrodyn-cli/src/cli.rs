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
    /// One steady state in the time domain (motors driving, feed on the trough).
    Run(RunArgs),
}

/// Arguments of `vibrodyn run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Machine description (TOML).
    pub model: PathBuf,
    /// Supply (synchronous) speed of the motors, rad/s (default: the description's).
    #[arg(long)]
    pub synchronous_speed: Option<f64>,
    /// Feed mass, kg (default: the description's).
    #[arg(long)]
    pub feed_mass: Option<f64>,
    /// Throw coefficient K to aim at (sets the eccentricity from the linear response).
    #[arg(long = "K")]
    pub throw: Option<f64>,
    /// Eccentricity of the rotors, m (ignored with --K).
    #[arg(long)]
    pub eccentricity: Option<f64>,
    /// Integration scheme, e.g. `rk4:step_s=2.5e-5` or `dopri5:rtol=1e-6`.
    #[arg(long, default_value = "rk4:step_s=2.5e-5")]
    pub scheme: String,
    /// Largest simulated time, s.
    #[arg(long, default_value_t = 40.0)]
    pub max_time: f64,
    /// Smallest simulated time before the state may count as steady, s.
    #[arg(long, default_value_t = 2.0)]
    pub min_time: f64,
    /// Relative change between consecutive windows that counts as steady.
    #[arg(long, default_value_t = 2e-3)]
    pub tolerance: f64,
    /// JSON file for the result.
    #[arg(long)]
    pub json: Option<PathBuf>,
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
