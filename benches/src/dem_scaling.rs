//! The DEM scaling table: particle-steps per second against N for 1 and more threads, on the
//! peer beds (beside LAMMPS where `lmp` is on PATH) and on constant-depth beds. Shared by
//! `dem-bench` and the validation report, so both print the same measurement.

use std::path::{Path, PathBuf};

use crate::dem_bed::{
    late_means, on_path, peer_bed_file, run_lammps, write_series, BedState, LammpsRun,
};

/// What to measure.
#[derive(Debug, Clone)]
pub struct ScalingOptions {
    /// Particle counts of the peer beds (`settled_N<n>.data`).
    pub peer_n: Vec<usize>,
    /// Particle counts of the constant-depth beds (multiples of the smallest peer bed).
    pub constant_depth_n: Vec<usize>,
    /// Thread counts (the first is the reference of the speed-up and of the bitwise check).
    pub threads: Vec<usize>,
    /// Timed steps per run.
    pub steps: u64,
    /// Thermo interval \[steps\].
    pub thermo: u64,
    /// The workload folder.
    pub bench_dir: PathBuf,
    /// Folder for series, LAMMPS logs and unpacked beds.
    pub out: PathBuf,
    /// LAMMPS rank counts (empty: LAMMPS not run).
    pub lammps_ranks: Vec<usize>,
}

/// One row of the table.
#[derive(Debug, Clone)]
pub struct ScalingRow {
    /// `peer` or `constant_depth`.
    pub series: &'static str,
    /// Particles.
    pub n: usize,
    /// Threads.
    pub threads: usize,
    /// Particle-steps per second, all threads.
    pub particle_steps_per_s: f64,
    /// ... per thread.
    pub per_thread: f64,
    /// Against the first thread count of the same bed.
    pub speedup: f64,
    /// Final positions and velocities bitwise equal to the first thread count's.
    pub same_bits: bool,
    /// LAMMPS runs of the same bed (peer beds only): ranks and particle-steps per second.
    pub lammps: Vec<(usize, f64)>,
    /// Mean translational KE (last 80 %) of vibrodyn over LAMMPS's 1-rank run.
    pub ke_ratio: Option<f64>,
    /// Mean COM height (last 80 %), vibrodyn minus LAMMPS \[m\].
    pub com_difference_m: Option<f64>,
}

impl ScalingRow {
    /// vibrodyn's particle-steps per second per thread over LAMMPS's per rank at the same count
    /// of cores (else at one rank).
    pub fn ratio_per_core(&self) -> Option<f64> {
        let at = |r: usize| {
            self.lammps
                .iter()
                .find(|x| x.0 == r)
                .map(|x| x.1 / r as f64)
        };
        at(self.threads)
            .or_else(|| at(1))
            .map(|l| self.per_thread / l)
    }
}

impl ScalingOptions {
    /// Check the options before any bed runs: at least one bed, steps, thermo interval, thread
    /// and rank counts of at least one, and constant-depth sizes that are whole multiples of
    /// the smallest peer bed (500 when there is none).
    pub fn validate(&self) -> Result<(), String> {
        if self.peer_n.is_empty() && self.constant_depth_n.is_empty() {
            return Err("--n or --constant-depth-n must name at least one bed".into());
        }
        if self.steps == 0 {
            return Err("--steps must be >= 1".into());
        }
        if self.thermo == 0 {
            return Err("--thermo must be >= 1 (a thermo row every that many steps)".into());
        }
        if self.threads.is_empty() || self.threads.contains(&0) {
            return Err("--threads takes counts >= 1 (at least one)".into());
        }
        if self.lammps_ranks.contains(&0) {
            return Err("--lammps-ranks takes counts >= 1".into());
        }
        if let Some(&n) = self.peer_n.iter().find(|&&n| n == 0) {
            return Err(format!("--n: a bed of {n} particles is no bed"));
        }
        let base_n = self.constant_depth_base_n();
        if let Some(&n) = self
            .constant_depth_n
            .iter()
            .find(|&&n| n == 0 || n % base_n != 0)
        {
            return Err(format!(
                "--constant-depth-n: N={n} is not a positive multiple of the {base_n}-particle \
                 bed it repeats (the smallest of --n, else 500)"
            ));
        }
        Ok(())
    }

    /// The peer bed that the constant-depth beds repeat: the smallest of `peer_n`, else 500.
    fn constant_depth_base_n(&self) -> usize {
        self.peer_n.iter().copied().min().unwrap_or(500)
    }
}

/// A speed-up over one thread above the thread count by more than this share means the machine
/// ran at another speed during one of the two runs (two threads cannot do more than twice the
/// work of one).
pub const SUPERLINEAR_MARGIN: f64 = 0.05;

/// The rows whose speed-up is above their thread count by more than [`SUPERLINEAR_MARGIN`]:
/// when there are any, every timing of the run is suspect.
pub fn superlinear(rows: &[ScalingRow]) -> Vec<&ScalingRow> {
    rows.iter()
        .filter(|r| r.speedup > r.threads as f64 * (1.0 + SUPERLINEAR_MARGIN))
        .collect()
}

/// Whether LAMMPS can run here (`lmp` on PATH, and `mpirun` for more than one rank).
pub fn lammps_available(ranks: &[usize]) -> bool {
    on_path("lmp") && (ranks.iter().all(|&r| r <= 1) || on_path("mpirun"))
}

/// Run the table; `progress` is told each run as it starts.
pub fn run(
    opts: &ScalingOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<ScalingRow>, String> {
    opts.validate()?;
    std::fs::create_dir_all(&opts.out).map_err(|e| {
        format!(
            "cannot create the output folder {}: {e}",
            opts.out.display()
        )
    })?;
    let mut rows = Vec::new();
    for &n in &opts.peer_n {
        let file = peer_bed_file(&opts.bench_dir, n, &opts.out)?;
        let bed = BedState::read(&file)?;
        let mut lammps: Vec<LammpsRun> = Vec::new();
        for &ranks in &opts.lammps_ranks {
            progress(&format!("LAMMPS, peer bed N={n}, {ranks} rank(s)"));
            lammps.push(run_lammps(
                &opts.bench_dir,
                &file,
                n,
                opts.steps,
                opts.thermo,
                ranks,
                &opts.out,
                &format!("N{n}"),
            )?);
        }
        if let Some(l) = lammps.first() {
            write_series(&opts.out.join(format!("lammps_N{n}.csv")), &l.series)?;
        }
        rows.extend(bed_rows("peer", &bed, opts, &lammps, progress)?);
    }
    if !opts.constant_depth_n.is_empty() {
        let base_n = opts.constant_depth_base_n();
        let base = BedState::read(&peer_bed_file(&opts.bench_dir, base_n, &opts.out)?)?;
        for &n in &opts.constant_depth_n {
            if n % base.len() != 0 {
                return Err(format!(
                    "constant-depth N={n} is not a multiple of the {base_n}-particle bed"
                ));
            }
            let bed = base.tiled(n / base.len())?;
            rows.extend(bed_rows("constant_depth", &bed, opts, &[], progress)?);
        }
    }
    Ok(rows)
}

fn bed_rows(
    series: &'static str,
    bed: &BedState,
    opts: &ScalingOptions,
    lammps: &[LammpsRun],
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<ScalingRow>, String> {
    let n = bed.len();
    let mut rows: Vec<ScalingRow> = Vec::new();
    let mut reference: Option<(f64, Vec<u64>)> = None;
    for &threads in &opts.threads {
        progress(&format!(
            "vibrodyn, {series} bed N={n}, {threads} thread(s)"
        ));
        let run = bed.run(opts.steps, opts.thermo, threads)?;
        write_series(
            &opts
                .out
                .join(format!("vibrodyn_{series}_N{n}_t{}.csv", run.threads)),
            &run.series,
        )?;
        let (ref_ps, ref_bits) = reference
            .get_or_insert_with(|| (run.particle_steps_per_s, run.final_bits.clone()))
            .clone();
        let one_rank = lammps.iter().find(|l| l.ranks == 1);
        let (ke_ratio, com_difference_m) = match one_rank {
            Some(l) => {
                let (ka, _, ya) = late_means(&run.series);
                let (kb, _, yb) = late_means(&l.series);
                (Some(ka / kb), Some(ya - yb))
            }
            None => (None, None),
        };
        rows.push(ScalingRow {
            series,
            n,
            threads: run.threads,
            particle_steps_per_s: run.particle_steps_per_s,
            per_thread: run.particle_steps_per_s / run.threads as f64,
            speedup: run.particle_steps_per_s / ref_ps,
            same_bits: run.final_bits == ref_bits,
            lammps: lammps
                .iter()
                .map(|l| (l.ranks, l.particle_steps_per_s))
                .collect(),
            ke_ratio,
            com_difference_m,
        });
    }
    Ok(rows)
}

/// The table as CSV.
pub fn write_csv(path: &Path, rows: &[ScalingRow]) -> Result<(), String> {
    let mut text = String::from(
        "series,n,threads,particle_steps_per_s,per_thread,speedup_vs_first_threads,same_bits,\
         lammps_1rank_particle_steps_per_s,lammps_2rank_particle_steps_per_s,ratio_per_core,\
         ke_ratio_vs_lammps,com_difference_m\n",
    );
    let opt = |x: Option<f64>| x.map(|v| format!("{v:.6e}")).unwrap_or_default();
    for r in rows {
        let l = |ranks: usize| r.lammps.iter().find(|x| x.0 == ranks).map(|x| x.1);
        text.push_str(&format!(
            "{},{},{},{:.6e},{:.6e},{:.4},{},{},{},{},{},{}\n",
            r.series,
            r.n,
            r.threads,
            r.particle_steps_per_s,
            r.per_thread,
            r.speedup,
            r.same_bits,
            opt(l(1)),
            opt(l(2)),
            opt(r.ratio_per_core()),
            opt(r.ke_ratio),
            opt(r.com_difference_m),
        ));
    }
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn options() -> ScalingOptions {
        ScalingOptions {
            peer_n: vec![2000],
            constant_depth_n: vec![4000],
            threads: vec![1, 2],
            steps: 100,
            thermo: 10,
            bench_dir: PathBuf::from("bench"),
            out: PathBuf::from("out"),
            lammps_ranks: vec![1],
        }
    }

    /// Each bad option is refused with the flag it came from, before any bed runs.
    #[test]
    fn bad_options_are_refused_naming_the_flag() {
        assert_eq!(options().validate(), Ok(()));
        type Spoil = fn(&mut ScalingOptions);
        let cases: [(&str, Spoil); 8] = [
            ("--n or --constant-depth-n", |o| {
                o.peer_n.clear();
                o.constant_depth_n.clear()
            }),
            ("--steps", |o| o.steps = 0),
            ("--thermo", |o| o.thermo = 0),
            ("--threads", |o| o.threads = vec![1, 0]),
            ("--threads", |o| o.threads.clear()),
            ("--lammps-ranks", |o| o.lammps_ranks = vec![0]),
            ("--constant-depth-n", |o| o.constant_depth_n = vec![3000]),
            ("--n", |o| o.peer_n = vec![0]),
        ];
        for (flag, spoil) in cases {
            let mut o = options();
            spoil(&mut o);
            let e = o.validate().expect_err(flag);
            assert!(e.contains(flag), "{flag}: {e}");
        }
        // Without peer beds the constant-depth beds repeat the 500-particle bed.
        let mut o = options();
        o.peer_n.clear();
        o.constant_depth_n = vec![1500];
        assert_eq!(o.validate(), Ok(()));
        o.constant_depth_n = vec![1200];
        assert!(o.validate().is_err());
    }
}
