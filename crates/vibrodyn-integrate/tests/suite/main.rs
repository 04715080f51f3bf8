//! Integration test suite for vibrodyn-integrate (one binary to keep builds lean).

mod accept_step;
mod common;
mod config;
mod convergence;
mod custom;
mod divergence;
mod dopri5;
mod energy;
mod events;
mod hht;
mod split;
