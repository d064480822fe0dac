//! Simulation: state, integrator, telemetry at T = 0.01 s and the closed-loop run.

pub mod control;
pub mod telemetry;

pub use control::{Command, Controller, Observation};
pub use telemetry::{Telemetry, Termination, TireChannels};
