//! Contact models of the bed: the exact LAMMPS `pair granular` law of the peer workload, or any
//! normal + tangential pair of laws from `vibrodyn-contact`, behind one evaluation call.

pub(crate) mod area;
mod generic;
mod lammps;

pub use area::AreaLaw;
pub use lammps::LammpsGranular;

use vibrodyn_contact::{ContactParameters, NormalContactLaw};

use crate::error::DemError;

/// Per-contact tangential history: two numbers whose meaning depends on the model
/// (LAMMPS: the tangential displacement vector ξ \[m\]; `vibrodyn-contact` laws: the
/// Cundall–Strack spring elongation \[m\] and the peak overlap \[m\]). Zero for a new contact.
pub type History = [f64; 2];

/// Kinematics of one contact as seen from particle `i` (the partner is another particle or a
/// wall).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactKinematics {
    /// Unit normal from the partner to particle `i`.
    pub normal: [f64; 2],
    /// Overlap δ > 0 \[m\].
    pub overlap_m: f64,
    /// Effective radius `r_i r_j/(r_i + r_j)` (wall: `r_i`) \[m\].
    pub r_eff_m: f64,
    /// Effective mass `m_i m_j/(m_i + m_j)` (wall: `m_i`) \[kg\].
    pub m_eff_kg: f64,
    /// Velocity of `i`'s centre minus the partner's (wall: minus the wall material velocity)
    /// \[m/s\].
    pub relative_velocity_m_s: [f64; 2],
    /// `r_i ω_i + r_j ω_j` (wall: `r_i ω_i`) \[m/s\]: the rotational part of the slip.
    pub spin_velocity_m_s: f64,
}

/// Force of one contact on particle `i`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactOutput {
    /// Total contact force on `i` \[N\].
    pub force_n: [f64; 2],
    /// Its tangential part \[N\] (the part that makes torque).
    pub tangential_n: [f64; 2],
}

/// A contact model for particle–particle or particle–wall contacts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactModel {
    /// LAMMPS `pair_style granular` with `hertz ... tangential mindlin ... damping tsuji
    /// limit_damping` (see [`LammpsGranular`]).
    Lammps(LammpsGranular),
    /// A normal and a tangential law from `vibrodyn-contact` (Hertz–Stajerman, Hunt–Crossley,
    /// linear spring–dashpot; regularised Coulomb, Cundall–Strack, frictionless). These laws
    /// use absolute stiffnesses (no radius scaling) and a scalar tangential spring along the
    /// contact tangent.
    Law(ContactParameters),
    /// The area-potential law of convex polygons ([`AreaLaw`]); polygon particles need it and
    /// discs refuse it. Evaluated on overlap areas, not on the [`ContactKinematics`] of round
    /// particles: [`ContactModel::evaluate`] returns no force for it.
    Area(AreaLaw),
}

impl ContactModel {
    /// Check the parameters.
    pub fn validate(&self) -> Result<(), DemError> {
        match self {
            Self::Lammps(l) => l.validate(),
            Self::Law(p) => p.validate().map_err(DemError::from),
            Self::Area(a) => a.validate(),
        }
    }

    /// True for the polygon law.
    pub fn is_area_law(&self) -> bool {
        matches!(self, Self::Area(_))
    }

    /// Evaluate the contact. With `dt_s > 0` the history is advanced over one step (rotated onto
    /// the current tangent and incremented by the slip); with `dt_s = 0` it is only read (and
    /// clipped to the Coulomb limit), as LAMMPS does in its setup force evaluation.
    #[inline]
    pub fn evaluate(
        &self,
        k: &ContactKinematics,
        history: &mut History,
        dt_s: f64,
    ) -> ContactOutput {
        match self {
            Self::Lammps(l) => l.evaluate(k, history, dt_s),
            Self::Law(p) => generic::evaluate(p, k, history, dt_s),
            Self::Area(_) => ContactOutput::default(),
        }
    }

    /// The model with per-evaluation constants precomputed (the Tsuji coefficient).
    pub(crate) fn prepared(&self) -> Prepared {
        match *self {
            Self::Lammps(l) => Prepared::Lammps(l, l.alpha()),
            Self::Law(p) => Prepared::Law(p),
            Self::Area(a) => Prepared::Area(a, a.damping_ratio()),
        }
    }

    /// Normal force \[N\] on the loading branch at `overlap_m` (no damping), for step-size
    /// hints and static estimates. For the polygon law: a flat face of length `2 r_eff_m` (no
    /// face of a polygon of circumradius `r_eff_m` is longer), `k_a (2 r)² δ`.
    pub fn loading_force_n(&self, overlap_m: f64, r_eff_m: f64) -> f64 {
        if overlap_m <= 0.0 {
            return 0.0;
        }
        match self {
            Self::Lammps(l) => l.kn_pa * (r_eff_m * overlap_m).sqrt() * overlap_m,
            Self::Law(p) => p.normal.force(
                overlap_m,
                f64::MIN_POSITIVE,
                &mut vibrodyn_contact::NormalState::default(),
            ),
            Self::Area(a) => a.area_stiffness_n_per_m3 * 4.0 * r_eff_m * r_eff_m * overlap_m,
        }
    }

    /// Tangent stiffness \[N/m\] of the loading branch at `overlap_m` (polygon law: the flat
    /// face of [`ContactModel::loading_force_n`]).
    pub fn loading_stiffness_n_m(&self, overlap_m: f64, r_eff_m: f64) -> f64 {
        if overlap_m <= 0.0 {
            return 0.0;
        }
        match self {
            Self::Lammps(l) => 1.5 * l.kn_pa * (r_eff_m * overlap_m).sqrt(),
            Self::Law(p) => p.normal.tangent_stiffness(overlap_m),
            Self::Area(a) => a.area_stiffness_n_per_m3 * 4.0 * r_eff_m * r_eff_m,
        }
    }

    /// True when the history is a vector in world axes (LAMMPS' ξ), which turns with the frame;
    /// false for the scalar springs of the `vibrodyn-contact` laws.
    pub fn history_is_vector(&self) -> bool {
        matches!(self, Self::Lammps(_))
    }

    /// Elastic energy \[J\] stored at `overlap_m` on the loading branch (for energy checks;
    /// polygon law: the flat face of [`ContactModel::loading_force_n`]).
    pub fn elastic_energy_j(&self, overlap_m: f64, r_eff_m: f64) -> f64 {
        if overlap_m <= 0.0 {
            return 0.0;
        }
        match self {
            Self::Lammps(l) => 0.4 * l.kn_pa * r_eff_m.sqrt() * overlap_m.powf(2.5),
            Self::Law(p) => generic::elastic_energy_j(p, overlap_m),
            Self::Area(a) => a.elastic_energy_j(2.0 * r_eff_m * overlap_m),
        }
    }
}

/// A [`ContactModel`] with its constants precomputed for one force evaluation.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Prepared {
    Lammps(LammpsGranular, f64),
    Law(ContactParameters),
    Area(AreaLaw, f64),
}

impl Prepared {
    /// Same as [`ContactModel::evaluate`].
    #[inline(always)]
    pub(crate) fn evaluate(
        &self,
        k: &ContactKinematics,
        history: &mut History,
        dt_s: f64,
    ) -> ContactOutput {
        match self {
            Self::Lammps(l, alpha) => l.evaluate_with_alpha(k, history, dt_s, *alpha),
            Self::Law(p) => generic::evaluate(p, k, history, dt_s),
            Self::Area(..) => ContactOutput::default(),
        }
    }
}

/// One contact law evaluated, chosen at compile time (the force loops are instantiated once per
/// law, so the law is not matched per contact).
pub(crate) trait LawEval {
    /// Same as [`ContactModel::evaluate`].
    fn eval(&self, k: &ContactKinematics, history: &mut History, dt_s: f64) -> ContactOutput;
}

impl LawEval for Prepared {
    #[inline(always)]
    fn eval(&self, k: &ContactKinematics, history: &mut History, dt_s: f64) -> ContactOutput {
        self.evaluate(k, history, dt_s)
    }
}

/// The LAMMPS law with its Tsuji coefficient.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LammpsLaw(pub(crate) LammpsGranular, pub(crate) f64);

impl LawEval for LammpsLaw {
    #[inline(always)]
    fn eval(&self, k: &ContactKinematics, history: &mut History, dt_s: f64) -> ContactOutput {
        self.0.evaluate_with_alpha(k, history, dt_s, self.1)
    }
}

/// A `vibrodyn-contact` law pair.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GenericLaw(pub(crate) ContactParameters);

impl LawEval for GenericLaw {
    #[inline(always)]
    fn eval(&self, k: &ContactKinematics, history: &mut History, dt_s: f64) -> ContactOutput {
        generic::evaluate(&self.0, k, history, dt_s)
    }
}
