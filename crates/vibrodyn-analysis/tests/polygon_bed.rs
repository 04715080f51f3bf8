//! `[[feed]] model = "particle_bed"` with `particle.shape = "polygon"`: the description's rules
//! for polygons and the area law (each bad value names its key), and a short steady state of the
//! feeder with a tiny bed of hexagons whose power balance closes.

use std::path::PathBuf;
use vibrodyn_analysis::{build_feeds, run_point, Settings, SteadyStateOptions};
use vibrodyn_description::{DescriptionError, FeedDescription, MachineDescription};

const BED: &str = r#"
[machine]
name = "polygons_on_a_table"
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
particle = { shape = "polygon", sides = 5, density_kg_m3 = 2500.0, thickness_m = 0.05 }
seed = 3
time_step_s = 2.5e-5
area_contact = { area_stiffness_n_m3 = 1.0e11, restitution = 0.5, friction_coefficient = 0.4 }
"#;

fn invalid(text: &str) -> (String, String) {
    match MachineDescription::from_toml_str(text, "test.toml") {
        Err(DescriptionError::Invalid { key, rule, .. }) => (key, rule),
        other => panic!("expected a validation error, got {other:?}"),
    }
}

const CONTACT: &str = "contact.normal = { law = \"hertz_stajerman\", stiffness_n_per_m_pow_p = 1.0e9, exponent_p = 1.5, restitution = 0.13, rate_regularisation_m_per_s = 1.0e-3 }\n";

#[test]
fn a_polygon_bed_builds_with_its_default_tangential_ratio() {
    let m = MachineDescription::from_toml_str(BED, "test.toml").unwrap();
    let FeedDescription::ParticleBed(b) = &m.feeds[0] else {
        panic!("not a particle bed");
    };
    assert_eq!(b.area_contact.unwrap().tangential_stiffness_ratio, 0.5);
    let feeds = build_feeds(&m).unwrap();
    assert!(feeds[0].1.dof() >= 3 * 10, "{} dof", feeds[0].1.dof());
    assert!(feeds[0].1.mass_kg() >= 1.0);
}

#[test]
fn each_bad_polygon_value_names_its_key() {
    let area_line = BED.lines().find(|l| l.starts_with("area_contact")).unwrap();
    let cases: Vec<(String, &str, &str)> = vec![
        (
            BED.replace("sides = 5", "sides = 2"),
            "feed[0].particle.sides",
            "3..=16",
        ),
        (
            BED.replace("sides = 5", "sides = 17"),
            "feed[0].particle.sides",
            "3..=16",
        ),
        (
            BED.replace("thickness_m = 0.05 }", "thickness_m = 0.0 }"),
            "feed[0].particle.thickness_m",
            "positive",
        ),
        (
            BED.replace("restitution = 0.5", "restitution = 1.5"),
            "feed[0].area_contact.restitution",
            "(0, 1]",
        ),
        (
            BED.replace("area_stiffness_n_m3 = 1.0e11", "area_stiffness_n_m3 = -1.0"),
            "feed[0].area_contact.area_stiffness_n_m3",
            "positive",
        ),
        (
            BED.replace("friction_coefficient = 0.4", "friction_coefficient = -0.4"),
            "feed[0].area_contact.friction_coefficient",
            "non-negative",
        ),
        // Polygons with a law of round particles.
        (
            BED.replace(area_line, CONTACT),
            "feed[0].area_contact",
            "polygon particles need",
        ),
        // Round particles with the area law.
        (
            BED.replace("shape = \"polygon\", sides = 5,", "shape = \"disc\","),
            "feed[0].area_contact",
            "only with",
        ),
        // Two laws.
        (format!("{BED}{CONTACT}"), "feed[0].contact", "exactly one"),
    ];
    for (text, key, rule) in &cases {
        let (k, r) = invalid(text);
        assert_eq!(&k, key, "{r}");
        assert!(r.contains(rule), "rule `{r}` lacks `{rule}`");
    }
}

#[test]
fn a_rapier_bed_refuses_polygons() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let text = std::fs::read_to_string(root.join("feeder_frahm_rapier_bed.toml")).unwrap();
    let line = text.lines().find(|l| l.starts_with("particle = ")).unwrap();
    let text = text.replace(
        line,
        "particle = { shape = \"polygon\", sides = 6, density_kg_m3 = 2500.0, thickness_m = 0.5 }",
    );
    let text = text.replace("extends = \"", &format!("extends = \"{}/", root.display()));
    let path = std::env::temp_dir().join(format!(
        "vibrodyn-rapier-polygon-{}.toml",
        std::process::id()
    ));
    std::fs::write(&path, text).unwrap();
    let result = MachineDescription::from_path(&path);
    std::fs::remove_file(&path).ok();
    let (k, r) = match result {
        Err(DescriptionError::Invalid { key, rule, .. }) => (key, rule),
        other => panic!("expected a validation error, got {other:?}"),
    };
    assert_eq!(k, "feed[0].particle.shape", "{r}");
    assert!(r.contains("balls only"), "{r}");
}

#[test]
fn a_tiny_polygon_bed_runs_and_its_power_balance_closes() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut m = MachineDescription::from_path(root.join("feeder_frahm_polygon_bed.toml")).unwrap();
    let FeedDescription::ParticleBed(b) = &mut m.feeds[0] else {
        panic!("the example has a particle bed");
    };
    // 20 kg in 0.6 m with end walls: about 6 hexagons.
    b.mass_kg = 20.0;
    b.surface_extent_m = [-0.3, 0.3];
    b.ends = vibrodyn_description::BedEndsDescription::Walls { height_m: 0.3 };
    let settings = Settings {
        synchronous_speed_rad_s: Some(104.0),
        throw: Some(2.2),
        ..Default::default()
    };
    let options = SteadyStateOptions {
        periods_per_window: 3,
        settle_min_s: 0.0,
        max_s: 0.35,
        ..Default::default()
    };
    let r = run_point(&m, &settings, &options).unwrap();
    assert!(r.windows >= 2, "{r:?}");
    assert!(r.impacts > 0, "thrown at K = 2.2: {r:?}");
    let p = r.power;
    assert!(p.contacts_w > 0.0, "{p:?}");
    let residual = p.motors_w - p.dampers_w - p.contacts_w - p.friction_w - p.energy_rate_w;
    println!("{p:?}: residual {residual} W");
    assert!(
        residual.abs() < 1e-3 * p.motors_w,
        "{p:?}: residual {residual}"
    );
}
