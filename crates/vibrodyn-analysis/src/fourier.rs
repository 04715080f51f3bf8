//! The first harmonic of a signal sampled over whole periods.

use num_complex::Complex64;

/// Fourier coefficient `X = (2 / T) int x(t) e^{-i w t} dt` of `samples` taken every `dt` from
/// `t0`, over a span `(n - 1) dt` that should be a whole number of periods of `omega_rad_s`. The
/// trapezoid rule on a periodic record is exact for the harmonic and rejects the mean, so that
/// `x(t) ~ Re(X e^{i w t})`. Fewer than two samples give zero.
pub fn first_harmonic(samples: &[f64], dt: f64, omega_rad_s: f64, t0: f64) -> Complex64 {
    if samples.len() < 2 {
        return Complex64::new(0.0, 0.0);
    }
    let n = samples.len() - 1;
    let mut acc = Complex64::new(0.0, 0.0);
    for (k, x) in samples.iter().enumerate() {
        let w = if k == 0 || k == n { 0.5 } else { 1.0 };
        acc += w * x * Complex64::from_polar(1.0, -omega_rad_s * (t0 + k as f64 * dt));
    }
    acc * (2.0 / n as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_amplitude_and_phase_and_rejects_mean_and_other_harmonics() {
        let (w, dt) = (7.0, 2.0 * std::f64::consts::PI / 7.0 / 64.0);
        let x: Vec<f64> = (0..=640)
            .map(|k| {
                let t = 0.3 + k as f64 * dt;
                5.0 + 2.0 * (w * t + 0.4).cos() + 0.7 * (3.0 * w * t).sin()
            })
            .collect();
        let c = first_harmonic(&x, dt, w, 0.3);
        assert!((c.norm() - 2.0).abs() < 1e-12, "{c}");
        assert!((c.arg() - 0.4).abs() < 1e-12, "{c}");
    }
}
