//! The linear two-mass vibratory machine as a second-order system, and one integration run of it.
//!
//! Trough `m1 = 3700 kg` on leaf springs `k1 = 42171481 N/m` to the frame `m2 = 2600 kg`, the frame
//! on its suspension `k2 = 2328000 N/m` to the ground (the Frahm conveyor of `examples/fig4`). The
//! paper's hysteretic loss factors `psi1 = 0.09`, `psi2 = 0.14` become viscous dashpots
//! `c = psi k / (2 pi w)` at the working frequency `w = 106.76 rad/s`, and the vibrators push the
//! frame with `90 kN cos(w t)`.

use num_complex::Complex64;
use std::f64::consts::PI;
use vibrodyn_integrate::{Integrator, NoObserver, Scheme, SecondOrderSystem, State, Stats};

/// Working frequency of the Frahm conveyor, rad/s (`sqrt(k1 / m1)`).
pub const OMEGA_RAD_S: f64 = 106.76;

/// Step size of every fixed-step benchmark run, s.
pub const STEP_S: f64 = 1e-4;

/// Number of steps of one benchmark run.
pub const STEPS: u64 = 1000;

/// The benchmarked schemes in the `FromStr` syntax of [`Scheme`], all with a step of
/// [`STEP_S`]. dopri5 is adaptive: its first and largest step are pinned to [`STEP_S`] so that it
/// takes the same [`STEPS`] steps and its cost per step is comparable.
pub const SCHEMES: [&str; 6] = [
    "rk4:step_s=1e-4",
    "rkc:step_s=1e-4,stages=3",
    "symplectic_euler:step_s=1e-4",
    "velocity_verlet:step_s=1e-4",
    "dopri5:initial_step_s=1e-4,max_step_s=1e-4",
    "hht_alpha:step_s=1e-4",
];

/// The linear two-mass machine `M q'' + C q' + K q = F(t)` with `q = [x_trough, x_frame]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoMassMachine {
    /// Trough mass, kg.
    pub m1_kg: f64,
    /// Frame mass, kg.
    pub m2_kg: f64,
    /// Trough-to-frame (leaf spring) stiffness, N/m.
    pub k1_n_per_m: f64,
    /// Frame-to-ground (suspension) stiffness, N/m.
    pub k2_n_per_m: f64,
    /// Trough-to-frame viscous damping, N s/m.
    pub c1_n_s_per_m: f64,
    /// Frame-to-ground viscous damping, N s/m.
    pub c2_n_s_per_m: f64,
    /// Amplitude of the harmonic force on the frame, N.
    pub force_n: f64,
    /// Circular frequency of the force, rad/s.
    pub omega_rad_s: f64,
}

/// The viscous coefficient `psi k / (2 pi w)` that dissipates per cycle at `omega_rad_s` what a
/// hysteretic loss factor `psi` does, N s/m.
pub fn viscous_equivalent(psi: f64, stiffness_n_per_m: f64, omega_rad_s: f64) -> f64 {
    psi * stiffness_n_per_m / (2.0 * PI * omega_rad_s)
}

impl TwoMassMachine {
    /// The Frahm conveyor with the paper's numbers (see the module documentation).
    pub fn frahm_conveyor() -> Self {
        let (k1, k2) = (42_171_481.0, 2_328_000.0);
        TwoMassMachine {
            m1_kg: 3700.0,
            m2_kg: 2600.0,
            k1_n_per_m: k1,
            k2_n_per_m: k2,
            c1_n_s_per_m: viscous_equivalent(0.09, k1, OMEGA_RAD_S),
            c2_n_s_per_m: viscous_equivalent(0.14, k2, OMEGA_RAD_S),
            force_n: 90_000.0,
            omega_rad_s: OMEGA_RAD_S,
        }
    }
}

impl TwoMassMachine {
    /// Undamped natural frequencies `(low, high)`, rad/s (eigenvalues of `M^-1 K`).
    pub fn natural_frequencies_rad_s(&self) -> (f64, f64) {
        let (a, b) = (self.k1_n_per_m / self.m1_kg, -self.k1_n_per_m / self.m1_kg);
        let (c, d) = (
            -self.k1_n_per_m / self.m2_kg,
            (self.k1_n_per_m + self.k2_n_per_m) / self.m2_kg,
        );
        let tr = a + d;
        let det = a * d - b * c;
        let disc = (0.25 * tr * tr - det).max(0.0).sqrt();
        ((0.5 * tr - disc).sqrt(), (0.5 * tr + disc).sqrt())
    }

    /// The periodic steady state `q(t) = Re(X e^{i w t})`: the complex amplitudes
    /// `X = (K - w^2 M + i w C)^-1 F` of `[trough, frame]`, m.
    pub fn steady_state_amplitudes(&self) -> [Complex64; 2] {
        let w = self.omega_rad_s;
        let i = Complex64::i();
        let (k1, k2) = (self.k1_n_per_m, self.k2_n_per_m);
        let (c1, c2) = (self.c1_n_s_per_m, self.c2_n_s_per_m);
        let z11 = Complex64::new(k1 - w * w * self.m1_kg, 0.0) + i * w * c1;
        let z12 = -(Complex64::new(k1, 0.0) + i * w * c1);
        let z22 = Complex64::new(k1 + k2 - w * w * self.m2_kg, 0.0) + i * w * (c1 + c2);
        let det = z11 * z22 - z12 * z12;
        let f = Complex64::new(self.force_n, 0.0);
        // Force on the frame only: X = Z^-1 [0, F].
        [-z12 * f / det, z11 * f / det]
    }

    /// The steady state at `t = 0`: positions `Re X` and velocities `Re(i w X)`.
    pub fn steady_state_at_zero(&self) -> State {
        let x = self.steady_state_amplitudes();
        let w = self.omega_rad_s;
        State::new(vec![x[0].re, x[1].re], vec![-w * x[0].im, -w * x[1].im])
    }
}

impl SecondOrderSystem for TwoMassMachine {
    fn dof(&self) -> usize {
        2
    }

    fn acceleration(&mut self, t: f64, q: &[f64], v: &[f64], a_out: &mut [f64]) {
        let spring1 = self.k1_n_per_m * (q[0] - q[1]) + self.c1_n_s_per_m * (v[0] - v[1]);
        let spring2 = self.k2_n_per_m * q[1] + self.c2_n_s_per_m * v[1];
        let force = self.force_n * (self.omega_rad_s * t).cos();
        a_out[0] = -spring1 / self.m1_kg;
        a_out[1] = (spring1 - spring2 + force) / self.m2_kg;
    }

    fn coordinate_name(&self, i: usize) -> Option<String> {
        ["trough_x", "frame_x"].get(i).map(|s| s.to_string())
    }

    fn fastest_period(&self) -> Option<f64> {
        Some(2.0 * PI / self.natural_frequencies_rad_s().1)
    }
}

/// One scheme on the two-mass machine, with its buffers allocated once: each [`Self::run`]
/// integrates [`STEPS`] steps of [`STEP_S`] from rest.
pub struct IntegratorWorkload {
    scheme: Scheme,
    integrator: Integrator,
    system: TwoMassMachine,
    state: State,
}

impl IntegratorWorkload {
    /// The workload of a scheme written in the [`Scheme`] `FromStr` syntax.
    pub fn new(scheme_text: &str) -> Result<Self, String> {
        let scheme: Scheme = scheme_text
            .parse()
            .map_err(|e| format!("scheme `{scheme_text}`: {e}"))?;
        let system = TwoMassMachine::frahm_conveyor();
        let integrator = Integrator::new(scheme, system.dof())
            .map_err(|e| format!("scheme `{scheme_text}`: {e}"))?;
        Ok(IntegratorWorkload {
            scheme,
            integrator,
            system,
            state: State::zeros(2),
        })
    }

    /// The scheme's config name (`rk4`, `dopri5`, ...).
    pub fn name(&self) -> &'static str {
        self.scheme.name()
    }

    /// Integrates from rest over `STEPS * STEP_S` and returns the work counters; fails if the
    /// integrator does or the final state is not finite.
    pub fn run(&mut self) -> Result<Stats, String> {
        self.state.q.fill(0.0);
        self.state.v.fill(0.0);
        let t_end = STEPS as f64 * STEP_S;
        let outcome = self
            .integrator
            .run(
                &mut self.system,
                0.0,
                t_end,
                &mut self.state,
                &mut NoObserver,
            )
            .map_err(|e| format!("{}: {e}", self.scheme.name()))?;
        if !self
            .state
            .q
            .iter()
            .chain(&self.state.v)
            .all(|x| x.is_finite())
        {
            return Err(format!("{}: the final state is not finite", self.name()));
        }
        Ok(outcome.stats)
    }

    /// The state after the last run (positions, velocities).
    pub fn state(&self) -> &State {
        &self.state
    }
}

/// The bare right-hand side: `calls` acceleration evaluations of the two-mass machine at
/// successive times (the floor under every scheme's cost per RHS evaluation). Returns the sum of
/// the accelerations so that the work cannot be optimised away.
pub fn rhs_evals(system: &mut TwoMassMachine, calls: u64) -> f64 {
    let q = [1e-3, 2e-4];
    let v = [1e-2, -3e-3];
    let mut a = [0.0; 2];
    let mut sum = 0.0;
    for k in 0..calls {
        system.acceleration(
            std::hint::black_box(k as f64 * STEP_S),
            std::hint::black_box(&q),
            std::hint::black_box(&v),
            &mut a,
        );
        sum += a[0] + a[1];
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_rest_only_the_force_accelerates_the_frame() {
        let mut m = TwoMassMachine::frahm_conveyor();
        let mut a = [0.0; 2];
        m.acceleration(0.0, &[0.0, 0.0], &[0.0, 0.0], &mut a);
        assert_eq!(a[0], 0.0);
        assert!((a[1] - 90_000.0 / 2600.0).abs() < 1e-12);
    }

    #[test]
    fn every_scheme_runs_the_same_number_of_steps() {
        for text in SCHEMES {
            let mut w = IntegratorWorkload::new(text).unwrap();
            let stats = w.run().unwrap();
            assert_eq!(stats.steps, STEPS, "{text}");
            assert!(stats.rhs_evals >= STEPS, "{text}");
        }
    }

    #[test]
    fn the_steady_state_satisfies_the_equations_of_motion() {
        let mut m = TwoMassMachine::frahm_conveyor();
        let x = m.steady_state_amplitudes();
        let w = m.omega_rad_s;
        let (lo, hi) = m.natural_frequencies_rad_s();
        assert!(lo < w && w < hi, "{lo} {w} {hi}");
        // Residual of the ODE on the harmonic solution at a few times.
        for t in [0.0, 0.013, 0.1] {
            let e = Complex64::new(0.0, w * t).exp();
            let q: Vec<f64> = x.iter().map(|xi| (xi * e).re).collect();
            let v: Vec<f64> = x
                .iter()
                .map(|xi| (Complex64::i() * w * xi * e).re)
                .collect();
            let acc: Vec<f64> = x.iter().map(|xi| (-w * w * xi * e).re).collect();
            let mut a = [0.0; 2];
            m.acceleration(t, &q, &v, &mut a);
            for k in 0..2 {
                assert!(
                    (a[k] - acc[k]).abs() < 1e-9 * acc[k].abs().max(1e-3),
                    "{a:?} {acc:?}"
                );
            }
        }
    }

    #[test]
    fn a_bad_scheme_is_an_error_not_a_panic() {
        assert!(IntegratorWorkload::new("rk5").is_err());
        assert!(IntegratorWorkload::new("rk4:step_s=-1").is_err());
    }
}
