//! A measuring copy of a particle bed that takes the run's history over
//! ([`FeedModel::follow`]) evaluates every state exactly as the run's own bed does, with no
//! evaluation of its own between; a copy that does not follow does not. The measuring load
//! ([`FeedModel::load`], the wall contacts alone) is the evaluation's load to the bit.

mod common;

use vibrodyn_dem::ParticleBedFeed;
use vibrodyn_feed::{FeedModel, HostState};

const G: [f64; 2] = [0.0, -9.81];
const STEP_S: f64 = 2e-5;

fn feed(mass_kg: f64) -> ParticleBedFeed {
    bed(mass_kg, false)
}

/// Discs with the LAMMPS law, or hexagons with the area law.
fn bed(mass_kg: f64, hexagons: bool) -> ParticleBedFeed {
    common::periodic_trough_bed(mass_kg, hexagons).0
}

/// The host shaken along a slanted line (so that the contacts slip and the springs load).
fn host(t: f64) -> HostState {
    let (w, a) = (100.0, 2e-3);
    let (s, c) = (w * t).sin_cos();
    HostState {
        position_m: [0.8 * a * s, 0.6 * a * s],
        angle_rad: 0.0,
        velocity_m_s: [0.8 * a * w * c, 0.6 * a * w * c],
        angular_velocity_rad_s: 0.0,
    }
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn a_following_copy_evaluates_as_the_run_and_a_stale_copy_does_not() {
    follows(bed(0.1, false));
    follows(bed(0.04, true));
}

fn follows(mut run: ParticleBedFeed) {
    let stale = run.clone();
    let mut copy = run.clone();
    let (mut q, mut v) = run.initial_state(&host(0.0), G);
    let n = q.len();
    let mut a = vec![0.0; n];
    // Symplectic Euler on the bed, committing every step as a run does.
    let mut t = 0.0;
    for _ in 0..400 {
        run.begin_step(t, STEP_S);
        run.evaluate(t, &host(t), G, &q, &v, &mut a);
        for i in 0..n {
            v[i] += STEP_S * a[i];
            q[i] += STEP_S * v[i];
        }
        t += STEP_S;
        // What the measuring copy is told before the run commits the step.
        copy.begin_step(t - STEP_S, STEP_S);
        assert!(copy.follow(&run));
        run.accept_step(t, &host(t), &q, &v);
    }
    // The step ending at `t` as the run evaluates it, and as the copy does.
    copy.begin_step(t, STEP_S);
    assert!(copy.follow(&run));
    run.begin_step(t, STEP_S);
    let (mut a_run, mut a_copy, mut a_stale) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let load_run = run.evaluate(t, &host(t), G, &q, &v, &mut a_run);
    let load_copy = copy.evaluate(t, &host(t), G, &q, &v, &mut a_copy);
    assert_eq!(bits(&a_run), bits(&a_copy));
    assert_eq!(load_run, load_copy);
    // The measuring load: the wall contacts alone, the same bits.
    let mut scratch = Vec::new();
    assert_eq!(copy.load(t, &host(t), G, &q, &v, &mut scratch), load_run);
    assert!(
        load_run.force_n[1] < 0.0,
        "the bed pushes down on the trough"
    );
    let (p_run, p_copy) = (run.power(&host(t), &q, &v), copy.power(&host(t), &q, &v));
    assert_eq!(p_run, p_copy);
    // The copy that never followed has no tangential history: its friction differs.
    let mut stale = stale;
    stale.begin_step(t, STEP_S);
    let load_stale = stale.evaluate(t, &host(t), G, &q, &v, &mut a_stale);
    assert_ne!(bits(&a_run), bits(&a_stale));
    assert_ne!(load_run, load_stale);
}

#[test]
fn a_copy_refuses_to_follow_another_bed() {
    let run = feed(0.1);
    let mut other = feed(0.05);
    assert!(!other.follow(&run));
}
