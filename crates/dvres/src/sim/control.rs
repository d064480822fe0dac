//! The interface between a driver (or an open-loop manoeuvre) and the vehicle.
//!
//! Once per telemetry period the simulation hands the controller an [`Observation`] of the
//! vehicle and the road it sees, and applies the returned [`Command`] until the next call
//! (zero-order hold), as a human or a test rig would.

use crate::road::Surface;

/// What the driver perceives of the vehicle at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Observation {
    /// Simulation time, s.
    pub t_s: f64,
    /// Station of the vehicle's CG projected on the reference line, m.
    pub station_m: f64,
    /// Lateral offset of the CG from the lane centre, m, positive to the left.
    pub lateral_offset_m: f64,
    /// Vehicle yaw minus the reference line's heading at `station_m`, rad, positive to the left.
    pub heading_error_rad: f64,
    /// Forward speed of the CG in the body frame, m/s.
    pub speed_mps: f64,
    /// Lateral velocity of the CG in the body frame, m/s.
    pub lateral_velocity_mps: f64,
    /// Yaw rate, rad/s, positive to the left.
    pub yaw_rate_radps: f64,
    /// Body-fixed lateral acceleration at the CG (non-gravity forces / mass), m/s².
    pub ay_mps2: f64,
    /// Body-fixed longitudinal acceleration at the CG (non-gravity forces / mass), m/s².
    pub ax_mps2: f64,
    /// CG position, world frame, m.
    pub x_m: f64,
    /// CG position, world frame, m.
    pub y_m: f64,
    /// Yaw angle, world frame, rad.
    pub yaw_rad: f64,
    /// Steering-wheel angle currently applied, rad.
    pub steer_wheel_rad: f64,
}

/// What the driver applies until the next call.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command {
    /// Steering-wheel angle, rad, positive to the left. The vehicle's steering ratio and
    /// Ackermann geometry turn it into road-wheel angles (seed 003 eq. 4–7).
    pub steer_wheel_rad: f64,
    /// Requested total drive torque at the driven wheels, N·m, ≥ 0. The powertrain limits
    /// it to what the engine map can give at the current speed.
    pub drive_torque_nm: f64,
    /// Requested total brake torque over all wheels, N·m, ≥ 0. The brake table limits it.
    pub brake_torque_nm: f64,
}

/// A driver or an open-loop input: turns observations into commands.
pub trait Controller: Send {
    /// The command to hold for the next `dt_s` seconds. `road` is available for preview;
    /// a human-like driver looks no further ahead than its preview distance.
    fn command(&mut self, obs: &Observation, road: &dyn Surface, dt_s: f64) -> Command;
}
