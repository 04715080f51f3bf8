//! The scheme advised for a description: the machine's own without a feed of dynamics of its
//! own, each built-in feed model's measured advice, the finest of several, and the library
//! default for a user's feed model that states none.

use vibrodyn_build::{
    advise_scheme, BuildError, BuiltFeed, FeedBuilder, FeedContext, MachineParts, Registry,
    MACHINE_SCHEME,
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
fn the_machine_alone_and_rigid_feeds_keep_the_machines_scheme() {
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
    assert_eq!(scheme, "rk4:step_s=1.25e-5");
    assert!(reason.starts_with("feed `columns`"), "{reason}");
    assert_eq!(advice(&[BED], r).0, "velocity_verlet:step_s=2e-5");
    // Both: the smaller step, in either order.
    assert_eq!(advice(&[BED, COLUMNS], r).0, "rk4:step_s=1.25e-5");
    assert_eq!(advice(&[COLUMNS, BED], r).0, "rk4:step_s=1.25e-5");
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
