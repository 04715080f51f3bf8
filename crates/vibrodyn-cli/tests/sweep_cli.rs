//! End-to-end tests of `vibrodyn sweep`, `merge` and `tune` on the cheap machine of the paper's
//! Fig. 5 without feed: an interrupted (killed) sweep resumes to the same file as an uninterrupted
//! one, the thread count does not change a byte, shards merge into the full sweep, bad input ends
//! with a clear message and a non-zero exit (never a panic), and tuning finds the minimum inside
//! its bracket, next to the paper's eq. (13).

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

const MODEL: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../examples/fig5/feeder_no_feed.toml"
);

/// The test sweep: 3 speeds x 2 throw targets = 6 points, each one measuring window (6 periods)
/// long, so not converged: cheap, and as deterministic as a long run.
const GRID: [&str; 10] = [
    "--omega",
    "100,103:106:3",
    "--K",
    "1.0,1.25",
    "--max-time",
    "0.5",
    "--min-time",
    "0",
    "--window-periods",
    "6",
];
const POINTS: usize = 6;

fn vibrodyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vibrodyn"))
        .args(args)
        .output()
        .expect("the vibrodyn binary runs")
}

fn tempdir() -> PathBuf {
    tempfile::tempdir().unwrap().keep()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Runs `sweep` of the test grid into `out` with `extra` arguments; panics unless it succeeds.
fn sweep(out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["sweep", MODEL, "--out", s(out)];
    args.extend(GRID);
    args.extend(extra);
    let o = vibrodyn(&args);
    assert!(
        o.status.success(),
        "sweep {extra:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// The uninterrupted single-thread sweep, computed once per test binary.
fn reference() -> &'static (Vec<u8>, Vec<u8>) {
    static REF: OnceLock<(Vec<u8>, Vec<u8>)> = OnceLock::new();
    REF.get_or_init(|| {
        let dir = tempdir();
        let out = dir.join("ref.csv");
        sweep(&out, &["--threads", "1"]);
        let csv = std::fs::read(&out).unwrap();
        let side = std::fs::read(dir.join("ref.csv.sweep.json")).unwrap();
        (csv, side)
    })
}

/// The header and rows of a CSV, below its provenance comment.
fn lines(bytes: &[u8]) -> Vec<String> {
    let text = String::from_utf8(bytes.to_vec()).unwrap();
    assert!(
        text.starts_with("# vibrodyn "),
        "no provenance line: {text:.120}"
    );
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .map(str::to_string)
        .collect()
}

#[test]
fn the_reference_sweep_is_complete_sorted_and_physical() {
    let (csv, side) = reference();
    let rows = lines(csv);
    assert_eq!(rows.len(), POINTS + 1, "header + one row per point");
    let header: Vec<&str> = rows[0].split(',').collect();
    assert_eq!(header[0], "point");
    assert!(header.contains(&"foundation_force_N"));
    assert_eq!(*header.last().unwrap(), "error");
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for (i, row) in rows[1..].iter().enumerate() {
        let f: Vec<&str> = row.split(',').collect();
        assert_eq!(f.len(), header.len(), "{row}");
        assert_eq!(f[0], i.to_string(), "sorted by point");
        assert_eq!(f[col("error")], "", "no point fails: {row}");
        assert_eq!(f[col("windows")], "1", "{row}");
        assert_eq!(
            f[col("converged")],
            "false",
            "one window cannot converge: {row}"
        );
        // Speed fastest: points 0..3 have K = 1.0, 3..6 K = 1.25; speeds 100, 103, 106.
        let w: f64 = f[col("synchronous_speed_rad_s")].parse().unwrap();
        assert_eq!(w, [100.0, 103.0, 106.0][i % 3]);
        let k_target: f64 = f[col("throw_target")].parse().unwrap();
        assert_eq!(k_target, [1.0, 1.25][i / 3]);
        // The throw target sets the eccentricity: the measured K is close to the target.
        let k: f64 = f[col("throw")].parse().unwrap();
        assert!(
            (k - k_target).abs() < 0.05 * k_target,
            "K {k} vs {k_target}"
        );
        // The rotors run just below the synchronous speed.
        let omega: f64 = f[col("omega_rad_s")].parse().unwrap();
        assert!(omega < w && omega > w - 1.0, "rotor {omega} at {w}");
        let force: f64 = f[col("foundation_force_N")].parse().unwrap();
        assert!(force > 0.0 && force.is_finite());
    }
    let side: serde_json::Value = serde_json::from_slice(side).unwrap();
    assert_eq!(side["definition"]["points"], POINTS);
    assert!(side["shard"].is_null());
}

#[test]
fn a_killed_sweep_resumes_to_the_same_file() {
    let dir = tempdir();
    let out = dir.join("killed.csv");
    let mut args: Vec<&str> = vec!["sweep", MODEL, "--out", s(&out), "--threads", "1"];
    args.extend(GRID);
    let mut child = Command::new(env!("CARGO_BIN_EXE_vibrodyn"))
        .args(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Kill it as soon as the first row is on disk.
    let t0 = Instant::now();
    loop {
        let n = std::fs::read(&out).map(|b| lines(&b).len()).unwrap_or(0);
        if n >= 2 {
            break;
        }
        assert!(t0.elapsed() < Duration::from_secs(60), "no row after 60 s");
        std::thread::sleep(Duration::from_millis(10));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let partial = std::fs::read(&out).unwrap();
    let done = lines(&partial).len() - 1;
    assert!(
        (1..POINTS).contains(&done),
        "the kill came mid-sweep ({done} of {POINTS} rows)"
    );
    // A write cut short by the kill: a partial last line is dropped on resume.
    let mut cut = partial.clone();
    if cut.ends_with(b"\n") {
        cut.extend_from_slice(b"5,106,,1.25,0.2");
    }
    std::fs::write(&out, &cut).unwrap();
    let o = sweep(&out, &["--threads", "1"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("partial last line"), "{err}");
    assert!(
        err.contains(&format!("{done} of {POINTS} points already done")),
        "{err}"
    );
    assert_eq!(std::fs::read(&out).unwrap(), reference().0);
    assert_eq!(
        std::fs::read(dir.join("killed.csv.sweep.json")).unwrap(),
        reference().1
    );
    // Resuming a finished sweep changes nothing.
    sweep(&out, &["--threads", "2"]);
    assert_eq!(std::fs::read(&out).unwrap(), reference().0);
}

#[test]
fn a_stopped_sweep_resumes_to_the_same_file() {
    let dir = tempdir();
    let out = dir.join("stopped.csv");
    sweep(&out, &["--threads", "2", "--stop-after", "2"]);
    let rows = lines(&std::fs::read(&out).unwrap()).len() - 1;
    assert!(
        (2..POINTS).contains(&rows),
        "{rows} rows after --stop-after 2"
    );
    sweep(&out, &["--threads", "2"]);
    assert_eq!(std::fs::read(&out).unwrap(), reference().0);
}

#[test]
fn two_threads_give_the_same_bytes_as_one() {
    let dir = tempdir();
    let out = dir.join("two.csv");
    sweep(&out, &["--threads", "2"]);
    assert_eq!(std::fs::read(&out).unwrap(), reference().0);
}

#[test]
fn shards_merge_into_the_full_sweep() {
    let dir = tempdir();
    let shards: Vec<PathBuf> = (0..3).map(|i| dir.join(format!("shard{i}.csv"))).collect();
    for (i, p) in shards.iter().enumerate() {
        sweep(p, &["--threads", "1", "--shard", &format!("{i}/3")]);
        let rows = lines(&std::fs::read(p).unwrap());
        assert_eq!(rows.len(), 1 + POINTS / 3, "shard {i}: {rows:?}");
        for r in &rows[1..] {
            let point: usize = r.split(',').next().unwrap().parse().unwrap();
            assert_eq!(point % 3, i);
        }
    }
    let merged = dir.join("merged.csv");
    // Given in a scrambled order: the result is sorted anyway.
    let o = vibrodyn(&[
        "merge",
        s(&merged),
        s(&shards[2]),
        s(&shards[0]),
        s(&shards[1]),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(&merged).unwrap(), reference().0);
    assert_eq!(
        std::fs::read(dir.join("merged.csv.sweep.json")).unwrap(),
        reference().1,
        "the merged sidecar is the whole sweep's"
    );
    // Missing shards and duplicates are refused.
    let o = vibrodyn(&[
        "merge",
        s(&dir.join("m2.csv")),
        s(&shards[0]),
        s(&shards[1]),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("missing"));
    assert!(!dir.join("m2.csv").exists());
    let o = vibrodyn(&["merge", s(&dir.join("m3.csv")), s(&merged), s(&shards[1])]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is in both"));
    let o = vibrodyn(&[
        "merge",
        s(&dir.join("m4.csv")),
        s(&shards[0]),
        s(&shards[1]),
        "--allow-incomplete",
    ]);
    assert!(o.status.success());
    assert_eq!(
        lines(&std::fs::read(dir.join("m4.csv")).unwrap()).len(),
        1 + 4
    );
}

/// Asserts a clear failure: exit `code`, stderr naming `needle`, no panic.
fn fails(o: &Output, code: i32, needle: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(code), "stderr: {err}");
    assert!(err.contains(needle), "`{needle}` not in: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bad_arguments_give_clear_errors() {
    let dir = tempdir();
    let out = dir.join("bad.csv");
    let o = s(&out);
    let run = |extra: &[&str]| {
        let mut a = vec!["sweep", MODEL, "--out", o];
        a.extend(extra);
        vibrodyn(&a)
    };
    fails(&run(&["--omega", "110:100:1"]), 2, "empty or inverted");
    fails(&run(&["--omega", "100:x:1"]), 2, "not a number");
    fails(&run(&["--omega", "100,100"]), 2, "appears twice");
    fails(&run(&["--omega", "-5"]), 2, "positive");
    fails(
        &run(&["--omega", "100", "--shard", "3/2"]),
        2,
        "below the count",
    );
    fails(&run(&["--omega", "100", "--shard", "1/0"]), 2, "at least 1");
    fails(&run(&["--omega", "100", "--shard", "x"]), 2, "expected i/n");
    fails(&run(&["--omega", "100", "--threads", "0"]), 2, "--threads");
    fails(
        &run(&["--omega", "100", "--max-time", "-1"]),
        2,
        "--max-time",
    );
    fails(&run(&["--omega", "100", "--scheme", "rk9"]), 2, "--scheme");
    fails(
        &run(&["--omega", "100", "--K", "1", "--eccentricity", "0.2"]),
        2,
        "--K",
    );
    fails(
        &run(&["--omega", "100", "--feed-mass", "400"]),
        2,
        "no [[feed]]",
    );
    fails(
        &vibrodyn(&["sweep", "no_such_model.toml", "--omega", "100", "--out", o]),
        1,
        "no_such_model.toml",
    );
    assert!(!out.exists(), "no file is started on bad arguments");
    // A CSV without its sweep definition is not taken over.
    std::fs::write(&out, "a,b\n1,2\n").unwrap();
    fails(&run(&["--omega", "100"]), 1, "sweep definition");
    assert_eq!(std::fs::read(&out).unwrap(), b"a,b\n1,2\n");
    let fig5 = dir.join("fig5.csv");
    fails(
        &vibrodyn(&["merge", s(&dir.join("m.csv")), s(&fig5)]),
        1,
        "no readable sweep definition",
    );
}

#[test]
fn a_different_definition_is_not_resumed() {
    let dir = tempdir();
    let out = dir.join("started.csv");
    sweep(&out, &["--threads", "1", "--stop-after", "1"]);
    let before = std::fs::read(&out).unwrap();
    let mut args = vec!["sweep", MODEL, "--out", s(&out)];
    args.extend(GRID);
    args[5] = "100:106:2"; // --omega: another grid
    fails(&vibrodyn(&args), 1, "synchronous_speeds_rad_s");
    args[5] = GRID[1];
    args.extend(["--tolerance", "1e-3"]);
    fails(&vibrodyn(&args), 1, "tolerance");
    args.truncate(args.len() - 2);
    args.extend(["--shard", "0/2"]);
    fails(&vibrodyn(&args), 1, "shard 0/2");
    assert_eq!(
        std::fs::read(&out).unwrap(),
        before,
        "the file is untouched"
    );
    // Another model under the same name is refused too.
    let other = dir.join("other.toml");
    let text = std::fs::read_to_string(MODEL)
        .unwrap()
        .replace("mass_kg = 3700.0", "mass_kg = 3600.0");
    std::fs::write(&other, text).unwrap();
    let mut args = vec!["sweep", s(&other), "--out", s(&out)];
    args.extend(GRID);
    fails(&vibrodyn(&args), 1, "model_hash");
}

/// Runs `tune` with `extra` and returns the parsed JSON result and stderr.
fn tune(dir: &Path, extra: &[&str]) -> (serde_json::Value, String) {
    let json = dir.join("tune.json");
    let mut args = vec![
        "tune",
        MODEL,
        "--K",
        "1.0",
        "--max-time",
        "0.5",
        "--min-time",
        "0",
        "--window-periods",
        "6",
        "--json",
        s(&json),
    ];
    args.extend(extra);
    let o = vibrodyn(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    (v, String::from_utf8_lossy(&o.stderr).into_owned())
}

#[test]
fn tune_finds_the_eliminator_speed_inside_the_bracket() {
    let dir = tempdir();
    let (v, err) = tune(&dir, &["--bracket", "101:113", "--omega-tolerance", "0.5"]);
    let r = &v["result"];
    let best = &r["best"];
    let w: f64 = best["synchronous_speed_rad_s"].as_f64().unwrap();
    let omega: f64 = best["omega_rad_s"].as_f64().unwrap();
    let force: f64 = best["foundation_force_n"].as_f64().unwrap();
    assert!(
        w > 102.0 && w < 112.0,
        "optimum {w} away from the bracket's ends"
    );
    assert_eq!(r["at_bracket_end"], false);
    assert!(!err.contains("widen --bracket"), "{err}");
    let (a, b) = (
        r["final_interval_rad_s"][0].as_f64().unwrap(),
        r["final_interval_rad_s"][1].as_f64().unwrap(),
    );
    assert!(b - a <= 0.5 && a <= w && w <= b, "{a}..{b} holds {w}");
    // The eliminator: the trough's leaf springs tuned to the rotor speed, eq. (13).
    let eq13 = v["estimates"]["eq13_rad_s"].as_f64().unwrap();
    assert!((eq13 - (42171481.0f64 / 3700.0).sqrt()).abs() < 1e-9);
    assert!(
        (omega - eq13).abs() < 0.5,
        "rotor {omega} vs eq. (13) {eq13}"
    );
    // The best point is the smallest force of all evaluated, and clearly below the ends'.
    let evals = r["evaluations"].as_array().unwrap();
    let scan = vibrodyn_analysis::TUNE_SCAN_POINTS;
    assert!(evals.len() > scan, "scan + refinement: {}", evals.len());
    assert!(evals[..scan].iter().all(|e| e["stage"] == "scan"));
    assert!(evals[scan..].iter().all(|e| e["stage"] == "refine"));
    for e in evals {
        assert!(e["foundation_force_n"].as_f64().unwrap() >= force);
    }
    let end_force = evals[0]["foundation_force_n"].as_f64().unwrap();
    assert!(end_force > 3.0 * force, "{end_force} vs {force}");
}

#[test]
fn tune_warns_when_the_minimum_lies_outside_the_bracket() {
    let dir = tempdir();
    let (v, err) = tune(&dir, &["--bracket", "95:101", "--omega-tolerance", "5"]);
    assert_eq!(v["result"]["at_bracket_end"], true);
    assert!(err.contains("widen --bracket"), "{err}");
    let w = v["result"]["best"]["synchronous_speed_rad_s"]
        .as_f64()
        .unwrap();
    assert_eq!(w, 101.0, "the force falls towards the eliminator speed");
}

#[test]
fn tune_refuses_bad_input() {
    fails(
        &vibrodyn(&["tune", MODEL, "--bracket", "110:100"]),
        2,
        "low < high",
    );
    fails(
        &vibrodyn(&["tune", MODEL, "--bracket", "100"]),
        2,
        "low:high",
    );
    fails(
        &vibrodyn(&["tune", MODEL, "--omega-tolerance", "0"]),
        2,
        "--omega-tolerance",
    );
    fails(
        &vibrodyn(&["tune", MODEL, "--feed-mass", "400"]),
        2,
        "no [[feed]]",
    );
    fails(
        &vibrodyn(&["tune", MODEL, "--K", "-1"]),
        2,
        "--K: must be positive",
    );
}
