//! `vibrodyn tune` runs its scan's points in parallel: one and two worker threads give the same
//! evaluations, bit for bit, and a bad `--threads` is refused.

use std::process::Command;

fn example(name: &str) -> String {
    format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// The JSON of `vibrodyn tune` on the feeder without feed (short windows) with `threads`.
fn tune(threads: &str) -> serde_json::Value {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("t.json");
    let out = Command::new(env!("CARGO_BIN_EXE_vibrodyn"))
        .args(["tune", &example("fig5/feeder_no_feed.toml")])
        .args(["--K", "1.4", "--K-linear", "--bracket", "100:112"])
        .args(["--omega-tolerance", "0.5", "--window-periods", "4"])
        .args(["--min-time", "0.5", "--max-time", "4"])
        .args(["--threads", threads, "--json", json.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap()
}

#[test]
fn one_and_two_threads_give_the_same_search() {
    let (one, two) = (tune("1"), tune("2"));
    assert_eq!(one["result"], two["result"]);
    let evaluations = one["result"]["evaluations"].as_array().unwrap();
    assert!(evaluations.len() > 7, "the scan and a refinement ran");
    // The scan's points are kept in bracket order.
    let scan: Vec<f64> = evaluations[..7]
        .iter()
        .map(|p| p["synchronous_speed_rad_s"].as_f64().unwrap())
        .collect();
    assert!(scan.windows(2).all(|w| w[0] < w[1]), "{scan:?}");
}

#[test]
fn zero_threads_are_refused() {
    let out = Command::new(env!("CARGO_BIN_EXE_vibrodyn"))
        .args([
            "tune",
            &example("fig5/feeder_no_feed.toml"),
            "--threads",
            "0",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("--threads"), "{stderr}");
}
