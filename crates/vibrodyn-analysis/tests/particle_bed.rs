//! A short steady state of the feeder with a tiny DEM bed (`[[feed]] model = "particle_bed"`):
//! measured, its power balance closed, and the bed stepped with whatever step the integrator
//! takes. The bed's rules are tested in `vibrodyn-build` (`tests/particle_bed_rules.rs`).

use std::path::PathBuf;
use vibrodyn_analysis::{run_point, Settings, SteadyStateOptions};
use vibrodyn_description::{parse_value, MachineDescription};

/// The feeder of `examples/feeder_frahm_particle_bed.toml` with 20 kg in 0.6 m between end
/// walls (about 30 discs).
fn feeder_with_tiny_bed() -> MachineDescription {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut m = MachineDescription::from_path(root.join("feeder_frahm_particle_bed.toml")).unwrap();
    for (path, value) in [
        ("feed.feed.mass_kg", "20.0"),
        ("feed.feed.surface_extent_m", "[-0.3, 0.3]"),
        ("feed.feed.ends", "{ kind = \"walls\", height_m = 0.3 }"),
    ] {
        m.set(path, parse_value(value), "test").unwrap();
    }
    m
}

fn short() -> SteadyStateOptions {
    SteadyStateOptions {
        periods_per_window: 3,
        settle_min_s: 0.0,
        max_s: 0.4,
        // The balance checked is the machine's own: the settling damper (which these short runs
        // never leave) does work outside it.
        damp_slow_modes: false,
        ..Default::default()
    }
}

/// The bed advances its tangential springs by the step the integrator takes, whatever its own
/// `time_step_s` (the settling step): a run at another fixed step and one with an adaptive
/// scheme both go through.
#[test]
fn the_bed_takes_the_integrators_step() {
    let m = feeder_with_tiny_bed();
    for scheme in ["rk4:step_s=2e-5", "dopri5:rtol=1e-5,atol=1e-8"] {
        let options = SteadyStateOptions {
            scheme: scheme.into(),
            max_s: 0.2,
            ..short()
        };
        let r = run_point(&m, "test", &Settings::default(), &options).unwrap();
        assert!(
            r.foundation_force_n.is_finite() && r.foundation_force_n > 0.0,
            "{scheme}: {r:?}"
        );
    }
}

#[test]
fn a_tiny_bed_runs_to_a_steady_state_measurement() {
    let m = feeder_with_tiny_bed();
    let settings = Settings {
        synchronous_speed_rad_s: Some(104.0),
        throw: Some(2.2),
        ..Default::default()
    };
    let r = run_point(&m, "test", &settings, &short()).unwrap();
    assert!(r.windows >= 2, "{r:?}");
    assert!(r.foundation_force_n.is_finite() && r.foundation_force_n > 0.0);
    // The linear start aims at K = 2.2 with the feed as added mass; 20 kg on a 1.2 t trough
    // barely changes it.
    assert!((r.throw - 2.2).abs() < 0.15, "K = {}", r.throw);
    // At K = 2.2 the bed is thrown: impacts are counted and the power into the contacts and
    // friction is positive.
    assert!(r.impacts > 0, "{r:?}");
    assert!(
        r.power.contacts_w > 0.0 && r.power.friction_w > 0.0,
        "{:?}",
        r.power
    );
    // The window's power balance closes: motors = dampers + contacts + friction + dE/dt
    // (measured: residual -0.03 W of 330 W, 1e-4; the window is still a transient, dE/dt is
    // -155 W).
    let p = r.power;
    let residual = p.motors_w - p.dampers_w - p.contacts_w - p.friction_w - p.energy_rate_w;
    assert!(
        residual.abs() < 1e-3 * p.motors_w,
        "{p:?}: residual {residual}"
    );
    let v = r
        .transport_velocity_m_s
        .expect("a bed has a centre of mass");
    // Between end walls the bed only shifts towards the downstream wall (the run is far too
    // short for a steady pile); its mean speed cannot exceed the trough's peak speed.
    let peak = r.trough_amplitude_along_m * r.omega_rad_s;
    assert!(
        v.is_finite() && v.abs() < peak,
        "bed centre {v} m/s, trough {peak} m/s"
    );
}

/// The rows of a history written by a writer that takes the run's bed history over before each
/// commit (`steady_state_watched`) and by one that commits its own copy every step
/// (`steady_state_observed` with a closure), and the two runs' forces.
fn histories(scheme: &str) -> (Vec<String>, Vec<String>, f64, f64) {
    use vibrodyn_analysis::{steady_state_observed, steady_state_watched, HistoryWriter};
    let m = feeder_with_tiny_bed();
    let machine = vibrodyn_build::CompiledMachine::compile(&m, "test").unwrap();
    let options = SteadyStateOptions {
        scheme: scheme.into(),
        max_s: 0.2,
        ..short()
    };
    let mut following = HistoryWriter::new(&machine, 7, Vec::new()).unwrap();
    let a = steady_state_watched(&machine, &options, &mut following).unwrap();
    let mut committing = HistoryWriter::new(&machine, 7, Vec::new()).unwrap();
    let b = steady_state_observed(&machine, &options, &mut |t, q, v| {
        committing.observe(t, q, v)
    })
    .unwrap();
    let lines = |w: HistoryWriter<'_, Vec<u8>>| {
        let (bytes, _) = w.finish().unwrap();
        String::from_utf8(bytes)
            .unwrap()
            .lines()
            .map(String::from)
            .collect::<Vec<_>>()
    };
    let (rows_a, rows_b) = (lines(following), lines(committing));
    (rows_a, rows_b, a.foundation_force_n, b.foundation_force_n)
}

/// The largest relative difference of the bed's load columns between the rows `a` and `b`;
/// panics if any other column differs.
fn load_difference(a: &[String], b: &[String]) -> f64 {
    assert!(
        a.len() > 100 && a.len() == b.len(),
        "{} and {} rows",
        a.len(),
        b.len()
    );
    let header: Vec<&str> = a[0].split(',').collect();
    let mut largest = 0.0_f64;
    for (x, y) in a.iter().zip(b).skip(1) {
        for ((name, u), v) in header.iter().zip(x.split(',')).zip(y.split(',')) {
            if u != v {
                assert!(name.starts_with("feed.load_"), "{name}: {u} vs {v}");
                let (u, v): (f64, f64) = (u.parse().unwrap(), v.parse().unwrap());
                largest = largest.max((u - v).abs() / u.abs().max(v.abs()));
            }
        }
    }
    largest
}

/// Under RK4 the run commits its bed's history from an evaluation at the accepted state, as a
/// committing copy does: the two writers' rows agree, the bed's load to rounding (the copies sum
/// the wall contacts in their own neighbour order) and every other column to the byte. Under
/// velocity Verlet the run commits the history of its last evaluation (the accepted positions
/// with the predicted velocities): the following writer measures that history, the committing
/// one a history of its own, and the bed's load on the trough (its tangential wall springs) tells
/// them apart. Either way the run is the same run.
#[test]
fn a_following_history_writer_measures_the_runs_own_bed_history() {
    let (a, b, fa, fb) = histories("rk4:step_s=2.5e-5");
    assert_eq!(fa.to_bits(), fb.to_bits());
    let rounding = load_difference(&a, &b);
    assert!(rounding < 1e-10, "{rounding:e}");
    let (a, b, fa, fb) = histories("velocity_verlet:step_s=2.5e-5");
    assert_eq!(fa.to_bits(), fb.to_bits());
    let apart = load_difference(&a, &b);
    assert!(apart > 1e-6, "{apart:e}");
}
