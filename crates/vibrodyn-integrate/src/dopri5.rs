//! Adaptive Dormand–Prince 5(4) with PI step-size control and dense output.
//!
//! Seven-stage FSAL pair (Dormand & Prince 1980): the 5th-order solution is
//! propagated (local extrapolation), the embedded 4th-order one gives the
//! error estimate. Six evaluations per accepted step (the seventh stage is
//! the first of the next step). Error norm (Hairer, Nørsett & Wanner, *Solving
//! ODEs I*, II.4):
//!
//! ```text
//! err = sqrt( 1/N sum_i ( e_i / (atol + rtol max(|y0_i|, |y1_i|)) )^2 )
//! ```
//!
//! PI controller (Gustafsson 1991, with Hairer's `dopri5.f` constants):
//! `h_new = h / clamp( err^(0.2 - 0.75 beta) / err_old^beta / safety,
//! 1/fac_max, 1/fac_min )` with `beta = 0.04`, `safety = 0.9`,
//! `fac_min = 0.2`, `fac_max = 10`; `err_old = max(err_prev_accepted, 1e-4)`.
//! After a rejection the step is not allowed to grow.
//!
//! Dense output: the 4th-order continuous extension of `dopri5.f`
//! (Shampine's coefficients `d_i`), valid on the last accepted step:
//! `y(t_old + theta h) = r1 + theta (r2 + (1 - theta) (r3 + theta (r4 + (1 - theta) r5)))`.

use crate::first_order::FirstOrderSystem;
use crate::scheme::Dopri5Config;
use crate::stats::Stats;

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Result of one attempted step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepOutcome {
    /// Step accepted: `y` now holds the solution at `t + h`; `h_next` is proposed.
    Accepted {
        /// Proposed next step.
        h_next: f64,
        /// Scaled error estimate (<= 1).
        error: f64,
    },
    /// Step rejected: `y` unchanged; retry with `h_next`.
    Rejected {
        /// Proposed retry step.
        h_next: f64,
        /// Scaled error estimate (> 1 or non-finite).
        error: f64,
    },
}

/// DOPRI5 work buffers, controller memory and dense-output coefficients.
#[derive(Debug, Clone)]
pub struct Dopri5 {
    cfg: Dopri5Config,
    k: [Vec<f64>; 7],
    y1: Vec<f64>,
    ytmp: Vec<f64>,
    rcont: [Vec<f64>; 5],
    k1_valid: bool,
    fac_old: f64,
    last_rejected: bool,
    t_old: f64,
    h_old: f64,
}

impl Dopri5 {
    /// Buffers for a first-order system of length `dim` (`2 * dof`).
    pub fn new(config: Dopri5Config, dim: usize) -> Self {
        Self {
            cfg: config,
            k: std::array::from_fn(|_| vec![0.0; dim]),
            y1: vec![0.0; dim],
            ytmp: vec![0.0; dim],
            rcont: std::array::from_fn(|_| vec![0.0; dim]),
            k1_valid: false,
            fac_old: 1e-4,
            last_rejected: false,
            t_old: 0.0,
            h_old: 0.0,
        }
    }

    /// The configuration in use.
    pub fn config(&self) -> &Dopri5Config {
        &self.cfg
    }

    /// Forgets the FSAL stage and the controller memory (call after changing
    /// the state externally, e.g. after an impact).
    pub fn reset(&mut self) {
        self.k1_valid = false;
        self.fac_old = 1e-4;
        self.last_rejected = false;
    }

    fn scale(&self, a: f64, b: f64) -> f64 {
        self.cfg.atol + self.cfg.rtol * a.abs().max(b.abs())
    }

    fn ensure_k1<F: FirstOrderSystem + ?Sized>(
        &mut self,
        sys: &mut F,
        t: f64,
        y: &[f64],
        stats: &mut Stats,
    ) {
        if !self.k1_valid {
            sys.rhs(t, y, &mut self.k[0]);
            stats.rhs_evals += 1;
            self.k1_valid = true;
        }
    }

    /// Initial step guess (Hairer's `hinit`), at most `h_max`. Costs one evaluation
    /// (plus the first stage if not yet computed).
    pub fn initial_step<F: FirstOrderSystem + ?Sized>(
        &mut self,
        sys: &mut F,
        t: f64,
        y: &[f64],
        h_max: f64,
        stats: &mut Stats,
    ) -> f64 {
        self.ensure_k1(sys, t, y, stats);
        let n = y.len().max(1) as f64;
        let (mut dnf, mut dny) = (0.0, 0.0);
        for (yi, fi) in y.iter().zip(&self.k[0]) {
            let sk = self.scale(*yi, *yi);
            dnf += (fi / sk).powi(2);
            dny += (yi / sk).powi(2);
        }
        let (dnf, dny) = ((dnf / n).sqrt(), (dny / n).sqrt());
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            0.01 * dny / dnf
        };
        h = h.min(h_max);
        for i in 0..y.len() {
            self.ytmp[i] = y[i] + h * self.k[0][i];
        }
        sys.rhs(t + h, &self.ytmp, &mut self.k[1]);
        stats.rhs_evals += 1;
        let mut der2 = 0.0;
        for i in 0..y.len() {
            let sk = self.scale(y[i], y[i]);
            der2 += ((self.k[1][i] - self.k[0][i]) / sk).powi(2);
        }
        let der2 = (der2 / n).sqrt() / h;
        let der12 = der2.max(dnf);
        let h1 = if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(0.2)
        };
        (100.0 * h).min(h1).min(h_max)
    }

    /// Attempts one step of size `h` from `(t, y)`. On acceptance `y` is
    /// advanced and the dense output covers `[t, t + h]`.
    pub fn try_step<F: FirstOrderSystem + ?Sized>(
        &mut self,
        sys: &mut F,
        t: f64,
        y: &mut [f64],
        h: f64,
        stats: &mut Stats,
    ) -> StepOutcome {
        self.ensure_k1(sys, t, y, stats);
        let dim = y.len();
        let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
        let yt = &mut self.ytmp;
        for i in 0..dim {
            yt[i] = y[i] + h * A21 * k1[i];
        }
        sys.rhs(t + C2 * h, yt, k2);
        for i in 0..dim {
            yt[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        sys.rhs(t + C3 * h, yt, k3);
        for i in 0..dim {
            yt[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        sys.rhs(t + C4 * h, yt, k4);
        for i in 0..dim {
            yt[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        sys.rhs(t + C5 * h, yt, k5);
        for i in 0..dim {
            yt[i] =
                y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        let t1 = t + h;
        sys.rhs(t1, yt, k6);
        let y1 = &mut self.y1;
        for i in 0..dim {
            y1[i] =
                y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        sys.rhs(t1, y1, k7);
        stats.rhs_evals += 6;

        let mut err = 0.0;
        for i in 0..dim {
            let e =
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            let sk = self.cfg.atol + self.cfg.rtol * y[i].abs().max(y1[i].abs());
            err += (e / sk).powi(2);
        }
        let err = (err / dim.max(1) as f64).sqrt();

        let expo1 = 0.2 - 0.75 * self.cfg.beta;
        let facc1 = 1.0 / self.cfg.fac_min;
        let facc2 = 1.0 / self.cfg.fac_max;
        if !err.is_finite() {
            self.last_rejected = true;
            stats.rejected_steps += 1;
            return StepOutcome::Rejected {
                h_next: h * self.cfg.fac_min,
                error: err,
            };
        }
        let fac11 = err.powf(expo1);
        if err <= 1.0 {
            let fac = fac11 / self.fac_old.powf(self.cfg.beta);
            let fac = (fac / self.cfg.safety).clamp(facc2, facc1);
            let mut h_next = h / fac;
            if self.last_rejected {
                h_next = h_next.min(h);
            }
            self.fac_old = err.max(1e-4);
            self.last_rejected = false;
            // Dense output coefficients on [t, t1].
            for i in 0..dim {
                let ydiff = y1[i] - y[i];
                let bspl = h * k1[i] - ydiff;
                self.rcont[0][i] = y[i];
                self.rcont[1][i] = ydiff;
                self.rcont[2][i] = bspl;
                self.rcont[3][i] = ydiff - h * k7[i] - bspl;
                self.rcont[4][i] = h
                    * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
            }
            self.t_old = t;
            self.h_old = h;
            y.copy_from_slice(y1);
            std::mem::swap(k1, k7);
            StepOutcome::Accepted { h_next, error: err }
        } else {
            let h_next = h / (fac11 / self.cfg.safety).min(facc1);
            self.last_rejected = true;
            stats.rejected_steps += 1;
            StepOutcome::Rejected { h_next, error: err }
        }
    }

    /// Dense output at `t` in the last accepted step `[t_old, t_old + h]`
    /// (4th order; exact at both ends).
    pub fn dense(&self, t: f64, out: &mut [f64]) {
        let theta = if self.h_old != 0.0 {
            (t - self.t_old) / self.h_old
        } else {
            0.0
        };
        let theta1 = 1.0 - theta;
        let r = &self.rcont;
        for (i, o) in out.iter_mut().enumerate() {
            *o = r[0][i]
                + theta * (r[1][i] + theta1 * (r[2][i] + theta * (r[3][i] + theta1 * r[4][i])));
        }
    }

    /// Interval `[t_old, t_old + h]` covered by the dense output.
    pub fn dense_interval(&self) -> (f64, f64) {
        (self.t_old, self.t_old + self.h_old)
    }
}
