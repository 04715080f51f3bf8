//! Closed-form results for a single body of mass `m` impacting / resting on a rigid surface
//! through a power-law contact `F = k δ^p`: used for defaults, time-step choices and tests.
//!
//! All functions return NaN (never panic) for non-physical input such as negative stiffness.

use std::f64::consts::PI;

/// Static overlap \[m\] under a load `weight` \[N\]: `(W / k)^(1/p)` (0 for `W ≤ 0`).
pub fn static_overlap(weight: f64, k: f64, p: f64) -> f64 {
    if weight <= 0.0 {
        return 0.0;
    }
    (weight / k).powf(1.0 / p)
}

/// Peak overlap \[m\] of an elastic impact at `v0` \[m/s\]: `((p+1) m v0² / (2 k))^(1/(p+1))`
/// (kinetic energy `m v0²/2` equals the stored energy `k δ^(p+1)/(p+1)`).
pub fn max_overlap(mass: f64, v0: f64, k: f64, p: f64) -> f64 {
    ((p + 1.0) * mass * v0 * v0 / (2.0 * k)).powf(1.0 / (p + 1.0))
}

/// `∫₀¹ (1 − x^n)^(−1/2) dx = √π Γ(1 + 1/n) / Γ(1/2 + 1/n)`; equals 1.4716 for Hertz
/// (n = 5/2) and π/2 for a linear spring (n = 2).
pub fn contact_time_integral(n: f64) -> f64 {
    PI.sqrt() * gamma(1.0 + 1.0 / n) / gamma(0.5 + 1.0 / n)
}

/// Duration \[s\] of an elastic impact (Hertz contact time for p = 1.5) of `mass` at `v0` on a
/// rigid surface, no gravity during contact: `2 δ_max / v0 · I(p+1)` with
/// [`contact_time_integral`]. For p = 1.5 this is `2.9432 δ_max / v0`; for p = 1, `π √(m/k)`.
pub fn elastic_contact_time(mass: f64, v0: f64, k: f64, p: f64) -> f64 {
    2.0 * max_overlap(mass, v0, k, p) / v0 * contact_time_integral(p + 1.0)
}

/// Duration \[s\] of an eq. (7) impact: loading on `k`, unloading on `R² k` from the same peak
/// overlap, leaving at `R v0`: `(1 + 1/R) δ_max / v0 · I(p+1)`.
pub fn hertz_stajerman_contact_time(mass: f64, v0: f64, k: f64, p: f64, restitution: f64) -> f64 {
    (1.0 + 1.0 / restitution) * max_overlap(mass, v0, k, p) / v0 * contact_time_integral(p + 1.0)
}

/// Damping ratio ζ of a linear oscillator whose (unclamped) half-cycle restitution is `e`:
/// `ζ = −ln e / √(π² + ln² e)`.
pub fn damping_ratio_from_restitution(e: f64) -> f64 {
    let l = e.ln();
    -l / (PI * PI + l * l).sqrt()
}

/// Gamma function for `x > 0` (Lanczos, g = 7, relative error ~1e-15).
pub fn gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection formula.
        return PI / ((PI * x).sin() * gamma(1.0 - x));
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    (2.0 * PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn gamma_values() {
        assert_relative_eq!(gamma(1.0), 1.0, max_relative = 1e-13);
        assert_relative_eq!(gamma(0.5), PI.sqrt(), max_relative = 1e-13);
        assert_relative_eq!(gamma(5.0), 24.0, max_relative = 1e-13);
    }

    #[test]
    fn contact_time_integrals() {
        assert_relative_eq!(contact_time_integral(2.0), PI / 2.0, max_relative = 1e-12);
        assert_relative_eq!(contact_time_integral(2.5), 1.4716, max_relative = 1e-4);
        // Linear spring: contact lasts half a period.
        let t = elastic_contact_time(2.0, 3.0, 50.0, 1.0);
        assert_relative_eq!(t, PI * (2.0f64 / 50.0).sqrt(), max_relative = 1e-12);
    }

    #[test]
    fn overlaps() {
        assert_relative_eq!(static_overlap(8.0, 1.0, 1.5), 4.0, max_relative = 1e-12);
        assert_eq!(static_overlap(-1.0, 1.0, 1.5), 0.0);
        // Linear: m v0² = k δ².
        assert_relative_eq!(max_overlap(1.0, 2.0, 4.0, 1.0), 1.0, max_relative = 1e-12);
        assert!(max_overlap(1.0, 1.0, -1.0, 1.5).is_nan());
    }
}
