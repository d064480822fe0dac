//! Simulation: state, integrator, telemetry at T = 0.01 s and the closed-loop run.
//!
//! [`run`] drives one vehicle along a road under a controller (a driver or an open-loop
//! manoeuvre from [`open_loop`]): every telemetry period T = 0.01 s (seed 002) it records a
//! row, asks the controller for a command (held until the next row, zero-order hold), and
//! integrates the model over T in `T / step_s` fixed steps ([`integrator`]). The run ends at
//! the end station, on rollover (|roll| > 50°, seed 003), spin (|heading error| > 90° or
//! |β| > 45°), off road, timeout or stall ([`Termination`]); a NaN or runaway state is
//! [`SimError::Diverged`] with the time and the state that ran away — never a panic.
//!
//! `run` allocates only at its start (state, stage buffers, telemetry columns reserved for the
//! expected row count); it is `Send`-safe to call from many rayon threads at once.

pub mod control;
pub mod integrator;
pub mod open_loop;
mod runner;
pub mod telemetry;

pub use control::{Command, Controller, Observation};
pub use integrator::{Integrator, IntegratorKind, System};
pub use runner::{run, run_with, SimOptions};
pub use telemetry::{Telemetry, Termination, TireChannels};

use serde::{Deserialize, Serialize};

/// Which vehicle model a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelKind {
    /// The full multi-axle vehicle (6-DOF body, wheel heave and spin, tire lags). Default.
    #[default]
    Full,
    /// The single-track (bicycle) model of seed 001 §3: one "tire" per axle in the
    /// telemetry, labelled with the axle number (`1`, `2`, …); LTR is the rigid-vehicle
    /// estimate `2·h·a_y/(T·g)` (no roll DOF).
    SingleTrack,
}

/// One run: where, how fast, how long, which model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RunSpec {
    /// Station where the run starts (CG), m. Default 0.
    pub start_station_m: f64,
    /// Station where the run ends (CG), m. Default `f64::INFINITY`: the road's end.
    pub end_station_m: f64,
    /// Initial forward speed, m/s. Default 20.
    pub initial_speed_mps: f64,
    /// Initial lateral offset of the CG from the lane centre, m, left +. Default 0.
    pub initial_lateral_offset_m: f64,
    /// Integrator step, s; must divide T = 0.01 s. On a road with an elevation profile the
    /// run subdivides it above 25 m/s (`SimOptions::step_reference_speed_mps`), so a wheel
    /// travels at most 0.25 m per step. Default 0.01 (chosen by measurement, see
    /// [`integrator`]).
    pub step_s: f64,
    /// Longest simulated time, s. Default 600.
    pub max_time_s: f64,
    /// Vehicle model. Default full.
    pub model: ModelKind,
}

impl Default for RunSpec {
    fn default() -> Self {
        RunSpec {
            start_station_m: 0.0,
            end_station_m: f64::INFINITY,
            initial_speed_mps: 20.0,
            initial_lateral_offset_m: 0.0,
            step_s: 0.01,
            max_time_s: 600.0,
            model: ModelKind::Full,
        }
    }
}

/// Errors of a run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The state became NaN or ran away (speed, body below the road, spin rates…).
    #[error("simulation diverged at t = {t_s:.3} s: {what}")]
    Diverged {
        /// Simulated time of the detection, s.
        t_s: f64,
        /// Which state ran away, with its value.
        what: String,
    },
    /// The run specification is unusable.
    #[error("invalid run: {0}")]
    InvalidSpec(String),
}
