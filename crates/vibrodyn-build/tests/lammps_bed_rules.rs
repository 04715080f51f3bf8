//! `[[feed]] model = "lammps_bed"`: it takes the table of `particle_bed` and refuses what LAMMPS
//! cannot run here (each refusal names its key); with the cargo feature `lammps` (Debian's
//! liblammps-dev), the bed it hands to LAMMPS is the native bed, and a machine runs with it.

use vibrodyn_build::{BuildError, CompiledMachine};
use vibrodyn_description::{DescriptionError, MachineDescription};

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
model = "lammps_bed"
name = "bed"
host = "trough"
mass_kg = 1.0
surface_extent_m = [-0.1, 0.1]
surface_y_m = 0.05
ends = { kind = "periodic" }
radii = { distribution = "uniform", min_m = 0.009, max_m = 0.011 }
particle = { shape = "sphere", density_kg_per_m3 = 2500.0 }
seed = 3
time_step_s = 1.0e-5
lammps_granular = { kn_pa = 7.326007e7, kt_pa = 9.049774e7, restitution = 0.8, tangential_damping_ratio = 1.0, friction_coefficient = 0.4 }
"#;

fn compile(text: &str) -> Result<CompiledMachine, BuildError> {
    let d = MachineDescription::from_toml_str(text, "test.toml")?;
    CompiledMachine::compile(&d, "test.toml")
}

fn invalid(text: &str) -> (String, String) {
    match compile(text) {
        Err(BuildError::Invalid { key, rule, .. })
        | Err(BuildError::Description(DescriptionError::Invalid { key, rule, .. })) => (key, rule),
        other => panic!("expected a validation error, got {other:?}"),
    }
}

#[test]
fn what_lammps_cannot_run_is_refused_by_key() {
    let cases: &[(&str, &str, &str, &str)] = &[
        (
            r#"particle = { shape = "sphere", density_kg_per_m3 = 2500.0 }"#,
            r#"particle = { shape = "disc", density_kg_per_m3 = 2500.0, thickness_m = 0.05 }"#,
            "feed.bed.particle.shape",
            "spheres only",
        ),
        (
            r#"ends = { kind = "periodic" }"#,
            r#"ends = { kind = "walls", height_m = 0.1 }"#,
            "feed.bed.ends",
            "periodic",
        ),
        (
            "lammps_granular = { kn_pa = 7.326007e7, kt_pa = 9.049774e7, restitution = 0.8, tangential_damping_ratio = 1.0, friction_coefficient = 0.4 }",
            r#"contact.normal = { law = "hertz_stajerman", stiffness_n_per_m_pow_p = 1.0e9, exponent_p = 1.5, restitution = 0.13, rate_regularisation_m_per_s = 1.0e-3 }
contact.tangential = { law = "cundall_strack", tangential_stiffness_n_per_m = 1.0e6, tangential_damping_n_s_per_m = 20.0, friction_coefficient = 0.4 }"#,
            "feed.bed.lammps_granular",
            "lammps_granular",
        ),
        // The table's own rules are those of `particle_bed`.
        ("mass_kg = 1.0", "mass_kg = -1.0", "feed.bed.mass_kg", "positive"),
    ];
    for (from, to, key, words) in cases {
        assert!(BED.contains(from), "{from}");
        let (k, rule) = invalid(&BED.replace(from, to));
        assert_eq!(&k, key, "{to}: {rule}");
        assert!(rule.contains(words), "{to}: {rule}");
    }
}

#[cfg(not(feature = "lammps"))]
#[test]
fn without_the_feature_the_build_says_how_to_get_it() {
    let (key, rule) = invalid(BED);
    assert_eq!(key, "feed.bed.model");
    assert!(
        rule.contains("liblammps-dev") && rule.contains("lammps"),
        "{rule}"
    );
}

#[cfg(feature = "lammps")]
#[test]
fn a_machine_runs_with_the_lammps_bed_of_the_native_bed() {
    use vibrodyn_integrate::{integrate, NoObserver, Scheme};
    let m = compile(BED).unwrap();
    let native =
        compile(&BED.replace("model = \"lammps_bed\"", "model = \"particle_bed\"")).unwrap();
    let (_, feed) = m.feeds().next().unwrap();
    let (_, twin) = native.feeds().next().unwrap();
    assert_eq!(feed.dof(), 0);
    assert!(feed.keeps_history());
    assert!((feed.mass_kg() - twin.mass_kg()).abs() <= 1e-12 * twin.mass_kg());
    // A free trough and its bed fall together for 0.02 s: the coupled run goes through, the
    // state stays finite, and the trough falls as g t^2 / 2 (the bed, 1 % of its mass, resting
    // on it, loads it little).
    let mut system = m.system();
    let (q0, v0) = system.initial_state(&[0.0, 0.0, 0.0], &[0.0, 0.0, 0.0]);
    let mut state = vibrodyn_integrate::State::new(q0, v0);
    let scheme: Scheme = "rk4:step_s=1e-5".parse().unwrap();
    integrate(&mut system, &scheme, 0.0, 0.02, &mut state, &mut NoObserver).unwrap();
    assert!(state.q.iter().chain(&state.v).all(|x| x.is_finite()));
    let fall = 0.5 * 9.81 * 0.02f64.powi(2);
    let y_trough = state.q[1];
    assert!((y_trough + fall).abs() < 0.2 * fall, "trough at {y_trough}");
}
