//! Variants and studies on the command line: `--set` on a model, `sweep --vary` over any path,
//! `run --history`, and the pictures (`draw`, `modes --plot`, `animate` with VTK).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn example(name: &str) -> String {
    format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn vibrodyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vibrodyn"))
        .args(args)
        .output()
        .expect("the vibrodyn binary runs")
}

fn ok(args: &[&str]) -> String {
    let o = vibrodyn(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn tempdir() -> PathBuf {
    tempfile::tempdir().unwrap().keep()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The rows of a CSV below its provenance line, split into fields.
fn rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

#[test]
fn set_moves_the_eliminators_minimum_to_the_new_tuning() {
    let d = tempdir();
    let out = d.join("f.csv");
    ok(&[
        "harmonic",
        &example("fig5/feeder_no_feed.toml"),
        "--set",
        "body.trough.mass_kg=4200",
        "--set",
        "spring.leaf.stiffness_n_per_m=50000000",
        "--omega",
        "100:120:0.01",
        "--out",
        s(&out),
    ]);
    let (header, rows) = rows(&out);
    let f = header
        .iter()
        .position(|h| h == "foundation_force_N")
        .unwrap();
    let min = rows
        .iter()
        .min_by(|a, b| {
            a[f].parse::<f64>()
                .unwrap()
                .total_cmp(&b[f].parse::<f64>().unwrap())
        })
        .unwrap();
    let w: f64 = min[0].parse().unwrap();
    let tuned = (5.0e7f64 / 4200.0).sqrt();
    assert!(
        (w - tuned).abs() <= 0.05,
        "minimum at {w}, sqrt(k_s/M_r) = {tuned}"
    );
}

#[test]
fn variants_run_one_motor_and_another_beta() {
    let short = [
        "--max-time",
        "0.8",
        "--min-time",
        "0",
        "--window-periods",
        "6",
    ];
    let mut one = vec!["run", "--json"];
    let d = tempdir();
    let json = d.join("one.json");
    one.push(s(&json));
    let model = example("gallery/feeder_one_motor.toml");
    one.push(&model);
    one.extend(short);
    ok(&one);
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert!(v["steady_state"]["foundation_force_n"].as_f64().unwrap() > 0.0);
    assert!(v["provenance"]["model_hash"].as_str().is_some(), "{v}");
    let beta = example("beta/feeder_frahm_beta.toml");
    let mut b = vec!["run", &beta, "--set", "parameters.beta_deg=60"];
    b.extend(short);
    let text = ok(&b);
    // The vibration follows the parameter: 60 deg from the horizontal.
    let line = text
        .lines()
        .find(|l| l.starts_with("vibration direction"))
        .unwrap();
    let deg: f64 = line.split_whitespace().last().unwrap().parse().unwrap();
    assert!((deg - 60.0).abs() < 3.0, "{line}");
    // A parameter that does not exist, or a removed part, is a command-line error.
    let o = vibrodyn(&["modes", &beta, "--set", "parameters.gamma=1"]);
    assert_eq!(o.status.code(), Some(2));
    let o = vibrodyn(&["modes", &model, "--set", "motor.motor_2.stall_torque_n_m=1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("removed"));
}

#[test]
fn a_sweep_varies_any_path_and_records_it() {
    let d = tempdir();
    let out = d.join("v.csv");
    ok(&[
        "sweep",
        &example("fig5/feeder_no_feed.toml"),
        "--omega",
        "104,106",
        "--vary",
        "body.trough.mass_kg=3500,3900",
        "--max-time",
        "0.5",
        "--min-time",
        "0",
        "--window-periods",
        "6",
        "--out",
        s(&out),
    ]);
    let (header, rows) = rows(&out);
    let col = header
        .iter()
        .position(|h| h == "body.trough.mass_kg")
        .unwrap();
    let masses: Vec<&str> = rows.iter().map(|r| r[col].as_str()).collect();
    assert_eq!(masses, ["3500", "3500", "3900", "3900"]);
    let f = header
        .iter()
        .position(|h| h == "foundation_force_N")
        .unwrap();
    assert_ne!(rows[0][f], rows[2][f], "the mass changes the force");
    let o = vibrodyn(&[
        "sweep",
        &example("fig5/feeder_no_feed.toml"),
        "--omega",
        "104",
        "--vary",
        "body.nowhere.mass_kg=1",
        "--out",
        s(&d.join("bad.csv")),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!d.join("bad.csv").exists());
}

#[test]
fn history_pictures_and_animation() {
    let d = tempdir();
    let model = example("feeder_frahm.toml");
    let history = d.join("h.csv");
    ok(&[
        "run",
        &model,
        "--max-time",
        "0.5",
        "--min-time",
        "0",
        "--window-periods",
        "6",
        "--history",
        s(&history),
        // Every other sample: the advised scheme's step (2e-4 s) makes few steps in 0.5 s.
        "--history-every",
        "2",
    ]);
    let (header, rows) = rows(&history);
    assert_eq!(header[0], "t_s");
    for col in [
        "frame.x_m",
        "vibrator_1.phi_rad_s",
        "coil_left.spring_force_N",
        "motor_1.torque_N_m",
        "foundation_force_y_N",
        "feed.com_x_m",
    ] {
        assert!(header.iter().any(|h| h == col), "no {col} in {header:?}");
    }
    assert!(rows.len() > 100, "{} rows", rows.len());
    assert!(rows.iter().all(|r| r.len() == header.len()));
    for pic in ["m.png", "m.svg"] {
        ok(&["draw", &model, "--out", s(&d.join(pic))]);
    }
    let png = std::fs::read(d.join("m.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert!(std::fs::read_to_string(d.join("m.svg"))
        .unwrap()
        .contains("<svg"));
    ok(&[
        "modes",
        &example("fig5/feeder_no_feed.toml"),
        "--plot",
        s(&d.join("modes.png")),
    ]);
    ok(&[
        "animate",
        &model,
        "--history",
        s(&history),
        "--out",
        s(&d.join("a.gif")),
        "--frames",
        "5",
        "--vtk",
        s(&d.join("vtk")),
    ]);
    assert_eq!(&std::fs::read(d.join("a.gif")).unwrap()[..3], b"GIF");
    let pvd = std::fs::read_to_string(d.join("vtk/feed.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 5, "{pvd}");
    // A history of another model is refused.
    let o = vibrodyn(&[
        "animate",
        &example("fig5/feeder_no_feed.toml"),
        "--history",
        s(&history),
        "--out",
        s(&d.join("b.gif")),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("not a history of this model"));
}
