//! `LammpsBed`: the granular bed in a LAMMPS instance, on a plane floor whose pose the host
//! sets at every coupling interval.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};

use vibrodyn_dem::{WallFrame, WallLoad};

use crate::config::LammpsBedConfig;
use crate::error::{finite, LammpsError};
use crate::library::Library;
use crate::particle::BedParticle;

/// Largest number of steps of one `run` (LAMMPS takes an `int`).
const MAX_RUN_STEPS: i64 = i32::MAX as i64;

/// The mean load on the floor over one coupling interval.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IntervalLoad {
    /// Load the bed exerts on the floor (world axes), averaged over the steps of the interval:
    /// force \[N\] and moment \[N·m\] about the floor frame origin (counter-clockwise
    /// positive), as `vibrodyn_dem::WallLoad` defines them.
    pub mean: WallLoad,
    /// Number of LAMMPS steps of the interval.
    pub steps: u64,
}

/// A 2D granular bed stepped by LAMMPS (`units si`, `dimension 2`, `atom_style sphere`,
/// x periodic), with a plane floor (`region plane` moved and rotated by equal-style variables,
/// `fix wall/gran/region granular … contacts`).
///
/// The floor is the local x axis (through the local origin, normal local +y) of a
/// [`WallFrame`]: a local point `p` sits at `origin + R(angle) p`, as for `vibrodyn_dem`'s
/// `Wall::floor()`. [`LammpsBed::advance`] moves it linearly in time over each interval.
///
/// Errors inside LAMMPS end the process when the library was built without C++ exceptions
/// (see [`crate::lammps_has_exceptions`]), so every input is checked in Rust before it is
/// handed to LAMMPS.
#[derive(Debug)]
pub struct LammpsBed {
    lib: Library,
    config: LammpsBedConfig,
    natoms: usize,
    total_mass_kg: f64,
    /// Current LAMMPS step.
    step: i64,
    /// Running sums of (Fx, Fy, Mz) on the particles over all steps sampled so far, and the
    /// number of those steps (from `fix ave/time … ave running`).
    sums: [f64; 3],
    samples: i64,
}

impl LammpsBed {
    /// Build the bed: check the input, open LAMMPS (`-log none -screen none -nocite`, on
    /// `MPI_COMM_WORLD`, initialising MPI if needed), read the particles from a temporary
    /// data file, define the law, floor and computes, and set up with `run 0` (the floor at
    /// `floor` at time 0, moving with its velocity).
    pub fn new(
        config: LammpsBedConfig,
        particles: &[BedParticle],
        floor: &WallFrame,
    ) -> Result<Self, LammpsError> {
        config.validate()?;
        validate_frame("floor", floor)?;
        if particles.is_empty() {
            return Err(LammpsError::invalid("particles", "must not be empty"));
        }
        if particles.len() > i32::MAX as usize {
            return Err(LammpsError::invalid(
                "particles",
                format!("at most {} particles, got {}", i32::MAX, particles.len()),
            ));
        }
        let mut max_r = 0.0f64;
        for (i, p) in particles.iter().enumerate() {
            p.validate(i)?;
            let y = p.position_m[1];
            if !(y > config.y_min_m && y < config.y_max_m) {
                return Err(LammpsError::invalid(
                    format!("particles[{i}].position_m[1]"),
                    format!(
                        "must lie strictly between y_min_m = {} and y_max_m = {}, got {y}",
                        config.y_min_m, config.y_max_m
                    ),
                ));
            }
            max_r = max_r.max(p.radius_m);
        }
        let cutoff = 2.0 * max_r + config.skin_m;
        if config.period_x_m <= 2.0 * cutoff {
            return Err(LammpsError::invalid(
                "period_x_m",
                format!(
                    "must exceed twice the neighbour cutoff 2 (2 r_max + skin) = {}, got {}",
                    2.0 * cutoff,
                    config.period_x_m
                ),
            ));
        }
        let total_mass_kg = particles.iter().map(BedParticle::mass_kg).sum();

        let lib = Library::open(&["-log", "none", "-screen", "none", "-nocite"])?;
        let data = TempFile::new();
        std::fs::write(&data.0, data_file(&config, particles, max_r)).map_err(|source| {
            LammpsError::Io {
                path: data.0.display().to_string(),
                source,
            }
        })?;
        let path = data.0.display().to_string();
        if path.contains(char::is_whitespace) {
            return Err(LammpsError::invalid(
                "temporary directory",
                format!("the path {path} must not contain white space (LAMMPS splits on it)"),
            ));
        }
        lib.commands(&setup_script(&config, &path, floor))?;
        drop(data);

        let natoms = lib.natoms()?;
        if natoms != particles.len() as f64 {
            return Err(LammpsError::State(format!(
                "LAMMPS holds {natoms} atoms, {} were given",
                particles.len()
            )));
        }
        let mut bed = Self {
            lib,
            config,
            natoms: particles.len(),
            total_mass_kg,
            step: 0,
            sums: [0.0; 3],
            samples: 0,
        };
        bed.lib.command("run 0 post no")?;
        let (sums, samples) = bed.running_sums()?;
        bed.sums = sums;
        bed.samples = samples;
        Ok(bed)
    }

    /// The configuration.
    pub fn config(&self) -> &LammpsBedConfig {
        &self.config
    }

    /// Number of atoms.
    pub fn len(&self) -> usize {
        self.natoms
    }

    /// True if the bed has no atoms (never: [`LammpsBed::new`] refuses an empty bed).
    pub fn is_empty(&self) -> bool {
        self.natoms == 0
    }

    /// Total mass of the particles \[kg\].
    pub fn total_mass_kg(&self) -> f64 {
        self.total_mass_kg
    }

    /// Steps taken so far.
    pub fn steps(&self) -> u64 {
        self.step as u64
    }

    /// Current time \[s\]: steps × time step (exact, no accumulated drift).
    pub fn time_s(&self) -> f64 {
        self.step as f64 * self.config.time_step_s
    }

    /// This process's MPI rank (`lammps_extract_setting(h, "world_rank")`).
    pub fn world_rank(&self) -> Result<i32, LammpsError> {
        self.lib.setting("world_rank")
    }

    /// Number of MPI ranks running this bed (`world_size`).
    pub fn world_size(&self) -> Result<i32, LammpsError> {
        self.lib.setting("world_size")
    }

    /// LAMMPS version number (e.g. 20210929).
    pub fn lammps_version(&self) -> i32 {
        self.lib.version()
    }

    /// Advance the bed to `until_time_s` (rounded to a whole step: target step
    /// `round(until_time_s / dt)`) with the floor moving linearly in time from the pose of
    /// `floor` at the current time with its velocity and angular velocity:
    /// `origin(t) = origin + v (t − t0)`, `angle(t) = angle + ω (t − t0)`.
    ///
    /// Runs `run N pre no post no` and returns the load on the floor averaged over the N
    /// steps. Every MPI rank must make the same calls with the same values.
    pub fn advance(
        &mut self,
        until_time_s: f64,
        floor: &WallFrame,
    ) -> Result<IntervalLoad, LammpsError> {
        finite("until_time_s", until_time_s)?;
        validate_frame("floor", floor)?;
        let dt = self.config.time_step_s;
        let target = (until_time_s / dt).round();
        if target.is_nan() || target <= self.step as f64 {
            return Err(LammpsError::invalid(
                "until_time_s",
                format!(
                    "must be at least half a time step ({dt} s) after the current time {} s, got {until_time_s}",
                    self.time_s()
                ),
            ));
        }
        if target - self.step as f64 > MAX_RUN_STEPS as f64 {
            return Err(LammpsError::invalid(
                "until_time_s",
                format!(
                    "at most {MAX_RUN_STEPS} steps per interval, got {target} - {}",
                    self.step
                ),
            ));
        }
        let target = target as i64;
        let n = target - self.step;
        let mut cmds = String::new();
        let _ = writeln!(cmds, "variable fs0 equal {}", self.step);
        for (name, v) in [
            ("fx0", floor.origin_m[0]),
            ("fy0", floor.origin_m[1]),
            ("fth0", floor.angle_rad),
            ("fvx", floor.velocity_m_s[0]),
            ("fvy", floor.velocity_m_s[1]),
            ("fw", floor.angular_velocity_rad_s),
        ] {
            let _ = writeln!(cmds, "variable {name} equal {}", num(v));
        }
        let _ = write!(cmds, "run {n} pre no post no");
        self.lib.commands(&cmds)?;

        let now = self.lib.ntimestep()?;
        if now != target {
            return Err(LammpsError::State(format!(
                "LAMMPS is at step {now}, expected {target}"
            )));
        }
        self.step = target;
        let (sums, samples) = self.running_sums()?;
        if samples - self.samples != n {
            return Err(LammpsError::State(format!(
                "the wall average sampled {} steps, expected {n}",
                samples - self.samples
            )));
        }
        let inv = 1.0 / n as f64;
        let mean = WallLoad {
            force_n: [
                -(sums[0] - self.sums[0]) * inv,
                -(sums[1] - self.sums[1]) * inv,
            ],
            torque_n_m: -(sums[2] - self.sums[2]) * inv,
        };
        self.sums = sums;
        self.samples = samples;
        if !(mean.force_n.iter().all(|f| f.is_finite()) && mean.torque_n_m.is_finite()) {
            return Err(LammpsError::State(format!(
                "non-finite wall load {mean:?} (the bed blew up)"
            )));
        }
        Ok(IntervalLoad {
            mean,
            steps: n as u64,
        })
    }

    /// Translational and rotational kinetic energy \[J\] (computes `ke` and
    /// `erotate/sphere`).
    pub fn kinetic_energy_j(&self) -> Result<(f64, f64), LammpsError> {
        Ok((
            self.lib.compute_scalar("ke")?,
            self.lib.compute_scalar("erot")?,
        ))
    }

    /// Centre of mass \[m\] (compute `com`; x from unwrapped positions, so it is continuous
    /// across the periodic boundary).
    pub fn centre_of_mass_m(&self) -> Result<[f64; 2], LammpsError> {
        let c = self.lib.compute_vector("com", 3)?;
        Ok([c[0], c[1]])
    }

    /// Velocity of the centre of mass \[m/s\] (group function `vcm(all, x|y)`).
    pub fn centre_of_mass_velocity_m_s(&self) -> Result<[f64; 2], LammpsError> {
        Ok([
            self.lib.equal_variable("fvcmx")?,
            self.lib.equal_variable("fvcmy")?,
        ])
    }

    /// The running sums of (Fx, Fy, Mz) on the particles and the number of sampled steps.
    ///
    /// `fix wallavg` averages (Fx, Fy, Mz, step) over every step since step 0; the steps
    /// sampled are contiguous from some k0 to the current step n, so their mean step m gives
    /// k0 = 2m − n and the count n − k0 + 1, and each sum is mean × count.
    fn running_sums(&self) -> Result<([f64; 3], i64), LammpsError> {
        let mean_step = self.lib.fix_vector("wallavg", 3)?;
        let n = self.step as f64;
        let k0 = (2.0 * mean_step - n).round();
        let count = n - k0 + 1.0;
        if count.is_nan() || count < 1.0 {
            return Err(LammpsError::State(format!(
                "wall average: mean step {mean_step} at step {n}"
            )));
        }
        let mut sums = [0.0; 3];
        for (k, s) in sums.iter_mut().enumerate() {
            *s = self.lib.fix_vector("wallavg", k)? * count;
        }
        Ok((sums, count as i64))
    }
}

/// Check that a frame is finite.
fn validate_frame(parameter: &str, f: &WallFrame) -> Result<(), LammpsError> {
    finite(&format!("{parameter}.origin_m[0]"), f.origin_m[0])?;
    finite(&format!("{parameter}.origin_m[1]"), f.origin_m[1])?;
    finite(&format!("{parameter}.angle_rad"), f.angle_rad)?;
    finite(&format!("{parameter}.velocity_m_s[0]"), f.velocity_m_s[0])?;
    finite(&format!("{parameter}.velocity_m_s[1]"), f.velocity_m_s[1])?;
    finite(
        &format!("{parameter}.angular_velocity_rad_s"),
        f.angular_velocity_rad_s,
    )
}

/// A finite number in a form LAMMPS parses exactly (shortest round-trip, exponent form).
fn num(v: f64) -> String {
    format!("{v:e}")
}

/// The LAMMPS data file (`atom_style sphere`) of the particles, x wrapped into the box.
fn data_file(config: &LammpsBedConfig, particles: &[BedParticle], max_r: f64) -> String {
    let x0 = config.x_min_m;
    let x1 = x0 + config.period_x_m;
    let mut s = String::with_capacity(120 * particles.len() + 400);
    let _ = writeln!(s, "LAMMPS data file written by vibrodyn-lammps\n");
    let _ = writeln!(s, "{} atoms\n1 atom types\n", particles.len());
    let _ = writeln!(s, "{} {} xlo xhi", num(x0), num(x1));
    let _ = writeln!(s, "{} {} ylo yhi", num(config.y_min_m), num(config.y_max_m));
    let _ = writeln!(s, "{} {} zlo zhi\n", num(-2.0 * max_r), num(2.0 * max_r));
    let _ = writeln!(s, "Atoms # sphere\n");
    for (i, p) in particles.iter().enumerate() {
        let mut x = x0 + (p.position_m[0] - x0).rem_euclid(config.period_x_m);
        if x >= x1 {
            x = x0;
        }
        let _ = writeln!(
            s,
            "{} 1 {} {} {} {} 0",
            i + 1,
            num(2.0 * p.radius_m),
            num(p.density_kg_per_m3),
            num(x),
            num(p.position_m[1])
        );
    }
    let _ = writeln!(s, "\nVelocities\n");
    for (i, p) in particles.iter().enumerate() {
        let _ = writeln!(
            s,
            "{} {} {} 0 0 0 {}",
            i + 1,
            num(p.velocity_m_s[0]),
            num(p.velocity_m_s[1]),
            num(p.angular_velocity_rad_s)
        );
    }
    s
}

/// The input that defines the bed (everything up to the set-up run).
fn setup_script(config: &LammpsBedConfig, data_path: &str, floor: &WallFrame) -> String {
    let l = &config.law;
    let law = format!(
        "hertz {} {} tangential mindlin {} {} {} damping tsuji limit_damping",
        num(l.kn_pa),
        num(l.restitution),
        num(l.kt_pa),
        num(l.tangential_damping_ratio),
        num(l.friction_coefficient)
    );
    let [gx, gy] = config.gravity_m_per_s2;
    let g = gx.hypot(gy);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "units si\ndimension 2\natom_style sphere\nboundary p mm p\ncomm_modify vel yes"
    );
    let _ = writeln!(s, "read_data {data_path}");
    let _ = writeln!(s, "pair_style granular\npair_coeff * * {law}");
    let _ = writeln!(s, "neighbor {} bin", num(config.skin_m));
    let _ = writeln!(s, "neigh_modify delay 0 every 1 check yes");
    let _ = writeln!(s, "timestep {}", num(config.time_step_s));
    let _ = writeln!(s, "fix integ all nve/sphere");
    if g > 0.0 {
        let _ = writeln!(
            s,
            "fix grav all gravity {} vector {} {} 0.0",
            num(g),
            num(gx / g),
            num(gy / g)
        );
    }
    // Floor pose: origin and angle linear in time from the interval start (step fs0).
    let _ = writeln!(s, "variable fs0 equal 0");
    for (name, v) in [
        ("fx0", floor.origin_m[0]),
        ("fy0", floor.origin_m[1]),
        ("fth0", floor.angle_rad),
        ("fvx", floor.velocity_m_s[0]),
        ("fvy", floor.velocity_m_s[1]),
        ("fw", floor.angular_velocity_rad_s),
    ] {
        let _ = writeln!(s, "variable {name} equal {}", num(v));
    }
    let _ = writeln!(s, "variable fdx equal v_fx0+v_fvx*(step-v_fs0)*dt");
    let _ = writeln!(s, "variable fdy equal v_fy0+v_fvy*(step-v_fs0)*dt");
    let _ = writeln!(s, "variable fth equal v_fth0+v_fw*(step-v_fs0)*dt");
    let _ = writeln!(
        s,
        "region floor plane 0.0 0.0 0.0 0.0 1.0 0.0 move v_fdx v_fdy NULL rotate v_fth 0.0 0.0 0.0 0.0 0.0 1.0 units box"
    );
    let _ = writeln!(
        s,
        "fix floorwall all wall/gran/region granular {law} region floor contacts"
    );
    let _ = writeln!(s, "fix twod all enforce2d");
    // Per-atom moment of the wall force about the frame origin, summed with the force.
    let _ = writeln!(
        s,
        "variable fmz atom (f_floorwall[5]-v_fdx)*f_floorwall[3]-(f_floorwall[6]-v_fdy)*f_floorwall[2]"
    );
    let _ = writeln!(
        s,
        "compute wallsum all reduce sum f_floorwall[2] f_floorwall[3] v_fmz"
    );
    let _ = writeln!(s, "variable fstep equal step");
    let _ = writeln!(
        s,
        "fix wallavg all ave/time 1 1 1 c_wallsum[1] c_wallsum[2] c_wallsum[3] v_fstep ave running"
    );
    let _ = writeln!(
        s,
        "variable fvcmx equal vcm(all,x)\nvariable fvcmy equal vcm(all,y)\ncompute ke all ke\ncompute erot all erotate/sphere\ncompute com all com"
    );
    let _ = write!(s, "thermo_style custom step\nthermo 0");
    s
}

/// A temporary data file, removed on drop.
struct TempFile(PathBuf);

impl TempFile {
    fn new() -> Self {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let k = COUNTER.fetch_add(1, Ordering::SeqCst);
        Self(std::env::temp_dir().join(format!("vibrodyn-lammps-{}-{k}.data", std::process::id())))
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}
