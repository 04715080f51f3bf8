//! `dem-snapshots`: PNG pictures of a DEM bed on a trough vibrating along a line at an angle
//! (a vibratory conveyor), over whole periods, with the bed coupled to the trough through
//! `vibrodyn-feed`'s `FedMachine`.
//!
//! ```sh
//! cargo run --release -p vibrodyn-dem --bin dem-snapshots -- --out snapshots
//! ```

use std::ops::ControlFlow;
use std::path::PathBuf;

use clap::Parser;
use vibrodyn_dem::{
    write_snapshot, ContactModel, LammpsGranular, MassModel, ParticleBedFeed, ParticleBedSpec,
    RadiusDistribution, SnapshotView, Trough, TroughEnds, WallFrame,
};
use vibrodyn_feed::{FedMachine, FeedModel};
use vibrodyn_integrate::{integrate, Scheme, State};
use vibrodyn_mbs::{BodySpec, JointSpec, ModelBuilder, TimeFunction};

const G: f64 = 9.81;

#[derive(Parser, Debug)]
#[command(about = "PNG snapshots of a DEM bed on a vibrating trough")]
struct Args {
    /// Output folder (created).
    #[arg(long)]
    out: PathBuf,
    /// Feed mass [kg] (10 mm spheres, density 1600 kg/m^3).
    #[arg(long, default_value_t = 0.25)]
    feed_mass_kg: f64,
    /// Trough length [m] (periodic along it).
    #[arg(long, default_value_t = 0.3)]
    length_m: f64,
    /// Throw number K = A w^2 sin(beta) / g.
    #[arg(long, default_value_t = 2.0)]
    throw: f64,
    /// Vibration angle beta from the trough [deg].
    #[arg(long, default_value_t = 30.0)]
    angle_deg: f64,
    /// Angular frequency [rad/s].
    #[arg(long, default_value_t = 106.0)]
    omega_rad_s: f64,
    /// Periods to run (snapshots are taken over the last one).
    #[arg(long, default_value_t = 2)]
    periods: u32,
    /// Snapshots per period.
    #[arg(long, default_value_t = 8)]
    frames: u32,
    /// Image width [px].
    #[arg(long, default_value_t = 1200)]
    width_px: u32,
    /// Seed of the fill.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

fn main() {
    if let Err(e) = run() {
        eprintln!("dem-snapshots: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let args = Args::parse();
    let positive = |name: &str, x: f64| {
        if x.is_finite() && x > 0.0 {
            Ok(())
        } else {
            Err(format!("--{name} must be finite and > 0, got {x}"))
        }
    };
    positive("throw", args.throw)?;
    positive("omega-rad-s", args.omega_rad_s)?;
    positive("length-m", args.length_m)?;
    if !(args.angle_deg > 0.0 && args.angle_deg <= 90.0) {
        return Err(format!(
            "--angle-deg must be in (0, 90], got {}",
            args.angle_deg
        ));
    }
    if args.periods == 0 || args.frames == 0 {
        return Err("--periods and --frames must be >= 1".into());
    }
    std::fs::create_dir_all(&args.out).map_err(|e| format!("{}: {e}", args.out.display()))?;
    let trough = Trough {
        x_min_m: -0.5 * args.length_m,
        x_max_m: 0.5 * args.length_m,
        surface_y_m: 0.0,
        ends: TroughEnds::Periodic,
    };
    let spec = ParticleBedSpec::new(
        trough,
        args.feed_mass_kg,
        RadiusDistribution::Uniform {
            min_m: 0.0045,
            max_m: 0.0055,
            seed: args.seed,
        },
        MassModel::Sphere {
            density_kg_m3: 1600.0,
        },
        ContactModel::Lammps(LammpsGranular::peer_workload()),
    );
    eprintln!("filling and settling {} kg ...", args.feed_mass_kg);
    let feed = ParticleBedFeed::fill("bed", &spec, args.seed).map_err(|e| e.to_string())?;
    let radii = feed.particles().radius_m.clone();
    let walls = feed.config().walls.clone();
    let bed_height = feed
        .settled_positions()
        .chunks_exact(3)
        .zip(&radii)
        .map(|(p, r)| p[1] + r)
        .fold(0.0, f64::max);
    let beta = args.angle_deg.to_radians();
    let dir = [beta.cos(), beta.sin()];
    let w = args.omega_rad_s;
    let amplitude = args.throw * G / (w * w * dir[1]);
    let model = ModelBuilder::new()
        .gravity([0.0, -G])
        .body(
            BodySpec::new(
                "trough",
                10.0,
                JointSpec::prismatic_prescribed(
                    "ground",
                    dir,
                    TimeFunction::Harmonic {
                        offset: 0.0,
                        amplitude,
                        omega: w,
                        phase: 0.0,
                    },
                ),
            )
            .inertia(1.0),
        )
        .compile()
        .map_err(|e| e.to_string())?;
    let dt = feed.history_step_s();
    let n = feed.dof() / 3;
    let mut system = FedMachine::new(&model).with_feed("trough", Box::new(feed))?;
    let (q0, v0) = system.initial_state(&[], &[]);
    let period = 2.0 * std::f64::consts::PI / w;
    let t_end = args.periods as f64 * period;
    let scheme: Scheme = format!("velocity_verlet:step_s={dt:e}")
        .parse()
        .map_err(|e| format!("{e}"))?;
    let mut state = State::new(q0, v0);
    let steps_per_frame = ((period / args.frames as f64) / dt).round().max(1.0) as u64;
    let first = ((t_end - period) / dt).round() as u64;
    let view = SnapshotView {
        x_min_m: trough.x_min_m - 2.0 * amplitude,
        x_max_m: trough.x_max_m + 2.0 * amplitude,
        y_min_m: -2.0 * amplitude - 0.01,
        width_px: args.width_px,
    };
    let y_max = 1.5 * bed_height + 0.02;
    let mut step: u64 = 0;
    let mut written = 0;
    let mut failure: Option<String> = None;
    eprintln!(
        "{n} particles, K = {}, A = {:.3} mm at {} deg, {} periods of {:.4} s ...",
        args.throw,
        amplitude * 1e3,
        args.angle_deg,
        args.periods,
        period
    );
    integrate(
        &mut system,
        &scheme,
        0.0,
        t_end,
        &mut state,
        &mut |t: f64, q: &[f64], _v: &[f64]| {
            let take = step >= first && (step - first).is_multiple_of(steps_per_frame);
            step += 1;
            if !take || written >= args.frames {
                return ControlFlow::Continue(());
            }
            let s = amplitude * (w * t).sin();
            let frame = WallFrame {
                origin_m: [s * dir[0], s * dir[1]],
                ..WallFrame::default()
            };
            let phase = (w * t).rem_euclid(2.0 * std::f64::consts::PI).to_degrees();
            let path = args.out.join(format!("bed_{written:03}.png"));
            let title = format!(
                "{n} spheres, K = {}, beta = {} deg, t = {t:.4} s, phase {phase:.0} deg",
                args.throw, args.angle_deg
            );
            let wrap = Some((trough.x_min_m + frame.origin_m[0], args.length_m));
            match write_snapshot(&path, &view, y_max, q, &radii, &walls, &frame, wrap, &title) {
                Ok(()) => {
                    written += 1;
                    ControlFlow::Continue(())
                }
                Err(e) => {
                    failure = Some(e.to_string());
                    ControlFlow::Break(())
                }
            }
        },
    )
    .map_err(|e| e.to_string())?;
    if let Some(e) = failure {
        return Err(e);
    }
    if let Some(e) = &system.last_error {
        return Err(e.to_string());
    }
    println!("{written} snapshots written to {}", args.out.display());
    Ok(())
}
