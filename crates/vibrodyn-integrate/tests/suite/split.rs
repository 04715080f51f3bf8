//! `split_rk4`: Strang splitting of a system's stiff rate-dependent forces (relaxed by the
//! system itself) from the rest (RK4).

use vibrodyn_integrate::{
    integrate, IntegrationError, NoObserver, Scheme, SecondOrderSystem, State,
};

/// `x'' = -w^2 x - c x'`: the damping is the split-off part, relaxed exactly at frozen `x`;
/// `included` says whether `acceleration` has it. With `carry`, the system carries the mean
/// damping acceleration of each step, `f`, into the next: the explicit part applies it, the
/// relaxation solves `v' = -c v - f`.
struct DampedOscillator {
    w: f64,
    c: f64,
    included: bool,
    carry: bool,
    estimate: f64,
    /// The relaxations' velocity change and duration in the current step.
    relaxed: (f64, f64),
}

impl DampedOscillator {
    fn new(w: f64, c: f64, carry: bool) -> Self {
        DampedOscillator {
            w,
            c,
            included: true,
            carry,
            estimate: 0.0,
            relaxed: (0.0, 0.0),
        }
    }
}

impl SecondOrderSystem for DampedOscillator {
    fn dof(&self) -> usize {
        1
    }
    fn acceleration(&mut self, _t: f64, q: &[f64], v: &[f64], a: &mut [f64]) {
        a[0] = -self.w * self.w * q[0]
            + if self.included {
                -self.c * v[0]
            } else {
                self.estimate
            };
    }
    fn splits_rate_forces(&self) -> Result<(), String> {
        Ok(())
    }
    fn set_rate_forces(&mut self, included: bool) {
        self.included = included;
    }
    fn relax_rate_forces(
        &mut self,
        _t: f64,
        _q: &[f64],
        v: &mut [f64],
        h: f64,
        closes_step: bool,
    ) -> Result<(), String> {
        // v' = -c (v + f / c): exact.
        if !closes_step {
            self.relaxed = (0.0, 0.0);
        }
        let rest = -self.estimate / self.c;
        let before = v[0];
        v[0] = rest + (v[0] - rest) * (-self.c * h).exp();
        self.relaxed.0 += v[0] - before;
        self.relaxed.1 += h;
        if closes_step && self.carry {
            // The mean damping over the step: f in the explicit part, plus the relaxations.
            self.estimate += self.relaxed.0 / self.relaxed.1;
        }
        Ok(())
    }
    fn forget_rate_estimate(&mut self) {
        self.estimate = 0.0;
    }
}

/// The exact solution of the damped oscillator from `x = 1, v = 0` at `t`.
fn exact(w: f64, c: f64, t: f64) -> f64 {
    let wd = (w * w - 0.25 * c * c).sqrt();
    (-0.5 * c * t).exp() * ((wd * t).cos() + 0.5 * c / wd * (wd * t).sin())
}

fn error(step: f64, carry: bool) -> f64 {
    let mut system = DampedOscillator::new(10.0, 4.0, carry);
    let scheme: Scheme = format!("split_rk4:step_s={step:e}").parse().unwrap();
    let mut state = State::new(vec![1.0], vec![0.0]);
    integrate(&mut system, &scheme, 0.0, 2.0, &mut state, &mut NoObserver).unwrap();
    assert!(system.included, "the damping is put back after every step");
    (state.q[0] - exact(10.0, 4.0, 2.0)).abs()
}

/// Symmetric composition: second order (halving the step divides the error by `2^p`, `p`
/// within 2 +- 0.2), with and without a carried estimate of the split-off force.
#[test]
fn strang_splitting_is_second_order() {
    for carry in [false, true] {
        let (e1, e2, e3) = (error(1e-2, carry), error(5e-3, carry), error(2.5e-3, carry));
        for ratio in [e1 / e2, e2 / e3] {
            let order = ratio.log2();
            assert!(
                (1.8..2.2).contains(&order),
                "carry {carry}: errors {e1:e} {e2:e} {e3:e}"
            );
        }
    }
}

/// A stiff damper (`c h = 50`) does not limit the step: the relaxation is exact, RK4 sees only
/// the oscillator. Without a carried estimate the splitting gets the overdamped creep wrong:
/// each RK4 part lets the spring act for `h` on a mass the damper then stops again, a
/// displacement of `-w^2 x h^2 / 2` per step, so `x` decays at `w^2 h / 2` instead of the true
/// `w^2 / c`. Carrying the damping force into the explicit part removes that drift.
#[test]
fn a_stiff_split_off_part_does_not_limit_the_step() {
    let (w, c, h) = (10.0, 5e4, 1e-3);
    let end = |carry: bool| -> (f64, f64) {
        let mut system = DampedOscillator::new(w, c, carry);
        let scheme: Scheme = format!("split_rk4:step_s={h:e}").parse().unwrap();
        let mut state = State::new(vec![1.0], vec![0.0]);
        integrate(&mut system, &scheme, 0.0, 1.0, &mut state, &mut NoObserver).unwrap();
        (state.q[0], state.v[0])
    };
    let (x, v) = end(false);
    let splitting_creep = (-w * w * h / 2.0f64).exp();
    assert!(
        (x - splitting_creep).abs() < 2e-3,
        "{x} vs {splitting_creep}"
    );
    assert!(v.abs() < 1e-6, "the damper holds the mass: v = {v}");
    let (x, _) = end(true);
    let creep = (-w * w / c).exp();
    assert!(
        (x - creep).abs() < 1e-4,
        "carried: {x} vs the true creep {creep}"
    );
}

/// A system without the split is refused before any step, naming the scheme.
#[test]
fn a_system_without_the_split_is_refused() {
    struct Plain;
    impl SecondOrderSystem for Plain {
        fn dof(&self) -> usize {
            1
        }
        fn acceleration(&mut self, _t: f64, q: &[f64], _v: &[f64], a: &mut [f64]) {
            a[0] = -q[0];
        }
    }
    let scheme: Scheme = "split_rk4:step_s=1e-3".parse().unwrap();
    let mut state = State::new(vec![1.0], vec![0.0]);
    let err = integrate(&mut Plain, &scheme, 0.0, 1.0, &mut state, &mut NoObserver).unwrap_err();
    assert!(
        matches!(
            err,
            IntegrationError::Unsupported {
                scheme: "split_rk4",
                ..
            }
        ),
        "{err}"
    );
    assert_eq!(state.q, vec![1.0], "nothing was stepped");
}

/// The scheme's text round-trips and its key is checked.
#[test]
fn the_scheme_text_round_trips() {
    let s: Scheme = "split_rk4:step_s=2e-4".parse().unwrap();
    assert_eq!(s.step_s(), Some(2e-4));
    assert_eq!(s.to_string().parse::<Scheme>().unwrap(), s);
    let e = "split_rk4:stepsize=1"
        .parse::<Scheme>()
        .unwrap_err()
        .to_string();
    assert!(e.contains("stepsize") && e.contains("step_s"), "{e}");
}
