//! The bed stepped by LAMMPS (`model = "lammps_bed"`) against the native bed it was made from
//! (`examples/feeder_frahm_lammps_bed.toml` against `examples/feeder_frahm_sphere_bed.toml`),
//! on the paper's feeder, with LAMMPS on 1 and on 2 MPI ranks. Each run is the `vibrodyn run`
//! command of a CLI built with the cargo feature `lammps` (found as `VIBRODYN_CLI`, else next to
//! this program), so that the 2-rank run is `mpirun -np 2` of the same command.
//!
//! Run with `cargo build --release -p vibrodyn-cli --features lammps` and then
//! `cargo run --release -p vibrodyn-validation -- lammps_bed`.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::report::Table;

/// Operating points: throw (linear rule) and excitation frequency \[rad/s\].
const POINTS: [(f64, f64); 2] = [(1.4, 104.0), (2.2, 106.0)];
/// Simulated time of a run and the time before its windows count \[s\].
const MAX_TIME_S: f64 = 4.0;
const MIN_TIME_S: f64 = 3.0;
/// Window length in periods.
const WINDOW_PERIODS: u32 = 10;
/// Forces agree within this many combined standard uncertainties of the two runs.
const FORCE_COVERAGE: f64 = 2.0;
/// Transport velocities agree within this fraction of the native bed's.
const TRANSPORT_TOLERANCE: f64 = 0.10;

/// One run's numbers.
#[derive(Debug, Clone, Copy)]
struct RunResult {
    force_n: f64,
    uncertainty_n: f64,
    transport_m_s: f64,
    impact_phase_deg: f64,
    throw: f64,
    wall_s: f64,
}

/// The CLI to run: `VIBRODYN_CLI`, else `vibrodyn` next to this program.
fn cli() -> PathBuf {
    if let Some(p) = std::env::var_os("VIBRODYN_CLI") {
        return PathBuf::from(p);
    }
    std::env::current_exe()
        .ok()
        .and_then(|e| e.parent().map(|d| d.join("vibrodyn")))
        .unwrap_or_else(|| PathBuf::from("vibrodyn"))
}

fn on_path(name: &str) -> bool {
    std::env::var_os("PATH")
        .map(|p| std::env::split_paths(&p).any(|d| d.join(name).is_file()))
        .unwrap_or(false)
}

/// One `vibrodyn run` (under `mpirun -np ranks` if `ranks` > 1); rank 0's JSON is read.
fn run(
    description: &Path,
    throw: f64,
    omega: f64,
    ranks: usize,
    scratch: &Path,
    tag: &str,
) -> Result<RunResult, String> {
    let json = scratch.join(format!("{tag}.json"));
    let args: Vec<String> = vec![
        "run".into(),
        description.display().to_string(),
        "--K".into(),
        throw.to_string(),
        "--K-linear".into(),
        "--plain-settling".into(),
        "--synchronous-speed".into(),
        omega.to_string(),
        "--max-time".into(),
        MAX_TIME_S.to_string(),
        "--min-time".into(),
        MIN_TIME_S.to_string(),
        "--window-periods".into(),
        WINDOW_PERIODS.to_string(),
    ];
    let exe = cli();
    let t0 = std::time::Instant::now();
    let output = if ranks > 1 {
        // Every rank runs the same machine; each writes its own JSON, rank 0's is read.
        let line = format!(
            "exec '{}' {} --json '{}'_$OMPI_COMM_WORLD_RANK",
            exe.display(),
            args.join(" "),
            json.display()
        );
        Command::new("mpirun")
            .args(["-np", &ranks.to_string(), "sh", "-c", &line])
            .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
            .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
            .env("OMP_NUM_THREADS", "1")
            .output()
    } else {
        Command::new(&exe)
            .args(&args)
            .arg("--json")
            .arg(&json)
            .env("OMP_NUM_THREADS", "1")
            .output()
    }
    .map_err(|e| format!("{}: {e}", exe.display()))?;
    let wall_s = t0.elapsed().as_secs_f64();
    if !output.status.success() {
        return Err(format!(
            "`{} {}` failed: {}",
            exe.display(),
            args.join(" "),
            String::from_utf8_lossy(&output.stderr).trim()
        ));
    }
    let path = if ranks > 1 {
        PathBuf::from(format!("{}_0", json.display()))
    } else {
        json
    };
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let value: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let s = value
        .get("steady_state")
        .ok_or_else(|| format!("{}: no steady_state", path.display()))?;
    let num = |k: &str| -> Result<f64, String> {
        s.get(k)
            .and_then(serde_json::Value::as_f64)
            .ok_or_else(|| format!("{}: no number `{k}`", path.display()))
    };
    Ok(RunResult {
        force_n: num("foundation_force_n")?,
        uncertainty_n: num("force_uncertainty_n")?,
        transport_m_s: num("transport_velocity_m_s")?,
        impact_phase_deg: num("impact_phase_rad")
            .map(f64::to_degrees)
            .unwrap_or(f64::NAN),
        throw: num("throw")?,
        wall_s,
    })
}

/// Runs the comparison, returns the Markdown page (`lammps_bed.md`).
pub fn run_study(examples: &Path) -> Result<String, String> {
    let scratch = std::env::temp_dir().join("vibrodyn-lammps-bed-study");
    std::fs::create_dir_all(&scratch).map_err(|e| e.to_string())?;
    let native = examples.join("feeder_frahm_sphere_bed.toml");
    let lammps = examples.join("feeder_frahm_lammps_bed.toml");
    let mut md = String::from("## The bed stepped by LAMMPS against the native bed\n\n");
    md.push_str(&format!(
        "`examples/feeder_frahm_lammps_bed.toml` (`model = \"lammps_bed\"`: the bed stepped by \
         LAMMPS through its C library, its floor a granular wall that follows the trough) against \
         `examples/feeder_frahm_sphere_bed.toml` (the same table as a native `particle_bed`: the \
         same spheres, law and settled bed). Each row: `vibrodyn run DESCRIPTION --K K --K-linear \
         --plain-settling --synchronous-speed W --max-time {MAX_TIME_S} --min-time {MIN_TIME_S} \
         --window-periods {WINDOW_PERIODS}` of a CLI built with `--features lammps`; the 2-rank \
         row runs it under `mpirun -np 2`. Forces agree when they differ by at most \
         {FORCE_COVERAGE} combined standard uncertainties of the two runs (each run's \
         `force_uncertainty_n`: window scatter, transient, change between windows); transport \
         velocities when they differ by at most {:.0} % of the native bed's. The beds are \
         chaotic, so runs that differ in their rounding (a different code, or LAMMPS on another \
         number of ranks) part after a few periods and agree only statistically.\n\n",
        100.0 * TRANSPORT_TOLERANCE
    ));
    let probe = Command::new(cli()).arg("--version").output();
    if probe.is_err() {
        md.push_str(&format!(
            "Not run: no CLI at `{}` (build it with `cargo build --release -p vibrodyn-cli \
             --features lammps`, or set `VIBRODYN_CLI`).\n",
            cli().display()
        ));
        return Ok(md);
    }
    let mut table = Table::new(&[
        "K, w [rad/s]",
        "bed",
        "MPI ranks",
        "foundation force [N]",
        "transport [m/s]",
        "impact phase [deg]",
        "throw K",
        "wall time [s]",
        "force agrees",
        "transport agrees",
    ]);
    let mpirun = on_path("mpirun");
    for (k, w) in POINTS {
        let tag = format!("K{k}_w{w}");
        let base = run(&native, k, w, 1, &scratch, &format!("native_{tag}"))?;
        let mut rows = vec![("native", 1usize, base)];
        match run(&lammps, k, w, 1, &scratch, &format!("lammps1_{tag}")) {
            Ok(r) => rows.push(("LAMMPS", 1, r)),
            Err(e) if e.contains("no LAMMPS") => {
                md.push_str(
                    "Not run: this CLI was built without LAMMPS (build it with \
                     `cargo build --release -p vibrodyn-cli --features lammps`; needs Debian's \
                     liblammps-dev).\n",
                );
                return Ok(md);
            }
            Err(e) => return Err(e),
        }
        if mpirun {
            rows.push((
                "LAMMPS",
                2,
                run(&lammps, k, w, 2, &scratch, &format!("lammps2_{tag}"))?,
            ));
        }
        for (bed, ranks, r) in rows {
            let (force_ok, transport_ok) = if bed == "native" {
                ("-".to_string(), "-".to_string())
            } else {
                let u = (r.uncertainty_n.powi(2) + base.uncertainty_n.powi(2)).sqrt();
                let df = (r.force_n - base.force_n).abs();
                let dv = (r.transport_m_s - base.transport_m_s).abs();
                (
                    format!(
                        "{} ({df:.1} N against {:.1} N)",
                        if df <= FORCE_COVERAGE * u {
                            "yes"
                        } else {
                            "no"
                        },
                        FORCE_COVERAGE * u
                    ),
                    format!(
                        "{} ({:+.1} %)",
                        if dv <= TRANSPORT_TOLERANCE * base.transport_m_s.abs() {
                            "yes"
                        } else {
                            "no"
                        },
                        100.0 * (r.transport_m_s - base.transport_m_s) / base.transport_m_s
                    ),
                )
            };
            table.row(vec![
                format!("{k}, {w}"),
                bed.into(),
                ranks.to_string(),
                format!("{:.1} ± {:.1}", r.force_n, r.uncertainty_n),
                format!("{:.4}", r.transport_m_s),
                format!("{:.1}", r.impact_phase_deg),
                format!("{:.3}", r.throw),
                format!("{:.0}", r.wall_s),
                force_ok,
                transport_ok,
            ]);
        }
    }
    md.push_str(&table.markdown());
    if !mpirun {
        md.push_str("\n`mpirun` was not on PATH: the 2-rank rows were not run.\n");
    }
    md.push_str(
        "\nThe wall time includes each process's filling and settling of the bed. LAMMPS \
         keeps no contact power for the machine's power balance, so its runs warn that the \
         balance does not close (docs/dem.md, \"Beds stepped by LAMMPS\").\n",
    );
    Ok(md)
}
