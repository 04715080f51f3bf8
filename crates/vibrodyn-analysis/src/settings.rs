//! The knobs of a study point: supply frequency, feed mass and eccentricity or throw target,
//! applied to a machine description.

use crate::linear_start;
use vibrodyn_description::{FeedDescription, MachineDescription};

/// Overrides applied to a description before a run.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Settings {
    /// Synchronous speed of every motor (the supply frequency of the inverter), rad/s.
    pub synchronous_speed_rad_s: Option<f64>,
    /// Mass of every feed, kg.
    pub feed_mass_kg: Option<f64>,
    /// Eccentricity of every rotor, m.
    pub eccentricity_m: Option<f64>,
    /// Throw coefficient to aim at: the eccentricity is scaled so that the linear response (feed
    /// as added mass) at the synchronous speed has this `K` (overrides `eccentricity_m`).
    pub throw: Option<f64>,
}

/// Why settings cannot be applied.
#[derive(Debug, thiserror::Error)]
pub enum SettingsError {
    /// A value breaks a rule.
    #[error("{key}: {rule}")]
    Invalid {
        /// The setting.
        key: &'static str,
        /// The rule.
        rule: String,
    },
    /// The linear response for the throw target failed.
    #[error(transparent)]
    Analysis(#[from] vibrodyn_mbs::AnalysisError),
}

fn positive(key: &'static str, v: Option<f64>) -> Result<(), SettingsError> {
    match v {
        Some(x) if !(x.is_finite() && x > 0.0) => Err(SettingsError::Invalid {
            key,
            rule: format!("must be positive and finite (got {x})"),
        }),
        _ => Ok(()),
    }
}

/// The trough's normal amplitude (m) of the linear steady state at `omega` (feed as added mass).
pub fn linear_normal_amplitude(
    machine: &MachineDescription,
    trough: &str,
    omega_rad_s: f64,
) -> Result<f64, SettingsError> {
    let start = linear_start(machine, omega_rad_s)?;
    let name = format!("{trough}.y");
    // The trough's vertical motion: a trough on a prismatic joint moves with its parent; take
    // the world y of its centre from the response via finite differences of the start state.
    let model = &start.model;
    let body = model
        .body_index(trough)
        .ok_or_else(|| SettingsError::Invalid {
            key: "trough",
            rule: format!("no body named `{trough}` ({name})"),
        })?;
    let mut dynamics = vibrodyn_mbs::Dynamics::new(model);
    let period = 2.0 * std::f64::consts::PI / omega_rad_s;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..64 {
        let (q, v) = start.state_for(model, period * k as f64 / 64.0);
        dynamics.update(model, 0.0, &q, &v);
        let y = dynamics
            .kinematics()
            .frame(vibrodyn_mbs::Frame::Body(body))
            .r[1];
        lo = lo.min(y);
        hi = hi.max(y);
    }
    Ok(0.5 * (hi - lo))
}

impl Settings {
    /// `machine` with these settings applied.
    pub fn apply(&self, machine: &MachineDescription) -> Result<MachineDescription, SettingsError> {
        positive("synchronous_speed_rad_s", self.synchronous_speed_rad_s)?;
        positive("feed_mass_kg", self.feed_mass_kg)?;
        positive("eccentricity_m", self.eccentricity_m)?;
        positive("throw", self.throw)?;
        let mut d = machine.clone();
        if let Some(w) = self.synchronous_speed_rad_s {
            for m in &mut d.motors {
                let slip = m.synchronous_speed_rad_s - m.stall_speed_rad_s;
                m.synchronous_speed_rad_s = w;
                // A frequency inverter keeps the slip at stall (constant V/f).
                m.stall_speed_rad_s = w - slip;
            }
        }
        if let Some(mass) = self.feed_mass_kg {
            for f in &mut d.feeds {
                match f {
                    FeedDescription::AddedMass { mass_kg, .. } => *mass_kg = mass,
                    FeedDescription::Columns(c) => c.mass_kg = mass,
                    FeedDescription::ParticleBed(b) => b.mass_kg = mass,
                    FeedDescription::RapierBed(b) => b.mass_kg = mass,
                }
            }
        }
        if let Some(e) = self.eccentricity_m {
            for r in &mut d.rotors {
                r.eccentricity_m = e;
            }
        }
        if let Some(k) = self.throw {
            let omega = d.motors.first().map(|m| m.synchronous_speed_rad_s).ok_or(
                SettingsError::Invalid {
                    key: "throw",
                    rule: "needs a motor (its synchronous speed is the frequency)".into(),
                },
            )?;
            let trough = d
                .feeds
                .first()
                .map(|f| f.host().to_string())
                .unwrap_or_else(|| "trough".into());
            let g = d.machine.gravity_m_per_s2[0].hypot(d.machine.gravity_m_per_s2[1]);
            if g <= 0.0 {
                return Err(SettingsError::Invalid {
                    key: "throw",
                    rule: "needs gravity".into(),
                });
            }
            let amplitude = linear_normal_amplitude(&d, &trough, omega)?;
            let k_now = amplitude * omega * omega / g;
            if k_now.is_nan() || k_now <= 0.0 {
                return Err(SettingsError::Invalid {
                    key: "throw",
                    rule: "the trough does not move normal to its surface".into(),
                });
            }
            for r in &mut d.rotors {
                r.eccentricity_m *= k / k_now;
            }
        }
        d.validate("settings").map_err(|e| SettingsError::Invalid {
            key: "description",
            rule: e.to_string(),
        })?;
        Ok(d)
    }
}
