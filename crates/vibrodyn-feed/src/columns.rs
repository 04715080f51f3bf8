//! The paper's layered column model (section 4, eqs. 7-9).
//!
//! Columns stand at fixed places `x_k` of the host's working surface (material flows through
//! them); each holds `L` layers, point masses with a tangential coordinate `xi` (world x) and a
//! normal coordinate `eta` (world y), of zero thickness as in eq. (7): layer `j` presses on layer
//! `j - 1` when `eta_j < eta_{j-1}`, the bottom layer on the surface when it is below the column's
//! surface point `P_k`.
//!
//! The bottom contact is measured at the column's place, not under the layer's drifting
//! position: `delta = cos(theta) (P_y - eta)`, with `theta` the host's angle. Without this
//! re-centring a layer transported a metre along a surface tilted by `theta` would see its overlap
//! change by `theta` metres per metre (model-notes: the contact and reaction points drift apart
//! and the coupling becomes non-conservative). The normal force is applied as the gradient of the
//! contact energy in this `delta`: `F cos(theta)` vertically on the layer, the opposite at `P_k`
//! on the host plus the small torque `F sin(theta) (P_y - eta)`, so that the normal contact does
//! no net work over a closed elastic cycle. Friction acts along the surface at `P_k`.
//!
//! A feed mass that changes in time ([`LayeredColumns::with_mass_profile`]): every layer's mass
//! is scaled by `s(t) = m(t) / m_nominal`, and so is the contact stiffness (`k_H s(t)`); mass comes
//! and goes at the layer's own velocity, so it brings no thrust (`d(m v)/dt = F + m' v` reduces to
//! `m v' = F`). Every force on a layer (gravity, the normal law, Coulomb friction `mu N`) is then
//! proportional to `s`, so the layers' accelerations are those of the nominal bed and their load
//! on the host is `s` times the nominal one: contact frequencies and static overlaps do not depend
//! on the mass, and a near-empty bed stays as easy to integrate as the full one.

use crate::column_relax::{ColumnWork, FrozenColumn, Piece, RateLaws};
use crate::{CoordinateKind, FeedModel, FeedPower, HostLoad, HostState};
use vibrodyn_contact::{
    ContactForce, ContactParameters, ContactState, NormalContactLaw, NormalLaw,
};

/// Columns of stacked layers on a host's working surface.
#[derive(Debug, Clone)]
pub struct LayeredColumns {
    name: String,
    columns_x_m: Vec<f64>,
    surface_y_m: f64,
    layers: usize,
    layer_mass_kg: Vec<f64>,
    contact: ContactParameters,
    states: Vec<ContactState>,
    profile: Option<MassProfile>,
    /// `m(t) / m_nominal` at the last evaluated time (1 without a profile).
    scale: f64,
    /// Whether [`FeedModel::evaluate`] includes the rate-dependent contact forces.
    rate_forces: bool,
    /// A column frozen for [`FeedModel::relax_rate_forces`], and its solver's buffers.
    frozen: FrozenColumn,
    relax_work: ColumnWork,
    /// Per layer, the pieces of its contact's clamps at the last relaxation (the next one's
    /// guess).
    relax_pieces: Vec<[Piece; 2]>,
    /// Per layer, the carried estimate `[normal, friction]` of its contact's rate-dependent
    /// forces, N (`FeedModel::relax_rate_forces`).
    rate_estimate: Vec<[f64; 2]>,
    /// Per layer, its contact's impulse `[normal, friction]` (N s) in the relaxations of the
    /// current step so far, and their duration (s).
    step_impulse: Vec<[f64; 2]>,
    step_relaxed_s: f64,
}

/// A feed mass that changes in time, kg: piecewise linear through `(t_s, mass_kg)` points,
/// constant before the first and after the last (a step is two points at nearly the same time;
/// inflow and discharge are the slopes).
#[derive(Debug, Clone, PartialEq)]
pub struct MassProfile {
    points: Vec<(f64, f64)>,
}

impl MassProfile {
    /// The profile through `points`; `Err` names the rule broken: at least one point, finite
    /// times strictly increasing, masses finite and `>= 0`.
    pub fn new(points: Vec<(f64, f64)>) -> Result<Self, String> {
        if points.is_empty() {
            return Err("needs at least one (time, mass) point".into());
        }
        for (i, &(t, m)) in points.iter().enumerate() {
            if !t.is_finite() {
                return Err(format!("point {i}: the time must be finite (got {t})"));
            }
            if !(m.is_finite() && m >= 0.0) {
                return Err(format!(
                    "point {i}: the mass must be finite and >= 0 kg (got {m})"
                ));
            }
            if i > 0 && t <= points[i - 1].0 {
                return Err(format!(
                    "point {i}: times must increase strictly (got {t} after {})",
                    points[i - 1].0
                ));
            }
        }
        Ok(MassProfile { points })
    }

    /// The points `(t_s, mass_kg)`.
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }

    /// The largest mass of the profile, kg.
    pub fn max_kg(&self) -> f64 {
        self.points.iter().map(|p| p.1).fold(0.0, f64::max)
    }

    /// The mass at `t`, kg.
    pub fn mass_kg(&self, t: f64) -> f64 {
        let p = &self.points;
        let i = p.partition_point(|q| q.0 <= t);
        if i == 0 {
            return p[0].1;
        }
        if i == p.len() {
            return p[p.len() - 1].1;
        }
        let ((t0, m0), (t1, m1)) = (p[i - 1], p[i]);
        m0 + (m1 - m0) * (t - t0) / (t1 - t0)
    }
}

/// One evaluated contact.
struct Contact {
    /// Index of the upper layer.
    upper: usize,
    /// Index of the lower layer, or None for the host surface.
    lower: Option<usize>,
    /// Host surface point of the column (for the bottom contact).
    surface_point: [f64; 2],
    /// Normal and tangential force (on the upper body).
    force: ContactForce,
    /// Overlap rate, m/s.
    overlap_rate: f64,
    /// Slip velocity of the upper body relative to the lower, m/s.
    slip: f64,
}

impl LayeredColumns {
    /// Columns at `columns_x_m` (host frame) on a surface at height `surface_y_m`, each of
    /// `layers` layers of the given masses (column-major: column 0 bottom to top, then column 1,
    /// ...), with contact laws `contact`.
    pub fn new(
        name: &str,
        columns_x_m: Vec<f64>,
        surface_y_m: f64,
        layers: usize,
        layer_mass_kg: Vec<f64>,
        contact: ContactParameters,
    ) -> Self {
        let n = columns_x_m.len() * layers;
        assert_eq!(layer_mass_kg.len(), n, "one mass per layer");
        LayeredColumns {
            name: name.to_string(),
            columns_x_m,
            surface_y_m,
            layers,
            layer_mass_kg,
            contact,
            states: vec![ContactState::default(); n],
            profile: None,
            scale: 1.0,
            rate_forces: true,
            frozen: FrozenColumn::default(),
            relax_work: ColumnWork::default(),
            relax_pieces: vec![[0; 2]; n],
            rate_estimate: vec![[0.0; 2]; n],
            step_impulse: vec![[0.0; 2]; n],
            step_relaxed_s: 0.0,
        }
    }

    /// The same bed with a mass that follows `profile` in time (see the module notes: layer
    /// masses and contact stiffness scaled together by `m(t) / m_nominal`, the nominal mass being
    /// the sum of the layer masses given to [`LayeredColumns::new`], which must be positive).
    pub fn with_mass_profile(mut self, profile: MassProfile) -> Self {
        self.scale = profile.mass_kg(0.0) / self.nominal_mass_kg();
        self.profile = Some(profile);
        self
    }

    /// Columns of `layers` layers at `columns_x_m` holding `mass_kg` in equal layers; `Err`
    /// names the key and the rule broken (no column, no layer, a mass that is not positive and
    /// finite, more layers than [`LayeredColumns::MAX_LAYERS`]).
    pub fn equal(
        name: &str,
        columns_x_m: Vec<f64>,
        surface_y_m: f64,
        layers: usize,
        mass_kg: f64,
        contact: ContactParameters,
    ) -> Result<Self, String> {
        if columns_x_m.is_empty() {
            return Err("columns_x_m: needs at least one column".into());
        }
        if layers == 0 {
            return Err("layers: a column needs at least one layer".into());
        }
        let count = columns_x_m.len().saturating_mul(layers);
        if count > Self::MAX_LAYERS {
            return Err(format!(
                "layers: {} columns of {layers} layers are {count} layers, more than the limit of {}",
                columns_x_m.len(),
                Self::MAX_LAYERS
            ));
        }
        if !(mass_kg.is_finite() && mass_kg > 0.0) {
            return Err(format!(
                "mass_kg: must be positive and finite (got {mass_kg})"
            ));
        }
        let masses = Self::equal_split(mass_kg, columns_x_m.len(), layers);
        Ok(Self::new(
            name,
            columns_x_m,
            surface_y_m,
            layers,
            masses,
            contact,
        ))
    }

    /// The most layers (all columns together) a bed may have: 1e6, about 100 MB of state.
    pub const MAX_LAYERS: usize = 1_000_000;

    /// The sum of the layer masses given to [`LayeredColumns::new`], kg.
    pub fn nominal_mass_kg(&self) -> f64 {
        self.layer_mass_kg.iter().sum()
    }

    /// `m(t) / m_nominal` at `t` (1 without a mass profile).
    pub fn mass_scale(&self, t: f64) -> f64 {
        match &self.profile {
            Some(p) => p.mass_kg(t) / self.nominal_mass_kg(),
            None => 1.0,
        }
    }

    /// Equal split of `mass_kg` over `columns * layers` layers (a bed of uniform depth).
    pub fn equal_split(mass_kg: f64, columns: usize, layers: usize) -> Vec<f64> {
        vec![mass_kg / (columns * layers) as f64; columns * layers]
    }

    /// Number of columns.
    pub fn columns(&self) -> usize {
        self.columns_x_m.len()
    }

    /// Layers per column.
    pub fn layers(&self) -> usize {
        self.layers
    }

    /// The contact laws.
    pub fn contact(&self) -> &ContactParameters {
        &self.contact
    }

    /// Index of layer `j` (0 = bottom) of column `k`.
    pub fn layer_index(&self, k: usize, j: usize) -> usize {
        k * self.layers + j
    }

    /// Overlap (m) at which the loading branch of the normal law carries `weight_n`.
    pub fn static_overlap(&self, weight_n: f64) -> f64 {
        self.contact.normal.loading_overlap(weight_n)
    }

    /// Weight (N) resting on the contact below layer `j` of column `k`.
    fn weight_on(&self, k: usize, j: usize, g: f64) -> f64 {
        (j..self.layers)
            .map(|i| self.layer_mass_kg[self.layer_index(k, i)])
            .sum::<f64>()
            * g
    }

    /// Visits every contact at `(host, q, v)`, bottom up, column by column; without `rate`,
    /// each contact's force is the rate-independent mean of eq. (7)'s branches alone (no
    /// friction), the part the splitting scheme integrates explicitly.
    fn contacts(
        &mut self,
        host: &HostState,
        q: &[f64],
        v: &[f64],
        rate: bool,
        mut visit: impl FnMut(&Contact),
    ) {
        let mean_law = match (&self.contact.normal, rate) {
            (NormalLaw::HertzStajerman(h), false) => Some(*h),
            _ => None,
        };
        let (s, c) = host.angle_rad.sin_cos();
        let w = host.angular_velocity_rad_s;
        for k in 0..self.columns_x_m.len() {
            let (p, pv) = host.point_with_sin_cos(s, c, [self.columns_x_m[k], self.surface_y_m]);
            for j in 0..self.layers {
                let i = k * self.layers + j;
                let (y, vy, vx) = (q[2 * i + 1], v[2 * i + 1], v[2 * i]);
                let (overlap, overlap_rate, slip, lower) = if j == 0 {
                    let gap = p[1] - y;
                    let slip = c * (vx - pv[0]) + s * (vy - pv[1]);
                    (c * gap, c * (pv[1] - vy) - s * w * gap, slip, None)
                } else {
                    let b = i - 1;
                    (q[2 * b + 1] - y, v[2 * b + 1] - vy, vx - v[2 * b], Some(b))
                };
                let force = match &mean_law {
                    Some(h) => {
                        // The mean branch and, touching, the carried estimate of the rest.
                        let mean = h.branch_split(overlap).0;
                        let [normal, friction] = if mean > 0.0 {
                            self.rate_estimate[i]
                        } else {
                            [0.0; 2]
                        };
                        ContactForce {
                            normal: mean + normal,
                            tangential: friction,
                        }
                    }
                    None => {
                        self.contact
                            .evaluate(overlap, overlap_rate, slip, 0.0, &mut self.states[i])
                    }
                };
                visit(&Contact {
                    upper: i,
                    lower,
                    surface_point: p,
                    force,
                    overlap_rate,
                    slip,
                });
            }
        }
    }
}

impl FeedModel for LayeredColumns {
    fn name(&self) -> &str {
        &self.name
    }

    fn dof(&self) -> usize {
        2 * self.layer_mass_kg.len()
    }

    fn coordinate_kind(&self, _i: usize) -> CoordinateKind {
        CoordinateKind::Translation
    }

    fn clone_box(&self) -> Box<dyn FeedModel> {
        Box::new(self.clone())
    }

    fn set_mass_profile(&mut self, profile: MassProfile) -> Result<(), String> {
        if self.nominal_mass_kg().is_nan() || self.nominal_mass_kg() <= 0.0 {
            return Err("the nominal mass must be positive".into());
        }
        self.scale = profile.mass_kg(0.0) / self.nominal_mass_kg();
        self.profile = Some(profile);
        Ok(())
    }

    fn splits_rate_forces(&self) -> Result<(), String> {
        RateLaws::of(&self.contact)
            .map(|_| ())
            .map_err(|why| format!("feed `{}`: {why}", self.name))
    }

    fn set_rate_forces(&mut self, included: bool) {
        self.rate_forces = included;
    }

    /// Column by column (module `column_relax`): the bottom contact's frozen host point moves
    /// with the host's velocity at `t`; the impulse goes to the host at that point. The carried
    /// estimate of each contact is the mean of its rate-dependent force over the last step (the
    /// estimate the explicit part applied plus the relaxations' impulses over the step's
    /// length), so that a stuck layer is held in the explicit part too instead of drifting by
    /// the drive over each step before the relaxation stops it again; a contact out of touch at
    /// the end of a step carries none.
    fn relax_rate_forces(
        &mut self,
        t: f64,
        host: &HostState,
        q: &[f64],
        v: &mut [f64],
        h: f64,
        closes_step: bool,
    ) -> Result<HostLoad, String> {
        let laws = RateLaws::of(&self.contact)?;
        let NormalLaw::HertzStajerman(law) = self.contact.normal else {
            return Err("the columns' split needs the hertz_stajerman normal law".into());
        };
        let (s, c) = host.angle_rad.sin_cos();
        let w = host.angular_velocity_rad_s;
        let layers = self.layers;
        let mut frozen = std::mem::take(&mut self.frozen);
        let mut work = std::mem::take(&mut self.relax_work);
        frozen.split.resize(layers, (0.0, 0.0));
        frozen.mass_kg.resize(layers, 0.0);
        frozen.estimate.resize(layers, [0.0; 2]);
        frozen.cos_sin = (c, s);
        if !closes_step {
            // A step opens: its impulses start from nothing.
            self.step_impulse.iter_mut().for_each(|e| *e = [0.0; 2]);
            self.step_relaxed_s = 0.0;
        }
        self.step_relaxed_s += h;
        let mut load = HostLoad::default();
        let mut result = Ok(());
        for k in 0..self.columns_x_m.len() {
            let (p, pv) = host.point_with_sin_cos(s, c, [self.columns_x_m[k], self.surface_y_m]);
            let first = k * layers;
            for j in 0..layers {
                let i = first + j;
                let y = q[2 * i + 1];
                let overlap = if j == 0 {
                    c * (p[1] - y)
                } else {
                    q[2 * i - 1] - y
                };
                frozen.split[j] = law.branch_split(overlap);
                frozen.mass_kg[j] = self.layer_mass_kg[i];
                // The explicit part applied the estimate only to touching contacts.
                frozen.estimate[j] = if frozen.split[j].0 > 0.0 {
                    self.rate_estimate[i]
                } else {
                    [0.0; 2]
                };
            }
            let gap = p[1] - q[2 * first + 1];
            frozen.rate_offset = c * pv[1] - s * w * gap;
            frozen.slip_offset = c * pv[0] + s * pv[1];
            let rows = 2 * first..2 * (first + layers);
            let pieces = &mut self.relax_pieces[first..first + layers];
            let impulses = &mut self.step_impulse[first..first + layers];
            match frozen.relax(&laws, &mut v[rows], h, pieces, impulses, &mut work) {
                Ok(impulse) => {
                    let m = impulse.momentum;
                    load.add_force_at(host.position_m, p, [-m[0], -m[1]]);
                    load.torque_n_m += impulse.normal * s * gap;
                    if closes_step {
                        for j in 0..layers {
                            let i = first + j;
                            self.rate_estimate[i] = if frozen.split[j].0 > 0.0 {
                                let [n, f] = self.step_impulse[i];
                                let [n0, f0] = frozen.estimate[j];
                                [n0 + n / self.step_relaxed_s, f0 + f / self.step_relaxed_s]
                            } else {
                                [0.0; 2]
                            };
                        }
                    }
                }
                Err(why) => {
                    result = Err(format!(
                        "feed `{}`, column {k}, t = {t} s: {why}",
                        self.name
                    ));
                    break;
                }
            }
        }
        self.frozen = frozen;
        self.relax_work = work;
        result?;
        let scale = self.mass_scale(t);
        load.force_n[0] *= scale;
        load.force_n[1] *= scale;
        load.torque_n_m *= scale;
        Ok(load)
    }

    /// Also forgets the pieces guessed from the last solve, so that a run is a function of its
    /// start alone, to the bit.
    fn forget_rate_estimate(&mut self) {
        self.rate_estimate.iter_mut().for_each(|e| *e = [0.0; 2]);
        self.relax_pieces.iter_mut().for_each(|p| *p = [0; 2]);
    }

    fn coordinate_name(&self, i: usize) -> String {
        let layer = i / 2;
        let (k, j) = (layer / self.layers, layer % self.layers);
        let axis = if i.is_multiple_of(2) { "xi" } else { "eta" };
        format!("{}.c{k}l{j}.{axis}", self.name)
    }

    fn initial_state(&self, host: &HostState, gravity_m_per_s2: [f64; 2]) -> (Vec<f64>, Vec<f64>) {
        // The component of gravity pressing the layers onto the surface (normal of the host).
        let (s, c) = host.angle_rad.sin_cos();
        let g = (gravity_m_per_s2[0] * s - gravity_m_per_s2[1] * c).max(0.0);
        let mut q = vec![0.0; self.dof()];
        let mut v = vec![0.0; self.dof()];
        for k in 0..self.columns_x_m.len() {
            let (p, pv) = host.point([self.columns_x_m[k], self.surface_y_m]);
            let mut y = p[1];
            for j in 0..self.layers {
                let i = self.layer_index(k, j);
                y -= self.static_overlap(self.weight_on(k, j, g));
                q[2 * i] = p[0];
                q[2 * i + 1] = y;
                v[2 * i] = pv[0];
                v[2 * i + 1] = pv[1];
            }
        }
        (q, v)
    }

    fn evaluate(
        &mut self,
        t: f64,
        host: &HostState,
        gravity_m_per_s2: [f64; 2],
        q: &[f64],
        v: &[f64],
        a: &mut [f64],
    ) -> HostLoad {
        for i in 0..self.layer_mass_kg.len() {
            a[2 * i] = 0.0;
            a[2 * i + 1] = 0.0;
        }
        let (s, c) = host.angle_rad.sin_cos();
        let centre = host.position_m;
        let mut load = HostLoad::default();
        let rate = self.rate_forces;
        self.contacts(host, q, v, rate, |ct| {
            let (fn_, ft) = (ct.force.normal, ct.force.tangential);
            let u = ct.upper;
            match ct.lower {
                None => {
                    // Normal: gradient of the contact energy in delta = cos(theta) (P_y - eta).
                    a[2 * u + 1] += fn_ * c;
                    // Friction along the surface.
                    a[2 * u] += ft * c;
                    a[2 * u + 1] += ft * s;
                    let f_host = [-ft * c, -fn_ * c - ft * s];
                    load.add_force_at(centre, ct.surface_point, f_host);
                    load.torque_n_m += fn_ * s * (ct.surface_point[1] - q[2 * u + 1]);
                }
                Some(b) => {
                    a[2 * u] += ft;
                    a[2 * u + 1] += fn_;
                    a[2 * b] -= ft;
                    a[2 * b + 1] -= fn_;
                }
            }
        });
        for (i, m) in self.layer_mass_kg.iter().enumerate() {
            a[2 * i] = a[2 * i] / m + gravity_m_per_s2[0];
            a[2 * i + 1] = a[2 * i + 1] / m + gravity_m_per_s2[1];
        }
        if self.profile.is_some() {
            // Masses and stiffness scaled together: the accelerations are the nominal bed's, the
            // load on the host scales.
            self.scale = self.mass_scale(t);
            load.force_n[0] *= self.scale;
            load.force_n[1] *= self.scale;
            load.torque_n_m *= self.scale;
        }
        load
    }

    fn power(&mut self, host: &HostState, q: &[f64], v: &[f64]) -> FeedPower {
        let mut p = FeedPower::default();
        self.contacts(host, q, v, true, |ct| {
            p.contact_w += ct.force.normal * ct.overlap_rate;
            p.friction_w -= ct.force.tangential * ct.slip;
        });
        p.contact_w *= self.scale;
        p.friction_w *= self.scale;
        p
    }

    fn energy(&self, gravity_m_per_s2: [f64; 2], q: &[f64], v: &[f64]) -> f64 {
        self.layer_mass_kg
            .iter()
            .enumerate()
            .map(|(i, m)| {
                let (x, y, vx, vy) = (q[2 * i], q[2 * i + 1], v[2 * i], v[2 * i + 1]);
                0.5 * m * (vx * vx + vy * vy)
                    - m * (gravity_m_per_s2[0] * x + gravity_m_per_s2[1] * y)
            })
            .sum::<f64>()
            * self.scale
    }

    /// The mass at the last evaluated time with a mass profile (the layers scale together, so
    /// the centre of mass and the motion do not depend on it).
    fn mass_kg(&self) -> f64 {
        self.nominal_mass_kg() * self.scale
    }

    /// Every layer as a point mass (the model's layers have no thickness).
    fn shapes(&self, q: &[f64]) -> Vec<crate::FeedShape> {
        q.chunks_exact(2)
            .map(|p| crate::FeedShape::Point { at_m: [p[0], p[1]] })
            .collect()
    }

    fn centre_of_mass(&self, q: &[f64]) -> Option<[f64; 2]> {
        let m: f64 = self.nominal_mass_kg();
        let mut c = [0.0; 2];
        for (i, mi) in self.layer_mass_kg.iter().enumerate() {
            c[0] += mi * q[2 * i];
            c[1] += mi * q[2 * i + 1];
        }
        Some([c[0] / m, c[1] / m])
    }

    /// The shortest of: the elastic contact period `2 pi sqrt(m / k_t)` at the static overlap,
    /// and `2 pi / rate` for the two first-order rates of the regularised laws, the friction band
    /// `mu W / (v_eps m)` and the regularised branch switch of eq. (7), `(1 - R^2) W / (2 v_r m)`
    /// (these, not the elastic contact, limit explicit steps of the loaded feeder).
    fn fastest_period_s(&self, gravity_m_per_s2: [f64; 2]) -> Option<f64> {
        self.fastest_period(gravity_m_per_s2, true)
    }

    /// The elastic contact period alone: the two regularised rates are the split-off part.
    fn fastest_period_without_rate_forces_s(&self, gravity_m_per_s2: [f64; 2]) -> Option<f64> {
        self.fastest_period(gravity_m_per_s2, false)
    }
}

impl LayeredColumns {
    /// The shortest elastic contact period and, with `rates`, the periods `2 pi / rate` of the
    /// two regularised laws (see [`FeedModel::fastest_period_s`]).
    fn fastest_period(&self, gravity_m_per_s2: [f64; 2], rates: bool) -> Option<f64> {
        use vibrodyn_contact::TangentialLaw;
        let g = gravity_m_per_s2[0].hypot(gravity_m_per_s2[1]);
        let two_pi = 2.0 * std::f64::consts::PI;
        let mut best: Option<f64> = None;
        let mut keep = |period: f64| {
            if period.is_finite() && period > 0.0 {
                best = Some(best.map_or(period, |b: f64| b.min(period)));
            }
        };
        for k in 0..self.columns_x_m.len() {
            for j in 0..self.layers {
                let m = self.layer_mass_kg[self.layer_index(k, j)];
                let w = self.weight_on(k, j, g).max(1e-9);
                let delta = self.static_overlap(w);
                let stiffness = self.contact.normal.tangent_stiffness(delta);
                if stiffness > 0.0 {
                    keep(two_pi * (m / stiffness).sqrt());
                }
                if !rates {
                    continue;
                }
                if let TangentialLaw::RegularisedCoulomb(f) = &self.contact.tangential {
                    keep(two_pi / f.regularisation_rate(w, m));
                }
                if let NormalLaw::HertzStajerman(h) = &self.contact.normal {
                    if h.rate_regularisation > 0.0 {
                        let r2 = h.restitution * h.restitution;
                        keep(two_pi * 2.0 * h.rate_regularisation * m / ((1.0 - r2) * w));
                    }
                }
            }
        }
        best
    }
}
