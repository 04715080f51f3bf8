//! The scheme advised for a description: the machine's own without a feed of dynamics of its
//! own, each built-in feed model's measured advice, the finest of several, and the library
//! default for a user's feed model that states none.

use vibrodyn_build::{
    advise_scheme, advise_scheme_up_to, machine_step_s, BuildError, BuiltFeed, FeedBuilder,
    FeedContext, MachineParts, Registry, MACHINE_SCHEME, MACHINE_STEP_RAD,
};
use vibrodyn_description::MachineDescription;
use vibrodyn_integrate::DEFAULT_SCHEME;

const MACHINE: &str = r#"
[machine]
name = "trough on a spring"

[[body]]
name = "trough"
mass_kg = 100.0
inertia_kg_m2 = 1.0
joint = { kind = "free", parent = "ground" }
"#;

const COLUMNS: &str = r#"
[[feed]]
model = "columns"
name = "columns"
host = "trough"
mass_kg = 400.0
"#;

const BED: &str = r#"
[[feed]]
model = "particle_bed"
name = "bed"
host = "trough"
mass_kg = 10.0
time_step_s = 2.0e-5
"#;

/// The advice for `MACHINE` with `feeds` appended, from `registry`.
fn advice(feeds: &[&str], registry: &Registry) -> (String, String) {
    let text = std::iter::once(MACHINE)
        .chain(feeds.iter().copied())
        .collect::<String>();
    let d = MachineDescription::from_toml_str(&text, "advice").unwrap();
    let a = advise_scheme(&d, registry);
    (a.scheme, a.reason)
}

#[test]
fn a_machine_of_unknown_time_scales_keeps_the_conservative_step_with_or_without_rigid_feeds() {
    let r = Registry::standard();
    assert_eq!(advice(&[], r).0, MACHINE_SCHEME);
    let added =
        "\n[[feed]]\nmodel = \"added_mass\"\nname = \"m\"\nhost = \"trough\"\nmass_kg = 5.0\n";
    assert_eq!(advice(&[added], r).0, MACHINE_SCHEME);
}

#[test]
fn each_feed_model_gives_its_measured_scheme_and_the_finest_wins() {
    let r = Registry::standard();
    let (scheme, reason) = advice(&[COLUMNS], r);
    assert_eq!(scheme, "split_rk4:step_s=2e-4");
    assert!(reason.starts_with("feed `columns`"), "{reason}");
    assert_eq!(advice(&[BED], r).0, "velocity_verlet:step_s=2e-5");
    // Both: the splitting scheme needs every feed to split, so the columns take their plain
    // scheme beside the bed; then the smaller step, in either order.
    assert_eq!(advice(&[BED, COLUMNS], r).0, "rk4:step_s=1.25e-5");
    assert_eq!(advice(&[COLUMNS, BED], r).0, "rk4:step_s=1.25e-5");
    assert!(advice(&[COLUMNS, BED], r)
        .1
        .contains("with the other feeds"));
    // Two column feeds agree: the splitting scheme.
    let second = COLUMNS.replace("name = \"columns\"", "name = \"more\"");
    assert_ne!(second, COLUMNS, "the second feed has its own name");
    assert_eq!(advice(&[COLUMNS, &second], r).0, "split_rk4:step_s=2e-4");
    // A bed without a usable step: the library default (the build reports the key).
    let bad = BED.replace("time_step_s = 2.0e-5", "time_step_s = \"fast\"");
    assert_eq!(advice(&[&bad], r).0, DEFAULT_SCHEME);
    // A model the registry does not know is skipped (compiling reports it).
    let unknown = COLUMNS.replace("\"columns\"", "\"no_such_model\"");
    assert_eq!(advice(&[&unknown], r).0, MACHINE_SCHEME);
}

/// A user's feed model that states no scheme.
struct Silent;

impl FeedBuilder for Silent {
    fn model(&self) -> &'static str {
        "silent"
    }

    fn build(&self, _c: &FeedContext<'_>) -> Result<BuiltFeed, BuildError> {
        Ok(BuiltFeed::Parts(MachineParts::default()))
    }
}

#[test]
fn a_feed_model_that_states_no_scheme_gets_the_library_default() {
    let mut r = Registry::builtin();
    r.add_feed(Box::new(Silent));
    let silent = COLUMNS.replace("\"columns\"", "\"silent\"");
    let (scheme, reason) = advice(&[&silent], &r);
    assert_eq!(scheme, DEFAULT_SCHEME);
    assert!(reason.contains("`silent`"), "{reason}");
}

/// `MACHINE` with the trough on a vertical spring of `stiffness` N/m (no feed, no excitation).
fn on_a_spring(stiffness: f64) -> MachineDescription {
    let text = format!(
        "{MACHINE}\n[[spring]]\nname = \"k\"\nfrom = \"trough\"\nto = \"ground\"\n\
         from_point_m = [0.0, 0.0]\nto_point_m = [0.0, 0.0]\n\
         geometry = {{ kind = \"fixed_direction\", direction_angle_rad = 1.5707963267948966 }}\n\
         stiffness_n_per_m = {stiffness:e}\n"
    );
    MachineDescription::from_toml_str(&text, "advice").unwrap()
}

#[test]
fn the_machines_own_step_resolves_its_fastest_mode_and_the_top_speed() {
    let r = Registry::standard();
    // 100 kg on 1e6 N/m: 100 rad/s, the only elastic mode (the free body's others are rigid).
    let d = on_a_spring(1e6);
    let a = advise_scheme(&d, r);
    assert_eq!(a.scheme, format!("rk4:step_s={:e}", machine_step_s(100.0)));
    assert!(a.reason.contains("100.0 rad/s"), "{}", a.reason);
    // A stiffer spring shortens it by the square root.
    let stiff = advise_scheme(&on_a_spring(1e8), r);
    assert_eq!(
        stiff.scheme,
        format!("rk4:step_s={:e}", machine_step_s(1000.0))
    );
    // A sweep above the mode: its top speed sets the step; below it, the mode does.
    let high = advise_scheme_up_to(&d, r, Some(400.0));
    assert_eq!(
        high.scheme,
        format!("rk4:step_s={:e}", machine_step_s(400.0))
    );
    assert_eq!(advise_scheme_up_to(&d, r, Some(50.0)).scheme, a.scheme);
    // A rotor turned at a prescribed 400 rad/s beside a motor-driven one at 100 rad/s is an
    // excitation the step resolves.
    let rotors = "[[rotor]]\nname = \"m\"\nbody = \"trough\"\nat_m = [0.0, 0.0]\nmass_kg = 1.0\n\
                  eccentricity_m = 0.01\n\n[[motor]]\nname = \"motor\"\nrotor = \"m\"\n\
                  stall_torque_n_m = 100.0\nsynchronous_speed_rad_s = 100.0\n\
                  stall_speed_rad_s = 80.0\n\n[[rotor]]\nname = \"r\"\nbody = \"trough\"\n\
                  at_m = [0.0, 0.0]\nmass_kg = 1.0\neccentricity_m = 0.01\n\
                  coordinate = { kind = \"prescribed_rate\", rate = -400.0 }\n";
    let mut driven = d.clone();
    let parts = MachineDescription::from_toml_str(&format!("{MACHINE}{rotors}"), "r").unwrap();
    driven.rotors = parts.rotors;
    driven.motors = parts.motors;
    assert_eq!(
        advise_scheme(&driven, r).scheme,
        format!("rk4:step_s={:e}", machine_step_s(400.0))
    );
    // An added mass is part of the machine: 105 kg on the spring.
    let mut loaded = d.clone();
    loaded.feeds.push(vibrodyn_description::FeedDescription {
        model: "added_mass".into(),
        name: "m".into(),
        host: "trough".into(),
        mass_kg: 5.0,
        parameters: Default::default(),
    });
    let w = (1e6f64 / 105.0).sqrt();
    assert_eq!(
        advise_scheme(&loaded, r).scheme,
        format!("rk4:step_s={:e}", machine_step_s(w))
    );
}

#[test]
fn the_machines_own_step_is_the_rule_rounded_down_to_two_digits() {
    for w in [1.0, 100.0, 170.8, 333.3, 1e4] {
        let h = machine_step_s(w);
        let rule = MACHINE_STEP_RAD / w;
        assert!(h <= rule && h > 0.9 * rule, "{w}: {h} against {rule}");
        let text = format!("{h:e}");
        let digits = text.split('e').next().unwrap().replace(['.', '-'], "");
        assert!(digits.len() <= 2, "{w}: {text}");
    }
    assert_eq!(machine_step_s(170.8), 1.4e-3);
}
