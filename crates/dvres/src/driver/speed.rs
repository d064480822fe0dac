//! Longitudinal control: a PID on speed error that commands drive or brake torque (seed 003
//! PID speed control), with a resistance feed-forward and anti-windup, and the target speeds
//! it tracks: a constant test speed, or seed 002's rule-based operating-speed profile that
//! slows for curves by a comfort lateral acceleration and accelerates after them.

use serde::{Deserialize, Serialize};

use super::steering::DriverVehicle;
use super::DriverClass;
use crate::road::Surface;
use crate::units::G_MPS2;

/// PID gains, as accelerations so they fit every vehicle mass (force = mass × output).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SpeedPidParams {
    /// Proportional gain, (m/s²)/(m/s). Default 1.0.
    pub kp_per_s: f64,
    /// Integral gain, (m/s²)/m. Default 0.3.
    pub ki_per_s2: f64,
    /// Derivative gain on the speed error, s·(m/s²)/(m/s). Default 0.0 (seed 003 uses D = 0).
    pub kd: f64,
}

impl Default for SpeedPidParams {
    fn default() -> Self {
        Self {
            kp_per_s: 1.0,
            ki_per_s2: 0.3,
            kd: 0.0,
        }
    }
}

/// What speed the driver aims for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "mode")]
pub enum SpeedMode {
    /// A constant test speed (the audit's limit-speed runs; seed 002 §3, seed 003).
    Constant {
        /// Target speed, m/s.
        target_speed_mps: f64,
    },
    /// The operating-speed profile of a driver class (seed 002 §2.4, seed 000 classes).
    OperatingProfile {
        /// Speed the driver wants on tangents before its class factor (posted or design speed), m/s.
        desired_speed_mps: f64,
        /// The driver class.
        class: DriverClass,
        /// How far ahead the driver sees curves, m. Default in audits: 200 m.
        sight_distance_m: f64,
    },
}

/// Spacing of the curve look-ahead of the operating-speed profile, m.
const PROFILE_SAMPLE_M: f64 = 5.0;
/// Curvature below which a station counts as tangent, 1/m (R 10 km).
const TANGENT_CURVATURE_PER_M: f64 = 1e-4;

/// The operating-speed rule at `station_m` (seed 002's rule-based profile): the desired
/// speed, lowered so that the driver can decelerate at its comfort deceleration to the
/// comfort curve speed v_c = √((a_comf + g·e)/|κ|) of every station within sight, where e is
/// the superelevation toward the curve's inside. m/s.
pub fn operating_speed_target_mps(
    road: &dyn Surface,
    station_m: f64,
    desired_speed_mps: f64,
    class: DriverClass,
    sight_distance_m: f64,
) -> f64 {
    let a_comf = class.comfort_lateral_accel_mps2();
    let a_dec = class.comfort_decel_mps2();
    let mut target = desired_speed_mps;
    let n = (sight_distance_m.max(0.0) / PROFILE_SAMPLE_M).ceil() as usize;
    for i in 0..=n {
        let u = i as f64 * PROFILE_SAMPLE_M;
        let c = road.centerline(station_m + u);
        let k = c.curvature_per_m.abs();
        if k < TANGENT_CURVATURE_PER_M {
            continue;
        }
        let e_inside = c.cross_slope * c.curvature_per_m.signum();
        let v_curve = ((a_comf + G_MPS2 * e_inside).max(0.3 * a_comf) / k).sqrt();
        let v_here = (v_curve * v_curve + 2.0 * a_dec * u).sqrt();
        target = target.min(v_here);
    }
    target
}

/// The longitudinal controller: PID on speed, torque out.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedController {
    params: SpeedPidParams,
    mode: SpeedMode,
    integral_m: f64,
    previous_error_mps: Option<f64>,
    /// Rate-limited target of the operating profile, m/s (accelerating after a curve).
    profile_target_mps: Option<f64>,
}

/// What the speed controller asks for.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TorqueRequest {
    /// Drive torque at the driven wheels, N·m, ≥ 0.
    pub drive_torque_nm: f64,
    /// Brake torque over all wheels, N·m, ≥ 0.
    pub brake_torque_nm: f64,
    /// Target speed this step, m/s.
    pub target_speed_mps: f64,
}

impl SpeedController {
    /// A controller in `mode` with these gains.
    pub fn new(params: SpeedPidParams, mode: SpeedMode) -> Self {
        Self {
            params,
            mode,
            integral_m: 0.0,
            previous_error_mps: None,
            profile_target_mps: None,
        }
    }

    /// The speed mode.
    pub fn mode(&self) -> &SpeedMode {
        &self.mode
    }

    /// Target speed at this instant, m/s.
    pub fn target_speed_mps(
        &mut self,
        road: &dyn Surface,
        station_m: f64,
        speed_mps: f64,
        dt_s: f64,
    ) -> f64 {
        match self.mode {
            SpeedMode::Constant { target_speed_mps } => target_speed_mps,
            SpeedMode::OperatingProfile {
                desired_speed_mps,
                class,
                sight_distance_m,
            } => {
                let rule = operating_speed_target_mps(
                    road,
                    station_m,
                    desired_speed_mps * class.speed_factor(),
                    class,
                    sight_distance_m,
                );
                // Accelerate out of a curve at the class's comfort acceleration.
                let previous = self.profile_target_mps.unwrap_or(speed_mps.min(rule));
                let t = rule.min(previous + class.comfort_accel_mps2() * dt_s);
                self.profile_target_mps = Some(t);
                t
            }
        }
    }

    /// Drive / brake torque for the next `dt_s`. Feed-forward of rolling, grade and drag
    /// resistance (the driver knows roughly what holds the car back), PID on the rest, and
    /// conditional integration as anti-windup: the integral only grows while the output is
    /// not saturated in the direction of the error.
    pub fn step(
        &mut self,
        road: &dyn Surface,
        station_m: f64,
        speed_mps: f64,
        vehicle: &DriverVehicle,
        dt_s: f64,
    ) -> TorqueRequest {
        let target = self.target_speed_mps(road, station_m, speed_mps, dt_s);
        let grade = road.centerline(station_m).grade;
        let resist_mps2 = G_MPS2 * (vehicle.rolling_resistance + grade)
            + vehicle.drag_per_mass_per_m * speed_mps * speed_mps;
        let error = target - speed_mps;
        let derivative = match self.previous_error_mps {
            Some(p) if dt_s > 0.0 => (error - p) / dt_s,
            _ => 0.0,
        };
        self.previous_error_mps = Some(error);
        let p = &self.params;
        let unclamped =
            resist_mps2 + p.kp_per_s * error + p.ki_per_s2 * self.integral_m + p.kd * derivative;
        let accel = unclamped.clamp(-vehicle.max_brake_decel_mps2, vehicle.max_drive_accel_mps2);
        let saturated_same_way =
            (unclamped > accel && error > 0.0) || (unclamped < accel && error < 0.0);
        if !saturated_same_way {
            self.integral_m += error * dt_s;
        }
        let force_n = vehicle.mass_kg * accel;
        let torque = force_n * vehicle.wheel_radius_m;
        TorqueRequest {
            drive_torque_nm: torque.max(0.0),
            brake_torque_nm: (-torque).max(0.0),
            target_speed_mps: target,
        }
    }
}
