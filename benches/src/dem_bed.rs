//! The LAMMPS vibrated-bed peer workload (`benches/peers/lammps-bed`), run by vibrodyn-dem and,
//! where `lmp` is on PATH, by LAMMPS: shared by `dem-bench` and the validation report.
//!
//! Two series of beds:
//! - **peer beds** `settled_N<n>.data`, the beds LAMMPS settled in its 1 m wide box: they grow
//!   deeper with `n` (80 particles a row), so the contacts per particle grow with `n`;
//! - **constant-depth beds**: the smallest peer bed repeated side by side along the periodic
//!   x axis (a box `tiles` m wide), so that every particle sees the same bed at every `n`: the
//!   cost per particle-step of this series is the code's own scaling.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use vibrodyn_dem::{BedConfig, DemBed, LammpsData, Particles, WallFrame};

/// Floor amplitude of `bed.in` \[m\].
pub const AMPLITUDE_M: f64 = 0.0024;
/// Floor angular frequency of `bed.in` \[rad/s\].
pub const OMEGA_RAD_S: f64 = 106.0;
/// Neighbour skin of `bed.in` \[m\].
pub const SKIN_M: f64 = 0.001;

/// `benches/peers/lammps-bed` of this workspace.
pub fn default_bench_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("peers/lammps-bed")
}

/// One thermo sample: step, translational KE \[J\], rotational KE \[J\], COM height \[m\].
pub type Sample = (u64, f64, f64, f64);

/// One timed vibrodyn run.
#[derive(Debug, Clone)]
pub struct BedRun {
    /// Particles.
    pub n: usize,
    /// Rayon threads.
    pub threads: usize,
    /// Wall time of the stepping loop \[s\].
    pub loop_s: f64,
    /// Particle-steps per second (all threads).
    pub particle_steps_per_s: f64,
    /// Neighbour-list builds during the run.
    pub neighbor_builds: u64,
    /// Thermo series.
    pub series: Vec<Sample>,
    /// The final positions and velocities, as bits (for bitwise comparisons between runs).
    pub final_bits: Vec<u64>,
}

/// A bed ready to run: particles, state and x period.
#[derive(Debug, Clone)]
pub struct BedState {
    particles: Particles,
    q: Vec<f64>,
    v: Vec<f64>,
    period_m: f64,
}

impl BedState {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.particles.len()
    }

    /// True when the bed has no particle (never: a data file holds at least one).
    pub fn is_empty(&self) -> bool {
        self.particles.is_empty()
    }

    /// The bed of a LAMMPS data file.
    pub fn read(data: &Path) -> Result<Self, String> {
        let d = LammpsData::read(data).map_err(|e| format!("{}: {e}", data.display()))?;
        let particles = d.particles().map_err(|e| e.to_string())?;
        Ok(Self {
            particles,
            q: d.q.clone(),
            v: d.v.clone(),
            period_m: d.x_bounds_m[1] - d.x_bounds_m[0],
        })
    }

    /// `tiles` copies of this bed side by side along x (the period grows to `tiles` periods).
    pub fn tiled(&self, tiles: usize) -> Result<Self, String> {
        let tiles = tiles.max(1);
        let p = &self.particles;
        let rep = |s: &[f64]| s.repeat(tiles);
        let particles =
            Particles::from_parts(rep(&p.radius_m), rep(&p.mass_kg), rep(&p.inertia_kg_m2))
                .map_err(|e| e.to_string())?;
        let mut q = Vec::with_capacity(self.q.len() * tiles);
        for t in 0..tiles {
            q.extend(
                self.q
                    .chunks_exact(3)
                    .flat_map(|s| [s[0] + t as f64 * self.period_m, s[1], s[2]]),
            );
        }
        Ok(Self {
            particles,
            q,
            v: self.v.repeat(tiles),
            period_m: self.period_m * tiles as f64,
        })
    }

    /// `steps` vibrated steps of this bed on `threads` rayon threads, thermo every `thermo` steps.
    pub fn run(&self, steps: u64, thermo: u64, threads: usize) -> Result<BedRun, String> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| e.to_string())?;
        let threads = pool.current_num_threads();
        pool.install(|| self.run_here(steps, thermo, threads))
    }

    fn run_here(&self, steps: u64, thermo: u64, threads: usize) -> Result<BedRun, String> {
        let mut config = BedConfig::peer_workload();
        config.skin_m = SKIN_M;
        config.periodic_x_m = Some(self.period_m);
        let mut bed = DemBed::new(
            config,
            self.particles.clone(),
            self.q.clone(),
            self.v.clone(),
        )
        .map_err(|e| e.to_string())?;
        let frame = |t: f64| WallFrame::vertical_vibration(AMPLITUDE_M, OMEGA_RAD_S, t);
        let mut series = vec![sample(&bed)];
        let thermo = thermo.max(1);
        let t0 = Instant::now();
        let mut done = 0;
        while done < steps {
            let k = thermo.min(steps - done);
            bed.run(k, &frame).map_err(|e| e.to_string())?;
            done += k;
            series.push(sample(&bed));
        }
        let loop_s = t0.elapsed().as_secs_f64();
        let n = bed.len();
        Ok(BedRun {
            n,
            threads,
            loop_s,
            particle_steps_per_s: (n as u64 * steps) as f64 / loop_s,
            neighbor_builds: bed.neighbor_builds(),
            series,
            final_bits: bed
                .positions()
                .iter()
                .chain(bed.velocities())
                .map(|x| x.to_bits())
                .collect(),
        })
    }
}

fn sample(bed: &DemBed) -> Sample {
    let (t, r) = bed.kinetic_energy_j();
    (bed.steps(), t, r, bed.centre_of_mass_m()[1])
}

/// The settled peer bed of `n` particles: `settled/settled_N<n>.data` of the workload folder,
/// or its gzip copy (`.data.gz`) unpacked once into `scratch`.
pub fn peer_bed_file(bench_dir: &Path, n: usize, scratch: &Path) -> Result<PathBuf, String> {
    let name = format!("settled_N{n}.data");
    let plain = bench_dir.join("settled").join(&name);
    if plain.is_file() {
        return Ok(plain);
    }
    let packed = bench_dir.join("settled").join(format!("{name}.gz"));
    if !packed.is_file() {
        return Err(format!(
            "no settled bed of {n} particles: neither {} nor {} exists (run.sh makes it with NS=\"{n}\")",
            plain.display(),
            packed.display()
        ));
    }
    let target = scratch.join(&name);
    if !target.is_file() {
        let out = Command::new("gzip")
            .arg("-dc")
            .arg(&packed)
            .output()
            .map_err(|e| format!("gzip: {e}"))?;
        if !out.status.success() {
            return Err(format!("gzip -dc {} failed", packed.display()));
        }
        std::fs::write(&target, out.stdout).map_err(|e| format!("{}: {e}", target.display()))?;
    }
    Ok(target)
}

/// One LAMMPS run of the workload.
#[derive(Debug, Clone)]
pub struct LammpsRun {
    /// Particle-steps per second (all ranks), from LAMMPS's own loop time.
    pub particle_steps_per_s: f64,
    /// MPI ranks.
    pub ranks: usize,
    /// Thermo series.
    pub series: Vec<Sample>,
}

/// True when `name` is an executable file on PATH.
pub fn on_path(name: &str) -> bool {
    std::env::var_os("PATH")
        .map(|p| std::env::split_paths(&p).any(|d| d.join(name).is_file()))
        .unwrap_or(false)
}

/// Run `bed.in` on `data` (a bed of `n` particles) in LAMMPS (`ranks` > 1: under `mpirun -np ranks`), logs in `out`.
#[allow(clippy::too_many_arguments)]
pub fn run_lammps(
    bench_dir: &Path,
    data: &Path,
    n: usize,
    steps: u64,
    thermo: u64,
    ranks: usize,
    out: &Path,
    tag: &str,
) -> Result<LammpsRun, String> {
    let log = out.join(format!("lammps_{tag}_np{ranks}.log"));
    let mut cmd = if ranks > 1 {
        let mut c = Command::new("mpirun");
        c.args(["-np", &ranks.to_string(), "lmp"]);
        c
    } else {
        Command::new("lmp")
    };
    let status = cmd
        .current_dir(out)
        .env("OMP_NUM_THREADS", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        .arg("-in")
        .arg(bench_dir.join("bed.in"))
        .args(["-var", "N", &n.to_string()])
        .args(["-var", "steps", &steps.to_string()])
        .args(["-var", "thermo", &thermo.to_string()])
        .arg("-var")
        .arg("data")
        .arg(data)
        .arg("-log")
        .arg(&log)
        .args(["-screen", "none"])
        .status()
        .map_err(|e| format!("lmp: {e}"))?;
    if !status.success() {
        return Err(format!("lmp failed ({status}); see {}", log.display()));
    }
    let text = std::fs::read_to_string(&log).map_err(|e| format!("{}: {e}", log.display()))?;
    let (ps, series) =
        parse_lammps_log(&text).ok_or_else(|| format!("{}: no timed run found", log.display()))?;
    Ok(LammpsRun {
        particle_steps_per_s: ps,
        ranks,
        series,
    })
}

/// Particle-steps/s from the last "Loop time of" line and the thermo rows of the timed run.
pub fn parse_lammps_log(text: &str) -> Option<(f64, Vec<Sample>)> {
    let vib = text.find("BENCH_PHASE vibrate")?;
    let text = &text[vib..];
    let mut series = Vec::new();
    let mut in_thermo = false;
    let mut ps = None;
    for line in text.lines() {
        let t: Vec<&str> = line.split_whitespace().collect();
        if t.first() == Some(&"Step") {
            in_thermo = true;
            continue;
        }
        if line.starts_with("Loop time of") {
            in_thermo = false;
            // Loop time of X on P procs for S steps with A atoms
            let secs: f64 = t.get(3)?.parse().ok()?;
            let steps: f64 = t.get(8)?.parse().ok()?;
            let atoms: f64 = t.get(11)?.parse().ok()?;
            ps = Some(atoms * steps / secs);
            continue;
        }
        if in_thermo && t.len() == 7 {
            let v: Option<Vec<f64>> = t.iter().map(|x| x.parse::<f64>().ok()).collect();
            if let Some(v) = v {
                series.push((v[0] as u64, v[3], v[4], v[5]));
            }
        }
    }
    Some((ps?, series))
}

/// Means over the last 80 % of a series (the first 20 % is the transient from the settled
/// bed to the vibrated state): translational KE \[J\], rotational KE \[J\], COM height \[m\].
pub fn late_means(s: &[Sample]) -> (f64, f64, f64) {
    let skip = s.len() / 5;
    let s = &s[skip..];
    let m = s.len().max(1) as f64;
    let mean = |f: &dyn Fn(&Sample) -> f64| s.iter().map(f).sum::<f64>() / m;
    (mean(&|x| x.1), mean(&|x| x.2), mean(&|x| x.3))
}

/// Least-squares slope of `ln y` against `ln x`.
pub fn log_log_slope(points: &[(f64, f64)]) -> f64 {
    let pts: Vec<(f64, f64)> = points.iter().map(|&(x, y)| (x.ln(), y.ln())).collect();
    let m = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / m;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / m;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    sxy / sxx
}

/// Write a thermo series as CSV.
pub fn write_series(path: &Path, s: &[Sample]) -> Result<(), String> {
    let mut text = String::from("step,ke_trans_j,ke_rot_j,com_y_m\n");
    for (k, t, r, y) in s {
        text.push_str(&format!("{k},{t:e},{r:e},{y:e}\n"));
    }
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiles_repeat_the_bed_one_period_apart() {
        let data = default_bench_dir().join("settled/settled_N500.data");
        let bed = BedState::read(&data).unwrap();
        let three = bed.tiled(3).unwrap();
        assert_eq!(three.len(), 1500);
        assert_eq!(three.period_m, 3.0 * bed.period_m);
        assert_eq!(three.q[3 * 1000], bed.q[0] + 2.0 * bed.period_m);
        assert_eq!(three.v[3 * 1000 + 1], bed.v[1]);
    }

    #[test]
    fn lammps_log_gives_the_timed_run() {
        let log = "BENCH_PHASE settle\nLoop time of 9 on 1 procs for 5 steps with 2 atoms\n\
                   BENCH_PHASE vibrate N=2\nStep Time Atoms c_ke c_erot c_com[2] v_ymax\n\
                   0 0 2 1.0 2.0 0.5 0.9\n10 0.0001 2 1.5 2.5 0.6 1.0\n\
                   Loop time of 2 on 1 procs for 10 steps with 2 atoms\n";
        let (ps, series) = parse_lammps_log(log).unwrap();
        assert_eq!(ps, 10.0);
        assert_eq!(series, vec![(0, 1.0, 2.0, 0.5), (10, 1.5, 2.5, 0.6)]);
    }
}
