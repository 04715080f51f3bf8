"""The Python module against the command line (the same numbers, bit for bit), its errors, its
settings, its Python spring against the built-in one, its progress and interruption."""

import csv
import json
import math
import subprocess

import numpy as np
import pytest

import vibrodyn
from conftest import example


def read_csv(path):
    """Header and columns of a CSV of the command line, below its provenance line."""
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    header, body = rows[0], rows[1:]
    return header, {h: [r[i] for r in body] for i, h in enumerate(header)}


def test_the_readme_line_finds_the_anti_resonance():
    m = vibrodyn.load(example("fig5/feeder_no_feed.toml"))
    r = m.harmonic(np.arange(100, 110, 0.01))
    w = r["omega_rad_s"][np.argmin(r["foundation_force_N"])]
    assert abs(w - math.sqrt(42171481.0 / 3700.0)) < 0.01
    assert r.metadata["version"] == vibrodyn.__version__
    assert r.metadata["model_hash"] == m.fingerprint


def test_harmonic_equals_the_command_line(cli, tmp_path):
    out = tmp_path / "h.csv"
    subprocess.run(
        [cli, "harmonic", example("feeder_frahm.toml"), "--omega", "90:120:0.5", "--out", out],
        check=True,
    )
    header, cols = read_csv(out)
    omega = [float(x) for x in cols["omega_rad_s"]]
    r = vibrodyn.load(example("feeder_frahm.toml")).harmonic(omega)
    assert list(r.keys()) == header
    for name in header:
        assert [float(x) for x in cols[name]] == list(r[name]), name


def test_steady_state_equals_the_command_line(cli, tmp_path):
    out = tmp_path / "r.json"
    args = ["--max-time", "1.2", "--min-time", "0", "--window-periods", "6", "--K", "1.4"]
    subprocess.run([cli, "run", example("feeder_frahm.toml"), *args, "--json", out], check=True)
    written = json.loads(out.read_text())
    # Both ran the scheme advised for layered columns (the command line records it).
    assert written["scheme"] == "split_rk4:step_s=2e-4"
    expected = written["steady_state"]
    got = vibrodyn.load(example("feeder_frahm.toml")).steady_state(
        max_time=1.2, min_time=0, window_periods=6, K=1.4
    )
    for key in ["omega_rad_s", "foundation_force_n", "throw", "simulated_s", "windows"]:
        assert got[key] == expected[key], key
    assert got["power"] == expected["power"]
    assert got["warnings"] == expected["warnings"]


def test_sweep_equals_the_command_line(cli, tmp_path):
    out = tmp_path / "s.csv"
    args = ["--max-time", "0.5", "--min-time", "0", "--window-periods", "6"]
    subprocess.run(
        [cli, "sweep", example("fig5/feeder_no_feed.toml"), "--omega", "104,106", "--vary",
         "body.trough.mass_kg=3500,3900", *args, "--out", out],
        check=True,
    )
    header, cols = read_csv(out)
    r = vibrodyn.load(example("fig5/feeder_no_feed.toml")).sweep(
        omega=[104, 106], vary={"body.trough.mass_kg": [3500, 3900]},
        max_time=0.5, min_time=0, window_periods=6,
    )
    assert len(r["point"]) == 4
    for name in ["synchronous_speed_rad_s", "body.trough.mass_kg", "omega_rad_s",
                 "foundation_force_N", "throw", "power_motors_W", "simulated_s"]:
        assert [float(x) for x in cols[name]] == list(r[name]), name
    assert [x == "true" for x in cols["converged"]] == list(r["converged"])
    assert cols["warnings"] == r["warnings"]


def test_errors_name_the_key_or_the_argument():
    with pytest.raises(vibrodyn.DescriptionError, match="body.trough.mas_kg"):
        vibrodyn.load(example("fig5/feeder_no_feed.toml"), set={"body.trough.mas_kg": 1.0})
    with pytest.raises(vibrodyn.DescriptionError, match="stiffness_n_per_m"):
        vibrodyn.loads("[machine]\nname = 'x'\n[[body]]\nname = 'b'\nmass_kg = 1.0\n"
                       "[[spring]]\nname = 's'\nfrom = 'b'\nto = 'ground'\nstiffness_n_per_m = 1e300\n")
    m = vibrodyn.load(example("feeder_frahm.toml"))
    with pytest.raises(vibrodyn.ArgumentError, match="max_time"):
        m.steady_state(max_time=-1)
    with pytest.raises(vibrodyn.ArgumentError, match="scheme"):
        m.steady_state(scheme="rk9")
    with pytest.raises(vibrodyn.BuildError, match="feed_mass"):
        vibrodyn.load(example("fig5/feeder_no_feed.toml")).steady_state(feed_mass=100.0)
    with pytest.raises(vibrodyn.SimulationError):
        m.steady_state(eccentricity=1e3, max_time=1.2, window_periods=6, min_time=0)
    assert issubclass(vibrodyn.SimulationError, vibrodyn.VibrodynError)


def test_set_get_and_parameters():
    m = vibrodyn.load(example("beta/feeder_frahm_beta.toml"))
    assert m.parameters["beta_deg"] == 30.0
    assert m.get("parameters.beta_deg") == 30.0
    m.set("parameters.beta_deg", 60)
    r = m.modes()
    assert "frequency_rad_s" in r and len(r["frequency_rad_s"]) > 0
    copy = m.copy().set("body.trough.mass_kg", 4200.0)
    assert copy.get("body.trough.mass_kg") == 4200.0
    assert m.get("body.trough.mass_kg") == 3700.0
    assert "beta_deg = 60" in m.to_toml()


def test_a_python_spring_gives_the_built_in_response():
    path = example("gallery/free_exciters.toml")
    text = open(path).read()
    # The horizontal coil (k = 2e6 N/m, c = 1e4 N s/m) as a Python law.
    builtin_part = text[text.index('[[spring]]\nname = "coil_horizontal"'):]
    python_part = (
        '[[element]]\nmodel = "python_spring"\nname = "coil_horizontal"\nfrom = "frame"\n'
        'to = "ground"\ndirection_angle_rad = 0.0\nlaw = "coil"\n'
    )
    calls = []

    def coil(elongation_m, rate_m_s):
        calls.append(1)
        return 2.0e6 * elongation_m + 1.0e4 * rate_m_s

    spring = vibrodyn.loads(text, origin="free_exciters")
    python = vibrodyn.loads(text.replace(builtin_part, python_part), origin="free_exciters_py",
                            laws={"coil": coil})
    a = spring.run(0.2, history_every=50, scheme="rk4:step_s=5e-5")
    b = python.run(0.2, history_every=50, scheme="rk4:step_s=5e-5")
    assert len(calls) > 1000
    for name in ["frame.x_m", "frame.y_m", "frame.theta_rad", "vibrator_2.phi_rad"]:
        assert np.allclose(a[name], b[name], rtol=1e-12, atol=1e-15), name


def test_a_failing_law_is_raised():
    def bad(elongation_m, rate_m_s):
        raise ValueError("no law here")

    text = (
        "[machine]\nname = 'm'\ngravity_m_per_s2 = [0.0, -9.81]\n"
        "[[body]]\nname = 'b'\nmass_kg = 1.0\n"
        "joint = { kind = 'prismatic', parent = 'ground', axis_angle_rad = 1.5707963267948966 }\n"
        "[[element]]\nmodel = 'python_spring'\nname = 'p'\nfrom = 'b'\nto = 'ground'\n"
        "direction_angle_rad = 1.5707963267948966\nlaw = 'bad'\n"
    )
    m = vibrodyn.loads(text, laws={"bad": bad})
    with pytest.raises(vibrodyn.SimulationError, match="no law here"):
        m.run(0.01, scheme="rk4:step_s=1e-3")
    with pytest.raises(vibrodyn.BuildError, match="law"):
        vibrodyn.loads(text).run(0.01)


def test_progress_is_reported_and_a_failing_callback_stops_the_run():
    m = vibrodyn.load(example("fig5/feeder_no_feed.toml"))
    seen = []
    m.steady_state(max_time=1.2, min_time=0, window_periods=6,
                   progress=lambda done, total: seen.append((done, total)))
    assert seen and all(total > 0 for _, total in seen)

    def stop(done, total):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        m.steady_state(max_time=40, scheme="rk4:step_s=1e-6", progress=stop)


def test_a_sweep_into_pandas():
    pandas = pytest.importorskip("pandas")
    r = vibrodyn.load(example("fig5/feeder_no_feed.toml")).sweep(
        omega=[104, 106], max_time=0.5, min_time=0, window_periods=6
    )
    frame = pandas.DataFrame(r)
    assert list(frame["synchronous_speed_rad_s"]) == [104.0, 106.0]
