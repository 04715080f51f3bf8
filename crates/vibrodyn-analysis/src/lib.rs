//! Analyses of compiled vibrodyn machines (`vibrodyn-build`): the first harmonic of a sampled
//! signal; the window meter that measures a run; the steady state of a machine driven by its
//! motors and its convergence; the steady state at prescribed rotor speed beside the frequency
//! response; tuning of the supply speed.
#![warn(missing_docs)]

mod accumulator;
mod columns;
mod copy;
mod driven;
mod fourier;
mod history;
mod leading;
mod limits;
mod meter;
mod point;
mod quantity;
mod settings;
pub mod settling;
mod steady_state;
mod throw;
mod tune;
mod warnings;
mod watcher;
mod work_precision;

pub use accumulator::HarmonicAccumulator;
pub use columns::{Column, ColumnKind, STEADY_STATE_COLUMNS};
pub use copy::MeasuringCopy;
pub use driven::{driven_steady_state, DrivenError, DrivenOptions, DrivenResponse};
pub use fourier::first_harmonic;
pub use history::HistoryWriter;
pub use limits::{check_step_budget, Budget, CancelFlag, LimitError, DEFAULT_MAX_STEPS};
pub use meter::{impact_phase, Reference, WindowMeasure, WindowMeter};
pub use point::{study_point, PointOutcome};
pub use quantity::{Measurement, Meter, Quantity};
pub use settings::Settings;
pub use steady_state::{
    run_point, steady_state, steady_state_observed, steady_state_watched, PowerAverages, RunState,
    SteadyState, SteadyStateError, SteadyStateOptions, StepObserver, TimeSeries,
};
pub use throw::{
    steady_state_at_throw, steady_state_at_throw_observed, ThrowTarget, DEFAULT_THROW_TOLERANCE,
};
pub use tune::{
    frahm_estimates, tune, FrahmEstimates, TuneError, TunePoint, TuneResult, TuneStage,
    TUNE_SCAN_POINTS,
};
pub use warnings::{
    result_warnings, sampling_warning, split_step_limit_s, step_limit_s, step_warning, Warning,
    POWER_BALANCE_TOLERANCE, QUADRATURE_TOLERANCE,
};
pub use watcher::StepWatcher;
pub use work_precision::{
    custom_sweep, initial_state, observed_order, reference_measurement, rows_csv, work_precision,
    ReferenceReport, WorkPrecisionReport, WorkPrecisionRow, WorkPrecisionSpec,
};
