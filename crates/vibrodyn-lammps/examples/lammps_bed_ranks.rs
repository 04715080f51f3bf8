//! The vibrated-bed workload of `benches/peers/lammps-bed` (N = 500, settled) in LAMMPS
//! through the C library: the floor follows y = A (1 − cos ω t), A = 2.4 mm, ω = 106 rad/s,
//! set at the start of every coupling interval.
//!
//! ```text
//! cargo build --release -p vibrodyn-lammps --features lammps --example lammps_bed_ranks
//! target/release/examples/lammps_bed_ranks [interval_steps=4] [steps=20000]
//! mpirun -np 2 target/release/examples/lammps_bed_ranks
//! ```
//!
//! Prints (rank 0 only) the means of translational KE and COM height over the last 80 % of
//! samples taken every 1000 steps, the mean vertical floor force over the same steps and
//! the particle-steps per second of the stepping loop.

use std::path::Path;
use std::time::Instant;

use vibrodyn_dem::{LammpsData, WallFrame};
use vibrodyn_lammps::{finalize_mpi, BedParticle, LammpsBed, LammpsBedConfig, LammpsError};

const AMPLITUDE_M: f64 = 0.0024;
const OMEGA_RAD_S: f64 = 106.0;
const SAMPLE_EVERY: u64 = 1000;

fn main() {
    let code = match run() {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("lammps_bed_ranks: {e}");
            1
        }
    };
    if let Err(e) = finalize_mpi() {
        eprintln!("lammps_bed_ranks: {e}");
    }
    std::process::exit(code);
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let interval: u64 = args.next().map(|a| a.parse()).transpose()?.unwrap_or(4);
    let steps: u64 = args.next().map(|a| a.parse()).transpose()?.unwrap_or(20000);
    if interval == 0 || steps == 0 {
        return Err("interval_steps and steps must be > 0".into());
    }
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../benches/peers/lammps-bed/settled/settled_N500.data");
    let data = LammpsData::read(&path)?;
    let particles = BedParticle::from_lammps_data(&data);
    let config = LammpsBedConfig {
        x_min_m: data.x_bounds_m[0],
        period_x_m: data.x_bounds_m[1] - data.x_bounds_m[0],
        ..LammpsBedConfig::peer_workload()
    };
    let frame = |t: f64| WallFrame::vertical_vibration(AMPLITUDE_M, OMEGA_RAD_S, t);
    let mut bed = LammpsBed::new(config, &particles, &frame(0.0))?;
    let rank = bed.world_rank()?;
    let size = bed.world_size()?;
    let dt = config.time_step_s;
    let first_kept = steps - (steps * 4) / 5; // samples after this step are the last 80 %
    let (mut ke_sum, mut com_sum, mut n_samples) = (0.0, 0.0, 0u32);
    let (mut fy_sum, mut fy_steps) = (0.0, 0u64);
    let mut stepping_s = 0.0;
    let mut done = 0u64;
    while done < steps {
        let n = interval.min(steps - done);
        let start = frame(done as f64 * dt);
        let t0 = Instant::now();
        let load = bed.advance((done + n) as f64 * dt, &start)?;
        stepping_s += t0.elapsed().as_secs_f64();
        if load.steps != n {
            return Err(Box::new(LammpsError::State(format!(
                "{} steps instead of {n}",
                load.steps
            ))));
        }
        done += n;
        if done > first_kept {
            fy_sum += load.mean.force_n[1] * n as f64;
            fy_steps += n;
        }
        if done.is_multiple_of(SAMPLE_EVERY) && done > first_kept {
            ke_sum += bed.kinetic_energy_j()?.0;
            com_sum += bed.centre_of_mass_m()?[1];
            n_samples += 1;
        }
    }
    if rank == 0 {
        let weight = bed.total_mass_kg() * 9.81;
        println!(
            "LAMMPS {} on {size} rank(s), N = {}, {steps} steps of {dt} s, coupling interval {interval} steps",
            bed.lammps_version(),
            bed.len()
        );
        println!(
            "  mean over last 80 % ({n_samples} samples every {SAMPLE_EVERY} steps): KE_trans = {:.6e} J, COM_y = {:.6e} m",
            ke_sum / n_samples.max(1) as f64,
            com_sum / n_samples.max(1) as f64
        );
        println!(
            "  mean floor force F_y over the last {fy_steps} steps = {:.6} N (bed weight m g = {weight:.6} N)",
            fy_sum / fy_steps.max(1) as f64
        );
        println!(
            "  stepping {stepping_s:.3} s, {:.4e} particle-steps/s",
            (bed.len() as f64) * steps as f64 / stepping_s
        );
    }
    Ok(())
}
