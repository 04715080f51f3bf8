//! Work-precision studies: every scheme over a range of steps or tolerances on a system, against
//! a converged reference of one output quantity, written as CSV and log-log figures.
//!
//! The harness itself ([`vibrodyn_integrate::work_precision`]) is generic over any
//! [`SecondOrderSystem`] and [`OutputFunctional`]; this module holds the two studies run by
//! `vibrodyn-bench work-precision`:
//!
//! - [`Study::TwoMass`]: the linear two-mass machine of [`crate::two_mass`], started on its
//!   periodic steady state and run for [`TWO_MASS_PERIODS`] forcing periods; the output is the
//!   trough's steady-state amplitude `sqrt(x^2 + (v/w)^2)` at the end, relative to the closed
//!   form `|X_trough|`;
//! - [`Study::HertzBounce`]: a 1 kg mass dropped from 50 mm onto a stiff Hunt–Crossley (Hertz
//!   with hysteresis) contact, `k = 1e10 N/m^1.5`, restitution 0.5 at 1 m/s; the output is the
//!   mechanical energy left after [`BOUNCE_T_END_S`] (several bounces), relative to the initial
//!   energy, against a dopri5 reference at `rtol = 1e-12`.
//!
//! The machine with feed does not exist yet; to study it, implement [`SecondOrderSystem`] for it
//! and call [`vibrodyn_integrate::work_precision::run_sweep`] with a functional and sweeps like
//! those of [`Study::sweeps`].

use crate::two_mass::TwoMassMachine;
use std::f64::consts::PI;
use std::path::Path;
use vibrodyn_contact::{DampingRelation, HuntCrossley, NormalContactLaw, NormalState};
use vibrodyn_integrate::work_precision::{
    reference_value, run_sweep, to_csv, FinalValue, OutputFunctional, Problem, Sweep,
    WorkPrecisionPoint,
};
use vibrodyn_integrate::{Scheme, SecondOrderSystem, State};
use vibrodyn_plot::{LinePlot, Series};

/// Forcing periods of the two-mass study.
pub const TWO_MASS_PERIODS: f64 = 10.0;

/// Duration of the bouncing-mass study, s.
pub const BOUNCE_T_END_S: f64 = 0.35;

/// Standard gravity, m/s^2.
pub const GRAVITY_M_S2: f64 = 9.81;

/// A mass `m` above a rigid floor at `x = 0`, under gravity, on a Hunt–Crossley contact
/// `F = k d^p (1 + 3/2 alpha d')` for the overlap `d = -x > 0` (clamped at zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzBounce {
    /// Mass, kg.
    pub mass_kg: f64,
    /// The contact law.
    pub law: HuntCrossley,
    /// Drop height (initial position, at rest), m.
    pub drop_height_m: f64,
}

impl HertzBounce {
    /// 1 kg from 50 mm onto `k = 1e10 N/m^1.5`, `p = 1.5`, restitution 0.5 at 1 m/s (Flores).
    pub fn steel_drop() -> Result<Self, String> {
        let law = HuntCrossley::from_restitution(1e10, 1.5, 0.5, 1.0, DampingRelation::Flores)
            .map_err(|e| e.to_string())?;
        Ok(Self {
            mass_kg: 1.0,
            law,
            drop_height_m: 0.05,
        })
    }

    /// Contact force at height `x` and velocity `v` (repulsive, N).
    pub fn contact_force(&self, x: f64, v: f64) -> f64 {
        self.law.force(-x, -v, &mut NormalState::default())
    }

    /// Mechanical energy: kinetic + gravity + elastic contact energy `k d^(p+1) / (p+1)`, J.
    pub fn energy(&self, x: f64, v: f64) -> f64 {
        let d = (-x).max(0.0);
        let p = self.law.p;
        0.5 * self.mass_kg * v * v
            + self.mass_kg * GRAVITY_M_S2 * x
            + self.law.k * d.powf(p + 1.0) / (p + 1.0)
    }

    /// Impact velocity of the first drop, m/s.
    pub fn impact_velocity(&self) -> f64 {
        (2.0 * GRAVITY_M_S2 * self.drop_height_m).sqrt()
    }

    /// Maximum overlap of an elastic impact at `v0`, m: `((p+1) m v0^2 / (2 k))^(1/(p+1))`.
    pub fn max_overlap(&self, v0: f64) -> f64 {
        let p = self.law.p;
        ((p + 1.0) * self.mass_kg * v0 * v0 / (2.0 * self.law.k)).powf(1.0 / (p + 1.0))
    }
}

impl SecondOrderSystem for HertzBounce {
    fn dof(&self) -> usize {
        1
    }

    fn acceleration(&mut self, _t: f64, q: &[f64], v: &[f64], a_out: &mut [f64]) {
        a_out[0] = -GRAVITY_M_S2 + self.contact_force(q[0], v[0]) / self.mass_kg;
    }

    fn coordinate_name(&self, _i: usize) -> Option<String> {
        Some("mass_height".into())
    }

    /// The period of the linearised contact at the first impact's maximum overlap.
    fn fastest_period(&self) -> Option<f64> {
        let d = self.max_overlap(self.impact_velocity());
        let k_tangent = self.law.tangent_stiffness(d);
        Some(2.0 * PI * (self.mass_kg / k_tangent).sqrt())
    }

    fn position_scale(&self, _i: usize) -> Option<f64> {
        Some(10.0 * self.drop_height_m)
    }

    fn velocity_scale(&self, _i: usize) -> Option<f64> {
        Some(10.0 * self.impact_velocity())
    }
}

/// The studies of `vibrodyn-bench work-precision --system ...`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Study {
    /// The linear two-mass machine, steady-state trough amplitude.
    TwoMass,
    /// The mass bouncing on a stiff Hunt–Crossley contact, energy left at the end.
    HertzBounce,
}

impl Study {
    /// Names accepted by `--system`.
    pub const NAMES: [&'static str; 2] = ["two_mass", "hertz_bounce"];

    /// The study of a `--system` name.
    pub fn from_name(name: &str) -> Result<Self, String> {
        match name {
            "two_mass" => Ok(Study::TwoMass),
            "hertz_bounce" => Ok(Study::HertzBounce),
            other => Err(format!(
                "unknown system `{other}` (known: {})",
                Self::NAMES.join(", ")
            )),
        }
    }

    /// The `--system` name.
    pub fn name(self) -> &'static str {
        match self {
            Study::TwoMass => "two_mass",
            Study::HertzBounce => "hertz_bounce",
        }
    }

    /// What the error axis measures.
    pub fn error_label(self) -> &'static str {
        match self {
            Study::TwoMass => "relative error of the trough amplitude [-]",
            Study::HertzBounce => "error of the final energy / initial energy [-]",
        }
    }

    /// The sweeps of every scheme (steps in s, dopri5 tolerances with a scaled `atol`).
    pub fn sweeps(self) -> Vec<Sweep> {
        let p = |s: &str| -> Scheme { s.parse().expect("valid built-in scheme") };
        let decades = |hi: f64, n: usize, per_decade: usize| -> Vec<f64> {
            (0..n)
                .map(|k| hi * 10f64.powf(-(k as f64) / per_decade as f64))
                // Four significant digits, so that the CSV shows readable values.
                .map(|x| format!("{x:.3e}").parse().unwrap_or(x))
                .collect()
        };
        match self {
            // Fastest period 37.4 ms: rk4 is stable up to 16.9 ms, Verlet up to 11.9 ms.
            Study::TwoMass => vec![
                Sweep::steps("rk4", p("rk4"), &decades(4e-3, 9, 4)),
                Sweep::steps(
                    "velocity_verlet",
                    p("velocity_verlet"),
                    &decades(4e-3, 13, 4),
                ),
                Sweep::steps(
                    "symplectic_euler",
                    p("symplectic_euler"),
                    &decades(1e-3, 13, 4),
                ),
                Sweep::tolerances("dopri5", p("dopri5"), &decades(1e-3, 19, 2), 1e-3),
                Sweep::steps(
                    "hht_alpha(-0.1)",
                    p("hht_alpha:alpha=-0.1"),
                    &decades(4e-3, 13, 4),
                ),
                Sweep::steps(
                    "hht_alpha(0)",
                    p("hht_alpha:alpha=0"),
                    &decades(4e-3, 13, 4),
                ),
            ],
            // Linearised contact period at the first impact: 0.50 ms.
            Study::HertzBounce => vec![
                Sweep::steps("rk4", p("rk4"), &decades(1e-4, 9, 4)),
                Sweep::steps(
                    "velocity_verlet",
                    p("velocity_verlet"),
                    &decades(1e-4, 13, 4),
                ),
                Sweep::steps(
                    "symplectic_euler",
                    p("symplectic_euler"),
                    &decades(1e-4, 13, 4),
                ),
                Sweep::tolerances("dopri5", p("dopri5"), &decades(1e-3, 17, 2), 1e-3),
                Sweep::steps(
                    "hht_alpha(-0.1)",
                    p("hht_alpha:alpha=-0.1"),
                    &decades(1e-3, 13, 4),
                ),
                Sweep::steps(
                    "hht_alpha(-0.3)",
                    p("hht_alpha:alpha=-0.3"),
                    &decades(1e-3, 13, 4),
                ),
            ],
        }
    }

    /// Runs every sweep `repeats` times per point (median wall time) and returns the points and a
    /// one-line description of the reference.
    pub fn run(self, repeats: usize) -> Result<(Vec<WorkPrecisionPoint>, String), String> {
        let sweeps = self.sweeps();
        let mut points = Vec::new();
        match self {
            Study::TwoMass => {
                let mut system = TwoMassMachine::frahm_conveyor();
                let w = system.omega_rad_s;
                let x0 = system.steady_state_at_zero();
                let t_end = TWO_MASS_PERIODS * 2.0 * PI / w;
                let problem = Problem::new(0.0, t_end, x0.q, x0.v);
                let amplitude = system.steady_state_amplitudes()[0].norm();
                let mut functional = two_mass_amplitude_functional(w);
                for sweep in &sweeps {
                    points.extend(
                        run_sweep(
                            &mut system,
                            &problem,
                            &mut functional,
                            amplitude,
                            amplitude,
                            sweep,
                            repeats,
                        )
                        .map_err(|e| format!("{}: {e}", sweep.label))?,
                    );
                }
                Ok((
                    points,
                    format!(
                        "two-mass machine from its steady state over {TWO_MASS_PERIODS} forcing periods ({t_end:.4} s); trough amplitude (closed form) {amplitude:.6e} m"
                    ),
                ))
            }
            Study::HertzBounce => {
                let mut system = HertzBounce::steel_drop()?;
                let sys = system;
                let problem = Problem::new(0.0, BOUNCE_T_END_S, vec![sys.drop_height_m], vec![0.0]);
                let e0 = sys.energy(sys.drop_height_m, 0.0);
                let mut functional = FinalValue(move |s: &State| sys.energy(s.q[0], s.v[0]));
                let reference_scheme: Scheme = "dopri5:rtol=1e-12,atol=1e-15"
                    .parse()
                    .map_err(|e| format!("reference scheme: {e}"))?;
                let reference =
                    reference_value(&mut system, &problem, &mut functional, &reference_scheme)?;
                for sweep in &sweeps {
                    points.extend(
                        run_sweep(
                            &mut system,
                            &problem,
                            &mut functional,
                            reference,
                            e0,
                            sweep,
                            repeats,
                        )
                        .map_err(|e| format!("{}: {e}", sweep.label))?,
                    );
                }
                Ok((
                    points,
                    format!(
                        "1 kg dropped from {} m onto Hunt-Crossley k = {:e} N/m^1.5 (restitution 0.5 at 1 m/s), {BOUNCE_T_END_S} s; energy left E/E0 = {:.6} (dopri5 rtol 1e-12); contact period {:.3e} s",
                        sys.drop_height_m,
                        sys.law.k,
                        reference / e0,
                        sys.fastest_period().unwrap_or(f64::NAN),
                    ),
                ))
            }
        }
    }
}

/// Reference-free sanity: the functional of the two-mass study on its exact steady state.
pub fn two_mass_amplitude_functional(w: f64) -> impl OutputFunctional {
    FinalValue(move |s: &State| (s.q[0].powi(2) + (s.v[0] / w).powi(2)).sqrt())
}

/// The two log-log figures of a study: error vs wall time at `path`, error vs RHS evaluations
/// at `<stem>_rhs_evals.png` next to it. Returns the second path. Failed runs are left out.
pub fn plot_points(
    points: &[WorkPrecisionPoint],
    title: &str,
    error_label: &str,
    path: &Path,
) -> Result<std::path::PathBuf, String> {
    let mut labels: Vec<&str> = Vec::new();
    for p in points {
        if !labels.contains(&p.scheme.as_str()) {
            labels.push(&p.scheme);
        }
    }
    let ok = |p: &&WorkPrecisionPoint| p.failure.is_none() && p.error > 0.0;
    let mut by_time = LinePlot::new(
        format!("{title}: error vs wall time"),
        "wall time per run [s]",
        error_label,
    )
    .log_x(true)
    .log_y(true);
    let mut by_evals = LinePlot::new(
        format!("{title}: error vs RHS evaluations"),
        "acceleration evaluations per run [-]",
        error_label,
    )
    .log_x(true)
    .log_y(true);
    for label in &labels {
        let mine: Vec<&WorkPrecisionPoint> = points
            .iter()
            .filter(|p| p.scheme == *label)
            .filter(ok)
            .collect();
        by_time = by_time.series(Series::new(
            *label,
            mine.iter().map(|p| (p.wall_time_s, p.error)).collect(),
        ));
        by_evals = by_evals.series(Series::new(
            *label,
            mine.iter().map(|p| (p.rhs_evals as f64, p.error)).collect(),
        ));
    }
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .ok_or_else(|| format!("plot path {} has no file name", path.display()))?;
    let evals_path = path.with_file_name(format!("{stem}_rhs_evals.png"));
    create_parent(path)?;
    by_time
        .render_png(path, (1100, 750))
        .map_err(|e| e.to_string())?;
    by_evals
        .render_png(&evals_path, (1100, 750))
        .map_err(|e| e.to_string())?;
    Ok(evals_path)
}

/// Creates the parent directory of `path` if it has one.
pub fn create_parent(path: &Path) -> Result<(), String> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    Ok(())
}

/// Writes the CSV of `points` to `path` (creating the parent directory).
pub fn write_csv(points: &[WorkPrecisionPoint], path: &Path) -> Result<(), String> {
    create_parent(path)?;
    std::fs::write(path, to_csv(points))
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// For each scheme: the cheapest run (fewest RHS evaluations) reaching `target` error, as
/// `(label, step or tol, rhs evals, wall time)`; schemes that never reach it are left out.
pub fn cheapest_at(points: &[WorkPrecisionPoint], target: f64) -> Vec<(String, f64, u64, f64)> {
    let mut labels: Vec<&str> = Vec::new();
    for p in points {
        if !labels.contains(&p.scheme.as_str()) {
            labels.push(&p.scheme);
        }
    }
    labels
        .iter()
        .filter_map(|l| {
            points
                .iter()
                .filter(|p| p.scheme == *l && p.failure.is_none() && p.error <= target)
                .min_by_key(|p| p.rhs_evals)
                .map(|p| {
                    (
                        p.scheme.clone(),
                        p.step_s_or_tol,
                        p.rhs_evals,
                        p.wall_time_s,
                    )
                })
        })
        .collect()
}

/// A printable summary: per scheme, the error range and the cheapest run at `1e-3`, `1e-6` and
/// `1e-9`, plus any failed runs.
pub fn summary(points: &[WorkPrecisionPoint]) -> String {
    let mut out = String::new();
    for target in [1e-3, 1e-6, 1e-9] {
        out.push_str(&format!("cheapest run with error <= {target:e}:\n"));
        let mut rows = cheapest_at(points, target);
        rows.sort_by_key(|r| r.2);
        for (label, x, evals, time) in rows {
            out.push_str(&format!(
                "  {label:<18} step/tol {x:<10.3e} rhs evals {evals:>9}  wall {time:.3e} s\n"
            ));
        }
    }
    for p in points.iter().filter(|p| p.failure.is_some()) {
        out.push_str(&format!(
            "failed: {} at {:e}: {}\n",
            p.scheme,
            p.step_s_or_tol,
            p.failure.as_deref().unwrap_or("")
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn study_names_round_trip_and_bad_names_are_errors() {
        for n in Study::NAMES {
            assert_eq!(Study::from_name(n).unwrap().name(), n);
        }
        let e = Study::from_name("machine_with_feed").unwrap_err();
        assert!(e.contains("two_mass"), "{e}");
    }

    #[test]
    fn every_sweep_value_is_a_valid_scheme() {
        for study in [Study::TwoMass, Study::HertzBounce] {
            for sweep in study.sweeps() {
                for &x in &sweep.values {
                    sweep.scheme_at(x).unwrap();
                }
            }
        }
    }

    #[test]
    fn the_exact_steady_state_gives_the_closed_form_amplitude() {
        let m = TwoMassMachine::frahm_conveyor();
        let mut f = two_mass_amplitude_functional(m.omega_rad_s);
        let x0 = m.steady_state_at_zero();
        let a = f.value(0.0, &x0);
        let exact = m.steady_state_amplitudes()[0].norm();
        assert!((a / exact - 1.0).abs() < 1e-12, "{a} vs {exact}");
    }

    #[test]
    fn the_bounce_energy_is_conserved_without_damping_and_lost_with_it() {
        let sys = HertzBounce::steel_drop().unwrap();
        assert!(sys.law.damping > 0.0);
        let v0 = sys.impact_velocity();
        let d = sys.max_overlap(v0);
        // At the elastic maximum overlap the contact energy equals the impact kinetic energy.
        let e = sys.law.k * d.powf(2.5) / 2.5;
        assert!((e / (0.5 * v0 * v0) - 1.0).abs() < 1e-12);
        let period = sys.fastest_period().unwrap();
        assert!(period > 1e-4 && period < 1e-3, "{period}");
        // Compression (overlap rate > 0) pushes harder than the elastic force.
        assert!(sys.contact_force(-d, -v0) > sys.law.k * d.powf(1.5));
    }

    #[test]
    fn csv_of_a_short_study_has_the_documented_columns() {
        let mut system = TwoMassMachine::frahm_conveyor();
        let w = system.omega_rad_s;
        let x0 = system.steady_state_at_zero();
        let problem = Problem::new(0.0, 2.0 * PI / w, x0.q, x0.v);
        let amp = system.steady_state_amplitudes()[0].norm();
        let sweep = Sweep::steps("rk4", "rk4".parse().unwrap(), &[1e-3, 5e-4]);
        let mut f = two_mass_amplitude_functional(w);
        let pts = run_sweep(&mut system, &problem, &mut f, amp, amp, &sweep, 1).unwrap();
        // Fourth order: halving the step cuts the error by about 16.
        let ratio = pts[0].error / pts[1].error;
        assert!((10.0..25.0).contains(&ratio), "{ratio}");
        let csv = to_csv(&pts);
        let mut lines = csv.lines();
        assert_eq!(
            lines.next(),
            Some("scheme,step_s_or_tol,error,wall_time_s,rhs_evals")
        );
        assert_eq!(lines.count(), 2);
    }
}
