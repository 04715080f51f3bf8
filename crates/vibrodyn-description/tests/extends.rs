//! `[machine] extends`: a variant machine over a base file.

use std::path::PathBuf;
use vibrodyn_description::{DescriptionError, MachineDescription};

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vibrodyn-extends-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const BASE: &str = "[machine]\nname = \"base\"\n[[body]]\nname = \"table\"\nmass_kg = 10.0\n\
[[spring]]\nname = \"mount\"\nfrom = \"table\"\nto = \"ground\"\nstiffness_n_per_m = 1.0e4\n";

#[test]
fn a_variant_adds_its_parts_after_the_base_and_replaces_the_header() {
    let d = dir("merge");
    std::fs::write(d.join("base.toml"), BASE).unwrap();
    std::fs::write(
        d.join("variant.toml"),
        "[machine]\nextends = \"base.toml\"\nname = \"variant\"\n[[body]]\nname = \"top\"\nmass_kg = 2.0\n\
         [[spring]]\nname = \"link\"\nfrom = \"top\"\nto = \"table\"\nstiffness_n_per_m = 5.0e3\n",
    )
    .unwrap();
    let m = MachineDescription::from_path(d.join("variant.toml")).unwrap();
    assert_eq!(m.machine.name, "variant");
    let bodies: Vec<&str> = m.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(bodies, ["table", "top"]);
    let springs: Vec<&str> = m.springs.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(springs, ["mount", "link"]);
}

#[test]
fn a_name_used_in_both_files_is_an_error_naming_the_key() {
    let d = dir("dup");
    std::fs::write(d.join("base.toml"), BASE).unwrap();
    std::fs::write(
        d.join("variant.toml"),
        "[machine]\nextends = \"base.toml\"\nname = \"v\"\n[[body]]\nname = \"table\"\nmass_kg = 2.0\n",
    )
    .unwrap();
    match MachineDescription::from_path(d.join("variant.toml")) {
        Err(DescriptionError::Invalid { key, rule, .. }) => {
            assert_eq!(key, "body[1].name");
            assert!(rule.contains("twice"), "{rule}");
        }
        other => panic!("expected a duplicate-name error, got {other:?}"),
    }
}

#[test]
fn a_cycle_and_a_missing_base_are_errors_and_text_cannot_extend() {
    let d = dir("cycle");
    std::fs::write(
        d.join("a.toml"),
        "[machine]\nextends = \"b.toml\"\nname = \"a\"\n",
    )
    .unwrap();
    std::fs::write(
        d.join("b.toml"),
        "[machine]\nextends = \"a.toml\"\nname = \"b\"\n",
    )
    .unwrap();
    let e = MachineDescription::from_path(d.join("a.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("machine.extends") && e.contains("cycle"), "{e}");
    std::fs::write(
        d.join("c.toml"),
        "[machine]\nextends = \"nowhere.toml\"\nname = \"c\"\n",
    )
    .unwrap();
    let e = MachineDescription::from_path(d.join("c.toml")).unwrap_err();
    assert!(matches!(e, DescriptionError::Io { .. }), "{e:?}");
    let e = MachineDescription::from_toml_str(
        "[machine]\nextends = \"x.toml\"\nname = \"t\"\n",
        "inline",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("machine.extends"), "{e}");
}
