//! `LammpsBedConfig`: contact law, time step, neighbour skin, gravity and box of the bed.

use vibrodyn_dem::LammpsGranular;

use crate::error::{finite, positive, LammpsError};

/// Everything about a LAMMPS bed except its particles and the floor motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LammpsBedConfig {
    /// The granular law of particle pairs and of the floor (`pair_style granular` and
    /// `fix wall/gran/region granular`, `hertz … tangential mindlin … damping tsuji
    /// limit_damping`).
    pub law: LammpsGranular,
    /// Time step \[s\] (default 1e-5).
    pub time_step_s: f64,
    /// Neighbour-list skin \[m\] (default 0.001).
    pub skin_m: f64,
    /// Gravity \[m/s²\] (world axes; default (0, −9.81)).
    pub gravity_m_per_s2: [f64; 2],
    /// Lower end of the periodic x range \[m\].
    pub x_min_m: f64,
    /// Period along x \[m\]: the box spans `[x_min_m, x_min_m + period_x_m)`.
    pub period_x_m: f64,
    /// Lower y bound of the box \[m\] (LAMMPS grows the box below it if an atom gets there).
    pub y_min_m: f64,
    /// Upper y bound of the box \[m\] (likewise grown above; make it generous).
    pub y_max_m: f64,
}

impl LammpsBedConfig {
    /// The peer workload of `benches/peers/lammps-bed/bed.in`: its law, dt = 1e-5 s, skin 1 mm,
    /// g = 9.81 m/s² downwards, x in [0, 1) m, y in [−0.005, 0.5] m.
    pub fn peer_workload() -> Self {
        Self {
            law: LammpsGranular::peer_workload(),
            time_step_s: 1.0e-5,
            skin_m: 0.001,
            gravity_m_per_s2: [0.0, -9.81],
            x_min_m: 0.0,
            period_x_m: 1.0,
            y_min_m: -0.005,
            y_max_m: 0.5,
        }
    }

    /// Check the values.
    pub fn validate(&self) -> Result<(), LammpsError> {
        let l = &self.law;
        positive("law.kn_pa", l.kn_pa)?;
        positive("law.kt_pa", l.kt_pa)?;
        if !(l.restitution > 0.0 && l.restitution <= 1.0) {
            return Err(LammpsError::invalid(
                "law.restitution",
                format!("must be in (0, 1], got {}", l.restitution),
            ));
        }
        for (name, v) in [
            ("law.tangential_damping_ratio", l.tangential_damping_ratio),
            ("law.friction_coefficient", l.friction_coefficient),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(LammpsError::invalid(
                    name,
                    format!("must be finite and >= 0, got {v}"),
                ));
            }
        }
        positive("time_step_s", self.time_step_s)?;
        positive("skin_m", self.skin_m)?;
        finite("gravity_m_per_s2[0]", self.gravity_m_per_s2[0])?;
        finite("gravity_m_per_s2[1]", self.gravity_m_per_s2[1])?;
        finite("x_min_m", self.x_min_m)?;
        positive("period_x_m", self.period_x_m)?;
        finite("y_min_m", self.y_min_m)?;
        finite("y_max_m", self.y_max_m)?;
        if self.y_max_m <= self.y_min_m {
            return Err(LammpsError::invalid(
                "y_max_m",
                format!(
                    "must be greater than y_min_m = {}, got {}",
                    self.y_min_m, self.y_max_m
                ),
            ));
        }
        Ok(())
    }
}

impl Default for LammpsBedConfig {
    fn default() -> Self {
        Self::peer_workload()
    }
}
