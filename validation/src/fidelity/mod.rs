//! Feed-model fidelity: the paper's feeder (`examples/feeder_frahm.toml`) at 800 kg and K = 1.4
//! and 2.2 with no feed, the feed as added mass, the layered columns, a DEM bed of discs
//! (`examples/feeder_frahm_particle_bed.toml`), a rapier2d bed and a DEM bed of hexagons
//! (`examples/feeder_frahm_polygon_bed.toml`): foundation force against the excitation
//! frequency, the frequency of minimum force beside eq. (11), transport velocity and cost.

mod cost;
mod every_point;
mod figures;
mod minima;
mod scheme_check;

use crate::progress::Progress;
use crate::report::{write_csv, StudyResult};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;
use vibrodyn_analysis::{frahm_estimates, run_point, Settings, SteadyState, SteadyStateOptions};
use vibrodyn_build::{CompiledMachine, Inputs, Registry};
use vibrodyn_description::{FeedDescription, MachineDescription};

/// Feed mass, kg.
pub(super) const MASS_KG: f64 = 800.0;
/// Throw coefficients.
pub(super) const THROWS: [f64; 2] = [1.4, 2.2];
/// Supply speeds, rad/s: 7 points over 100..108.
pub(super) const SUPPLY: [f64; 7] = [100.0, 101.5, 103.0, 104.0, 105.0, 106.5, 108.0];
/// The point whose cost is measured alone (no other run in parallel).
pub(super) const COST_POINT: (f64, f64) = (1.4, 104.0);
/// Longest simulated time of a DEM point, s (the bed's windows scatter by more than the
/// engine's tolerance; see the report).
const DEM_MAX_S: f64 = 8.0;
/// The DEM beds' scheme: one evaluation of the bed per step (the step is the beds'
/// `time_step_s`, the step of their tangential history).
const DEM_SCHEME: &str = "velocity_verlet:step_s=2.5e-5";

/// One feed model of the comparison.
pub(super) struct Variant {
    name: &'static str,
    machine: MachineDescription,
    origin: String,
    options: SteadyStateOptions,
}

#[derive(Debug)]
pub(super) struct Point {
    variant: usize,
    throw: f64,
    supply: f64,
    result: Result<(SteadyState, f64), String>,
}

fn variants(examples: &Path) -> StudyResult<Vec<Variant>> {
    let columns = MachineDescription::from_path(examples.join("feeder_frahm.toml"))?;
    let bed = MachineDescription::from_path(examples.join("feeder_frahm_particle_bed.toml"))?;
    let mut none = columns.clone();
    none.feeds.clear();
    let mut added = columns.clone();
    added.feeds = vec![FeedDescription {
        model: "added_mass".into(),
        name: "feed".into(),
        host: "trough".into(),
        mass_kg: MASS_KG,
        parameters: toml::Table::new(),
    }];
    // Plain settling: a particle bed's run is capped at DEM_MAX_S, shorter than the settling
    // damper's longest use, and every model is settled alike (docs/fidelity.md).
    let default = SteadyStateOptions {
        damp_slow_modes: false,
        ..SteadyStateOptions::default()
    };
    // The rapier bed steps its own world; the machine around it keeps RK4.
    let rapier = SteadyStateOptions {
        max_s: DEM_MAX_S,
        ..default.clone()
    };
    let dem = SteadyStateOptions {
        scheme: DEM_SCHEME.into(),
        ..rapier.clone()
    };
    let mut out = vec![
        Variant {
            name: "no feed",
            origin: format!("{} variant", "no feed"),
            machine: none,
            options: default.clone(),
        },
        Variant {
            name: "added mass",
            origin: format!("{} variant", "added mass"),
            machine: added,
            options: default.clone(),
        },
        Variant {
            name: "columns",
            origin: format!("{} variant", "columns"),
            machine: columns,
            options: default,
        },
        Variant {
            name: "DEM bed",
            origin: format!("{} variant", "DEM bed"),
            machine: bed,
            options: dem.clone(),
        },
    ];
    if cfg!(feature = "rapier") {
        out.push(Variant {
            name: "rapier bed",
            origin: "rapier bed variant".into(),
            machine: MachineDescription::from_path(examples.join("feeder_frahm_rapier_bed.toml"))?,
            options: rapier,
        });
    }
    out.push(Variant {
        name: "polygon bed",
        origin: "polygon bed variant".into(),
        machine: MachineDescription::from_path(examples.join("feeder_frahm_polygon_bed.toml"))?,
        options: dem,
    });
    Ok(out)
}

/// The variant compiled with its feed at the study's mass (a particle bed is filled and settled
/// here, once: the bed builder caches it for every run below).
fn compiled_at_mass(v: &Variant) -> StudyResult<CompiledMachine> {
    let inputs = Inputs {
        feed_mass_kg: Some(MASS_KG),
        eccentricity_m: None,
    };
    Ok(CompiledMachine::compile_with(
        &v.machine,
        &v.origin,
        Registry::standard(),
        &inputs,
    )?)
}

fn settings(variant: &Variant, throw: f64, supply: f64) -> Settings {
    Settings {
        synchronous_speed_rad_s: Some(supply),
        feed_mass_kg: (!variant.machine.feeds.is_empty()).then_some(MASS_KG),
        throw: Some(throw),
        eccentricity_m: None,
        // Every model at the same excitation: the linear rule's eccentricity (the feed as added
        // mass, the same for every model of 800 kg), so the models' responses are compared
        // under one input; the K each reaches is reported.
        throw_linear: true,
        ..Default::default()
    }
}

/// Runs the study; returns a one-line summary.
pub fn run(examples: &Path, out: &Path) -> StudyResult<String> {
    let vs = variants(examples)?;
    // Fill and settle each particle bed once (cached in memory for every run below).
    let settle_bed = |name: &str| -> StudyResult<(f64, usize, f64)> {
        let v = vs
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| format!("no variant `{name}`"))?;
        let start = Instant::now();
        let settled = compiled_at_mass(v)?;
        let feed = settled.feeds().next().map(|f| f.1);
        let particles = feed.map(|f| f.dof() / 3).unwrap_or(0);
        let mass = feed.map(|f| f.mass_kg()).unwrap_or(0.0);
        Ok((start.elapsed().as_secs_f64(), particles, mass))
    };
    eprintln!("[fidelity] settling the particle beds (once, then cached)");
    let (settle_s, particles, bed_mass) = settle_bed("DEM bed")?;
    let (polygon_settle_s, polygons, polygon_mass) = settle_bed("polygon bed")?;
    // The rapier bed, likewise settled once (cached in memory).
    let rapier_note = match vs.iter().find(|v| v.name == "rapier bed") {
        Some(v) => {
            let start = Instant::now();
            let m = compiled_at_mass(v)?;
            let mass = m.feeds().next().map(|f| f.1.mass_kg()).unwrap_or(0.0);
            format!(
                " The rapier bed (`examples/feeder_frahm_rapier_bed.toml`: the DEM bed's \
                 particles, {mass:.1} kg, as rigid balls in rapier2d, restitution 0.13, friction \
                 0.4, rapier stepping every 1e-4 s of machine time) was settled once in {:.1} s.",
                start.elapsed().as_secs_f64()
            )
        }
        None => " The rapier bed is left out: this build has no cargo feature `rapier`.".into(),
    };

    let grid: Vec<(usize, f64, f64)> = (0..vs.len())
        .flat_map(|v| {
            THROWS
                .iter()
                .flat_map(move |&k| SUPPLY.iter().map(move |&w| (v, k, w)))
        })
        .collect();
    let sweep_start = Instant::now();
    let progress = Progress::new("fidelity sweep", grid.len());
    let points: Vec<Point> = grid
        .par_iter()
        .map(|&(v, throw, supply)| {
            let t = Instant::now();
            let r = run_point(
                &vs[v].machine,
                &vs[v].origin,
                &settings(&vs[v], throw, supply),
                &vs[v].options,
            );
            progress.tick();
            Point {
                variant: v,
                throw,
                supply,
                result: r
                    .map(|r| (r, t.elapsed().as_secs_f64()))
                    .map_err(|e| e.to_string()),
            }
        })
        .collect();
    let sweep_s = sweep_start.elapsed().as_secs_f64();

    // Cost: each model's point at COST_POINT alone (nothing else running in this process).
    let progress = Progress::new("fidelity cost, one point per model alone", vs.len());
    let mut costs = Vec::new();
    for v in &vs {
        let t = Instant::now();
        let r = run_point(
            &v.machine,
            &v.origin,
            &settings(v, COST_POINT.0, COST_POINT.1),
            &v.options,
        )?;
        let wall = t.elapsed().as_secs_f64();
        costs.push((wall, r.simulated_s));
        progress.tick();
    }
    // The DEM beds run again by RK4 at the checked supply.
    let beds: Vec<usize> = (0..vs.len())
        .filter(|&v| vs[v].options.scheme == DEM_SCHEME)
        .collect();
    let checks = scheme_check::run(&vs, &beds)?;

    let est = frahm_estimates(
        &CompiledMachine::compile(&vs[2].machine, &vs[2].origin)?,
        Some(MASS_KG),
    )?;
    let est0 = frahm_estimates(
        &CompiledMachine::compile(&vs[0].machine, &vs[0].origin)?,
        None,
    )?;
    let mut md = String::new();
    let _ = writeln!(md, "# Feed-model fidelity\n");
    let _ = writeln!(
        md,
        "Generated by `cargo run --release -p vibrodyn-validation -- fidelity`. The feeder of \
         `examples/feeder_frahm.toml` (the paper's Fig. 5 machine) at {MASS_KG} kg of feed and \
         K = 1.4 and 2.2 (eccentricity scaled so that the linear response with the feed as \
         added mass has that K at the supply speed), supply speeds {SUPPLY:?} rad/s, six feed \
         models: none (the trough alone; its K target uses the machine without feed), added \
         mass (a body on a prismatic joint along the surface, eq. 11's model), the paper's \
         layered columns (5 x 4 layers), a DEM bed (`examples/feeder_frahm_particle_bed.toml`: \
         {particles} discs, {bed_mass:.1} kg, radii 3.0-3.5 cm, 0.5 m thick, 2500 kg/m^3, \
         periodic 4 m trough, the columns' contact laws plus a Cundall-Strack spring), a rapier2d \
         bed (below) and a DEM bed of convex polygons (`examples/feeder_frahm_polygon_bed.toml`: \
         {polygons} regular hexagons, {polygon_mass:.1} kg, circumradii 3.0-3.5 cm, the same \
         trough, the area-potential law with k_a = 3e10 N/m^3, restitution 0.13, friction 0.4; \
         settled once in {polygon_settle_s:.1} s). Steady \
         states by the engine of docs/steady-state.md, RK4 at 2.5e-5 s, the two DEM beds \
         `{DEM_SCHEME}` (one evaluation of the bed per step; checked against RK4 below); the \
         particle-bed points stop at {DEM_MAX_S} s of simulated time if their windows do not \
         agree within 2e-3.\n"
    );
    let _ = writeln!(
        md,
        "Eq. (11) at {MASS_KG} kg: {:.3} rad/s; eq. (13) (no feed): {:.3} rad/s. The DEM bed was \
         filled and settled once in {settle_s:.1} s of wall time and reused by every DEM point.\
         {rapier_note} The sweep ({} points, 2 rayon threads) took {sweep_s:.0} s.\n",
        est.eq11_rad_s,
        est0.eq13_rad_s,
        grid.len()
    );
    let (minima_md, csv_cols) = minima::minima(&vs, &points, &est);
    md.push_str(&minima_md);
    md.push_str(&every_point::every_point(&vs, &points));
    md.push_str(&cost::cost(&vs, &costs));
    md.push_str(&scheme_check::section(&vs, &points, &beds, &checks, &costs));
    md.push_str(&figures::figures(&vs, &points, &est, out)?);
    write_csv(
        &out.join("fidelity.csv"),
        &[
            "model_index".into(),
            "throw_target".into(),
            "omega_rad_s".into(),
            "foundation_force_N".into(),
            "throw".into(),
            "transport_velocity_m_s".into(),
            "simulated_s".into(),
            "converged".into(),
            "windows".into(),
        ],
        &csv_cols,
    )?;
    let _ = writeln!(
        md,
        "Data: `fidelity.csv` (model_index: {}).",
        vs.iter()
            .enumerate()
            .map(|(i, v)| format!("{i} = {}", v.name))
            .collect::<Vec<_>>()
            .join(", ")
    );
    std::fs::write(out.join("fidelity.md"), md)?;
    Ok(format!(
        "fidelity: {} points in {sweep_s:.0} s, written fidelity.md",
        grid.len()
    ))
}
