//! `[[feed]] model = "rapier_bed"`: the description's rules, the engine's check of the
//! integrator step against rapier's, and a short steady state of the feeder with a light bed
//! (only with the cargo feature `rapier`; `cargo test --workspace` has it through the
//! validation crate).

use std::path::PathBuf;
use vibrodyn_analysis::{check_history_steps, Settings, SteadyStateOptions};
use vibrodyn_description::{DescriptionError, FeedDescription, MachineDescription};

fn example() -> (PathBuf, String) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let text = std::fs::read_to_string(root.join("feeder_frahm_rapier_bed.toml")).unwrap();
    (root, text)
}

/// Validates `text` (the example edited) read from a file beside nothing: its `extends` is made
/// absolute.
fn invalid(text: &str) -> (String, String) {
    let (root, _) = example();
    let base = root.join("fig5/feeder_no_feed.toml");
    let text = text.replace(
        "extends = \"fig5/feeder_no_feed.toml\"",
        &format!("extends = {:?}", base.to_str().unwrap()),
    );
    let dir = std::env::temp_dir().join(format!("vibrodyn-rapier-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!(
        "case-{:x}.toml",
        text.len() * 31 + text.as_bytes()[200] as usize
    ));
    std::fs::write(&path, &text).unwrap();
    let result = MachineDescription::from_path(&path);
    let _ = std::fs::remove_file(&path);
    match result {
        Err(DescriptionError::Invalid { key, rule, .. }) => (key, rule),
        other => panic!("expected a validation error, got {other:?}"),
    }
}

#[test]
fn each_bad_rapier_value_names_its_key() {
    let (_, text) = example();
    let cases: &[(&str, &str, &str, &str)] = &[
        (
            "restitution = 0.13",
            "restitution = 1.5",
            "feed[0].restitution",
            "[0, 1]",
        ),
        (
            "friction_coefficient = 0.4",
            "friction_coefficient = -0.4",
            "feed[0].friction_coefficient",
            "non-negative",
        ),
        (
            "time_step_s = 1.0e-4",
            "time_step_s = 0.0",
            "feed[0].time_step_s",
            "positive",
        ),
        (
            "solver_iterations = 4",
            "solver_iterations = 0",
            "feed[0].solver_iterations",
            "at least 1",
        ),
        (
            "contact_natural_frequency_hz = 250.0",
            "contact_natural_frequency_hz = -1.0",
            "feed[0].contact_natural_frequency_hz",
            "positive",
        ),
        (
            "min_m = 0.030",
            "min_m = 0.040",
            "feed[0].radii.max_m",
            "at least radii.min_m",
        ),
    ];
    for (from, to, key, rule) in cases {
        assert!(text.contains(from), "{from}");
        let (k, r) = invalid(&text.replace(from, to));
        assert_eq!(&k, key, "{to}: {r}");
        assert!(r.contains(rule), "{to}: {r}");
    }
}

#[test]
fn the_engine_checks_the_step_against_rapier_s() {
    let (root, _) = example();
    let m = MachineDescription::from_path(root.join("feeder_frahm_rapier_bed.toml")).unwrap();
    let ok = |s: &str| check_history_steps(&m, &s.parse().unwrap());
    assert!(ok("rk4:step_s=2.5e-5").is_ok());
    assert!(ok("rk4:step_s=1e-4").is_ok());
    let e = ok("rk4:step_s=3e-5").unwrap_err();
    assert!(e.contains("whole multiple") && e.contains("`feed`"), "{e}");
    let e = ok("rk4:step_s=2e-4").unwrap_err();
    assert!(e.contains("whole multiple"), "{e}");
    let e = ok("dopri5").unwrap_err();
    assert!(e.contains("adaptive"), "{e}");
}

#[cfg(feature = "rapier")]
#[test]
fn a_light_rapier_bed_runs_to_a_steady_state_measurement() {
    let (root, _) = example();
    let mut m = MachineDescription::from_path(root.join("feeder_frahm_rapier_bed.toml")).unwrap();
    let FeedDescription::RapierBed(b) = &mut m.feeds[0] else {
        panic!("the example has a rapier bed");
    };
    // 20 kg in 0.6 m between end walls: about 30 discs, settled for 0.3 s.
    b.mass_kg = 20.0;
    b.surface_extent_m = [-0.3, 0.3];
    b.ends = vibrodyn_description::BedEndsDescription::Walls { height_m: 0.3 };
    b.settle_s = Some(0.3);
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
    let r = vibrodyn_analysis::run_point(&m, &settings, &options).unwrap();
    assert!(r.windows >= 2, "{r:?}");
    assert!(r.foundation_force_n.is_finite() && r.foundation_force_n > 0.0);
    assert!((r.throw - 2.2).abs() < 0.15, "K = {}", r.throw);
    assert!(r.impacts > 0, "{r:?}");
    // The bed dissipates (rapier's impacts and friction), and the window's power balance
    // closes to the lag of the split coupling (the load is held for rapier's step).
    let p = r.power;
    assert!(p.contacts_w > 0.0, "{p:?}");
    let residual = p.motors_w - p.dampers_w - p.contacts_w - p.friction_w - p.energy_rate_w;
    assert!(
        residual.abs() < 2e-2 * p.motors_w,
        "{p:?}: residual {residual}"
    );
}
