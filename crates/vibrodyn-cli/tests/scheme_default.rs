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

#[test]
fn the_advised_scheme_is_the_default_and_is_said() {
    let (stderr, scheme) = run("fig5/feeder_no_feed.toml", &[]);
    assert_eq!(scheme, vibrodyn_build::MACHINE_SCHEME);
    assert!(stderr.contains(&format!("scheme: {scheme} (")), "{stderr}");
    let (stderr, scheme) = run("feeder_frahm.toml", &[]);
    assert_eq!(scheme, "rk4:step_s=1.25e-5");
    assert!(stderr.contains("feed `feed`: layered columns"), "{stderr}");
}

#[test]
fn a_given_scheme_overrides_the_advice() {
    let (stderr, scheme) = run("fig5/feeder_no_feed.toml", &["--scheme", "rk4:step_s=5e-5"]);
    assert_eq!(scheme, "rk4:step_s=5e-5");
    assert!(!stderr.contains("scheme:"), "{stderr}");
}
