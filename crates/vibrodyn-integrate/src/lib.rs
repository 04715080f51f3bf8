//! Swappable time integrators for vibrodyn.
//!
//! Integrators act on a *system* (anything implementing [`SecondOrderSystem`]),
//! never on a machine: a multibody block, a DEM feed or a toy oscillator all
//! look the same to them. A scheme is chosen by name in a config
//! ([`Scheme`], serde-deserializable or parsed with [`std::str::FromStr`]),
//! and nothing else changes.
//!
//! ```
//! use std::ops::ControlFlow;
//! use vibrodyn_integrate::{integrate, Scheme, SecondOrderSystem, State};
//!
//! struct Oscillator;
//! impl SecondOrderSystem for Oscillator {
//!     fn dof(&self) -> usize { 1 }
//!     fn acceleration(&mut self, _t: f64, q: &[f64], _v: &[f64], a: &mut [f64]) {
//!         a[0] = -q[0];
//!     }
//! }
//!
//! let scheme: Scheme = "dopri5:rtol=1e-9,atol=1e-12".parse().unwrap();
//! let mut state = State::new(vec![1.0], vec![0.0]);
//! let outcome = integrate(&mut Oscillator, &scheme, 0.0, 1.0, &mut state,
//!     &mut |_t: f64, _q: &[f64], _v: &[f64]| ControlFlow::Continue(())).unwrap();
//! assert!((state.q[0] - 1.0f64.cos()).abs() < 1e-8);
//! assert!(outcome.stats.rhs_evals > 0);
//! ```
//!
//! See `docs/integrators.md` for the equations, orders, costs and advice.
#![warn(missing_docs)]
// Numerical kernels index several equal-length buffers in one loop.
#![allow(clippy::needless_range_loop)]

mod divergence;
pub mod dopri5;
mod driver;
mod error;
pub mod events;
mod first_order;
pub mod hht_alpha;
pub mod jacobian;
mod observer;
mod options;
pub mod rk4;
pub mod rkc;
mod scheme;
pub mod split_rk4;
mod state;
mod stats;
mod stepper;
pub mod symplectic_euler;
mod system;
pub mod velocity_verlet;
pub mod work_precision;

pub use divergence::StateQuantity;
pub use dopri5::{Dopri5, StepOutcome};
pub use driver::{integrate, integrate_custom, integrate_with, FixedStepRun, Integrator, Outcome};
pub use error::{ConfigError, IntegrationError, StepFailure};
pub use events::{Direction, Event, EventFunction, ScalarEvent};
pub use first_order::{FirstOrderSystem, FirstOrderView};
pub use hht_alpha::HhtAlpha;
pub use jacobian::FdJacobian;
pub use observer::{NoObserver, Observer, Trajectory};
pub use options::RunOptions;
pub use rk4::Rk4;
pub use rkc::Rkc;
pub use scheme::{
    Dopri5Config, FixedStepConfig, HhtAlphaConfig, RkcConfig, Scheme, DEFAULT_SCHEME,
};
pub use split_rk4::SplitRk4;
pub use state::State;
pub use stats::Stats;
pub use std::ops::ControlFlow;
pub use stepper::FixedStepScheme;
pub use symplectic_euler::SymplecticEuler;
pub use system::SecondOrderSystem;
pub use velocity_verlet::VelocityVerlet;
