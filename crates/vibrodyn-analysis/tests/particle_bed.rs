//! `[[feed]] model = "particle_bed"`: the description's rules (each bad value names its key),
//! the feeds built from it (settled once, cached by parameters, checkpoint files keyed), the
//! engine's check of the integrator step against the bed's history step, and a short steady
//! state of the feeder with a tiny bed.

use std::path::PathBuf;
use vibrodyn_analysis::{build_feeds, run_point, Settings, SteadyStateOptions};
use vibrodyn_description::{DescriptionError, FeedDescription, MachineDescription};

const BED: &str = r#"
[machine]
name = "bed_on_a_table"
gravity_m_per_s2 = [0.0, -9.81]

[[body]]
name = "trough"
mass_kg = 100.0
inertia_kg_m2 = 10.0
joint = { kind = "free", parent = "ground" }

[[feed]]
model = "particle_bed"
name = "bed"
host = "trough"
mass_kg = 1.0
surface_extent_m = [-0.1, 0.1]
surface_y_m = 0.05
ends = { kind = "walls", height_m = 0.1 }
radii = { distribution = "uniform", min_m = 0.009, max_m = 0.011 }
particle = { shape = "disc", density_kg_m3 = 2500.0, thickness_m = 0.05 }
seed = 3
time_step_s = 2.5e-5
contact.normal = { law = "hertz_stajerman", stiffness_n_per_m_pow_p = 1.0e9, exponent_p = 1.5, restitution = 0.13, rate_regularisation_m_per_s = 1.0e-3 }
contact.tangential = { law = "cundall_strack", tangential_stiffness_n_per_m = 1.0e6, tangential_damping_n_s_per_m = 20.0, friction_coefficient = 0.4 }
"#;

fn invalid(text: &str) -> (String, String) {
    match MachineDescription::from_toml_str(text, "test.toml") {
        Err(DescriptionError::Invalid { key, rule, .. }) => (key, rule),
        other => panic!("expected a validation error, got {other:?}"),
    }
}

#[test]
fn the_bed_description_is_valid() {
    let m = MachineDescription::from_toml_str(BED, "test.toml").unwrap();
    let FeedDescription::ParticleBed(b) = &m.feeds[0] else {
        panic!("not a particle bed");
    };
    assert_eq!(b.seed, 3);
    assert_eq!(m.feeds[0].mass_kg(), 1.0);
}

#[test]
fn each_bad_bed_value_names_its_key() {
    let cases: &[(&str, &str, &str, &str)] = &[
        ("mass_kg = 1.0", "mass_kg = -1.0", "feed[0].mass_kg", "positive"),
        ("[-0.1, 0.1]", "[0.1, -0.1]", "feed[0].surface_extent_m", "start < end"),
        ("surface_y_m = 0.05", "surface_y_m = nan", "feed[0].surface_y_m", "finite"),
        ("height_m = 0.1", "height_m = 0.0", "feed[0].ends.height_m", "positive"),
        ("min_m = 0.009", "min_m = -0.009", "feed[0].radii.min_m", "positive"),
        ("max_m = 0.011", "max_m = 0.008", "feed[0].radii.max_m", "at least"),
        (
            "density_kg_m3 = 2500.0",
            "density_kg_m3 = 0.0",
            "feed[0].particle.density_kg_m3",
            "positive",
        ),
        (
            "thickness_m = 0.05",
            "thickness_m = -1.0",
            "feed[0].particle.thickness_m",
            "positive",
        ),
        ("time_step_s = 2.5e-5", "time_step_s = 0.0", "feed[0].time_step_s", "positive"),
        (
            "time_step_s = 2.5e-5",
            "time_step_s = 2.5e-5\nskin_m = -0.001",
            "feed[0].skin_m",
            "non-negative",
        ),
        (
            "time_step_s = 2.5e-5",
            "time_step_s = 2.5e-5\ncheckpoint_path = \" \"",
            "feed[0].checkpoint_path",
            "empty",
        ),
        (
            "time_step_s = 2.5e-5",
            "time_step_s = 2.5e-5\nsettle_kinetic_energy_j_per_kg = -1.0",
            "feed[0].settle_kinetic_energy_j_per_kg",
            "positive",
        ),
        (
            "surface_extent_m = [-0.1, 0.1]\nsurface_y_m = 0.05\nends = { kind = \"walls\", height_m = 0.1 }",
            "surface_extent_m = [-0.02, 0.02]\nsurface_y_m = 0.05\nends = { kind = \"periodic\" }",
            "feed[0].surface_extent_m",
            "periodic bed must be longer",
        ),
        (
            "[-0.1, 0.1]",
            "[-0.01, 0.01]",
            "feed[0].surface_extent_m",
            "longer than the largest particle",
        ),
        (
            "stiffness_n_per_m_pow_p = 1.0e9",
            "stiffness_n_per_m_pow_p = -1.0e9",
            "feed[0].contact",
            "",
        ),
        (
            "seed = 3",
            "seed = 3\nlammps_granular = { kn_pa = 1e7, kt_pa = 1e7, restitution = 0.8, tangential_damping_ratio = 1.0, friction_coefficient = 0.4 }",
            "feed[0].contact",
            "exactly one",
        ),
        ("host = \"trough\"", "host = \"tray\"", "feed[0].host", "unknown body"),
    ];
    for (from, to, key, rule) in cases {
        assert!(BED.contains(from), "{from}");
        let (k, r) = invalid(&BED.replacen(from, to, 1));
        assert_eq!(&k, key, "{to}: {r}");
        assert!(r.contains(rule), "{to}: rule `{r}` lacks `{rule}`");
    }
}

#[test]
fn the_lammps_law_alone_is_valid_and_its_bad_values_are_named() {
    let contact_lines: String = BED
        .lines()
        .filter(|l| !l.starts_with("contact."))
        .collect::<Vec<_>>()
        .join("\n");
    let lammps = format!(
        "{contact_lines}\nlammps_granular = {{ kn_pa = 7.3e7, kt_pa = 9.0e7, restitution = 0.8, tangential_damping_ratio = 1.0, friction_coefficient = 0.4 }}\n"
    );
    MachineDescription::from_toml_str(&lammps, "test.toml").unwrap();
    let (k, r) = invalid(&lammps.replace("restitution = 0.8", "restitution = 1.5"));
    assert_eq!(k, "feed[0].lammps_granular.restitution");
    assert!(r.contains("(0, 1]"), "{r}");
    let (k, _) = invalid(&lammps.replace("kn_pa = 7.3e7", "kn_pa = 0.0"));
    assert_eq!(k, "feed[0].lammps_granular.kn_pa");
    let (k, r) = invalid(&format!(
        "{lammps}wall_contact.normal = {{ law = \"hunt_crossley\", stiffness_n_per_m_pow_p = 1.0e9, exponent_p = 1.5, damping_s_per_m = 0.1 }}\n"
    ));
    assert_eq!(k, "feed[0].wall_contact", "{r}");
    let (k, r) = invalid(&contact_lines);
    assert_eq!(k, "feed[0].contact");
    assert!(r.contains("exactly one"), "{r}");
}

#[test]
fn unknown_bed_keys_are_refused() {
    let e = MachineDescription::from_toml_str(
        &BED.replace("seed = 3", "seed = 3\nradius_m = 0.01"),
        "test.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("radius_m"), "{e}");
}

/// A unique scratch directory under the target directory.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_checkpoint_file_is_keyed_by_the_bed_parameters() {
    let dir = scratch("particle_bed_checkpoint");
    let path = dir.join("bed.checkpoint");
    let with_path = |seed: u64| {
        let mut m = MachineDescription::from_toml_str(BED, "test.toml").unwrap();
        let FeedDescription::ParticleBed(b) = &mut m.feeds[0] else {
            unreachable!()
        };
        b.checkpoint_path = Some(path.display().to_string());
        b.seed = seed;
        m
    };
    let host = vibrodyn_feed::HostState::default();
    let first = build_feeds(&with_path(3)).unwrap();
    assert_eq!(first.len(), 1);
    assert_eq!(first[0].0, "trough");
    assert!(first[0].1.mass_kg() >= 1.0 && first[0].1.mass_kg() < 1.1);
    let key = std::fs::read_to_string(dir.join("bed.checkpoint.key")).unwrap();
    assert!(key.contains("seed 3"), "{key}");
    let text = std::fs::read_to_string(&path).unwrap();
    // Another bed (seed 4) must not take this file: it is settled anew and overwrites it.
    let other = build_feeds(&with_path(4)).unwrap();
    let key4 = std::fs::read_to_string(dir.join("bed.checkpoint.key")).unwrap();
    assert!(key4.contains("seed 4"), "{key4}");
    assert_ne!(std::fs::read_to_string(&path).unwrap(), text);
    let (q3, _) = first[0].1.initial_state(&host, [0.0, -9.81]);
    let (q4, _) = other[0].1.initial_state(&host, [0.0, -9.81]);
    assert_ne!(q3, q4);
    // Seed 3 again: the same settled bed, bit for bit.
    let again = build_feeds(&with_path(3)).unwrap();
    let (q3b, _) = again[0].1.initial_state(&host, [0.0, -9.81]);
    assert_eq!(q3, q3b);
}

fn feeder_with_tiny_bed(time_step_s: f64) -> MachineDescription {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut m = MachineDescription::from_path(root.join("feeder_frahm_particle_bed.toml")).unwrap();
    let FeedDescription::ParticleBed(b) = &mut m.feeds[0] else {
        panic!("the example has a particle bed");
    };
    // 20 kg in 0.6 m with end walls: about 30 discs.
    b.mass_kg = 20.0;
    b.surface_extent_m = [-0.3, 0.3];
    b.ends = vibrodyn_description::BedEndsDescription::Walls { height_m: 0.3 };
    b.time_step_s = time_step_s;
    m
}

fn short() -> SteadyStateOptions {
    SteadyStateOptions {
        periods_per_window: 3,
        settle_min_s: 0.0,
        max_s: 0.35,
        ..Default::default()
    }
}

#[test]
fn the_engine_refuses_a_step_other_than_the_history_step() {
    let m = feeder_with_tiny_bed(2.0e-5);
    let e = run_point(&m, &Settings::default(), &short())
        .unwrap_err()
        .to_string();
    assert!(e.contains("time_step_s = 0.00002"), "{e}");
    assert!(e.contains("`feed`"), "{e}");
    assert!(e.contains("must be equal"), "{e}");
    let adaptive = SteadyStateOptions {
        scheme: "dopri5".into(),
        ..short()
    };
    let e = run_point(
        &feeder_with_tiny_bed(2.5e-5),
        &Settings::default(),
        &adaptive,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("adaptive"), "{e}");
}

#[test]
fn a_tiny_bed_runs_to_a_steady_state_measurement() {
    let m = feeder_with_tiny_bed(2.5e-5);
    let settings = Settings {
        synchronous_speed_rad_s: Some(104.0),
        throw: Some(2.2),
        ..Default::default()
    };
    let r = run_point(&m, &settings, &short()).unwrap();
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
