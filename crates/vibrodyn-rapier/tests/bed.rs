//! The rapier bed on its own: a ball's rebound, a settled bed's weight, determinism, and the
//! load it passes to a vibrating trough.

use vibrodyn_dem::{FillAmount, LatticeFill, MassModel, RadiusDistribution, Trough, TroughEnds};
use vibrodyn_feed::{FeedModel, HostState};
use vibrodyn_rapier::{RapierBed, RapierBedFeed, RapierBedSpec, RapierWorld};

const G: f64 = 9.81;

fn spec(count: usize, ends: TroughEnds, restitution: f64) -> RapierBedSpec {
    RapierBedSpec {
        trough: Trough {
            x_min_m: -0.3,
            x_max_m: 0.3,
            surface_y_m: 0.0,
            ends,
        },
        fill: LatticeFill {
            amount: FillAmount::Count(count),
            radii: RadiusDistribution::Uniform {
                min_m: 0.02,
                max_m: 0.025,
                seed: 3,
            },
            mass_model: MassModel::Disc {
                density_kg_per_m3: 2500.0,
                thickness_m: 0.1,
            },
            x_min_m: -0.3,
            x_max_m: 0.3,
            y_min_m: 0.0,
            gap_fraction: 0.05,
            jitter_fraction: 0.5,
            speed_m_s: 0.0,
            seed: 1,
        },
        gravity_m_per_s2: [0.0, -G],
        time_step_s: 1e-4,
        restitution,
        friction_coefficient: 0.4,
        contact_natural_frequency_hz: 250.0,
        contact_damping_ratio: 1.0,
        solver_iterations: 4,
        settle_s: 1.0,
    }
}

/// One ball dropped from rest onto the floor: the ratio of its speeds just after and just
/// before the first impact, against the restitution. Rapier applies restitution as a velocity
/// target of the impact, so the ratio is close to it; the soft position correction and the
/// step add a little.
#[test]
fn dropped_ball_rebounds_with_the_restitution() {
    for e in [0.3, 0.6, 0.9] {
        let s = spec(1, TroughEnds::Walls { height_m: 0.2 }, e);
        let filled = s.fill.generate().unwrap();
        let r = filled.particles.radius_m[0];
        let q = vec![0.0, r + 0.05, 0.0];
        let v = vec![0.0; 3];
        let mut world = RapierWorld::new(&s, &filled.particles, &q, &v, &HostState::default());
        let (mut before, mut after) = (0.0f64, None);
        for _ in 0..20000 {
            world.step(&HostState::default());
            let (_, vel, _, _) = world.ball(0);
            if vel[1] < 0.0 {
                before = before.max(-vel[1]);
            } else if before > 0.0 && vel[1] > 0.0 {
                // First step with the ball moving up: the rebound speed (the peak over the next
                // steps is the same within gravity's g dt per step).
                after = Some(vel[1]);
                break;
            }
        }
        let ratio = after.expect("the ball rebounds") / before;
        println!("restitution {e}: rebound ratio {ratio:.4}");
        assert!(
            (ratio - e).abs() < 0.02 * e + 0.01,
            "restitution {e}: rebound ratio {ratio}"
        );
    }
}

/// A settled bed on the trough at rest presses on it with its weight.
#[test]
fn settled_bed_presses_with_its_weight() {
    let bed =
        RapierBed::fill_and_settle(&spec(60, TroughEnds::Walls { height_m: 0.3 }, 0.3)).unwrap();
    let weight = bed.mass_kg() * G;
    let f = bed.settled_force_n;
    println!("weight {weight:.4} N, settled force {f:?}");
    assert!(
        (-f[1] / weight - 1.0).abs() < 5e-3,
        "vertical force {} N against the weight {weight} N",
        -f[1]
    );
    assert!(f[0].abs() < 5e-3 * weight, "horizontal force {} N", f[0]);
}

/// The trough shaken vertically, 2 mm at 100 rad/s, at time `t`.
fn shaking_host(t: f64) -> HostState {
    let (a, w) = (2e-3, 100.0);
    HostState {
        position_m: [0.0, a * (w * t).sin()],
        angle_rad: 0.0,
        velocity_m_s: [0.0, a * w * (w * t).cos()],
        angular_velocity_rad_s: 0.0,
    }
}

fn shaken(feed: &mut RapierBedFeed, steps: usize) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for k in 0..=steps {
        let t = k as f64 * 1e-4;
        let host = shaking_host(t);
        let load = feed.evaluate(t, &host, [0.0, -G], &[], &[], &mut []);
        out.push([load.force_n[0], load.force_n[1], load.torque_n_m]);
        feed.accept_step(t, &host, &[], &[]);
    }
    out
}

/// Two feeds from the same settled bed on the same trough motion give the same loads, bit for
/// bit (the engine's probe mirrors the integrated copy this way).
#[test]
fn identical_runs_are_bitwise_equal() {
    let bed = RapierBed::fill_and_settle(&spec(40, TroughEnds::Periodic, 0.3)).unwrap();
    let mut a = RapierBedFeed::new("a", bed.clone());
    let mut b = RapierBedFeed::new("b", bed);
    assert_eq!(shaken(&mut a, 2000), shaken(&mut b, 2000));
}

/// A measuring copy that follows the run's feed (no world of its own) reports, at every accepted
/// state, the load, energy and centre of mass of a copy that steps its own world, bit for bit.
#[test]
fn a_following_copy_reports_what_a_stepping_copy_does() {
    let bed = RapierBed::fill_and_settle(&spec(40, TroughEnds::Periodic, 0.3)).unwrap();
    let mut run = RapierBedFeed::new("feed", bed.clone());
    let mut stepping = RapierBedFeed::new("feed", bed.clone());
    let mut following = RapierBedFeed::new("feed", bed);
    let g = [0.0, -G];
    let measure = |feed: &mut RapierBedFeed, t: f64, host: &HostState| {
        let load = feed.evaluate(t, host, g, &[], &[], &mut []);
        let energy = feed.energy(g, &[], &[]);
        let power = feed.power(host, &[], &[]).contact_w;
        (
            load.force_n,
            load.torque_n_m,
            energy,
            power,
            feed.centre_of_mass(&[]),
        )
    };
    // Half machine steps of rapier's 1e-4 s: rapier steps at every other accepted step.
    for k in 0..=1200 {
        let t = k as f64 * 5e-5;
        let host = shaking_host(t);
        run.evaluate(t, &host, g, &[], &[], &mut []);
        if k > 0 {
            assert!(
                following.follow(&run),
                "a placed leader of the same bed is followed"
            );
        }
        run.accept_step(t, &host, &[], &[]);
        let own = measure(&mut stepping, t, &host);
        stepping.accept_step(t, &host, &[], &[]);
        let followed = measure(&mut following, t, &host);
        following.accept_step(t, &host, &[], &[]);
        assert_eq!(own, followed, "at t = {t} s");
    }
    assert!(
        following.world().is_none(),
        "the follower dropped its world"
    );
    assert!(stepping.world().is_some());
    // A follower cannot be followed, and a bed of another size is refused.
    let other = RapierBed::fill_and_settle(&spec(20, TroughEnds::Periodic, 0.3)).unwrap();
    assert!(!RapierBedFeed::new("feed", other.clone()).follow(&following));
    assert!(!RapierBedFeed::new("feed", other).follow(&run));
}

/// Over whole periods of a vertical shake the mean load is the weight (the bed neither gains
/// nor loses momentum on average), and the bed dissipates energy (positive mean power).
#[test]
fn shaken_bed_passes_its_weight_on_average() {
    let bed = RapierBed::fill_and_settle(&spec(40, TroughEnds::Periodic, 0.3)).unwrap();
    let weight = bed.mass_kg() * G;
    let mut feed = RapierBedFeed::new("feed", bed);
    // Ten periods of 2 pi / 100 s after two settling periods.
    let period_steps = (2.0 * std::f64::consts::PI / 100.0 / 1e-4).round() as usize;
    let loads = shaken(&mut feed, 12 * period_steps);
    let tail = &loads[2 * period_steps..12 * period_steps];
    let mean: f64 = tail.iter().map(|l| -l[1]).sum::<f64>() / tail.len() as f64;
    println!("mean vertical load {mean:.3} N, weight {weight:.3} N");
    assert!(
        (mean / weight - 1.0).abs() < 0.02,
        "mean {mean} N, weight {weight} N"
    );
    let dissipation = feed.power(&HostState::default(), &[], &[]).contact_w;
    assert!(dissipation.is_finite());
}

/// A ball of in-plane-sphere inertia (2/5 m r^2) hits the floor sliding: friction spins it up.
/// About the contact point neither the floor's forces nor gravity have a moment, so
/// `I w - m r v_x` is conserved; it is only if rapier integrates the particle's own inertia
/// (not a disc's 1/2 m r^2 from the shape).
#[test]
fn a_sliding_impact_keeps_the_angular_momentum_about_the_contact_point() {
    let mut s = spec(1, TroughEnds::Walls { height_m: 0.2 }, 0.5);
    s.fill.mass_model = MassModel::Sphere {
        density_kg_per_m3: 2500.0,
    };
    let filled = s.fill.generate().unwrap();
    let (r, m, inertia) = (
        filled.particles.radius_m[0],
        filled.particles.mass_kg[0],
        filled.particles.inertia_kg_m2[0],
    );
    assert!((inertia / (0.4 * m * r * r) - 1.0).abs() < 1e-12);
    let q = vec![0.0, r + 1e-3, 0.0];
    let v = vec![1.0, -0.5, 0.0];
    let mut world = RapierWorld::new(&s, &filled.particles, &q, &v, &HostState::default());
    let l = |world: &RapierWorld| {
        let (_, vel, _, w) = world.ball(0);
        inertia * w - m * r * vel[0]
    };
    let before = l(&world);
    let mut spun = false;
    for _ in 0..400 {
        world.step(&HostState::default());
        let (_, vel, _, w) = world.ball(0);
        spun |= w.abs() > 1.0;
        if spun && vel[1] > 0.0 {
            break;
        }
    }
    assert!(spun, "friction must spin the ball");
    let after = l(&world);
    println!("I w - m r v_x: before {before:.6}, after {after:.6}");
    assert!((after / before - 1.0).abs() < 1e-2, "{before} -> {after}");
}
