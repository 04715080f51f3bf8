//! Polydisperse radius distributions: uniform with a seed, or read from a file.

use std::path::Path;

use crate::error::{positive, DemError};
use crate::rng::SplitMix64;

/// Where particle radii come from.
#[derive(Debug, Clone, PartialEq)]
pub enum RadiusDistribution {
    /// Uniform in `[min_m, max_m]`, reproducible from `seed` ([`SplitMix64`]).
    Uniform {
        /// Smallest radius \[m\].
        min_m: f64,
        /// Largest radius \[m\].
        max_m: f64,
        /// Seed of the generator.
        seed: u64,
    },
    /// Explicit list (cycled if shorter than the particle count).
    List(Vec<f64>),
}

impl RadiusDistribution {
    /// Read a list from a text file: one radius \[m\] per line, `#` starts a comment.
    pub fn from_file(path: &Path) -> Result<Self, DemError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| DemError::Io {
            path: name.clone(),
            source,
        })?;
        let mut radii = Vec::new();
        for (k, line) in text.lines().enumerate() {
            let body = line.split('#').next().unwrap_or("").trim();
            if body.is_empty() {
                continue;
            }
            let r: f64 = body.parse().map_err(|_| DemError::Parse {
                path: name.clone(),
                line: k + 1,
                message: format!("not a number: `{body}`"),
            })?;
            if !(r.is_finite() && r > 0.0) {
                return Err(DemError::Parse {
                    path: name.clone(),
                    line: k + 1,
                    message: format!("radius must be finite and > 0, got {r}"),
                });
            }
            radii.push(r);
        }
        if radii.is_empty() {
            return Err(DemError::Parse {
                path: name,
                line: 0,
                message: "no radii in file".into(),
            });
        }
        Ok(Self::List(radii))
    }

    /// Check the parameters.
    pub fn validate(&self) -> Result<(), DemError> {
        match self {
            Self::Uniform { min_m, max_m, .. } => {
                positive("radii.uniform.min_m", *min_m)?;
                positive("radii.uniform.max_m", *max_m)?;
                if max_m < min_m {
                    return Err(DemError::config(
                        "radii.uniform.max_m",
                        format!("must be >= min_m = {min_m}, got {max_m}"),
                    ));
                }
                Ok(())
            }
            Self::List(v) => {
                if v.is_empty() {
                    return Err(DemError::config("radii.list", "must not be empty"));
                }
                v.iter().try_for_each(|&r| positive("radii.list", r))
            }
        }
    }

    /// Largest radius the distribution can produce \[m\].
    pub fn max_radius_m(&self) -> f64 {
        match self {
            Self::Uniform { max_m, .. } => *max_m,
            Self::List(v) => v.iter().fold(0.0, |a, &b| a.max(b)),
        }
    }

    /// A stream of radii \[m\] (infinite; take what you need).
    pub fn stream(&self) -> Result<impl Iterator<Item = f64> + '_, DemError> {
        self.validate()?;
        let mut rng = match self {
            Self::Uniform { seed, .. } => SplitMix64::new(*seed),
            Self::List(_) => SplitMix64::new(0),
        };
        let mut k = 0usize;
        Ok(std::iter::from_fn(move || {
            let r = match self {
                Self::Uniform { min_m, max_m, .. } => min_m + (max_m - min_m) * rng.next_f64(),
                Self::List(v) => v[k % v.len()],
            };
            k += 1;
            Some(r)
        }))
    }

    /// `count` radii \[m\].
    pub fn generate(&self, count: usize) -> Result<Vec<f64>, DemError> {
        Ok(self.stream()?.take(count).collect())
    }
}
