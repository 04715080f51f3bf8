//! The steady-state engine's bounds and warnings (docs/limits.md) on the machine of Fig. 5:
//! `max_s` is a hard limit, a window longer than it is refused, the step count and the wall
//! clock stop a run with their reason, an explicit step beyond the stated stability limit is
//! flagged, and so are an adaptive scheme's uneven steps measured too far apart.

use vibrodyn_analysis::{
    run_point, steady_state, LimitError, Settings, SteadyStateError, SteadyStateOptions, Warning,
};
use vibrodyn_build::CompiledMachine;
use vibrodyn_description::MachineDescription;

fn example(name: &str) -> (MachineDescription, String) {
    let path = format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"));
    (MachineDescription::from_path(&path).unwrap(), path)
}

fn short() -> SteadyStateOptions {
    SteadyStateOptions {
        periods_per_window: 4,
        settle_min_s: 0.0,
        max_s: 0.5,
        tolerance: 1e-12,
        ..Default::default()
    }
}

#[test]
fn max_s_is_a_hard_limit_on_simulated_time() {
    let (d, path) = example("fig5/feeder_no_feed.toml");
    let r = run_point(&d, &path, &Settings::default(), &short()).unwrap();
    // Four-period windows at about 106 rad/s are 0.237 s: two fit, a third would end late.
    assert_eq!(r.windows, 2, "{r:?}");
    assert!(r.simulated_s <= 0.5 && !r.converged);
    assert!(r
        .warnings
        .iter()
        .any(|w| matches!(w, Warning::NotConverged { windows: 2, .. })));
}

#[test]
fn a_first_window_longer_than_max_s_is_refused() {
    let (d, path) = example("fig5/feeder_no_feed.toml");
    let options = SteadyStateOptions {
        max_s: 0.2,
        ..short()
    };
    let e = run_point(&d, &path, &Settings::default(), &options).unwrap_err();
    assert!(
        matches!(e, SteadyStateError::WindowTooLong { periods: 4, .. }),
        "{e}"
    );
}

#[test]
fn the_step_count_and_the_clock_stop_a_run() {
    let (d, path) = example("fig5/feeder_no_feed.toml");
    let m = CompiledMachine::compile(&d, &path).unwrap();
    let too_fine = SteadyStateOptions {
        scheme: "rk4:step_s=1e-9".into(),
        ..short()
    };
    assert!(matches!(
        steady_state(&m, &too_fine),
        Err(SteadyStateError::Limit(LimitError::TooManySteps { .. }))
    ));
    let adaptive = SteadyStateOptions {
        scheme: "dopri5:rtol=1e-6".into(),
        max_steps: 50,
        ..short()
    };
    assert!(matches!(
        steady_state(&m, &adaptive),
        Err(SteadyStateError::Limit(LimitError::StepsUsed {
            max_steps: 50,
            ..
        }))
    ));
    let clock = SteadyStateOptions {
        max_wall_s: Some(0.0),
        ..short()
    };
    assert!(matches!(
        steady_state(&m, &clock),
        Err(SteadyStateError::Limit(LimitError::WallTime { .. }))
    ));
}

#[test]
fn a_step_beyond_the_stability_limit_is_flagged() {
    let (d, path) = example("feeder_frahm.toml");
    let m = CompiledMachine::compile(&d, &path).unwrap();
    let limit = vibrodyn_analysis::step_limit_s(&m).expect("the columns report their period");
    let scheme: vibrodyn_integrate::Scheme =
        format!("rk4:step_s={:e}", 2.0 * limit).parse().unwrap();
    assert!(matches!(
        vibrodyn_analysis::step_warning(&m, &scheme),
        Some(Warning::StepBeyondLimit { .. })
    ));
    let fine: vibrodyn_integrate::Scheme = format!("rk4:step_s={:e}", 0.5 * limit).parse().unwrap();
    assert!(vibrodyn_analysis::step_warning(&m, &fine).is_none());
    let implicit: vibrodyn_integrate::Scheme = format!("hht_alpha:step_s={:e}", 2.0 * limit)
        .parse()
        .unwrap();
    assert!(vibrodyn_analysis::step_warning(&m, &implicit).is_none());
    // The splitting scheme's explicit part sees the elastic contacts only, not the rates of the
    // regularisations it solves implicitly: a longer limit, checked in its turn.
    let split = vibrodyn_analysis::split_step_limit_s(&m).expect("the columns' elastic period");
    assert!(
        split > 4.0 * limit,
        "split limit {split:e} s, explicit {limit:e} s"
    );
    let within: vibrodyn_integrate::Scheme = format!("split_rk4:step_s={:e}", 0.5 * split)
        .parse()
        .unwrap();
    assert!(vibrodyn_analysis::step_warning(&m, &within).is_none());
    let beyond: vibrodyn_integrate::Scheme = format!("split_rk4:step_s={:e}", 2.0 * split)
        .parse()
        .unwrap();
    assert!(matches!(
        vibrodyn_analysis::step_warning(&m, &beyond),
        Some(Warning::StepBeyondLimit { .. })
    ));
}

/// An adaptive scheme whose long, uneven steps are measured too far apart is flagged, with an
/// estimate of the quadrature error that covers the error it makes against a converged fixed
/// step; equal steps measured as far apart are not flagged (and are accurate).
#[test]
fn coarse_uneven_sampling_is_flagged_with_an_estimate_that_covers_its_error() {
    let (mut d, path) = example("fig5/feeder_no_feed.toml");
    d.motors
        .iter_mut()
        .for_each(|m| m.synchronous_speed_rad_s = 104.0);
    let m = CompiledMachine::compile(&d, &path).unwrap();
    let run = |scheme: &str| {
        let options = SteadyStateOptions {
            scheme: scheme.into(),
            ..Default::default()
        };
        steady_state(&m, &options).unwrap()
    };
    let reference = run("rk4:step_s=1e-4");
    let coarse_fixed = run("rk4:step_s=1e-3");
    assert!(
        coarse_fixed.warnings.is_empty(),
        "{:?}",
        coarse_fixed.warnings
    );
    let fixed_error = coarse_fixed.foundation_force_n / reference.foundation_force_n - 1.0;
    assert!(
        fixed_error.abs() < vibrodyn_analysis::QUADRATURE_TOLERANCE,
        "{fixed_error:e}"
    );
    let adaptive = run("dopri5:rtol=1e-6");
    let estimate = adaptive
        .warnings
        .iter()
        .find_map(|w| match w {
            Warning::CoarseSampling { error_estimate, .. } => Some(*error_estimate),
            _ => None,
        })
        .expect("the coarse sampling is flagged");
    let error = adaptive.foundation_force_n / reference.foundation_force_n - 1.0;
    assert!(
        error.abs() > vibrodyn_analysis::QUADRATURE_TOLERANCE && error.abs() <= estimate,
        "error {error:e}, estimate {estimate:e}"
    );
}
