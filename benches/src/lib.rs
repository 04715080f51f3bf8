//! Shared workloads of the vibrodyn benchmarks (criterion benches and the `vibrodyn-bench` table).
//!
//! Everything a benchmark runs is built here, once, so that the criterion benches in `benches/`
//! and the ratio table of `vibrodyn-bench` measure exactly the same work:
//!
//! - [`two_mass`]: the linear two-mass vibratory machine as a
//!   [`vibrodyn_integrate::SecondOrderSystem`], and one integration run per scheme;
//! - [`harmonic`]: the Frahm conveyor of `examples/fig4`, the 1901-point sweep and random
//!   n-DOF chains for the frequency-response solver;
//! - [`work_precision`]: the work-precision studies (the two-mass machine, a block dropped on a stiff
//!   Hertz contact, the loaded feeder) as descriptions under `examples/`, run by the mechanism of
//!   `vibrodyn work-precision` (`vibrodyn_analysis::work_precision`);
//! - [`energy`]: long-run energy behaviour on a Kepler orbit (the energy figure);
//! - [`ratios`]: the ratio table of `vibrodyn-bench`;
//! - [`timing`]: the repeat-and-take-the-median timer of `vibrodyn-bench`;
//! - [`cli`]: the argument parser of `vibrodyn-bench`;
//! - [`dem_bed`]: the LAMMPS vibrated-bed peer workload of `dem-bench` and the validation report;
//! - [`dem_scaling`]: its scaling table (N, threads, LAMMPS).
//!
//! No test of this crate times anything: timing lives in the benches and the bench command only.
#![warn(missing_docs)]

pub mod cli;
pub mod dem_bed;
pub mod dem_scaling;
pub mod energy;
pub mod feeder;
pub mod harmonic;
pub mod ratios;
pub mod timing;
pub mod two_mass;
pub mod work_precision;
