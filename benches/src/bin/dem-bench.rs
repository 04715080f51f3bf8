//! `dem-bench`: the LAMMPS vibrated-bed peer workload on vibrodyn-dem, for 1 and 2 threads, on
//! the peer beds (deeper with N) and on constant-depth beds, beside LAMMPS when `lmp` is on
//! PATH: particle-steps per second per thread, the speed-up of the threads (with a bitwise
//! check of the final state), the ratio to LAMMPS per core and a statistical physics check.
//!
//! ```sh
//! cargo run --release -p vibrodyn-benches --bin dem-bench
//! ```

use std::path::PathBuf;

use clap::Parser;
use vibrodyn_benches::dem_bed::{default_bench_dir, log_log_slope, SKIN_M};
use vibrodyn_benches::dem_scaling::{self, lammps_available, ScalingOptions, ScalingRow};

#[derive(Parser, Debug)]
#[command(about = "2D vibrated-bed benchmark (vibrodyn-dem vs LAMMPS)")]
struct Args {
    /// Particle counts of the peer beds (comma separated); reads settled/settled_N<n>.data(.gz).
    /// The flag with no value runs none.
    #[arg(long, value_delimiter = ',', num_args = 0.., default_value = "500,2000,8000,32000")]
    n: Vec<usize>,
    /// Particle counts of the constant-depth beds (multiples of the smallest peer bed); the flag
    /// with no value runs none.
    #[arg(long, value_delimiter = ',', num_args = 0.., default_value = "500,2000,8000,32000")]
    constant_depth_n: Vec<usize>,
    /// Thread counts (comma separated; the first is the reference of speed-up and bits).
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    threads: Vec<usize>,
    /// Timed vibrated steps per run.
    #[arg(long, default_value_t = 20000)]
    steps: u64,
    /// Folder of the peer workload (bed.in, settled/); default: the one shipped in the project,
    /// `benches/peers/lammps-bed`.
    #[arg(long, default_value_os_t = default_bench_dir())]
    bench_dir: PathBuf,
    /// Thermo interval (steps) of the kinetic-energy / centre-of-mass series.
    #[arg(long, default_value_t = 1000)]
    thermo: u64,
    /// Folder for the table (dem_bench.csv), series and LAMMPS logs (default: a temporary folder).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Skip LAMMPS even if `lmp` is on PATH.
    #[arg(long)]
    no_lammps: bool,
    /// LAMMPS MPI rank counts (comma separated).
    #[arg(long, value_delimiter = ',', default_value = "1")]
    lammps_ranks: Vec<usize>,
}

fn main() {
    if let Err(e) = run() {
        eprintln!("dem-bench: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let args = Args::parse();
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| std::env::temp_dir().join("vibrodyn-dem-bench"));
    let mut opts = ScalingOptions {
        peer_n: args.n.clone(),
        constant_depth_n: args.constant_depth_n.clone(),
        threads: args.threads.clone(),
        steps: args.steps,
        thermo: args.thermo,
        bench_dir: args.bench_dir.clone(),
        out: out.clone(),
        lammps_ranks: args.lammps_ranks.clone(),
    };
    opts.validate()?;
    if args.no_lammps || !lammps_available(&args.lammps_ranks) {
        println!("note: LAMMPS not run (`lmp`, or `mpirun` for several ranks, not on PATH, or --no-lammps)");
        opts.lammps_ranks.clear();
    }
    println!("steps={} skin_m={SKIN_M} dt=1e-5", args.steps);
    let rows = dem_scaling::run(&opts, &mut |what| eprintln!("running: {what}"))?;
    print_table(&rows);
    for r in dem_scaling::superlinear(&rows) {
        println!(
            "warning: {} N={}: {} threads ran {:.2}x one thread, more than the thread count; the \
             machine's speed changed during the runs, so these timings are not a measurement",
            r.series, r.n, r.threads, r.speedup
        );
    }
    let csv = out.join("dem_bench.csv");
    dem_scaling::write_csv(&csv, &rows)?;
    println!("table and series written to {}", out.display());
    Ok(())
}

fn print_table(rows: &[ScalingRow]) {
    println!(
        "{:<15} {:>6} {:>7} {:>13} {:>13} {:>8} {:>9} {:>13} {:>13} {:>9} {:>8} {:>10}",
        "series",
        "N",
        "threads",
        "ps_per_s",
        "per_thread",
        "speedup",
        "same_bits",
        "lammps_1rank",
        "lammps_2rank",
        "ratio/core",
        "KE_ratio",
        "dCOM_m"
    );
    let opt = |x: Option<f64>, p: usize| x.map_or("-".to_string(), |v| format!("{v:.p$e}"));
    for r in rows {
        let l = |ranks: usize| r.lammps.iter().find(|x| x.0 == ranks).map(|x| x.1);
        println!(
            "{:<15} {:>6} {:>7} {:>13.4e} {:>13.4e} {:>8.3} {:>9} {:>13} {:>13} {:>9} {:>8} {:>10}",
            r.series,
            r.n,
            r.threads,
            r.particle_steps_per_s,
            r.per_thread,
            r.speedup,
            r.same_bits,
            opt(l(1), 3),
            opt(l(2), 3),
            r.ratio_per_core().map_or("-".into(), |v| format!("{v:.3}")),
            r.ke_ratio.map_or("-".into(), |v| format!("{v:.3}")),
            r.com_difference_m
                .map_or("-".into(), |v| format!("{v:.2e}")),
        );
    }
    for series in ["peer", "constant_depth"] {
        let first_threads = rows.first().map(|r| r.threads).unwrap_or(1);
        let pts: Vec<&ScalingRow> = rows
            .iter()
            .filter(|r| r.series == series && r.threads == first_threads)
            .collect();
        if pts.len() >= 2 {
            let xy: Vec<(f64, f64)> = pts
                .iter()
                .map(|r| (r.n as f64, r.n as f64 / r.particle_steps_per_s))
                .collect();
            let (lo, hi) = (pts[0], pts[pts.len() - 1]);
            println!(
                "{series}: {first_threads} thread(s), particle-steps/s at N={} over N={}: {:.3}; cost exponent (slope of log time/step vs log N) {:.3}",
                hi.n,
                lo.n,
                hi.particle_steps_per_s / lo.particle_steps_per_s,
                log_log_slope(&xy)
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_size_flag_without_values_runs_no_bed_of_that_kind() {
        let args = Args::try_parse_from(["dem-bench", "--n", "2000", "--constant-depth-n"])
            .expect("the flag alone parses");
        assert_eq!(args.n, vec![2000]);
        assert!(args.constant_depth_n.is_empty());
        let args = Args::try_parse_from(["dem-bench", "--n", "--constant-depth-n", "500,1000"])
            .expect("the flag alone parses");
        assert!(args.n.is_empty());
        assert_eq!(args.constant_depth_n, vec![500, 1000]);
        let args = Args::try_parse_from(["dem-bench"]).expect("defaults parse");
        assert_eq!(args.constant_depth_n, vec![500, 2000, 8000, 32000]);
        assert!(Args::try_parse_from(["dem-bench", "--n", "x"]).is_err());
    }
}
