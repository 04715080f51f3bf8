//! The LAMMPS granular law of the peer workload (`pair_style granular`, `fix wall/gran
//! granular`): Hertz normal force with Tsuji damping clamped at zero, Mindlin tangential spring
//! with history, damping and a Coulomb limit.

use super::{ContactKinematics, ContactOutput, History};
use crate::error::{non_negative, positive, DemError};

/// Threshold of LAMMPS' history frame update (`EPSILON` in `pair_granular.cpp`).
const FRAME_EPSILON: f64 = 1e-10;

/// `pair_coeff * * hertz kn e tangential mindlin kt xgt mu damping tsuji limit_damping`:
///
/// ```text
/// a   = sqrt(R* δ)
/// Fn  = max(0, kn a δ − α(e) sqrt(m* kn a) v_n)          v_n = (v_i − v_j)·n (< 0 approaching)
/// ξ  ← rot(ξ) + v_t dt                                    (rotated onto the tangent, |ξ| kept)
/// Ft  = −kt a ξ − xgt α(e) sqrt(m* kn a) v_t,  |Ft| ≤ μ Fn (else Ft and ξ rescaled to the limit)
/// ```
///
/// with `α(e)` the polynomial LAMMPS uses for Tsuji damping ([`LammpsGranular::alpha`]). A wall
/// is a partner of infinite radius and mass (`R* = r_i`, `m* = m_i`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LammpsGranular {
    /// Hertz stiffness `kn` \[Pa\] (LAMMPS' explicit `hertz` coefficient).
    pub kn_pa: f64,
    /// Mindlin tangential stiffness `kt` \[Pa\].
    pub kt_pa: f64,
    /// Restitution `e` turned into the Tsuji coefficient α(e).
    pub restitution: f64,
    /// Tangential damping as a multiple of the normal damping prefactor (`xgt`).
    pub tangential_damping_ratio: f64,
    /// Coulomb friction coefficient μ.
    pub friction_coefficient: f64,
}

impl LammpsGranular {
    /// The parameters of `bed.in` / `collision.in`: `kn = 4/3 E/(2(1−ν²))`,
    /// `kt = 8E/(4(2−ν)(1+ν))` with E = 1e8 Pa, ν = 0.3; e = 0.8, xgt = 1, μ = 0.4.
    pub fn peer_workload() -> Self {
        let (e_mod, nu) = (1.0e8, 0.3);
        Self {
            kn_pa: 4.0 / 3.0 * e_mod / (2.0 * (1.0 - nu * nu)),
            kt_pa: 8.0 * e_mod / (4.0 * (2.0 - nu) * (1.0 + nu)),
            restitution: 0.8,
            tangential_damping_ratio: 1.0,
            friction_coefficient: 0.4,
        }
    }

    /// Tsuji damping coefficient LAMMPS derives from the restitution:
    /// `α = 1.2728 − 4.2783 e + 11.087 e² − 22.348 e³ + 27.467 e⁴ − 18.022 e⁵ + 4.8218 e⁶`.
    pub fn alpha(&self) -> f64 {
        let e = self.restitution;
        1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * e.powi(3) + 27.467 * e.powi(4)
            - 18.022 * e.powi(5)
            + 4.8218 * e.powi(6)
    }

    /// Check the parameters.
    pub fn validate(&self) -> Result<(), DemError> {
        positive("lammps.kn_pa", self.kn_pa)?;
        positive("lammps.kt_pa", self.kt_pa)?;
        if !(self.restitution > 0.0 && self.restitution <= 1.0) {
            return Err(DemError::config(
                "lammps.restitution",
                format!("must be in (0, 1], got {}", self.restitution),
            ));
        }
        non_negative(
            "lammps.tangential_damping_ratio",
            self.tangential_damping_ratio,
        )?;
        non_negative("lammps.friction_coefficient", self.friction_coefficient)
    }

    /// Evaluate one contact (see the type documentation; `dt_s = 0` skips the history update).
    #[inline]
    pub fn evaluate(&self, k: &ContactKinematics, h: &mut History, dt_s: f64) -> ContactOutput {
        self.evaluate_with_alpha(k, h, dt_s, self.alpha())
    }

    /// [`LammpsGranular::evaluate`] with the Tsuji coefficient `alpha` computed by the caller
    /// (once per force evaluation instead of once per contact).
    #[inline(always)]
    pub(crate) fn evaluate_with_alpha(
        &self,
        k: &ContactKinematics,
        h: &mut History,
        dt_s: f64,
        alpha: f64,
    ) -> ContactOutput {
        let [nx, ny] = k.normal;
        let delta = k.overlap_m;
        let a = (k.r_eff_m * delta).sqrt();
        let knfac = self.kn_pa * a;
        let fne = knfac * delta;
        let damp_normal = (k.m_eff_kg * knfac).sqrt();
        let damp_prefactor = alpha * damp_normal;
        let [vx, vy] = k.relative_velocity_m_s;
        let vnnr = vx * nx + vy * ny;
        let mut fntot = fne - damp_prefactor * vnnr;
        if fntot < 0.0 {
            fntot = 0.0;
        }
        let fscrit = self.friction_coefficient * fntot.abs();
        let kt = self.kt_pa * a;
        let damp_t = self.tangential_damping_ratio * damp_prefactor;
        // Relative tangential velocity at the contact (LAMMPS: vt − n × wr).
        let vt = [vx - vnnr * nx, vy - vnnr * ny];
        let w = k.spin_velocity_m_s;
        let vtr = [vt[0] + ny * w, vt[1] - nx * w];
        if dt_s > 0.0 {
            let rsht = h[0] * nx + h[1] * ny;
            if rsht.abs() * kt > FRAME_EPSILON * fscrit {
                let shrmag = (h[0] * h[0] + h[1] * h[1]).sqrt();
                h[0] -= rsht * nx;
                h[1] -= rsht * ny;
                let prjmag = (h[0] * h[0] + h[1] * h[1]).sqrt();
                let scale = if prjmag > 0.0 { shrmag / prjmag } else { 0.0 };
                h[0] *= scale;
                h[1] *= scale;
            }
            h[0] += vtr[0] * dt_s;
            h[1] += vtr[1] * dt_s;
        }
        let mut fs = [-kt * h[0] - damp_t * vtr[0], -kt * h[1] - damp_t * vtr[1]];
        let fs2 = fs[0] * fs[0] + fs[1] * fs[1];
        // Clearly below the Coulomb limit: skip the square root. The margin (1e-14, far above
        // the rounding of the squares and of the root) makes this decide exactly as
        // `sqrt(fs2) > fscrit` does.
        if fs2 < fscrit * fscrit * (1.0 - 1e-14) {
            return ContactOutput {
                force_n: [nx * fntot + fs[0], ny * fntot + fs[1]],
                tangential_n: fs,
            };
        }
        let fsmag = fs2.sqrt();
        if fsmag > fscrit {
            let shrmag = (h[0] * h[0] + h[1] * h[1]).sqrt();
            if shrmag != 0.0 {
                h[0] = -(fscrit * fs[0] / fsmag + damp_t * vtr[0]) / kt;
                h[1] = -(fscrit * fs[1] / fsmag + damp_t * vtr[1]) / kt;
                fs[0] *= fscrit / fsmag;
                fs[1] *= fscrit / fsmag;
            } else {
                fs = [0.0, 0.0];
            }
        }
        ContactOutput {
            force_n: [nx * fntot + fs[0], ny * fntot + fs[1]],
            tangential_n: fs,
        }
    }
}
