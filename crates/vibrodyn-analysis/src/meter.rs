//! The window meter: one measurement engine for every analysis that runs a machine in windows of
//! whole excitation periods (the steady-state engine, the control simulation, the benches).
//!
//! It observes the accepted steps of a run on a measuring copy of the machine (so that measuring
//! never changes the integrated run) and gives, per window: the mean rotor speed, the first
//! harmonics of the measured body's motion and of the foundation force (Hann window), the largest
//! deviation of the force from its mean, the power flows and the change of mechanical energy, the
//! feed's transport velocity and the phases of its impacts.
//!
//! A feed that keeps a history between steps ([`vibrodyn_feed::FeedModel::keeps_history`]) is
//! told every accepted step on the copy, with the step the integrator took, after it is measured:
//! the copy then follows the integrated feed.

use crate::copy::MeasuringCopy;
use crate::{HarmonicAccumulator, PowerAverages};
use num_complex::Complex64;
use std::f64::consts::PI;
use vibrodyn_mbs::{FedMachine, PowerReport};

/// What the first harmonics are demodulated against.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reference {
    /// `e^{-i w t}` at the frequency given when the window starts.
    Frequency,
    /// `e^{-i phi(t)}` with `phi` the excitation rotor's angle (exact while the speed changes).
    RotorAngle,
}

/// A time and a point, (s, m).
type TimedPoint = (f64, [f64; 2]);

/// The measures of one window.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowMeasure {
    /// Start of the window, s.
    pub t0_s: f64,
    /// Length of the record, s.
    pub span_s: f64,
    /// Mean rotor speed, rad/s.
    pub omega_rad_s: f64,
    /// First-harmonic phasors of the measured body's centre, world x and y, m.
    pub body_m: [Complex64; 2],
    /// First-harmonic phasors of its velocity, world x and y, m/s.
    pub body_velocity_m_s: [Complex64; 2],
    /// First-harmonic phasors of the foundation force, world x and y, N.
    pub force_n: [Complex64; 2],
    /// Mean of the foundation force (the static load), world x and y, N.
    pub mean_force_n: [f64; 2],
    /// Largest deviation of the foundation force from the mean of its excitation period, N (the
    /// slow motion excluded: see `slow_force_n`).
    pub force_max_n: f64,
    /// Slow part of the foundation force: the largest deviation of a period's mean force from
    /// the window's mean, N. Zero on a motion of the excitation period; the footprint of the
    /// slow suspension modes (and of an irregular motion) otherwise.
    pub slow_force_n: f64,
    /// Slow motion of the measured body: the largest deviation of a period's mean position of
    /// its centre from the window's mean, m.
    pub slow_motion_m: f64,
    /// Power flows averaged over the window, W.
    pub power: PowerAverages,
    /// Mean velocity of the first feed's centre of mass along world x, m/s.
    pub transport_velocity_m_s: Option<f64>,
    /// Times of the first feed's impacts on its host, s.
    pub impacts_s: Vec<f64>,
    /// Largest time between two consecutive measured states of the window, s (the step of the
    /// window's trapezoidal quadrature).
    pub largest_sample_interval_s: f64,
}

impl WindowMeasure {
    /// Major semi-axis and direction (rad from x) of the ellipse `Re([a, b] e^{i w t})`.
    pub fn ellipse_major(a: Complex64, b: Complex64) -> (f64, f64) {
        // |v(t)|^2 = (|a|^2 + |b|^2)/2 + Re((a^2 + b^2) e^{2 i w t})/2; the direction at the max.
        let s = a * a + b * b;
        let major2 = 0.5 * (a.norm_sqr() + b.norm_sqr()) + 0.5 * s.norm();
        let phase = -0.5 * s.arg();
        let dir = [
            (a * Complex64::from_polar(1.0, phase)).re,
            (b * Complex64::from_polar(1.0, phase)).re,
        ];
        (major2.sqrt(), dir[1].atan2(dir[0]))
    }

    /// The foundation force: major semi-axis of its first-harmonic ellipse, N.
    pub fn foundation_force_n(&self) -> f64 {
        Self::ellipse_major(self.force_n[0], self.force_n[1]).0
    }
}

/// Observes a run window by window (see the module notes).
#[derive(Debug)]
pub struct WindowMeter<'m> {
    copy: MeasuringCopy<'m>,
    body: usize,
    rotor: usize,
    reference: Reference,
    every: usize,
    feed_weight_n: f64,
    window: Option<Window>,
}

/// The running sums of one window.
#[derive(Debug)]
struct Window {
    t0: f64,
    span: f64,
    period: f64,
    acc: [HarmonicAccumulator; 7],
    force_samples: Vec<(f64, [f64; 2])>,
    /// The last sample of the body's centre, m.
    last_position: [f64; 2],
    /// Per excitation period of the window: the time integrals of the force (x, y) and of the
    /// body's position (x, y), and the time.
    periods: Vec<([f64; 4], f64)>,
    power: PowerAverages,
    last_power: Option<(f64, PowerReport)>,
    energy: (Option<f64>, f64),
    com: (Option<TimedPoint>, Option<TimedPoint>),
    /// Since when the whole feed has been airborne (None: it rests on its host).
    flight_start: Option<f64>,
    impacts: Vec<f64>,
    step_index: usize,
    /// Largest time between consecutive samples so far, s.
    largest_interval: f64,
}

/// Adds the trapezoid between the samples `(ta, a)` and `(tb, b)` (force x, y and body position
/// x, y) to `periods`, the integrals and durations of the excitation periods of `period` s from
/// `t0`, split at each period boundary it crosses, where the signals are interpolated linearly:
/// so each period's mean spans that period exactly, and a sampling interval that does not divide
/// the period leaves no spread between the period means (which the slow-motion measure would
/// read as a slow motion). Times before the first period count to it, after the last to the last.
fn add_to_periods(
    periods: &mut [([f64; 4], f64)],
    t0: f64,
    period: f64,
    (ta, a): (f64, [f64; 4]),
    (tb, b): (f64, [f64; 4]),
) {
    let Some(last) = periods.len().checked_sub(1) else {
        return;
    };
    let mut k = (((ta - t0) / period).floor().max(0.0) as usize).min(last);
    let at = |t: f64| -> [f64; 4] {
        let u = if tb > ta { (t - ta) / (tb - ta) } else { 1.0 };
        std::array::from_fn(|i| a[i] + u * (b[i] - a[i]))
    };
    let (mut start, mut x0) = (ta, a);
    loop {
        let boundary = t0 + (k + 1) as f64 * period;
        let (end, x1) = if k < last && boundary < tb {
            (boundary, at(boundary))
        } else {
            (tb, b)
        };
        let bin = &mut periods[k];
        let dt = end - start;
        for i in 0..4 {
            bin.0[i] += 0.5 * dt * (x0[i] + x1[i]);
        }
        bin.1 += dt;
        if end >= tb {
            return;
        }
        (start, x0, k) = (end, x1, k + 1);
    }
}

/// A flight shorter than this fraction of the excitation period is a bounce of a landing, not a
/// flight: its end is not counted as an impact.
const MIN_FLIGHT_FRACTION: f64 = 0.1;

impl<'m> WindowMeter<'m> {
    /// A meter on `probe` (a fresh copy of the run's machine) that measures body `body` and the
    /// rotor coordinate `rotor`, sampling every `sample_every`-th accepted step (and always the
    /// window's last).
    pub fn new(
        probe: FedMachine<'m>,
        body: usize,
        rotor: usize,
        reference: Reference,
        sample_every: usize,
    ) -> Self {
        let g = probe.model().gravity();
        let g = g[0].hypot(g[1]).max(f64::MIN_POSITIVE);
        WindowMeter {
            feed_weight_n: probe.feed_mass_kg() * g,
            copy: MeasuringCopy::new(probe),
            body,
            rotor,
            reference,
            every: sample_every.max(1),
            window: None,
        }
    }

    /// The measuring copy.
    pub fn probe(&mut self) -> &mut FedMachine<'m> {
        self.copy.machine()
    }

    /// Starts a window of `span_s` at `t0_s`, demodulated at `omega_rad_s` with
    /// [`Reference::Frequency`].
    pub fn start(&mut self, t0_s: f64, span_s: f64, omega_rad_s: f64) {
        let acc = std::array::from_fn(|_| HarmonicAccumulator::hann(omega_rad_s, t0_s, span_s));
        let period = 2.0 * PI / omega_rad_s;
        let n_periods = ((span_s / period).round() as usize).max(1);
        self.window = Some(Window {
            t0: t0_s,
            span: span_s,
            period,
            acc,
            force_samples: Vec::new(),
            last_position: [0.0; 2],
            periods: vec![([0.0; 4], 0.0); n_periods],
            power: PowerAverages::default(),
            last_power: None,
            energy: (None, 0.0),
            com: (None, None),
            flight_start: None,
            impacts: Vec::new(),
            step_index: 0,
            largest_interval: 0.0,
        });
    }

    /// Observes the accepted state `(t, q, v)`: measures it if it is a sample, then commits it on
    /// the measuring copy if a feed keeps a history.
    pub fn observe(&mut self, t: f64, q: &[f64], v: &[f64]) {
        if let Some(w) = self.window.as_mut() {
            let t_end = w.t0 + w.span;
            // Every n-th accepted step is measured, and always the window's last one (the energy
            // and centre-of-mass differences span the whole window).
            let sample = w.step_index.is_multiple_of(self.every) || t >= t_end - 1e-9 * w.span;
            w.step_index += 1;
            if sample {
                let p = self.copy.machine().probe(t, q, v, self.body);
                let phase = match self.reference {
                    Reference::Frequency => None,
                    Reference::RotorAngle => Some(q[self.rotor]),
                };
                let signals = [
                    v[self.rotor],
                    p.body.position_m[0],
                    p.body.position_m[1],
                    p.ground_force_n[0],
                    p.ground_force_n[1],
                    p.body.velocity_m_s[0],
                    p.body.velocity_m_s[1],
                ];
                for (acc, x) in w.acc.iter_mut().zip(signals) {
                    match phase {
                        None => acc.push(t, x),
                        Some(phi) => acc.push_phased(t, phi, x),
                    }
                }
                if let Some(&(tp, fp)) = w.force_samples.last() {
                    let dt = t - tp;
                    w.largest_interval = w.largest_interval.max(dt);
                    let (f, r, rp) = (p.ground_force_n, p.body.position_m, w.last_position);
                    add_to_periods(
                        &mut w.periods,
                        w.t0,
                        w.period,
                        (tp, [fp[0], fp[1], rp[0], rp[1]]),
                        (t, [f[0], f[1], r[0], r[1]]),
                    );
                }
                w.last_position = p.body.position_m;
                w.force_samples.push((t, p.ground_force_n));
                if let Some((tp, prev)) = w.last_power {
                    let h = 0.5 * (t - tp);
                    w.power.motors_w += h * (p.power.motors_w + prev.motors_w);
                    w.power.dampers_w -= h
                        * (p.power.machine_nonconservative_w - p.power.motors_w
                            + prev.machine_nonconservative_w
                            - prev.motors_w);
                    w.power.contacts_w += h * (p.power.feed.contact_w + prev.feed.contact_w);
                    w.power.friction_w += h * (p.power.feed.friction_w + prev.feed.friction_w);
                }
                w.last_power = Some((t, p.power));
                w.energy.0.get_or_insert(p.power.energy_j);
                w.energy.1 = p.power.energy_j;
                if let Some(feed) = p.feeds.first() {
                    if let Some(c) = feed.centre_of_mass_m {
                        w.com.0.get_or_insert((t, c));
                        w.com.1 = Some((t, c));
                    }
                    // The feed's normal push on its host: impacts are rising crossings of half
                    // its weight after a flight (below 5 % of its weight) of at least a tenth
                    // of a period (shorter ones are the bounces of a landing).
                    let push = -feed.load.force_n[1];
                    if push < 0.05 * self.feed_weight_n {
                        w.flight_start.get_or_insert(t);
                    } else if push > 0.5 * self.feed_weight_n {
                        if let Some(start) = w.flight_start.take() {
                            if t - start >= MIN_FLIGHT_FRACTION * w.period {
                                w.impacts.push(t);
                            }
                        }
                    }
                }
            }
        }
        self.commit(t, q, v);
    }

    /// The measuring copy takes over `leader`'s feed history for the step ending at `t`
    /// ([`MeasuringCopy::follow`]); call it before `leader` commits that step.
    pub fn follow(&mut self, t: f64, leader: &FedMachine<'_>) {
        self.copy.follow(t, leader);
    }

    /// Commits `(t, q, v)` on the measuring copy (feeds with history only), with the step taken.
    pub fn commit(&mut self, t: f64, q: &[f64], v: &[f64]) {
        self.copy.commit(t, q, v);
    }

    /// World position of the measured body's centre at `(t, q, v)`, m (measured on the copy,
    /// nothing committed).
    pub fn body_position(&mut self, t: f64, q: &[f64], v: &[f64]) -> [f64; 2] {
        self.copy
            .machine()
            .probe(t, q, v, self.body)
            .body
            .position_m
    }

    /// The measures of the window being observed (None before [`Self::start`]).
    pub fn finish(&self) -> Option<WindowMeasure> {
        let w = self.window.as_ref()?;
        let span = w.acc[0].span_s().max(f64::MIN_POSITIVE);
        let mean_f = [w.acc[3].mean(), w.acc[4].mean()];
        let period_means: Vec<Option<[f64; 4]>> = w
            .periods
            .iter()
            .map(|(f, dt)| (*dt > 0.0).then(|| f.map(|x| x / dt)))
            .collect();
        let spread = |i: usize| {
            let means: Vec<[f64; 2]> = period_means
                .iter()
                .flatten()
                .map(|m| [m[i], m[i + 1]])
                .collect();
            let n = means.len().max(1) as f64;
            let c = means
                .iter()
                .fold([0.0; 2], |a, m| [a[0] + m[0] / n, a[1] + m[1] / n]);
            means
                .iter()
                .map(|m| (m[0] - c[0]).hypot(m[1] - c[1]))
                .fold(0.0, f64::max)
        };
        let (slow_force_n, slow_motion_m) = (spread(0), spread(2));
        let force_max_n = w
            .force_samples
            .iter()
            .map(|&(t, f)| {
                let k =
                    (((t - w.t0) / w.period).floor().max(0.0) as usize).min(period_means.len() - 1);
                let m = period_means[k].map_or(mean_f, |m| [m[0], m[1]]);
                (f[0] - m[0]).hypot(f[1] - m[1])
            })
            .fold(0.0, f64::max);
        let transport = match w.com {
            (Some((ta, a)), Some((tb, b))) if tb > ta => Some((b[0] - a[0]) / (tb - ta)),
            _ => None,
        };
        let (e0, e1) = (w.energy.0.unwrap_or(w.energy.1), w.energy.1);
        Some(WindowMeasure {
            t0_s: w.t0,
            span_s: w.acc[0].span_s(),
            omega_rad_s: w.acc[0].mean(),
            body_m: [w.acc[1].phasor(), w.acc[2].phasor()],
            body_velocity_m_s: [w.acc[5].phasor(), w.acc[6].phasor()],
            force_n: [w.acc[3].phasor(), w.acc[4].phasor()],
            mean_force_n: mean_f,
            force_max_n,
            slow_force_n,
            slow_motion_m,
            power: PowerAverages {
                motors_w: w.power.motors_w / span,
                dampers_w: w.power.dampers_w / span,
                contacts_w: w.power.contacts_w / span,
                friction_w: w.power.friction_w / span,
                energy_rate_w: (e1 - e0) / span,
            },
            transport_velocity_m_s: transport,
            impacts_s: w.impacts.clone(),
            largest_sample_interval_s: w.largest_interval,
        })
    }
}

/// The phase of each impact after the highest position of a body moving as `Re(Y e^{i w t})`
/// (it is highest at `w t = -arg Y`), and their circular mean, rad in `[0, 2 pi)`.
pub fn impact_phase(impacts_s: &[f64], omega_rad_s: f64, y: Complex64) -> Option<f64> {
    if impacts_s.is_empty() {
        return None;
    }
    let (sx, sy) = impacts_s
        .iter()
        .map(|ti| (omega_rad_s * ti + y.arg()).rem_euclid(2.0 * PI))
        .fold((0.0, 0.0), |(a, b), p| (a + p.cos(), b + p.sin()));
    Some(sy.atan2(sx).rem_euclid(2.0 * PI))
}

#[cfg(test)]
mod tests {
    use super::add_to_periods;
    use std::f64::consts::PI;

    /// The period means of `x(t)` sampled every `dt` over `n` periods of 1 s from t = 0.3 s.
    fn period_means(x: impl Fn(f64) -> f64, dt: f64, n: usize) -> Vec<f64> {
        let mut periods = vec![([0.0; 4], 0.0); n];
        let sample = |t: f64| (t, [x(t), 0.0, 0.0, 0.0]);
        let end = 0.3 + n as f64;
        let mut ta = 0.3;
        while ta < end {
            let tb = (ta + dt).min(end);
            add_to_periods(&mut periods, 0.3, 1.0, sample(ta), sample(tb));
            ta = tb;
        }
        periods.iter().map(|(f, d)| f[0] / d).collect()
    }

    #[test]
    fn period_means_of_a_sinusoid_do_not_depend_on_where_the_samples_fall() {
        // 7.3 samples per period: the boundaries fall at a different place in every period.
        let dt = 1.0 / 7.3;
        let means = period_means(|t| 1.0 + (2.0 * PI * t).sin(), dt, 5);
        let spread = means.iter().fold(0.0f64, |m, x| m.max((x - 1.0).abs()));
        // The trapezoidal rule with linear interpolation at the boundaries errs by O(dt^2) of the
        // amplitude; the means lie within it, far from the O(dt) of whole intervals.
        assert!(spread < (2.0 * PI * dt).powi(2) / 12.0, "{means:?}");
        assert!(spread < 0.1 * dt, "{means:?}");
    }

    #[test]
    fn an_interval_longer_than_a_period_is_split_over_every_period_it_covers() {
        let mut periods = vec![([0.0; 4], 0.0); 4];
        // A constant 2 from t = 0.5 to 3.25 over periods of 1 s from t = 0.
        add_to_periods(&mut periods, 0.0, 1.0, (0.5, [2.0; 4]), (3.25, [2.0; 4]));
        let durations: Vec<f64> = periods.iter().map(|p| p.1).collect();
        assert_eq!(durations, [0.5, 1.0, 1.0, 0.25]);
        for (f, d) in &periods {
            assert!((f[3] - 2.0 * d).abs() < 1e-12);
        }
    }
}
