//! The repeat-and-take-the-median timer of `vibrodyn-bench`.
//!
//! A *sample* runs the workload a calibrated number of times (so that one sample lasts at least
//! [`MIN_SAMPLE_S`]); the reported time per call is the median over the samples, which is robust
//! to the occasional descheduled sample. Ratios are only ever taken between timings made in the
//! same process, so that machine speed cancels.

use std::hint::black_box;
use std::time::Instant;

/// Shortest duration of one sample, s.
pub const MIN_SAMPLE_S: f64 = 0.02;

/// Timing of one workload: seconds per call over `samples` samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Median time per call, s.
    pub median_s: f64,
    /// Fastest sample's time per call, s.
    pub min_s: f64,
    /// Slowest sample's time per call, s.
    pub max_s: f64,
    /// Calls per sample.
    pub calls_per_sample: u64,
    /// Number of samples.
    pub samples: usize,
}

/// Median of a slice (sorts it; `NaN` if empty).
pub fn median(xs: &mut [f64]) -> f64 {
    vibrodyn_integrate::work_precision::median(xs)
}

/// Times `f`: calibrates the calls per sample by doubling until a sample lasts at least
/// `min_sample_s`, then takes `samples` samples (at least 1) and returns the time per call.
pub fn measure<T>(samples: usize, min_sample_s: f64, mut f: impl FnMut() -> T) -> Timing {
    let mut calls: u64 = 1;
    loop {
        let start = Instant::now();
        for _ in 0..calls {
            black_box(f());
        }
        let dt = start.elapsed().as_secs_f64();
        if dt >= min_sample_s || calls >= 1 << 40 {
            break;
        }
        // Jump close to the target once the sample is long enough to be measured.
        let factor = if dt > 1e-4 {
            (min_sample_s / dt * 1.2).ceil().clamp(2.0, 1e6) as u64
        } else {
            2
        };
        calls = calls.saturating_mul(factor);
    }
    let mut per_call = Vec::with_capacity(samples.max(1));
    for _ in 0..samples.max(1) {
        let start = Instant::now();
        for _ in 0..calls {
            black_box(f());
        }
        per_call.push(start.elapsed().as_secs_f64() / calls as f64);
    }
    let min_s = per_call.iter().copied().fold(f64::INFINITY, f64::min);
    let max_s = per_call.iter().copied().fold(0.0, f64::max);
    Timing {
        median_s: median(&mut per_call),
        min_s,
        max_s,
        calls_per_sample: calls,
        samples: samples.max(1),
    }
}

/// Runs the fallible workload `f` `repeats` times (at least once) and returns the median wall
/// time of one run, s; the first error stops it.
pub fn median_seconds(
    repeats: usize,
    mut f: impl FnMut() -> Result<(), String>,
) -> Result<f64, String> {
    let mut times = Vec::with_capacity(repeats.max(1));
    for _ in 0..repeats.max(1) {
        let start = Instant::now();
        f()?;
        times.push(start.elapsed().as_secs_f64());
    }
    Ok(median(&mut times))
}

#[cfg(test)]
mod tests {
    use super::*;

    // Checks the bookkeeping only; no assertion on any duration.
    #[test]
    fn measure_counts_calls_and_samples() {
        let mut n = 0u64;
        let t = measure(3, 0.0, || {
            n += 1;
            n
        });
        assert_eq!(t.samples, 3);
        assert_eq!(t.calls_per_sample, 1);
        assert_eq!(n, 1 + 3);
        assert!(t.min_s <= t.median_s && t.median_s <= t.max_s);
    }
}
