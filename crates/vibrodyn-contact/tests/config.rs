//! Configuration parsing (TOML), validation errors, the species pair table, and property tests.

use proptest::prelude::*;
use vibrodyn_contact::{
    ConfigError, ContactParameters, ContactState, ContactTable, ContactTableConfig, CundallStrack,
    HertzStajerman, HuntCrossley, LinearSpringDashpot, NormalContactLaw, NormalLaw, NormalState,
    RegularisedCoulomb, Species, TableError, TangentialContactLaw, TangentialLaw, TangentialState,
};

#[test]
fn parses_every_law() {
    let hs: NormalLaw = toml::from_str(
        "law = 'hertz_stajerman'\nstiffness_n_per_m_pow_p = 1e6\nexponent_p = 1.5\nrestitution = 0.13",
    )
    .unwrap();
    assert_eq!(
        hs,
        NormalLaw::HertzStajerman(HertzStajerman {
            k_h: 1e6,
            p: 1.5,
            restitution: 0.13,
            rate_regularisation: 0.0,
        })
    );
    assert!(hs.validate().is_ok());
    assert_eq!(hs.tag(), "hertz_stajerman");

    let hc: NormalLaw = toml::from_str(
        "law = 'hunt_crossley'\nstiffness_n_per_m_pow_p = 1e6\nexponent_p = 1.5\ndamping_s_per_m = 0.2",
    )
    .unwrap();
    assert!(matches!(hc, NormalLaw::HuntCrossley(HuntCrossley { damping, .. }) if damping == 0.2));

    let lin: NormalLaw = toml::from_str(
        "law = 'linear_spring_dashpot'\nstiffness_n_per_m = 1e5\ndamping_n_s_per_m = 3.0",
    )
    .unwrap();
    assert_eq!(lin, LinearSpringDashpot { k: 1e5, c: 3.0 }.into());

    let rc: TangentialLaw = toml::from_str(
        "law = 'regularised_coulomb'\nfriction_coefficient = 0.4\nregularisation_velocity_m_per_s = 1e-3",
    )
    .unwrap();
    assert_eq!(
        rc,
        RegularisedCoulomb {
            mu: 0.4,
            v_eps: 1e-3
        }
        .into()
    );

    // Tangential dashpot is optional.
    let cs: TangentialLaw = toml::from_str(
        "law = 'cundall_strack'\ntangential_stiffness_n_per_m = 1e4\nfriction_coefficient = 0.4",
    )
    .unwrap();
    assert_eq!(
        cs,
        CundallStrack {
            k_t: 1e4,
            c_t: 0.0,
            mu: 0.4
        }
        .into()
    );

    let none: TangentialLaw = toml::from_str("law = 'frictionless'").unwrap();
    assert_eq!(none, TangentialLaw::default());
}

#[test]
fn unknown_key_is_rejected_by_name() {
    let err = toml::from_str::<NormalLaw>(
        "law = 'hertz_stajerman'\nstiffness_n_per_m_pow_p = 1e6\nexponent_p = 1.5\nrestitution = 0.13\nstifness = 3",
    )
    .unwrap_err()
    .to_string();
    println!("{err}");
    assert!(err.contains("stifness"), "{err}");

    let err = toml::from_str::<TangentialLaw>("law = 'frictionless'\nfriction_coefficient = 0.4")
        .unwrap_err()
        .to_string();
    assert!(err.contains("friction_coefficient"), "{err}");

    let err = toml::from_str::<NormalLaw>("law = 'hertz'\nexponent_p = 1.5")
        .unwrap_err()
        .to_string();
    println!("{err}");
    assert!(err.contains("hertz"), "{err}");

    let err = toml::from_str::<NormalLaw>("law = 'hertz_stajerman'\nexponent_p = 1.5")
        .unwrap_err()
        .to_string();
    assert!(err.contains("stiffness_n_per_m_pow_p"), "{err}");
}

#[test]
fn bad_values_name_key_and_rule() {
    let law: NormalLaw = toml::from_str(
        "law = 'hertz_stajerman'\nstiffness_n_per_m_pow_p = 1e6\nexponent_p = 1.5\nrestitution = 1.5",
    )
    .unwrap();
    let err = law.validate().unwrap_err();
    assert_eq!(
        err,
        ConfigError::InvalidParameter {
            law: "hertz_stajerman",
            key: "restitution",
            value: 1.5,
            rule: "must be in (0, 1]"
        }
    );
    let msg = err.to_string();
    println!("{msg}");
    assert!(msg.contains("restitution") && msg.contains("(0, 1]"));

    let cases: [(Result<(), ConfigError>, &str); 6] = [
        (
            HertzStajerman::new(0.0, 1.5, 0.5).map(|_| ()),
            "stiffness_n_per_m_pow_p",
        ),
        (HertzStajerman::new(1.0, 0.9, 0.5).map(|_| ()), "exponent_p"),
        (
            HuntCrossley::new(1.0, 1.5, -1.0).map(|_| ()),
            "damping_s_per_m",
        ),
        (
            LinearSpringDashpot::new(1.0, f64::NAN).map(|_| ()),
            "damping_n_s_per_m",
        ),
        (
            RegularisedCoulomb::new(0.4, 0.0).map(|_| ()),
            "regularisation_velocity_m_per_s",
        ),
        (
            CundallStrack::new(1.0, 0.0, -0.1).map(|_| ()),
            "friction_coefficient",
        ),
    ];
    for (result, key) in cases {
        match result {
            Err(ConfigError::InvalidParameter { key: k, .. }) => assert_eq!(k, key),
            other => panic!("expected error on {key}, got {other:?}"),
        }
    }
}

const TABLE: &str = r#"
[[species]]
name = "tray"

[[species]]
name = "grain"
density_kg_per_m3 = 1400.0

[[pair]]
species = ["tray", "grain"]
normal = { law = "hertz_stajerman", stiffness_n_per_m_pow_p = 1e6, exponent_p = 1.5, restitution = 0.13 }
tangential = { law = "regularised_coulomb", friction_coefficient = 0.4, regularisation_velocity_m_per_s = 1e-3 }

[[pair]]
species = ["grain", "grain"]
[pair.normal]
law = "hertz_stajerman"
stiffness_n_per_m_pow_p = 5e5
exponent_p = 1.5
restitution = 0.13
"#;

#[test]
fn species_table_from_toml() {
    let config: ContactTableConfig = toml::from_str(TABLE).unwrap();
    let table = ContactTable::from_config(config).unwrap();
    let tray = table.species_id("tray").unwrap();
    let grain = table.species_id("grain").unwrap();
    assert_eq!(table.len(), 2);
    assert_eq!(
        table.species(grain).unwrap().density_kg_per_m3,
        Some(1400.0)
    );
    // Symmetric lookup.
    assert_eq!(
        table.get(tray, grain).unwrap(),
        table.get(grain, tray).unwrap()
    );
    assert_eq!(
        table
            .get(tray, grain)
            .unwrap()
            .tangential
            .friction_coefficient(),
        0.4
    );
    // Missing tangential defaults to frictionless.
    assert_eq!(
        table.get(grain, grain).unwrap().tangential,
        TangentialLaw::default()
    );
    // Missing pair is an error naming both species.
    let err = table.get(tray, tray).unwrap_err();
    assert_eq!(
        err,
        TableError::MissingPair {
            a: "tray".into(),
            b: "tray".into()
        }
    );
    assert!(err.to_string().contains("tray"));
    assert!(table.check_complete().is_err());
    assert!(
        matches!(table.get_by_name("tray", "sand"), Err(TableError::UnknownSpecies(s)) if s == "sand")
    );
}

#[test]
fn species_table_rejects_bad_config() {
    let bad_value = TABLE.replace("restitution = 0.13 }", "restitution = 0.0 }");
    let err = ContactTable::from_config(toml::from_str(&bad_value).unwrap()).unwrap_err();
    println!("{err}");
    assert!(matches!(err, TableError::InvalidPair { .. }));
    assert!(err.to_string().contains("restitution"));

    let unknown = TABLE.replace("[\"grain\", \"grain\"]", "[\"grain\", \"sand\"]");
    let err = ContactTable::from_config(toml::from_str(&unknown).unwrap()).unwrap_err();
    assert_eq!(err, TableError::UnknownSpecies("sand".into()));

    let dup = TABLE.replace("[\"grain\", \"grain\"]", "[\"grain\", \"tray\"]");
    let err = ContactTable::from_config(toml::from_str(&dup).unwrap()).unwrap_err();
    assert!(matches!(err, TableError::DuplicatePair { .. }));

    let typo = TABLE.replace("density_kg_per_m3", "density");
    assert!(toml::from_str::<ContactTableConfig>(&typo).is_err());

    let extra = TABLE.replace(
        "species = [\"grain\", \"grain\"]",
        "species = [\"grain\", \"grain\"]\ncolour = 3",
    );
    assert_ne!(extra, TABLE);
    let err = toml::from_str::<ContactTableConfig>(&extra)
        .unwrap_err()
        .to_string();
    assert!(err.contains("colour"), "{err}");

    let nested = TABLE.replace(
        "exponent_p = 1.5\nrestitution",
        "exponent_p = 1.5\nrestitutoin = 0.1\nrestitution",
    );
    assert_ne!(nested, TABLE);
    let err = toml::from_str::<ContactTableConfig>(&nested)
        .unwrap_err()
        .to_string();
    assert!(err.contains("restitutoin"), "{err}");

    let mut table = ContactTable::new();
    table.add_species(Species::named("a")).unwrap();
    assert!(matches!(
        table.add_species(Species::named("a")),
        Err(TableError::DuplicateSpecies(_))
    ));
}

#[test]
fn combined_evaluation() {
    let params = ContactParameters::new(
        HertzStajerman::new(1e6, 1.5, 0.13).unwrap(),
        RegularisedCoulomb::new(0.4, 1e-3).unwrap(),
    )
    .unwrap();
    let mut state = ContactState::default();
    let f = params.evaluate(1e-4, 0.1, 1.0, 1e-5, &mut state);
    assert!((f.normal - 1e6 * 1e-6).abs() < 1e-12);
    assert!((f.tangential + 0.4 * f.normal).abs() < 1e-12);
    assert_eq!(state.normal.max_overlap, 1e-4);
    assert!(params.stable_time_step(1e-4, 0.01).is_finite());
    // One contact state is a few words: cheap to keep in a Vec.
    assert!(std::mem::size_of::<ContactState>() <= 32);
}

fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL | prop::num::f64::ZERO,
        -1.0f64..1.0,
        -1e-3f64..1e-3,
    ]
}

fn normal_law() -> impl Strategy<Value = NormalLaw> {
    prop_oneof![
        (1e-3f64..1e12, 1.0f64..3.0, 1e-3f64..=1.0).prop_map(|(k, p, r)| HertzStajerman::new(
            k, p, r
        )
        .unwrap()
        .into()),
        (1e-3f64..1e12, 1.0f64..3.0, 0.0f64..1e3)
            .prop_map(|(k, p, a)| HuntCrossley::new(k, p, a).unwrap().into()),
        (1e-3f64..1e12, 0.0f64..1e6)
            .prop_map(|(k, c)| LinearSpringDashpot::new(k, c).unwrap().into()),
    ]
}

fn tangential_law() -> impl Strategy<Value = TangentialLaw> {
    prop_oneof![
        (0.0f64..2.0, 1e-9f64..1.0)
            .prop_map(|(mu, v)| RegularisedCoulomb::new(mu, v).unwrap().into()),
        (1e-3f64..1e9, 0.0f64..1e4, 0.0f64..2.0).prop_map(|(k, c, mu)| CundallStrack::new(
            k, c, mu
        )
        .unwrap()
        .into()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig {
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn normal_force_never_negative_or_nan(law in normal_law(), d in finite(), dd in finite()) {
        let mut state = NormalState::default();
        let f = law.force(d, dd, &mut state);
        prop_assert!(!f.is_nan(), "{law:?} δ={d} δ̇={dd} -> {f}");
        prop_assert!(f >= 0.0, "{law:?} δ={d} δ̇={dd} -> {f}");
        if d <= 0.0 {
            prop_assert_eq!(f, 0.0);
        }
        prop_assert!(!state.max_overlap.is_nan());
    }

    #[test]
    fn tangential_force_bounded_by_coulomb(
        law in tangential_law(),
        n in prop_oneof![0.0f64..1e6, finite()],
        steps in prop::collection::vec((finite(), 0.0f64..1e-2), 1..8),
    ) {
        let mu = law.friction_coefficient();
        let mut state = TangentialState::default();
        for (v, dt) in steps {
            let t = law.force(n, v, dt, &mut state);
            prop_assert!(!t.is_nan(), "{law:?} N={n} v={v} -> {t}");
            prop_assert!(t.abs() <= mu * n.max(0.0) * (1.0 + 1e-12), "{law:?} N={n} v={v} -> {t}");
            prop_assert!(!state.elongation.is_nan());
        }
    }
}
