//! Without `--scheme`, the steady-state commands run the scheme advised for the description's
//! feeds, say which on standard error and record it in the JSON; `--scheme` overrides it.

use std::process::Command;

fn example(name: &str) -> String {
    format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// `vibrodyn run MODEL` for two measuring windows of 2 periods with `extra`: (stderr, the JSON's
/// `scheme`).
fn run(model: &str, extra: &[&str]) -> (String, String) {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("r.json");
    let out = Command::new(env!("CARGO_BIN_EXE_vibrodyn"))
        .args(["run", &example(model), "--json", json.to_str().unwrap()])
        .args([
            "--max-time",
            "0.25",
            "--min-time",
            "0",
            "--window-periods",
            "2",
        ])
        .args(extra)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{stderr}");
    let value: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    (stderr, value["scheme"].as_str().unwrap().to_string())
}

/// The machine's own RK4 step for `w_rad_s`, as the scheme's text.
fn machine_scheme(w_rad_s: f64) -> String {
    format!("rk4:step_s={:e}", vibrodyn_build::machine_step_s(w_rad_s))
}

#[test]
fn the_advised_scheme_is_the_default_and_is_said() {
    let path = example("fig5/feeder_no_feed.toml");
    let description = vibrodyn_description::MachineDescription::from_path(&path).unwrap();
    let machine = vibrodyn_build::CompiledMachine::compile(&description, &path).unwrap();
    let mode = machine.fastest_natural_frequency_rad_s().unwrap();
    let supply = machine.excitation_top_rad_s().unwrap();
    assert!(mode > supply, "{mode} {supply}");
    let (stderr, scheme) = run("fig5/feeder_no_feed.toml", &[]);
    assert_eq!(scheme, machine_scheme(mode));
    assert!(stderr.contains(&format!("scheme: {scheme} (")), "{stderr}");
    // A supply above the fastest mode sets the step.
    let (_, scheme) = run("fig5/feeder_no_feed.toml", &["--synchronous-speed", "400"]);
    assert_eq!(scheme, machine_scheme(400.0));
    let (stderr, scheme) = run("feeder_frahm.toml", &[]);
    assert_eq!(scheme, "split_rk4:step_s=2e-4");
    assert!(stderr.contains("feed `feed`: layered columns"), "{stderr}");
}

#[test]
fn a_given_scheme_overrides_the_advice() {
    let (stderr, scheme) = run("fig5/feeder_no_feed.toml", &["--scheme", "rk4:step_s=5e-5"]);
    assert_eq!(scheme, "rk4:step_s=5e-5");
    assert!(!stderr.contains("scheme:"), "{stderr}");
}
