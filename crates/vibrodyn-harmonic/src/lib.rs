//! Complex steady-state (frequency) response of linear vibrodyn models.
//!
//! A [`LinearModel`] is a mass matrix, a set of linear spring–damper elements (each acting on a
//! linear combination of the coordinates, some of them attached to the ground) and harmonic loads.
//! At each circular frequency `w` the steady state `x(t) = Re(X e^{i w t})` solves
//!
//! ```text
//! ( -w^2 M + sum_e (k_e + i w b_e(w)) c_e c_e^T ) X = F(w)
//! ```
//!
//! with `c_e` the element's coupling vector (elongation `= c_e . x`) and `w b_e(w)` the element's
//! loss modulus (viscous `w b`, or hysteretic `psi k / (2 pi)`). The force an element passes to the
//! ground is `(k_e + i w b_e) c_e . X` along its direction; the foundation force is the phasor sum
//! over grounded elements.
//!
//! ```
//! use vibrodyn_description::MachineDescription;
//! use vibrodyn_harmonic::{LinearModel, HarmonicSolver};
//! let text = r#"
//! [machine]
//! name = "one_mass"
//! [[body]]
//! name = "table"
//! mass_kg = 1.0
//! [[spring]]
//! name = "mount"
//! from = "table"
//! to = "ground"
//! stiffness_n_per_m = 100.0
//! [[excitation]]
//! name = "shaker"
//! body = "table"
//! force = { kind = "constant_amplitude", amplitude_n = 1.0 }
//! "#;
//! let machine = MachineDescription::from_toml_str(text, "inline").unwrap();
//! let model = LinearModel::from_description(&machine);
//! let response = HarmonicSolver::new(&model).solve(5.0).unwrap();
//! // X = F / (k - m w^2) = 1 / 75
//! assert!((response.amplitude_m(0) - 1.0 / 75.0).abs() < 1e-15);
//! ```

#![warn(missing_docs)]

mod error;
mod model;
mod modes;
mod range;
mod response;
mod solver;

pub use error::HarmonicError;
pub use model::{AmplitudeLaw, HarmonicLoad, LinearElement, LinearModel};
pub use range::OmegaRange;
pub use response::{peak_magnitude, GroundForce, HarmonicResponse};
pub use solver::HarmonicSolver;
