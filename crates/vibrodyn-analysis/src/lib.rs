//! Analyses of vibrodyn machines built on the multibody core and the integrators: the first
//! harmonic of a sampled signal, and the steady state of a machine whose rotors are driven at a
//! prescribed speed, compared with the frequency response of the same description.
#![warn(missing_docs)]

mod accumulator;
mod driven;
mod feeds;
mod fourier;
mod linear_start;
pub mod rapier_bed;
mod settings;
mod steady_state;
mod tune;

pub use accumulator::HarmonicAccumulator;
pub use driven::{driven_steady_state, DrivenError, DrivenOptions, DrivenResponse};
pub use feeds::{
    build_feeds, check_history_steps, mass_model, particle_bed, particle_bed_spec,
    radius_distribution, BuildFeedsError, HostedFeed,
};
pub use fourier::first_harmonic;
pub use linear_start::{linear_start, LinearStart};
pub use settings::{linear_normal_amplitude, Settings, SettingsError};
pub use steady_state::{
    run_point, steady_state, PowerAverages, SteadyState, SteadyStateError, SteadyStateOptions,
    TimeSeries,
};
pub use tune::{
    frahm_estimates, tune, FrahmEstimates, TuneError, TunePoint, TuneResult, TuneStage,
    TUNE_SCAN_POINTS,
};
