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
    /// Natural frequencies, damping ratios and mode shapes of the linearized machine.
    Modes(ModesArgs),
    /// One steady state in the time domain (motors driving, feed on the trough).
    Run(RunArgs),
    /// Steady states over a grid of supply speeds, throws, feed masses and eccentricities, in
    /// parallel, resumable and shardable, one CSV row per point.
    Sweep(SweepArgs),
    /// The supply speed that minimises the foundation force (scan + Brent refinement).
    Tune(TuneArgs),
    /// Joins the shard files of a sweep (`--shard i/n`) into one sorted CSV.
    Merge(MergeArgs),
    /// Closed-loop retuning of the supply frequency under a varying feed load (docs/control.md).
    Control(ControlArgs),
    /// A picture of the machine at rest (PNG or SVG): bodies, springs, rotors, feed.
    Draw(DrawArgs),
    /// A GIF of a run from its time history (`run --history`), and the feed's frames as VTK.
    Animate(AnimateArgs),
    /// Integrators benchmarked on the machine: error against work for each scheme and step.
    WorkPrecision(WorkPrecisionArgs),
}

/// Arguments of `vibrodyn work-precision`.
#[derive(Debug, clap::Args)]
pub struct WorkPrecisionArgs {
    /// The machine description and its settings.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The schemes, comma-separated (each in the `--scheme` syntax without its step or
    /// tolerance, which the study sets), e.g. `rk4,velocity_verlet,dopri5,hht_alpha:alpha=-0.1`.
    #[arg(
        long,
        default_value = "rk4,rkc,velocity_verlet,symplectic_euler,dopri5,hht_alpha"
    )]
    pub schemes: String,
    /// Steps of the fixed-step schemes, s, a list like --omega (default: six halvings from a
    /// tenth of the machine's fastest period).
    #[arg(long, value_parser = parse_list)]
    pub steps: Option<ValueList>,
    /// Tolerances (rtol; atol = rtol / 1000) of dopri5, a list like --omega (default 1e-3 .. 1e-9).
    #[arg(long, value_parser = parse_list)]
    pub tolerances: Option<ValueList>,
    /// Simulated time of every run, s (default: 20 excitation periods, or 1 s).
    #[arg(long, allow_negative_numbers = true)]
    pub t_end: Option<f64>,
    /// What is measured: state (default), foundation_force, trough_amplitude, energy or
    /// coordinate:NAME (docs/integrators.md).
    #[arg(long, default_value = "state")]
    pub quantity: String,
    /// Length of the measuring window at the end, s (default: 10 excitation periods).
    #[arg(long, allow_negative_numbers = true)]
    pub window: Option<f64>,
    /// Spacing of the outputs the quantity is measured at, s (default: every step).
    #[arg(long)]
    pub output_interval: Option<f64>,
    /// Timed runs per point (the median wall time is reported).
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u64).range(1..=100))]
    pub repeats: u64,
    /// The reference scheme: refined by the command until two successive runs agree.
    #[arg(long, default_value = "rk4")]
    pub reference: String,
    /// How closely two successive references must agree (in the quantity's error).
    #[arg(long, default_value_t = 1e-9)]
    pub reference_tolerance: f64,
    /// An offset of the initial state, `COORDINATE=VALUE` (e.g. `block.y=0.05`: a drop);
    /// repeatable.
    #[arg(long, allow_hyphen_values = true)]
    pub initial: Vec<String>,
    /// CSV of every run: scheme, parameter, value, error, wall time, evaluations, steps,
    /// rejected steps, failure.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// PNG of the error against wall time; `<stem>_evals.png` beside it against evaluations.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// Arguments of `vibrodyn draw`.
#[derive(Debug, clap::Args)]
pub struct DrawArgs {
    /// The machine description and its settings.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The picture: PNG, or SVG by the extension `.svg`.
    #[arg(long)]
    pub out: PathBuf,
    /// Width of the picture, px.
    #[arg(long, default_value_t = 1200, value_parser = clap::value_parser!(u32).range(100..=8000))]
    pub width: u32,
}

/// Arguments of `vibrodyn animate`.
#[derive(Debug, clap::Args)]
pub struct AnimateArgs {
    /// The machine description and its settings (those of the run).
    #[command(flatten)]
    pub model: ModelArgs,
    /// The run's history (`vibrodyn run --history`).
    #[arg(long)]
    pub history: PathBuf,
    /// The GIF to write.
    #[arg(long)]
    pub out: PathBuf,
    /// Excitation periods shown, at the end of the history.
    #[arg(long, default_value_t = 2.0)]
    pub periods: f64,
    /// Frames of the animation.
    #[arg(long, default_value_t = 40, value_parser = clap::value_parser!(u64).range(2..=2000))]
    pub frames: u64,
    /// How many times the machine's motion is enlarged (default: its largest motion drawn at 4 %
    /// of the machine's size).
    #[arg(long)]
    pub exaggerate: Option<f64>,
    /// Slow motion: the GIF plays this many times slower than the run.
    #[arg(long, default_value_t = 20.0)]
    pub slow_motion: f64,
    /// Width of the frames, px.
    #[arg(long, default_value_t = 900, value_parser = clap::value_parser!(u32).range(100..=4000))]
    pub width: u32,
    /// Also write the feed's pieces of every frame as VTK (`feed_NNNNN.vtp`, `feed.pvd`) into
    /// this folder.
    #[arg(long)]
    pub vtk: Option<PathBuf>,
}

/// The machine description of a command, with settings over it.
#[derive(Debug, Clone, clap::Args)]
pub struct ModelArgs {
    /// Machine description (TOML).
    #[arg(value_name = "MODEL")]
    pub path: PathBuf,
    /// Set a value before the command runs: `PATH=VALUE`, the path `KIND.NAME.KEY`,
    /// `machine.KEY` or `parameters.NAME` (e.g. `body.trough.mass_kg=4200`,
    /// `parameters.beta_deg=45`); repeatable, applied in order.
    #[arg(long = "set", value_name = "PATH=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
}

/// Arguments of `vibrodyn control`.
#[derive(Debug, clap::Args)]
pub struct ControlArgs {
    /// The machine description and its settings.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Control configuration (TOML: [setup], [feed], [inverter], [signal], [controller], [run]).
    #[arg(long)]
    pub config: PathBuf,
    /// CSV file of the control steps (SI units in the header).
    #[arg(long)]
    pub out: PathBuf,
    /// JSON file of the whole run.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Print every control step on stderr.
    #[arg(long)]
    pub verbose: bool,
}

/// How the steady state of every point is sought (shared by `sweep` and `tune`).
#[derive(Debug, Clone, clap::Args)]
pub struct SteadyArgs {
    /// Integration scheme, e.g. `rk4:step_s=2.5e-5`, `rkc:step_s=3.5e-5,stages=3` (the validation
    /// sweep's) or `velocity_verlet:step_s=2.5e-5` (default: the scheme advised for the
    /// description's feeds, printed at the start: `split_rk4:step_s=2e-4` for layered columns,
    /// velocity Verlet at the bed's `time_step_s` for a particle bed, for the machine alone or
    /// with an added mass RK4 at a step that resolves its fastest mode and the command's top
    /// speed; docs/integrators.md, "Which scheme for which feed model").
    #[arg(long)]
    pub scheme: Option<String>,
    /// Largest simulated time of one point, s.
    #[arg(long, default_value_t = 40.0, allow_negative_numbers = true)]
    pub max_time: f64,
    /// Smallest simulated time before a point may count as steady, s.
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub min_time: f64,
    /// Relative change between consecutive windows that counts as steady.
    #[arg(long, default_value_t = 2e-3, allow_negative_numbers = true)]
    pub tolerance: f64,
    /// Measure every n-th accepted step (and the last of each window); 1 measures every step,
    /// which resolves short contact and friction power peaks at about 25 % more cost.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    pub sample_every: u64,
    /// Excitation periods per measuring window.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub window_periods: u64,
    /// Largest number of integration steps of one steady state (a fixed step is checked before
    /// the run: --max-time / step_s must not exceed it).
    #[arg(long, default_value_t = vibrodyn_analysis::DEFAULT_MAX_STEPS)]
    pub max_steps: u64,
    /// Largest wall-clock time of one steady state, s (default: none).
    #[arg(long, allow_negative_numbers = true)]
    pub max_wall_time: Option<f64>,
    /// With --K: keep the eccentricity the linear rule gives (the feed rigid with the trough)
    /// instead of correcting it until the simulated trough achieves K.
    #[arg(long = "K-linear")]
    pub throw_linear: bool,
    /// With --K: largest relative miss of the achieved K.
    #[arg(long = "K-tolerance", default_value_t = vibrodyn_analysis::DEFAULT_THROW_TOLERANCE, allow_negative_numbers = true)]
    pub throw_tolerance: f64,
    /// Settle without damping the slow suspension modes: every window counts from the start
    /// (docs/steady-state.md).
    #[arg(long)]
    pub plain_settling: bool,
    /// Exit with status 3 if a result carries a warning (not converged, a stalled rotor, an
    /// open power balance, a missed throw, a step beyond the stability limit) or a sweep point
    /// failed; the results are written all the same.
    #[arg(long)]
    pub strict: bool,
}

/// Arguments of `vibrodyn sweep`.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// The machine description and its settings.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Synchronous speeds of the motors, rad/s: `start:stop:step`, or a comma-separated list of
    /// values and ranges, e.g. `100:110:0.5` or `98,100:104:2`.
    #[arg(long, value_parser = parse_list, allow_hyphen_values = true)]
    pub omega: ValueList,
    /// Throw coefficients K to achieve (each sets the eccentricity: from the linear response,
    /// then corrected until the simulated trough achieves K; see --K-linear); a list like
    /// --omega.
    #[arg(long = "K", value_parser = parse_list, allow_hyphen_values = true)]
    pub throw: Option<ValueList>,
    /// Feed masses, kg; a list like --omega (default: the description's).
    #[arg(long, value_parser = parse_list, allow_hyphen_values = true)]
    pub feed_mass: Option<ValueList>,
    /// Rotor eccentricities, m; a list like --omega (not with --K, which sets them).
    #[arg(long, value_parser = parse_list, allow_hyphen_values = true)]
    pub eccentricity: Option<ValueList>,
    /// Any other value of the description, `PATH=LIST` (the path as for `--set`, the list as
    /// for `--omega` but signed values allowed, e.g. `parameters.beta_deg=20,30,45,60,90`);
    /// repeatable, each an axis of the grid and a CSV column named by its path.
    #[arg(long, value_parser = parse_vary, allow_hyphen_values = true)]
    pub vary: Vec<Vary>,
    /// CSV file of the results; its definition goes to `<out>.sweep.json`. An existing pair is
    /// resumed.
    #[arg(long)]
    pub out: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=4096))]
    pub threads: Option<u64>,
    /// Run only the points with `point % n == i`, written `i/n` (e.g. a Slurm array task).
    #[arg(long, value_parser = parse_shard)]
    pub shard: Option<Shard>,
    /// How each steady state is sought.
    #[command(flatten)]
    pub steady: SteadyArgs,
    /// Stop after this many newly finished points (for tests of resuming).
    #[arg(long, hide = true)]
    pub stop_after: Option<usize>,
}

/// Arguments of `vibrodyn tune`.
#[derive(Debug, clap::Args)]
pub struct TuneArgs {
    /// The machine description and its settings.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Feed mass, kg (default: the description's).
    #[arg(long, allow_negative_numbers = true)]
    pub feed_mass: Option<f64>,
    /// Throw coefficient K to achieve at every speed (sets the eccentricity; see --K-linear).
    #[arg(long = "K", allow_negative_numbers = true)]
    pub throw: Option<f64>,
    /// Eccentricity of the rotors, m (not with --K).
    #[arg(long, allow_negative_numbers = true)]
    pub eccentricity: Option<f64>,
    /// Interval of synchronous speeds to search, `low:high` in rad/s.
    #[arg(long, default_value = "95:115", value_parser = parse_bracket)]
    pub bracket: (f64, f64),
    /// Width of the final interval of the search, rad/s.
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
    pub omega_tolerance: f64,
    /// How each steady state is sought.
    #[command(flatten)]
    pub steady: SteadyArgs,
    /// Worker threads of the scan, whose points run in parallel (default: all cores; the
    /// result is the same for any number).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=4096))]
    pub threads: Option<u64>,
    /// JSON file for the result and every evaluated point.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Arguments of `vibrodyn merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The merged CSV to write (with its `<out>.sweep.json`).
    pub out: PathBuf,
    /// Shard CSV files of one sweep (each with its `.sweep.json`).
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// Write the merged file even if points of the sweep are missing (resume it with
    /// `vibrodyn sweep` to fill them).
    #[arg(long)]
    pub allow_incomplete: bool,
}

/// A list of values from the command line, in the order given.
#[derive(Debug, Clone, PartialEq)]
pub struct ValueList(
    /// The values.
    pub Vec<f64>,
);

/// One shard of a sweep: the points with `point % count == index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Shard {
    /// Which shard, `0..count`.
    pub index: u64,
    /// How many shards.
    pub count: u64,
}

/// Parses `v1,v2,start:stop:step,...`: positive, finite, distinct values.
fn parse_list(text: &str) -> Result<ValueList, String> {
    let mut values = Vec::new();
    for item in text.split(',') {
        let item = item.trim();
        if item.is_empty() {
            return Err(format!(
                "`{text}`: empty item (expected values or start:stop:step, comma-separated)"
            ));
        }
        if item.contains(':') {
            let range = item.parse::<OmegaRange>().map_err(|e| e.to_string())?;
            values.extend(range.points());
        } else {
            let v: f64 = item
                .parse()
                .map_err(|_| format!("`{item}` is not a number"))?;
            values.push(v);
        }
    }
    for &v in &values {
        if !(v.is_finite() && v > 0.0) {
            return Err(format!(
                "`{text}`: every value must be positive and finite (got {v})"
            ));
        }
    }
    for (i, a) in values.iter().enumerate() {
        if values[..i].contains(a) {
            return Err(format!("`{text}`: the value {a} appears twice"));
        }
    }
    if values.len() > 1_000_000 {
        return Err(format!(
            "`{text}`: {} values is more than the limit of 1000000",
            values.len()
        ));
    }
    Ok(ValueList(values))
}

/// One `--vary` axis: a path of the description and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// The path.
    pub path: String,
    /// Its values, in the order given.
    pub values: Vec<f64>,
}

/// Parses `PATH=v1,v2,start:stop:step,...` (finite, distinct values of any sign).
fn parse_vary(text: &str) -> Result<Vary, String> {
    let (path, list) = text.split_once('=').ok_or_else(|| {
        format!("`{text}`: expected PATH=LIST, e.g. parameters.beta_deg=20,30,45")
    })?;
    let path = path.trim();
    if path.is_empty() {
        return Err(format!("`{text}`: the path is empty"));
    }
    let mut values = Vec::new();
    for item in list.split(',') {
        let item = item.trim();
        let number = |s: &str| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("`{s}` is not a finite number"))
        };
        match item.split(':').collect::<Vec<_>>().as_slice() {
            [v] if !v.is_empty() => values.push(number(v)?),
            [a, b, step] => {
                let (a, b, step) = (number(a)?, number(b)?, number(step)?);
                if !(step > 0.0 && b > a) {
                    return Err(format!("`{item}`: needs start < stop and a positive step"));
                }
                let n = ((b - a) / step * (1.0 + 1e-12)).floor() as usize + 1;
                if n > 1_000_000 {
                    return Err(format!("`{item}`: more than 1000000 values"));
                }
                values.extend((0..n).map(|i| (a + i as f64 * step).min(b)));
            }
            _ => return Err(format!("`{item}`: expected a value or start:stop:step")),
        }
    }
    for (i, a) in values.iter().enumerate() {
        if values[..i].contains(a) {
            return Err(format!("`{text}`: the value {a} appears twice"));
        }
    }
    Ok(Vary {
        path: path.to_string(),
        values,
    })
}

/// Parses `i/n` with `0 <= i < n`.
fn parse_shard(text: &str) -> Result<Shard, String> {
    let (i, n) = text
        .split_once('/')
        .ok_or_else(|| format!("`{text}`: expected i/n, e.g. 0/4"))?;
    let index: u64 = i
        .trim()
        .parse()
        .map_err(|_| format!("`{text}`: the index `{i}` is not a whole number >= 0"))?;
    let count: u64 = n
        .trim()
        .parse()
        .map_err(|_| format!("`{text}`: the count `{n}` is not a whole number >= 1"))?;
    if count == 0 {
        return Err(format!("`{text}`: the count must be at least 1"));
    }
    if index >= count {
        return Err(format!(
            "`{text}`: the index must be below the count (shards are 0/{count} .. {}/{count})",
            count - 1
        ));
    }
    Ok(Shard { index, count })
}

/// Parses `low:high` with `0 < low < high`.
fn parse_bracket(text: &str) -> Result<(f64, f64), String> {
    let (a, b) = text
        .split_once(':')
        .ok_or_else(|| format!("`{text}`: expected low:high in rad/s, e.g. 95:115"))?;
    let lo: f64 = a
        .trim()
        .parse()
        .map_err(|_| format!("`{a}` is not a number"))?;
    let hi: f64 = b
        .trim()
        .parse()
        .map_err(|_| format!("`{b}` is not a number"))?;
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
        return Err(format!("`{text}`: needs 0 < low < high"));
    }
    Ok((lo, hi))
}

/// Arguments of `vibrodyn run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The machine description and its settings.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Supply (synchronous) speed of the motors, rad/s (default: the description's).
    #[arg(long, allow_negative_numbers = true)]
    pub synchronous_speed: Option<f64>,
    /// Feed mass, kg (default: the description's).
    #[arg(long, allow_negative_numbers = true)]
    pub feed_mass: Option<f64>,
    /// Throw coefficient K to achieve (sets the eccentricity: from the linear response, then
    /// corrected until the simulated trough achieves K; see --K-linear).
    #[arg(long = "K", allow_negative_numbers = true)]
    pub throw: Option<f64>,
    /// Eccentricity of the rotors, m (not with --K, which sets it).
    #[arg(long, allow_negative_numbers = true)]
    pub eccentricity: Option<f64>,
    /// How the steady state is sought.
    #[command(flatten)]
    pub steady: SteadyArgs,
    /// JSON file for the result.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// CSV file of the run's time history, written while it runs: time, every coordinate and
    /// velocity, every spring's, damper's and motor's quantities, the foundation force, each
    /// feed's centre of mass and load (units in the header).
    #[arg(long)]
    pub history: Option<PathBuf>,
    /// Write every n-th accepted step to --history.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..=100_000_000))]
    pub history_every: u64,
}

/// Arguments of `vibrodyn modes`.
#[derive(Debug, clap::Args)]
pub struct ModesArgs {
    /// The machine description and its settings.
    #[command(flatten)]
    pub model: ModelArgs,
    /// CSV file of the modes: `mode, frequency_rad_s, frequency_hz, damping_ratio` and the shape
    /// over every coordinate (largest entry +1).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// PNG of every mode shape drawn on the machine (at rest in grey).
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// Arguments of `vibrodyn harmonic`.
#[derive(Debug, clap::Args)]
pub struct HarmonicArgs {
    /// The machine description and its settings.
    #[command(flatten)]
    pub model: ModelArgs,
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
