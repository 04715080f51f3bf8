//! The argument parser of `vibrodyn-bench` (no dependencies; every mistake is a clear error).

use crate::work_precision::Study;
use std::path::PathBuf;

/// Usage text printed by `--help` and after an argument error.
pub const USAGE: &str = "\
usage:
  vibrodyn-bench [ratios] [--repeats N]
      cost ratios against baselines run in the same process (median of N samples, default 11)
  vibrodyn-bench work-precision [--system two_mass|hertz_bounce|feeder|feeder_stiff] [--out FILE.csv]
                                [--plot FILE.png] [--repeats N]
      every scheme over a range of steps/tolerances against a converged reference
      (default system two_mass, repeats 5); --plot also writes FILE_rhs_evals.png
  vibrodyn-bench energy [--plot FILE.png] [--out FILE.csv]
      long-run energy error of symplectic Euler, velocity Verlet and RK4 on a Kepler orbit
  vibrodyn-bench feeder [--model FILE.toml] [--repeats N] [--speed-only]
      simulated seconds per wall second on one core of the machine alone and with its feed,
      each against rk4 at 2.5e-5 s timed in the same process, and of each at its advised
      scheme; the foundation-force error of every scheme against a converged rk4 reference at
      400 and 800 kg, K = 1.4 and 2.2; and the wall time of one steady state (--speed-only:
      the speed table alone)
  vibrodyn-bench --help";

/// A parsed command line.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Print the usage.
    Help,
    /// The ratio table.
    Ratios {
        /// Samples per timing (the median is reported).
        repeats: usize,
    },
    /// A work-precision study.
    WorkPrecision {
        /// Which system.
        study: Study,
        /// CSV output path.
        out: Option<PathBuf>,
        /// Figure path (error vs wall time; `_rhs_evals` variant next to it).
        plot: Option<PathBuf>,
        /// Timed runs per point (the median is reported).
        repeats: usize,
    },
    /// The loaded feeder's speed.
    Feeder {
        /// Machine description.
        model: PathBuf,
        /// Timings per figure (the median is reported).
        repeats: usize,
        /// The speed table alone (no error tables, no steady states).
        speed_only: bool,
    },
    /// The energy study.
    Energy {
        /// Figure path.
        plot: Option<PathBuf>,
        /// CSV output path.
        out: Option<PathBuf>,
    },
}

fn value<'a>(flag: &str, it: &mut impl Iterator<Item = &'a String>) -> Result<&'a String, String> {
    it.next()
        .filter(|v| !v.starts_with("--"))
        .ok_or_else(|| format!("`{flag}` needs a value"))
}

fn repeats(flag: &str, text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(n) if (1..=1000).contains(&n) => Ok(n),
        _ => Err(format!(
            "invalid `{flag}` = `{text}`: must be an integer from 1 to 1000"
        )),
    }
}

fn path(flag: &str, text: &str) -> Result<PathBuf, String> {
    if text.trim().is_empty() {
        Err(format!("`{flag}` needs a non-empty path"))
    } else {
        Ok(PathBuf::from(text))
    }
}

/// Parses the arguments after the program name.
pub fn parse(args: &[String]) -> Result<Command, String> {
    if args.iter().any(|a| a == "--help" || a == "-h") {
        return Ok(Command::Help);
    }
    let (sub, rest) = match args.first().map(String::as_str) {
        None => ("ratios", &args[..0]),
        Some(a) if a.starts_with("--") => ("ratios", args),
        Some(a) => (a, &args[1..]),
    };
    let mut it = rest.iter();
    match sub {
        "ratios" => {
            let mut n = 11;
            while let Some(flag) = it.next() {
                match flag.as_str() {
                    "--repeats" => n = repeats(flag, value(flag, &mut it)?)?,
                    other => return Err(format!("unknown option `{other}` for `ratios`")),
                }
            }
            Ok(Command::Ratios { repeats: n })
        }
        "work-precision" => {
            let (mut study, mut out, mut plot, mut n) = (Study::TwoMass, None, None, 5);
            while let Some(flag) = it.next() {
                match flag.as_str() {
                    "--system" => study = Study::from_name(value(flag, &mut it)?)?,
                    "--out" => out = Some(path(flag, value(flag, &mut it)?)?),
                    "--plot" => plot = Some(path(flag, value(flag, &mut it)?)?),
                    "--repeats" => n = repeats(flag, value(flag, &mut it)?)?,
                    other => return Err(format!("unknown option `{other}` for `work-precision`")),
                }
            }
            Ok(Command::WorkPrecision {
                study,
                out,
                plot,
                repeats: n,
            })
        }
        "energy" => {
            let (mut out, mut plot) = (None, None);
            while let Some(flag) = it.next() {
                match flag.as_str() {
                    "--out" => out = Some(path(flag, value(flag, &mut it)?)?),
                    "--plot" => plot = Some(path(flag, value(flag, &mut it)?)?),
                    other => return Err(format!("unknown option `{other}` for `energy`")),
                }
            }
            Ok(Command::Energy { plot, out })
        }
        "feeder" => {
            let (mut model, mut n) = (crate::feeder::default_feeder_path(), 3);
            let mut speed_only = false;
            let mut it = rest.iter();
            while let Some(flag) = it.next() {
                match flag.as_str() {
                    "--model" => model = path(flag, value(flag, &mut it)?)?,
                    "--repeats" => n = repeats(flag, value(flag, &mut it)?)?,
                    "--speed-only" => speed_only = true,
                    other => return Err(format!("unknown option `{other}` for `feeder`")),
                }
            }
            Ok(Command::Feeder {
                model,
                repeats: n,
                speed_only,
            })
        }
        other => Err(format!(
            "unknown command `{other}` (known: ratios, work-precision, energy, feeder)"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn good_command_lines() {
        assert_eq!(parse(&[]).unwrap(), Command::Ratios { repeats: 11 });
        assert_eq!(
            parse(&args("--repeats 3")).unwrap(),
            Command::Ratios { repeats: 3 }
        );
        assert_eq!(parse(&args("energy --help")).unwrap(), Command::Help);
        assert_eq!(
            parse(&args(
                "work-precision --system hertz_bounce --out a.csv --plot b.png --repeats 2"
            ))
            .unwrap(),
            Command::WorkPrecision {
                study: Study::HertzBounce,
                out: Some("a.csv".into()),
                plot: Some("b.png".into()),
                repeats: 2
            }
        );
        assert_eq!(
            parse(&args("work-precision --system feeder")).unwrap(),
            Command::WorkPrecision {
                study: Study::Feeder,
                out: None,
                plot: None,
                repeats: 5
            }
        );
        assert_eq!(
            parse(&args("energy --plot e.png")).unwrap(),
            Command::Energy {
                plot: Some("e.png".into()),
                out: None
            }
        );
    }

    #[test]
    fn bad_command_lines_are_clear_errors() {
        for (line, needle) in [
            ("frobnicate", "unknown command `frobnicate`"),
            ("ratios --repeats 0", "invalid `--repeats` = `0`"),
            ("ratios --repeats x", "invalid `--repeats` = `x`"),
            ("ratios --repeats", "`--repeats` needs a value"),
            ("work-precision --system feed", "unknown system `feed`"),
            ("work-precision --out", "`--out` needs a value"),
            ("work-precision --plot --out x", "`--plot` needs a value"),
            ("work-precision --tol 1", "unknown option `--tol`"),
            (
                "energy --repeats 2",
                "unknown option `--repeats` for `energy`",
            ),
        ] {
            let e = parse(&args(line)).unwrap_err();
            assert!(e.contains(needle), "{line}: {e}");
        }
    }
}
