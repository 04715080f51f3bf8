//! Controllers of the supply frequency: discrete-time laws that see measured signals only.

/// What the controller sees at the end of one control step (one chunk of whole excitation
/// periods): only quantities a real installation measures.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurement {
    /// End of the step, s.
    pub t_s: f64,
    /// The supply frequency the inverter was commanded during the step (its set point at the
    /// end), rad/s.
    pub supply_rad_s: f64,
    /// Mean rotor speed over the step (tachometer), rad/s.
    pub rotor_speed_rad_s: f64,
    /// The signal to minimise over the step: the first-harmonic amplitude of the foundation force
    /// (N) or of the frame acceleration (m/s^2), demodulated with the rotor's angle.
    pub signal: f64,
    /// Mean (static) load on the suspension over the step, N.
    pub static_load_n: f64,
    /// Feed mass estimated from the static load: `(static load - empty machine's weight) / g`,
    /// kg (never below 0).
    pub mass_estimate_kg: f64,
}

/// A discrete-time law for the supply frequency.
pub trait Controller: std::fmt::Debug + Send {
    /// The supply frequency to command for the next step, rad/s, from the step just measured.
    /// The inverter applies its limits to it.
    fn update(&mut self, m: &Measurement) -> f64;

    /// The controller's operating point, rad/s: for extremum seeking the centre of the dither
    /// (its estimate of the optimum), for the others the last target.
    fn operating_point_rad_s(&self) -> f64;

    /// Tells the controller the set point the inverter actually applied (after its limits), so
    /// that its state does not wind up beyond them. Default: nothing.
    fn applied(&mut self, supply_rad_s: f64) {
        let _ = supply_rad_s;
    }
}

/// A fixed supply frequency (open loop).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedTuning {
    /// The supply frequency, rad/s.
    pub supply_rad_s: f64,
}

impl Controller for FixedTuning {
    fn update(&mut self, _m: &Measurement) -> f64 {
        self.supply_rad_s
    }

    fn operating_point_rad_s(&self) -> f64 {
        self.supply_rad_s
    }
}

/// The paper's eq. (11), `w = sqrt(k_s / (M_r + m_n sin^2 beta))`, read from a description
/// (`vibrodyn_analysis::frahm_estimates`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eq11 {
    /// Leaf-spring stiffness `k_s`, N/m.
    pub spring_stiffness_n_per_m: f64,
    /// Trough mass `M_r`, kg.
    pub trough_mass_kg: f64,
    /// Vibration direction `beta`, rad.
    pub beta_rad: f64,
}

impl Eq11 {
    /// The frequency of eq. (11) for a feed mass `m_n` (kg, negative values taken as 0), rad/s.
    pub fn omega_rad_s(&self, feed_mass_kg: f64) -> f64 {
        let s = self.beta_rad.sin();
        (self.spring_stiffness_n_per_m / (self.trough_mass_kg + feed_mass_kg.max(0.0) * s * s))
            .sqrt()
    }
}

/// Model-based retuning: the rotor speed of eq. (11) at the estimated feed mass, plus the
/// measured slip (the supply must exceed the rotor speed by it), plus a fixed offset.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelBased {
    /// The model.
    pub eq11: Eq11,
    /// Added to the supply frequency, rad/s (0: the paper's law).
    pub offset_rad_s: f64,
    /// Weight of the newest slip measurement in the slip's exponential filter, (0, 1].
    pub slip_filter: f64,
    slip_rad_s: Option<f64>,
    last_rad_s: f64,
}

impl ModelBased {
    /// The law with `eq11`, an offset and the slip filter weight; `initial_rad_s` is the
    /// operating point before the first update.
    pub fn new(eq11: Eq11, offset_rad_s: f64, slip_filter: f64, initial_rad_s: f64) -> Self {
        ModelBased {
            eq11,
            offset_rad_s,
            slip_filter,
            slip_rad_s: None,
            last_rad_s: initial_rad_s,
        }
    }
}

impl Controller for ModelBased {
    fn update(&mut self, m: &Measurement) -> f64 {
        let slip = m.supply_rad_s - m.rotor_speed_rad_s;
        let s = match self.slip_rad_s {
            Some(s) => s + self.slip_filter * (slip - s),
            None => slip,
        };
        self.slip_rad_s = Some(s);
        self.last_rad_s = self.eq11.omega_rad_s(m.mass_estimate_kg) + s + self.offset_rad_s;
        self.last_rad_s
    }

    fn operating_point_rad_s(&self) -> f64 {
        self.last_rad_s
    }
}

/// The dither pattern of [`ExtremumSeeking`], one level per hold: `+ - - +`. It is orthogonal to
/// a constant and to a linear trend (`1 - 2 - 3 + 4 = 0`), so a signal drifting linearly during a
/// pattern (a feed mass changing at a constant rate) does not bias the gradient.
pub const DITHER_PATTERN: [f64; 4] = [1.0, -1.0, -1.0, 1.0];

/// Parameters of [`ExtremumSeeking`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExtremumSeekingParameters {
    /// Dither amplitude `a`, rad/s: the supply is `centre + a d_k`, `d_k` from [`DITHER_PATTERN`].
    pub dither_rad_s: f64,
    /// Control steps per dither level.
    pub hold_steps: usize,
    /// Steps at the start of each level that are not measured (the machine settles after the
    /// frequency change); `< hold_steps`.
    pub settle_steps: usize,
    /// Gradient gain `gamma`, (rad/s) per (signal unit per rad/s): the centre moves by
    /// `-gamma g` after each pattern, `g` the demodulated gradient.
    pub gain: f64,
    /// Largest move of the centre per pattern, rad/s. The bound adapts (as in Rprop): it halves
    /// when the gradient changes sign between patterns (the centre stepped over the minimum),
    /// grows by 1.5 up to this value while the sign holds, and is reset to it by a load change.
    pub max_step_rad_s: f64,
    /// The gradient of a pattern is not used when the feed-mass estimate changed by more than
    /// this during the pattern, kg (the load, not the frequency, moved the signal).
    pub freeze_mass_change_kg: f64,
}

/// Extremum seeking on the measured signal: a square dither of the supply frequency, slow
/// beside the excitation (one level lasts `hold_steps` control steps of whole excitation
/// periods) and fast beside the loop (the centre moves once per pattern of four levels),
/// demodulated into the gradient `g = sum_l d_l S_l / (4 a)` of the signal `S` with respect to
/// the supply frequency, with `S_l` the mean signal of level `l` after its settling steps. With
/// `eq11` as feedforward the centre also follows the change of eq. (11)'s frequency with the
/// estimated feed mass, so a load change is answered at once and the dither only trims.
#[derive(Debug, Clone, PartialEq)]
pub struct ExtremumSeeking {
    parameters: ExtremumSeekingParameters,
    feedforward: Option<Eq11>,
    centre_rad_s: f64,
    /// Step counter within the pattern, `0 .. 4 hold_steps`.
    step: usize,
    /// Sum and count of measured samples per level.
    sums: [(f64, usize); 4],
    mass_at_pattern_start: Option<f64>,
    last_mass: Option<f64>,
    /// Gradients of the completed patterns (signal unit per rad/s), None when frozen.
    gradients: Vec<Option<f64>>,
    /// The current bound of a move, rad/s.
    bound_rad_s: f64,
}

impl ExtremumSeeking {
    /// A controller starting at `centre_rad_s`, with `feedforward` if given.
    pub fn new(
        parameters: ExtremumSeekingParameters,
        feedforward: Option<Eq11>,
        centre_rad_s: f64,
    ) -> Self {
        ExtremumSeeking {
            parameters,
            feedforward,
            centre_rad_s,
            step: 0,
            sums: [(0.0, 0); 4],
            mass_at_pattern_start: None,
            last_mass: None,
            gradients: Vec::new(),
            bound_rad_s: parameters.max_step_rad_s,
        }
    }

    /// The dither level (`+1` or `-1`) of the current step.
    pub fn level(&self) -> f64 {
        DITHER_PATTERN[self.step / self.parameters.hold_steps.max(1)]
    }

    /// The supply frequency of the current step: centre plus dither.
    pub fn supply_rad_s(&self) -> f64 {
        self.centre_rad_s + self.parameters.dither_rad_s * self.level()
    }

    /// Gradients of the completed patterns (None: frozen by a load change).
    pub fn gradients(&self) -> &[Option<f64>] {
        &self.gradients
    }
}

impl Controller for ExtremumSeeking {
    fn update(&mut self, m: &Measurement) -> f64 {
        let p = self.parameters;
        let hold = p.hold_steps.max(1);
        let level = self.step / hold;
        self.mass_at_pattern_start.get_or_insert(m.mass_estimate_kg);
        if self.step % hold >= p.settle_steps {
            self.sums[level].0 += m.signal;
            self.sums[level].1 += 1;
        }
        self.step += 1;
        if self.step == 4 * hold {
            let start = self.mass_at_pattern_start.unwrap_or(m.mass_estimate_kg);
            let frozen = (m.mass_estimate_kg - start).abs() > p.freeze_mass_change_kg;
            let complete = self.sums.iter().all(|s| s.1 > 0);
            let gradient = if complete && !frozen {
                let g: f64 = self
                    .sums
                    .iter()
                    .zip(DITHER_PATTERN)
                    .map(|(s, d)| d * s.0 / s.1 as f64)
                    .sum::<f64>()
                    / (4.0 * p.dither_rad_s);
                if let Some(Some(previous)) = self.gradients.last() {
                    self.bound_rad_s = if previous * g < 0.0 {
                        0.5 * self.bound_rad_s
                    } else {
                        (1.5 * self.bound_rad_s).min(p.max_step_rad_s)
                    };
                }
                let step = (p.gain * g).clamp(-self.bound_rad_s, self.bound_rad_s);
                self.centre_rad_s -= step;
                Some(g)
            } else {
                if frozen {
                    self.bound_rad_s = p.max_step_rad_s;
                }
                None
            };
            self.gradients.push(gradient);
            self.step = 0;
            self.sums = [(0.0, 0); 4];
            self.mass_at_pattern_start = None;
        }
        if let Some(model) = &self.feedforward {
            if let Some(last) = self.last_mass {
                self.centre_rad_s +=
                    model.omega_rad_s(m.mass_estimate_kg) - model.omega_rad_s(last);
            }
        }
        self.last_mass = Some(m.mass_estimate_kg);
        self.supply_rad_s()
    }

    fn operating_point_rad_s(&self) -> f64 {
        self.centre_rad_s
    }

    fn applied(&mut self, supply_rad_s: f64) {
        // Anti-windup: if the inverter limited the set point, move the centre so that centre +
        // dither is what was applied.
        let wanted = self.supply_rad_s();
        if (wanted - supply_rad_s).abs() > 1e-9 {
            self.centre_rad_s += supply_rad_s - wanted;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cheap surrogate of the machine: a static map of the supply frequency and the feed
    /// mass to the force amplitude, V-shaped with a rounded bottom (as the feeder's, see
    /// `validation/report/feeder.md`), minimum at `w0(m)`.
    fn force(w: f64, m: f64) -> f64 {
        let w0 = 106.9 - 2.6 * m / 800.0;
        let f_min = 120.0 + 0.3 * m;
        (f_min * f_min + (90.0 * (w - w0)).powi(2)).sqrt()
    }

    fn eq11() -> Eq11 {
        Eq11 {
            spring_stiffness_n_per_m: 42171481.0,
            trough_mass_kg: 3700.0,
            beta_rad: 30f64.to_radians(),
        }
    }

    fn params() -> ExtremumSeekingParameters {
        ExtremumSeekingParameters {
            dither_rad_s: 0.2,
            hold_steps: 2,
            settle_steps: 1,
            gain: 0.02,
            max_step_rad_s: 0.4,
            freeze_mass_change_kg: 50.0,
        }
    }

    /// Runs a controller on the surrogate for `steps` steps with feed mass `mass(k)`; returns
    /// the operating points.
    fn run(c: &mut dyn Controller, steps: usize, mass: impl Fn(usize) -> f64) -> Vec<f64> {
        let mut supply = c.operating_point_rad_s();
        let mut out = Vec::new();
        for k in 0..steps {
            let m = mass(k);
            let meas = Measurement {
                t_s: k as f64,
                supply_rad_s: supply,
                rotor_speed_rad_s: supply - 0.3,
                signal: force(supply, m),
                static_load_n: 0.0,
                mass_estimate_kg: m,
            };
            supply = c.update(&meas);
            out.push(c.operating_point_rad_s());
        }
        out
    }

    #[test]
    fn extremum_seeking_finds_the_minimum_of_the_surrogate_from_both_sides() {
        for start in [103.0, 104.0, 107.5, 109.0] {
            let mut c = ExtremumSeeking::new(params(), None, start);
            let w = run(&mut c, 8 * 40, |_| 800.0);
            let last = *w.last().unwrap();
            assert!((last - 104.3).abs() < 0.05, "from {start}: {last}");
        }
    }

    #[test]
    fn a_sharp_minimum_does_not_make_it_oscillate() {
        // A V with a sharp bottom (gradient +-300 N per rad/s right up to the minimum): the
        // bound halves at every overshoot, so the centre converges instead of cycling.
        let v = |w: f64| 50.0 + 300.0 * (w - 104.0).abs();
        let mut c = ExtremumSeeking::new(params(), None, 106.0);
        let mut supply = c.supply_rad_s();
        for _ in 0..8 * 30 {
            supply = c.update(&Measurement {
                supply_rad_s: supply,
                signal: v(supply),
                ..Default::default()
            });
        }
        assert!(
            (c.operating_point_rad_s() - 104.0).abs() < 0.05,
            "{}",
            c.operating_point_rad_s()
        );
    }

    #[test]
    fn the_dither_pattern_rejects_a_linear_drift() {
        // A signal that only drifts in time, whatever the frequency: the gradient must be 0.
        let mut c = ExtremumSeeking::new(params(), None, 105.0);
        for k in 0..8 {
            c.update(&Measurement {
                signal: 300.0 + 7.0 * k as f64,
                ..Default::default()
            });
        }
        assert_eq!(c.gradients().len(), 1);
        assert!(c.gradients()[0].unwrap().abs() < 1e-12);
        assert_eq!(c.operating_point_rad_s(), 105.0);
    }

    #[test]
    fn the_gradient_is_the_slope_of_a_linear_map() {
        let mut c = ExtremumSeeking::new(params(), None, 105.0);
        for _ in 0..8 {
            let w = c.supply_rad_s();
            c.update(&Measurement {
                signal: 50.0 * w,
                ..Default::default()
            });
        }
        assert!((c.gradients()[0].unwrap() - 50.0).abs() < 1e-9);
        // Moved down by gain * g = 1 rad/s, bounded to 0.4.
        assert!((c.operating_point_rad_s() - 104.6).abs() < 1e-12);
    }

    #[test]
    fn a_load_change_freezes_the_gradient_and_the_feedforward_follows_eq11() {
        let mut c = ExtremumSeeking::new(params(), Some(eq11()), 106.9);
        let w = run(&mut c, 8, |k| if k < 3 { 0.0 } else { 800.0 });
        assert_eq!(c.gradients(), &[None]);
        let jump = eq11().omega_rad_s(800.0) - eq11().omega_rad_s(0.0);
        assert!((w[7] - (106.9 + jump)).abs() < 1e-12, "{}", w[7]);
    }

    #[test]
    fn with_feedforward_it_tracks_a_step_of_the_load_faster() {
        // Step 0 -> 800 kg at step 16; the optimum moves by 2.6 rad/s.
        let mass = |k: usize| if k < 16 { 0.0 } else { 800.0 };
        let settle = |w: &[f64]| {
            w.iter()
                .rposition(|x| (x - 104.3).abs() > 0.2)
                .map_or(0, |i| i + 1)
        };
        let mut plain = ExtremumSeeking::new(params(), None, 106.9);
        let mut ff = ExtremumSeeking::new(params(), Some(eq11()), 106.9);
        let (wp, wf) = (run(&mut plain, 400, mass), run(&mut ff, 400, mass));
        assert!((wp[399] - 104.3).abs() < 0.05 && (wf[399] - 104.3).abs() < 0.05);
        assert!(
            settle(&wf) < settle(&wp),
            "{} vs {}",
            settle(&wf),
            settle(&wp)
        );
    }

    #[test]
    fn model_based_law_is_eq11_plus_the_filtered_slip() {
        let mut c = ModelBased::new(eq11(), 0.1, 0.5, 106.0);
        let w = c.update(&Measurement {
            supply_rad_s: 106.0,
            rotor_speed_rad_s: 105.6,
            mass_estimate_kg: 800.0,
            ..Default::default()
        });
        assert!((w - (eq11().omega_rad_s(800.0) + 0.4 + 0.1)).abs() < 1e-12);
        let w = c.update(&Measurement {
            supply_rad_s: 106.0,
            rotor_speed_rad_s: 105.8,
            mass_estimate_kg: 800.0,
            ..Default::default()
        });
        assert!((w - (eq11().omega_rad_s(800.0) + 0.3 + 0.1)).abs() < 1e-12);
    }

    #[test]
    fn anti_windup_keeps_the_centre_at_what_the_inverter_applied() {
        let mut c = ExtremumSeeking::new(params(), None, 105.0);
        let wanted = c.supply_rad_s();
        c.applied(wanted - 1.0);
        assert!((c.supply_rad_s() - (wanted - 1.0)).abs() < 1e-12);
    }
}
