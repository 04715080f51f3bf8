//! Equations of motion `M(q) q'' = Q(t, q, q')`, assembled from the bodies' Jacobians:
//!
//! ```text
//! M = sum_b m_b (J_x^T J_x + J_y^T J_y) + I_b J_th^T J_th
//! Q = sum_b J_b^T m_b (g - a_bias,b) - I_b J_th^T al_bias,b + sum_e Q_e
//! ```
//!
//! where `a_bias` are the accelerations at `q'' = 0`. [`MachineSystem`] exposes a model to the
//! integrators of `vibrodyn-integrate`.

use crate::elements::Eval;
use crate::{Kinematics, Model, SimulationError, TimeFunction};
use nalgebra::DMatrix;
use vibrodyn_integrate::SecondOrderSystem;

/// The mutable data of a model's evaluation (allocated once): the kinematics workspace, the mass
/// matrix and its factor, and the values of the control channels (the inputs, at their defaults
/// until set).
#[derive(Debug, Clone)]
pub struct Dynamics {
    kin: Kinematics,
    mass: DMatrix<f64>,
    factor: DMatrix<f64>,
    force: Vec<f64>,
    controls: Vec<TimeFunction>,
}

impl Dynamics {
    /// A workspace for `model`.
    pub fn new(model: &Model) -> Self {
        let n = model.dof();
        Dynamics {
            kin: Kinematics::new(model),
            mass: DMatrix::zeros(n, n),
            factor: DMatrix::zeros(n, n),
            force: vec![0.0; n],
            controls: model.default_controls(),
        }
    }

    /// Sets control channel `index` ([`Model::controls`]) to `value` (a function of time: a
    /// constant, or a ramp that an inverter follows); out-of-range indices are refused.
    pub fn set_control(&mut self, index: usize, value: TimeFunction) -> Result<(), String> {
        match self.controls.get_mut(index) {
            Some(c) => {
                *c = value;
                Ok(())
            }
            None => Err(format!(
                "no control channel {index} (the model has {})",
                self.controls.len()
            )),
        }
    }

    /// The current values of the control channels.
    pub fn controls(&self) -> &[TimeFunction] {
        &self.controls
    }

    /// Kinematics of the last update.
    pub fn kinematics(&self) -> &Kinematics {
        &self.kin
    }

    /// Updates the kinematics at `(t, q, v)`.
    pub fn update(&mut self, model: &Model, t: f64, q: &[f64], v: &[f64]) {
        self.kin.update(model, t, q, v);
    }

    /// The element view of the last update.
    pub fn eval<'a>(&'a self, model: &Model, t: f64, q: &'a [f64], v: &'a [f64]) -> Eval<'a> {
        Eval {
            t,
            q,
            v,
            kin: &self.kin,
            omega_excitation_rad_s: model.excitation_frequency(v),
            controls: &self.controls,
        }
    }

    /// `M = sum_b m_b (J_x^T J_x + J_y^T J_y) + I_b J_th^T J_th` into `self.mass`, both
    /// triangles.
    fn assemble_mass(&mut self, model: &Model) {
        lower_mass(model, &self.kin, &mut self.mass);
        let n = model.dof();
        let m = self.mass.as_mut_slice();
        for j in 0..n {
            for i in j + 1..n {
                m[i * n + j] = m[j * n + i];
            }
        }
    }

    /// Factors the mass matrix of the last kinematics update into `self.factor` (its lower
    /// triangle, the only one the factorisation reads, assembled in place); false if it is not
    /// positive definite.
    fn factor_mass(&mut self, model: &Model) -> bool {
        lower_mass(model, &self.kin, &mut self.factor);
        cholesky_in_place(&mut self.factor)
    }

    /// The mass matrix at `(t, q, v)` (prescribed motions may depend on `t`).
    pub fn mass_matrix(&mut self, model: &Model, t: f64, q: &[f64], v: &[f64]) -> DMatrix<f64> {
        self.update(model, t, q, v);
        self.assemble_mass(model);
        self.mass.clone()
    }

    /// Inertial bias and gravity part of `Q` (no elements), added to `out`; kinematics must be current.
    fn add_body_forces(&self, model: &Model, out: &mut [f64]) {
        let g = model.gravity;
        for (b, k) in model.bodies.iter().zip(&self.kin.bodies) {
            let fx = b.mass_kg * (g[0] - k.a_bias[0]);
            let fy = b.mass_kg * (g[1] - k.a_bias[1]);
            let tau = -b.inertia_kg_m2 * k.alpha_bias;
            let n = out.len();
            let (jx, jy, jth) = (&k.jx[..n], &k.jy[..n], &k.jth[..n]);
            for i in 0..n {
                out[i] += fx * jx[i] + fy * jy[i] + tau * jth[i];
            }
        }
    }

    /// The generalized force `Q(t, q, v)` (inertial bias, gravity and all elements) into `out`.
    pub fn generalized_force(
        &mut self,
        model: &Model,
        t: f64,
        q: &[f64],
        v: &[f64],
        out: &mut [f64],
    ) {
        self.update(model, t, q, v);
        out.iter_mut().for_each(|x| *x = 0.0);
        self.add_body_forces(model, out);
        let e = self.eval(model, t, q, v);
        for el in &model.elements {
            el.add_force(&e, out);
        }
    }

    /// Like [`Self::generalized_force`] but without the force elements (bodies and gravity only).
    pub fn body_force(&mut self, model: &Model, t: f64, q: &[f64], v: &[f64], out: &mut [f64]) {
        self.update(model, t, q, v);
        out.iter_mut().for_each(|x| *x = 0.0);
        self.add_body_forces(model, out);
    }

    /// Solves `M q'' = Q` at `(t, q, v)` into `a`.
    pub fn acceleration(
        &mut self,
        model: &Model,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: &mut [f64],
    ) -> Result<(), SimulationError> {
        let mut force = std::mem::take(&mut self.force);
        self.generalized_force(model, t, q, v, &mut force);
        let ok = self.factor_mass(model);
        a.copy_from_slice(&force);
        self.force = force;
        if !ok {
            return Err(SimulationError::SingularMass { t_s: t });
        }
        cholesky_solve(&self.factor, a);
        Ok(())
    }

    /// Solves `M(q) a = rhs` in place with the mass matrix of the last kinematics update (call
    /// [`Self::generalized_force`] first, add any external generalized forces to its output, then
    /// solve: how feed models couple to the machine without entering its mass matrix).
    pub fn solve_mass(
        &mut self,
        model: &Model,
        t: f64,
        rhs: &mut [f64],
    ) -> Result<(), SimulationError> {
        if !self.factor_mass(model) {
            return Err(SimulationError::SingularMass { t_s: t });
        }
        cholesky_solve(&self.factor, rhs);
        Ok(())
    }

    /// Sum of the forces the elements pass to the ground at `(t, q, v)`, N (world frame).
    pub fn ground_force(&mut self, model: &Model, t: f64, q: &[f64], v: &[f64]) -> [f64; 2] {
        self.ground_force_of(model, t, q, v, None)
    }

    /// Every element's own quantities at `(t, q, v)` ([`crate::ForceElement::outputs`]), each
    /// as `(element, quantity, value)` in element order.
    pub fn element_outputs(
        &mut self,
        model: &Model,
        t: f64,
        q: &[f64],
        v: &[f64],
    ) -> Vec<(String, &'static str, f64)> {
        self.update(model, t, q, v);
        let e = self.eval(model, t, q, v);
        let mut out = Vec::new();
        let mut one = Vec::new();
        for el in &model.elements {
            one.clear();
            el.outputs(&e, &mut one);
            out.extend(one.iter().map(|&(k, x)| (el.name().to_string(), k, x)));
        }
        out
    }

    /// [`Self::ground_force`] over the elements of index `elements` only (all with `None`).
    pub fn ground_force_of(
        &mut self,
        model: &Model,
        t: f64,
        q: &[f64],
        v: &[f64],
        elements: Option<&[usize]>,
    ) -> [f64; 2] {
        self.update(model, t, q, v);
        let e = self.eval(model, t, q, v);
        let mut f = [0.0; 2];
        let mut add = |el: &dyn crate::ForceElement| {
            if let Some(g) = el.ground_force(&e) {
                f[0] += g[0];
                f[1] += g[1];
            }
        };
        match elements {
            None => model.elements.iter().for_each(|el| add(el.as_ref())),
            Some(list) => list
                .iter()
                .filter_map(|&i| model.elements.get(i))
                .for_each(|el| add(el.as_ref())),
        }
        f
    }
}

/// The lower triangle of `M = sum_b m_b (J_x^T J_x + J_y^T J_y) + I_b J_th^T J_th` at the
/// kinematics `kin` into `out` (the strict upper triangle is left as it was), visiting only the
/// pairs of coordinates in each body's support ([`Kinematics::support`]).
fn lower_mass(model: &Model, kin: &Kinematics, out: &mut DMatrix<f64>) {
    let n = model.dof();
    let m = out.as_mut_slice(); // column-major, n x n
    for j in 0..n {
        m[j * n + j..(j + 1) * n].iter_mut().for_each(|x| *x = 0.0);
    }
    for (index, (b, k)) in model.bodies.iter().zip(&kin.bodies).enumerate() {
        let support = kin.support(index);
        let (jx, jy, jth) = (&k.jx[..n], &k.jy[..n], &k.jth[..n]);
        let (mass, inertia) = (b.mass_kg, b.inertia_kg_m2);
        for (a, &j) in support.iter().enumerate() {
            let (xj, yj, tj) = (mass * jx[j], mass * jy[j], inertia * jth[j]);
            // Lower triangle of column j (rows i >= j; the support is ascending).
            let col = &mut m[j * n..(j + 1) * n];
            for &i in &support[a..] {
                col[i] += xj * jx[i] + yj * jy[i] + tj * jth[i];
            }
        }
    }
}

/// In-place Cholesky factorisation (lower triangle holds L); false if not positive definite.
fn cholesky_in_place(a: &mut DMatrix<f64>) -> bool {
    let n = a.nrows();
    // Column-major storage: element (i, k) at k * n + i. Row j of L is read along k with stride
    // n; the slices below keep the bounds checks out of the inner loops.
    let m = a.as_mut_slice();
    for j in 0..n {
        let mut d = m[j * n + j];
        for k in 0..j {
            let ljk = m[k * n + j];
            d -= ljk * ljk;
        }
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let l = d.sqrt();
        m[j * n + j] = l;
        for i in j + 1..n {
            let mut s = m[j * n + i];
            for k in 0..j {
                s -= m[k * n + i] * m[k * n + j];
            }
            m[j * n + i] = s / l;
        }
    }
    true
}

/// Solves `L L^T x = b` in place with the factor of [`cholesky_in_place`].
fn cholesky_solve(l: &DMatrix<f64>, b: &mut [f64]) {
    let n = b.len();
    let m = l.as_slice();
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= m[k * n + i] * b[k];
        }
        b[i] = s / m[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        let col = &m[i * n..(i + 1) * n];
        for k in i + 1..n {
            s -= col[k] * b[k];
        }
        b[i] = s / col[i];
    }
}

/// A model as a [`SecondOrderSystem`] for the integrators. A singular mass matrix makes the
/// acceleration NaN, which the integrators' divergence detection stops on; the reason is kept in
/// [`MachineSystem::last_error`].
#[derive(Debug)]
pub struct MachineSystem<'a> {
    model: &'a Model,
    dynamics: Dynamics,
    /// The last evaluation error, if any.
    pub last_error: Option<SimulationError>,
}

impl<'a> MachineSystem<'a> {
    /// Wraps `model`.
    pub fn new(model: &'a Model) -> Self {
        MachineSystem {
            model,
            dynamics: Dynamics::new(model),
            last_error: None,
        }
    }

    /// The model.
    pub fn model(&self) -> &'a Model {
        self.model
    }

    /// The workspace (e.g. to evaluate ground forces at output times).
    pub fn dynamics(&mut self) -> &mut Dynamics {
        &mut self.dynamics
    }
}

impl SecondOrderSystem for MachineSystem<'_> {
    fn dof(&self) -> usize {
        self.model.dof()
    }

    /// A machine alone has no stiff rate-dependent forces to split off: `split_rk4` is RK4.
    fn splits_rate_forces(&self) -> Result<(), String> {
        Ok(())
    }

    fn acceleration(&mut self, t: f64, q: &[f64], v: &[f64], a_out: &mut [f64]) {
        if let Err(e) = self.dynamics.acceleration(self.model, t, q, v, a_out) {
            a_out.iter_mut().for_each(|x| *x = f64::NAN);
            self.last_error = Some(e);
        }
    }

    fn coordinate_name(&self, i: usize) -> Option<String> {
        self.model.coordinates.get(i).map(|c| c.name.clone())
    }
}
