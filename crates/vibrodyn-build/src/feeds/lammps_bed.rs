//! `model = "lammps_bed"`: the particle bed stepped by LAMMPS through its C library
//! (`vibrodyn-lammps`, cargo feature `lammps`, Debian's `liblammps-dev`). It takes the table of
//! `model = "particle_bed"` (spheres, a periodic trough, the `lammps_granular` law): the bed is
//! filled and settled natively, exactly as that model's bed, then handed to LAMMPS, where the
//! trough's floor is a granular wall (`fix wall/gran/region` on a plane region) that follows the
//! host. At every accepted machine step LAMMPS advances the bed to the machine's time with the
//! floor moving linearly from its last pose to the host's present one, and the mean load of the
//! floor over those steps is held as the feed's load until the next accepted step (docs/dem.md,
//! "Beds stepped by LAMMPS").

use super::bed_geometry::{split, BedGeometry, Ends};
use super::particle_bed::settled_bed;
use crate::{BuildError, BuiltFeed, FeedBuilder, FeedContext};
use vibrodyn_dem::{ContactModel, MassModel};

/// The builder of `lammps_bed` feeds.
#[derive(Debug, Clone, Copy)]
pub struct LammpsBedModel;

impl FeedBuilder for LammpsBedModel {
    fn model(&self) -> &'static str {
        "lammps_bed"
    }

    fn build(&self, c: &FeedContext<'_>) -> Result<BuiltFeed, BuildError> {
        let r = &c.rules;
        // What LAMMPS cannot run is refused before the bed is settled.
        let (geometry, own) = split(r, &c.feed.parameters)?;
        if !matches!(geometry.mass_model(), MassModel::Sphere { .. }) {
            return Err(r.fail(
                "particle.shape",
                "a LAMMPS bed has spheres only (`particle = { shape = \"sphere\", ... }`)",
            ));
        }
        if !matches!(geometry.ends, Ends::Periodic) {
            return Err(r.fail(
                "ends",
                "a LAMMPS bed needs a periodic trough (`ends = { kind = \"periodic\" }`)",
            ));
        }
        if !own.contains_key("lammps_granular") {
            return Err(r.fail(
                "lammps_granular",
                "a LAMMPS bed takes the `lammps_granular` law (LAMMPS's own `pair granular`)",
            ));
        }
        let (settled, geometry) = settled_bed(c)?;
        let ContactModel::Lammps(law) = settled.config().pair_law else {
            return Err(r.fail("lammps_granular", "the bed's law is not `lammps_granular`"));
        };
        enabled::build(c, &geometry, &settled, law)
    }
}

#[cfg(feature = "lammps")]
mod enabled {
    use super::BedGeometry;
    use crate::{BuildError, BuiltFeed, FeedContext};
    use std::sync::{Arc, Mutex};
    use vibrodyn_dem::{LammpsGranular, ParticleBedFeed, WallFrame};
    use vibrodyn_feed::{CoordinateKind, FeedModel, FeedPower, HostLoad, HostState};
    use vibrodyn_lammps::{BedParticle, LammpsBed, LammpsBedConfig};

    /// The feed as a LAMMPS bed.
    pub(super) fn build(
        c: &FeedContext<'_>,
        g: &BedGeometry,
        settled: &ParticleBedFeed,
        law: LammpsGranular,
    ) -> Result<BuiltFeed, BuildError> {
        let cp = settled.settled();
        let p = &cp.particles;
        let particles: Vec<BedParticle> = (0..p.len())
            .map(|k| {
                let r = p.radius_m[k];
                BedParticle {
                    radius_m: r,
                    density_kg_per_m3: p.mass_kg[k]
                        / (4.0 / 3.0 * std::f64::consts::PI * r * r * r),
                    // Host frame for now; placed on the host at the first evaluation.
                    position_m: [cp.q[3 * k], cp.q[3 * k + 1]],
                    velocity_m_s: [cp.v[3 * k], cp.v[3 * k + 1]],
                    angular_velocity_rad_s: cp.v[3 * k + 2],
                }
            })
            .collect();
        Ok(BuiltFeed::Model(Box::new(LammpsBedFeed {
            name: c.feed.name.clone(),
            law,
            time_step_s: settled.config().time_step_s,
            skin_m: settled.config().skin_m,
            gravity_m_per_s2: c.gravity_m_per_s2,
            surface_extent_m: g.surface_extent_m,
            surface_y_m: g.surface_y_m,
            particles,
            mass_kg: p.total_mass_kg(),
            run: None,
            failed: false,
        })))
    }

    /// A bed running in LAMMPS: the instance, the floor's last pose and time, the held load.
    #[derive(Debug)]
    struct Running {
        bed: LammpsBed,
        last_t: f64,
        last_floor: WallFrame,
        load: HostLoad,
        error: Option<String>,
    }

    /// The feed: the settled bed (host frame) until it is placed, then the running LAMMPS bed,
    /// shared by the copies made after placement (a measuring copy follows the same bed; a
    /// copy made before placement gets its own instance).
    #[derive(Debug, Clone)]
    struct LammpsBedFeed {
        name: String,
        law: LammpsGranular,
        time_step_s: f64,
        skin_m: f64,
        gravity_m_per_s2: [f64; 2],
        surface_extent_m: [f64; 2],
        surface_y_m: f64,
        particles: Vec<BedParticle>,
        mass_kg: f64,
        run: Option<Arc<Mutex<Running>>>,
        /// LAMMPS refused the bed (the message was printed): every load is NaN.
        failed: bool,
    }

    impl LammpsBedFeed {
        /// The floor (the surface line of the host, normal up in the host frame) as a wall
        /// frame: origin on the surface below the host's centre of mass.
        fn floor(&self, host: &HostState) -> WallFrame {
            let (p, v) = host.point([0.0, self.surface_y_m]);
            WallFrame {
                origin_m: p,
                angle_rad: host.angle_rad,
                velocity_m_s: v,
                angular_velocity_rad_s: host.angular_velocity_rad_s,
            }
        }

        /// The floor's load as the host's: force, and torque about the host's centre of mass.
        fn host_load(host: &HostState, floor: &WallFrame, f: [f64; 2], m_floor: f64) -> HostLoad {
            let arm = [
                floor.origin_m[0] - host.position_m[0],
                floor.origin_m[1] - host.position_m[1],
            ];
            HostLoad {
                force_n: f,
                torque_n_m: m_floor + arm[0] * f[1] - arm[1] * f[0],
            }
        }

        /// Start LAMMPS with the settled bed on the host at `host` (time `t`).
        fn place(&mut self, t: f64, host: &HostState) {
            let (s, c) = host.angle_rad.sin_cos();
            let placed: Vec<BedParticle> = self
                .particles
                .iter()
                .map(|b| {
                    let (p, pv) = host.point(b.position_m);
                    let [vx, vy] = b.velocity_m_s;
                    BedParticle {
                        position_m: p,
                        velocity_m_s: [pv[0] + c * vx - s * vy, pv[1] + s * vx + c * vy],
                        angular_velocity_rad_s: b.angular_velocity_rad_s
                            + host.angular_velocity_rad_s,
                        ..*b
                    }
                })
                .collect();
            let y_lo = placed.iter().map(|b| b.position_m[1] - b.radius_m).fold(f64::MAX, f64::min);
            let y_hi = placed.iter().map(|b| b.position_m[1] + b.radius_m).fold(f64::MIN, f64::max);
            let height = (y_hi - y_lo).max(0.1);
            let config = LammpsBedConfig {
                law: self.law,
                time_step_s: self.time_step_s,
                skin_m: self.skin_m,
                gravity_m_per_s2: self.gravity_m_per_s2,
                x_min_m: host.position_m[0] + self.surface_extent_m[0],
                period_x_m: self.surface_extent_m[1] - self.surface_extent_m[0],
                y_min_m: y_lo - 2.0 * height,
                y_max_m: y_hi + 20.0 * height,
            };
            let floor = self.floor(host);
            // Under mpirun, MPI must be finalised when the process ends.
            vibrodyn_lammps::finalize_mpi_at_exit();
            let running = match LammpsBed::new(config, &placed, &floor) {
                Ok(bed) => Running {
                    bed,
                    last_t: t,
                    last_floor: floor,
                    load: HostLoad::default(),
                    error: None,
                },
                Err(e) => {
                    // No bed: every load is NaN, which the integrator reports as a divergence;
                    // this says why.
                    eprintln!("error: feed `{}`: the LAMMPS bed cannot start: {e}", self.name);
                    self.failed = true;
                    return;
                }
            };
            self.run = Some(Arc::new(Mutex::new(running)));
        }
    }

    impl FeedModel for LammpsBedFeed {
        fn name(&self) -> &str {
            &self.name
        }

        fn dof(&self) -> usize {
            0
        }

        fn coordinate_name(&self, i: usize) -> String {
            format!("{}.none{i}", self.name)
        }

        fn coordinate_kind(&self, _i: usize) -> CoordinateKind {
            CoordinateKind::Translation
        }

        fn clone_box(&self) -> Box<dyn FeedModel> {
            Box::new(self.clone())
        }

        /// Its bed steps in LAMMPS between the machine's steps.
        fn keeps_history(&self) -> bool {
            true
        }

        fn initial_state(
            &self,
            _host: &HostState,
            _gravity_m_per_s2: [f64; 2],
        ) -> (Vec<f64>, Vec<f64>) {
            (Vec::new(), Vec::new())
        }

        fn evaluate(
            &mut self,
            t: f64,
            host: &HostState,
            _gravity_m_per_s2: [f64; 2],
            _q: &[f64],
            _v: &[f64],
            _a: &mut [f64],
        ) -> HostLoad {
            if self.run.is_none() && !self.failed {
                self.place(t, host);
            }
            match &self.run {
                Some(run) => {
                    let r = run.lock().unwrap_or_else(|e| e.into_inner());
                    if r.error.is_some() {
                        HostLoad {
                            force_n: [f64::NAN; 2],
                            torque_n_m: f64::NAN,
                        }
                    } else {
                        r.load
                    }
                }
                None => HostLoad {
                    force_n: [f64::NAN; 2],
                    torque_n_m: f64::NAN,
                },
            }
        }

        /// LAMMPS keeps no contact energy for us: both powers are zero (the bed's dissipation
        /// is not in the machine's power balance).
        fn power(&mut self, _host: &HostState, _q: &[f64], _v: &[f64]) -> FeedPower {
            FeedPower {
                contact_w: 0.0,
                friction_w: 0.0,
            }
        }

        fn accept_step(&mut self, t: f64, host: &HostState, _q: &[f64], _v: &[f64]) {
            if self.failed {
                return;
            }
            if self.run.is_none() {
                self.place(t, host);
                return;
            }
            let floor_now = self.floor(host);
            let Some(run) = &self.run else { return };
            let mut r = run.lock().unwrap_or_else(|e| e.into_inner());
            if r.error.is_some() {
                return;
            }
            // A copy that shares the bed (the meter's) finds it advanced already.
            let dt = self.time_step_s;
            if t - r.bed.time_s() < 0.5 * dt {
                return;
            }
            // The floor moves linearly from its last pose to the host's present one.
            let span = t - r.last_t;
            let last = r.last_floor;
            let moving = WallFrame {
                origin_m: last.origin_m,
                angle_rad: last.angle_rad,
                velocity_m_s: [
                    (floor_now.origin_m[0] - last.origin_m[0]) / span,
                    (floor_now.origin_m[1] - last.origin_m[1]) / span,
                ],
                angular_velocity_rad_s: (floor_now.angle_rad - last.angle_rad) / span,
            };
            // Pose at the bed's present time (it may lag the last accepted time by < dt).
            let lag = r.bed.time_s() - r.last_t;
            let start = WallFrame {
                origin_m: [
                    last.origin_m[0] + moving.velocity_m_s[0] * lag,
                    last.origin_m[1] + moving.velocity_m_s[1] * lag,
                ],
                angle_rad: last.angle_rad + moving.angular_velocity_rad_s * lag,
                ..moving
            };
            match r.bed.advance(t, &start) {
                Ok(interval) => {
                    let f = interval.mean.force_n;
                    r.load = Self::host_load(host, &floor_now, f, interval.mean.torque_n_m);
                }
                Err(e) => {
                    eprintln!("error: feed `{}`: LAMMPS at t = {t} s: {e}", self.name);
                    r.error = Some(e.to_string());
                }
            }
            r.last_t = t;
            r.last_floor = floor_now;
        }

        fn energy(&self, gravity_m_per_s2: [f64; 2], _q: &[f64], _v: &[f64]) -> f64 {
            let Some(run) = &self.run else { return 0.0 };
            let r = run.lock().unwrap_or_else(|e| e.into_inner());
            let (kt, kr) = r.bed.kinetic_energy_j().unwrap_or((f64::NAN, f64::NAN));
            let c = r.bed.centre_of_mass_m().unwrap_or([f64::NAN; 2]);
            kt + kr - self.mass_kg * (gravity_m_per_s2[0] * c[0] + gravity_m_per_s2[1] * c[1])
        }

        fn mass_kg(&self) -> f64 {
            self.mass_kg
        }

        /// LAMMPS's centre of mass (unwrapped x, so it follows the transported material).
        fn centre_of_mass(&self, _q: &[f64]) -> Option<[f64; 2]> {
            let run = self.run.as_ref()?;
            let r = run.lock().unwrap_or_else(|e| e.into_inner());
            r.bed.centre_of_mass_m().ok()
        }
    }
}

#[cfg(not(feature = "lammps"))]
mod enabled {
    use super::BedGeometry;
    use crate::{BuildError, BuiltFeed, FeedContext};
    use vibrodyn_dem::{LammpsGranular, ParticleBedFeed};

    /// This build has no LAMMPS: an error that says how to build with it.
    pub(super) fn build(
        c: &FeedContext<'_>,
        _g: &BedGeometry,
        _settled: &ParticleBedFeed,
        _law: LammpsGranular,
    ) -> Result<BuiltFeed, BuildError> {
        Err(c.rules.fail(
            "model",
            "this build has no LAMMPS: install Debian's liblammps-dev and build with the cargo \
             feature `lammps` (e.g. `cargo run --release --features vibrodyn-cli/lammps -p vibrodyn-cli`)",
        ))
    }
}
