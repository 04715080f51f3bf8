//! Config parsing: serde (TOML) and the CLI `FromStr` syntax, good and bad inputs.

use serde::Deserialize;
use vibrodyn_integrate::{ConfigError, RunOptions, Scheme};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    integrator: Scheme,
    #[serde(default)]
    run: RunOptions,
}

fn parse(text: &str) -> Result<File, String> {
    toml::from_str::<File>(text).map_err(|e| e.to_string())
}

#[test]
fn good_toml_configs() {
    let f = parse("[integrator]\nscheme = \"dopri5\"\nrtol = 1e-8\natol = 1e-10\n").unwrap();
    let Scheme::Dopri5(c) = f.integrator else {
        panic!()
    };
    assert_eq!((c.rtol, c.atol, c.safety), (1e-8, 1e-10, 0.9));
    assert_eq!(f.run, RunOptions::default());

    let f = parse(
        "[integrator]\nscheme = \"hht_alpha\"\nstep_s = 1e-3\nalpha = -0.2\n[run]\noutput_interval_s = 0.01\n",
    )
    .unwrap();
    let Scheme::HhtAlpha(c) = f.integrator else {
        panic!()
    };
    assert_eq!((c.step_s, c.alpha), (1e-3, -0.2));
    approx::assert_abs_diff_eq!(c.gamma_value(), 0.7, epsilon = 1e-15);
    approx::assert_abs_diff_eq!(c.beta_value(), 0.36, epsilon = 1e-15);
    assert_eq!(f.run.output_interval_s, Some(0.01));

    for name in Scheme::NAMES {
        let f = parse(&format!("[integrator]\nscheme = \"{name}\"\n")).unwrap();
        assert_eq!(f.integrator.name(), name);
    }
    let f = parse("[integrator]\nscheme = \"velocity_verlet\"\nstep_s = 2e-5\n").unwrap();
    assert_eq!(f.integrator.step_s(), Some(2e-5));
}

#[test]
fn bad_toml_configs_name_the_key_and_rule() {
    let e = parse("[integrator]\nscheme = \"rk4\"\nstepsize = 1e-3\n").unwrap_err();
    eprintln!("unknown key: {e}");
    assert!(e.contains("stepsize"), "{e}");
    let e = parse("[integrator]\nscheme = \"rk4\"\nstep_s = -1e-3\n").unwrap_err();
    eprintln!("negative step: {e}");
    assert!(e.contains("step_s") && e.contains("> 0"), "{e}");
    let e = parse("[integrator]\nscheme = \"dopri5\"\nrtol = 0.0\n").unwrap_err();
    assert!(e.contains("rtol") && e.contains("> 0"), "{e}");
    let e = parse("[integrator]\nscheme = \"hht_alpha\"\nalpha = -0.5\n").unwrap_err();
    assert!(e.contains("alpha") && e.contains("[-1/3, 0]"), "{e}");
    let e = parse("[integrator]\nscheme = \"hht_alpha\"\nalpha = 0.1\n").unwrap_err();
    assert!(e.contains("alpha"), "{e}");
    let e = parse("[integrator]\nscheme = \"euler\"\n").unwrap_err();
    assert!(e.contains("euler"), "{e}");
    let e = parse("[integrator]\nscheme = \"rk4\"\n[run]\ndivergence = 3.0\n").unwrap_err();
    assert!(e.contains("divergence"), "{e}");
    let e = parse("[integrator]\nstep_s = 1e-3\n").unwrap_err();
    assert!(e.contains("scheme"), "{e}");
}

#[test]
fn cli_syntax() {
    let s: Scheme = "rk4".parse().unwrap();
    assert_eq!(s.step_s(), Some(1e-4));
    let s: Scheme = "hht_alpha:step_s=1e-4, alpha=-0.3".parse().unwrap();
    assert_eq!(s.step_s(), Some(1e-4));
    let s: Scheme = "dopri5:rtol=1e-8,max_step_s=1e-3".parse().unwrap();
    let Scheme::Dopri5(c) = s else { panic!() };
    assert_eq!((c.rtol, c.max_step_s), (1e-8, Some(1e-3)));
    // Display round-trips.
    for text in [
        "symplectic_euler:step_s=3e-5",
        "dopri5:rtol=1e-7",
        "hht_alpha:alpha=-0.05",
    ] {
        let s: Scheme = text.parse().unwrap();
        let again: Scheme = s.to_string().parse().unwrap();
        assert_eq!(s, again, "{s}");
    }

    assert!(matches!(
        "leapfrog".parse::<Scheme>(),
        Err(ConfigError::UnknownScheme { .. })
    ));
    let e = "rk4:step_s=-1".parse::<Scheme>().unwrap_err();
    assert_eq!(
        e,
        ConfigError::Invalid {
            key: "step_s",
            value: -1.0,
            rule: "must be finite and > 0"
        }
    );
    assert!(e.to_string().contains("`step_s`"));
    let e = "rk4:rtol=1e-6".parse::<Scheme>().unwrap_err();
    assert!(matches!(e, ConfigError::UnknownKey { .. }), "{e}");
    assert!(e.to_string().contains("rtol") && e.to_string().contains("step_s"));
    let e = "dopri5:rtol=abc".parse::<Scheme>().unwrap_err();
    assert!(matches!(e, ConfigError::BadValue { .. }), "{e}");
    let e = "dopri5:safety=1.5".parse::<Scheme>().unwrap_err();
    assert!(e.to_string().contains("safety"));
    let e = "hht_alpha:gamma=0.4".parse::<Scheme>().unwrap_err();
    assert!(e.to_string().contains("gamma"));
    let e = "hht_alpha:max_newton_iter=0".parse::<Scheme>().unwrap_err();
    assert!(e.to_string().contains("max_newton_iter"));
}

#[test]
fn run_options_validate() {
    let bad = RunOptions {
        output_interval_s: Some(-1.0),
        ..RunOptions::default()
    };
    assert!(bad
        .validate()
        .unwrap_err()
        .to_string()
        .contains("output_interval_s"));
}
