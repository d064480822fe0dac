//! Drivers: closed-loop lateral control with preview and longitudinal speed control
//! (seed 002 §2.4 closed loop, seed 000 control and driver classes, seed 003 PID).
//!
//! A [`PreviewDriver`] is a [`Controller`]: every T = 0.01 s it reads an [`Observation`]
//! and the road ahead up to its preview distance (no further), and returns a steering-wheel
//! angle and drive / brake torques. Lateral law: the preview follower
//! ([`PreviewSteering`]) or seed 000's super-twisting lane keeper ([`SuperTwisting`]),
//! both through the human [`SteeringActuator`] (reaction delay, neuromuscular lag, rate
//! limit). Longitudinal law: [`SpeedController`], a PID to a constant target speed or to
//! the operating-speed profile of a [`DriverClass`].

mod class;
mod speed;
mod steering;

pub use class::DriverClass;
pub use speed::{
    operating_speed_target_mps, SpeedController, SpeedMode, SpeedPidParams, TorqueRequest,
};
pub use steering::{
    road_wheel_angle_rad, ActuatorParams, DriverVehicle, PreviewParams, PreviewSteering,
    SteeringActuator, SuperTwisting, SuperTwistingParams,
};

use serde::{Deserialize, Serialize};

use crate::road::Surface;
use crate::sim::{Command, Controller, Observation};

/// What can go wrong when building a driver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DriverError {
    /// A driver class name that is not `cautious`, `normal` or `aggressive`.
    #[error("unknown driver class `{0}`: expected cautious, normal or aggressive")]
    UnknownClass(String),
    /// A parameter outside its physical range.
    #[error("driver parameter `{name}` = {value} is out of range: {expected}")]
    OutOfRange {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
}

/// Which lateral law steers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "law")]
pub enum LateralLaw {
    /// Preview lane-centre follower (default).
    Preview(PreviewParams),
    /// Seed 000's super-twisting sliding-mode lane keeper.
    SuperTwisting(SuperTwistingParams),
}

impl Default for LateralLaw {
    fn default() -> Self {
        LateralLaw::Preview(PreviewParams::default())
    }
}

/// Every parameter of a driver. Defaults: the normal driver with the preview law.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct DriverParams {
    /// Lateral law and its parameters.
    pub lateral: LateralLaw,
    /// The human steering actuator.
    pub actuator: ActuatorParams,
    /// Speed PID gains.
    pub speed_pid: SpeedPidParams,
}

impl DriverParams {
    /// Parameters of a driver class: the preview time and the human steering delays of the
    /// class ([`DriverClass::reaction_delay_s`], [`DriverClass::neuromuscular_lag_s`]); the
    /// speed choice comes with [`SpeedMode::OperatingProfile`].
    pub fn for_class(class: DriverClass) -> Self {
        let preview = PreviewParams {
            preview_time_s: class.preview_time_s(),
            ..PreviewParams::default()
        };
        Self {
            lateral: LateralLaw::Preview(preview),
            actuator: ActuatorParams {
                reaction_delay_s: class.reaction_delay_s(),
                neuromuscular_lag_s: class.neuromuscular_lag_s(),
                ..ActuatorParams::default()
            },
            ..Self::default()
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Lateral {
    Preview(PreviewSteering),
    SuperTwisting(SuperTwisting),
}

/// The closed-loop driver: lateral law + human actuator + speed PID (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct PreviewDriver {
    vehicle: DriverVehicle,
    lateral: Lateral,
    actuator: SteeringActuator,
    speed: SpeedController,
    last_target_speed_mps: f64,
}

fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<(), DriverError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(DriverError::OutOfRange {
            name,
            value,
            expected,
        })
    }
}

impl PreviewDriver {
    /// A driver for `vehicle` with `params`, aiming at speeds per `mode`.
    pub fn new(
        vehicle: DriverVehicle,
        params: DriverParams,
        mode: SpeedMode,
    ) -> Result<Self, DriverError> {
        check(
            "wheelbase_m",
            vehicle.wheelbase_m,
            vehicle.wheelbase_m > 0.0,
            "> 0 m",
        )?;
        check(
            "steering_ratio",
            vehicle.steering_ratio,
            vehicle.steering_ratio > 0.0,
            "> 0",
        )?;
        check("mass_kg", vehicle.mass_kg, vehicle.mass_kg > 0.0, "> 0 kg")?;
        check(
            "wheel_radius_m",
            vehicle.wheel_radius_m,
            vehicle.wheel_radius_m > 0.0,
            "> 0 m",
        )?;
        check(
            "max_steer_wheel_rad",
            vehicle.max_steer_wheel_rad,
            vehicle.max_steer_wheel_rad > 0.0,
            "> 0 rad",
        )?;
        check(
            "reaction_delay_s",
            params.actuator.reaction_delay_s,
            (0.0..=1.0).contains(&params.actuator.reaction_delay_s),
            "0 … 1 s",
        )?;
        check(
            "max_rate_radps",
            params.actuator.max_rate_radps,
            params.actuator.max_rate_radps > 0.0,
            "> 0 rad/s",
        )?;
        let lateral = match params.lateral {
            LateralLaw::Preview(p) => {
                check(
                    "preview_time_s",
                    p.preview_time_s,
                    p.preview_time_s > 0.0,
                    "> 0 s",
                )?;
                check(
                    "lag_preview_multiple",
                    p.lag_preview_multiple,
                    p.lag_preview_multiple >= 0.0,
                    "≥ 0",
                )?;
                check(
                    "min_preview_m",
                    p.min_preview_m,
                    p.min_preview_m > 0.0,
                    "> 0 m",
                )?;
                Lateral::Preview(PreviewSteering::new(p))
            }
            LateralLaw::SuperTwisting(p) => {
                check(
                    "lambda_per_s",
                    p.lambda_per_s,
                    p.lambda_per_s > 0.0,
                    "> 0 1/s",
                )?;
                Lateral::SuperTwisting(SuperTwisting::new(p))
            }
        };
        match mode {
            SpeedMode::Constant { target_speed_mps } => check(
                "target_speed_mps",
                target_speed_mps,
                target_speed_mps > 0.0,
                "> 0 m/s",
            )?,
            SpeedMode::OperatingProfile {
                desired_speed_mps,
                sight_distance_m,
                ..
            } => {
                check(
                    "desired_speed_mps",
                    desired_speed_mps,
                    desired_speed_mps > 0.0,
                    "> 0 m/s",
                )?;
                check(
                    "sight_distance_m",
                    sight_distance_m,
                    sight_distance_m >= 0.0,
                    "≥ 0 m",
                )?;
            }
        }
        Ok(Self {
            vehicle,
            lateral,
            actuator: SteeringActuator::new(params.actuator),
            speed: SpeedController::new(params.speed_pid, mode),
            last_target_speed_mps: 0.0,
        })
    }

    /// The driver every closed-loop run of roadaudit uses (the audit's limit-speed and
    /// operating-speed runs, `roadaudit simulate`): what it knows of `vehicle`
    /// ([`DriverVehicle::from_vehicle`]) and the default parameters — the normal driver
    /// ([`DriverParams::default`]) at a constant target speed, the class's preview
    /// ([`DriverParams::for_class`]) on an operating-speed profile. Build drivers here so the
    /// audit and a single simulation drive alike. The preview distance is
    /// max(v·T_p, L_min) for every class, long vehicles included
    /// ([`PreviewParams::min_preview_m`] says why it does not grow with the wheelbase).
    pub fn for_vehicle(
        vehicle: &crate::vehicle::Vehicle,
        mode: SpeedMode,
    ) -> Result<Self, DriverError> {
        let params = match mode {
            SpeedMode::OperatingProfile { class, .. } => DriverParams::for_class(class),
            SpeedMode::Constant { .. } => DriverParams::default(),
        };
        Self::new(DriverVehicle::from_vehicle(vehicle), params, mode)
    }

    /// The driver of a tractor-semitrailer: it steers the tractor and knows the
    /// combination ([`DriverVehicle::from_combination`]); parameters as [`Self::for_vehicle`].
    pub fn for_combination(
        combination: &crate::vehicle::Combination,
        mode: SpeedMode,
    ) -> Result<Self, DriverError> {
        let params = match mode {
            SpeedMode::OperatingProfile { class, .. } => DriverParams::for_class(class),
            SpeedMode::Constant { .. } => DriverParams::default(),
        };
        Self::new(DriverVehicle::from_combination(combination), params, mode)
    }

    /// The target speed of the last command, m/s.
    pub fn last_target_speed_mps(&self) -> f64 {
        self.last_target_speed_mps
    }

    /// What the driver knows of its vehicle.
    pub fn vehicle(&self) -> &DriverVehicle {
        &self.vehicle
    }
}

impl Controller for PreviewDriver {
    fn command(&mut self, obs: &Observation, road: &dyn Surface, dt_s: f64) -> Command {
        let road_wheel_rad = match &mut self.lateral {
            Lateral::Preview(p) => p.road_wheel_rad(obs, road, &self.vehicle, dt_s),
            Lateral::SuperTwisting(st) => st.road_wheel_rad(obs, road, &self.vehicle, dt_s),
        };
        let wanted = road_wheel_rad * self.vehicle.steering_ratio;
        let steer = self
            .actuator
            .step(wanted, self.vehicle.max_steer_wheel_rad, dt_s);
        let torque = self
            .speed
            .step(road, obs.station_m, obs.speed_mps, &self.vehicle, dt_s);
        self.last_target_speed_mps = torque.target_speed_mps;
        Command {
            steer_wheel_rad: steer,
            drive_torque_nm: torque.drive_torque_nm,
            brake_torque_nm: torque.brake_torque_nm,
        }
    }
}

impl DriverVehicle {
    /// What a driver of a tractor-semitrailer knows of it: the tractor's steering, wheels,
    /// understeer (its axle loads include the kingpin load) and envelope
    /// ([`Self::from_vehicle`]), with the combination's mass and the cornering stiffness of
    /// all its tires, so that the lateral lag m·v/ΣC of the preview's feed-forward
    /// ([`PreviewSteering`]'s module docs) and the speed controller's inertia are the whole
    /// combination's; the tractor's drag over the combination's mass; the trailer's geometry,
    /// so that the driver centres the swept path of both units on the lane
    /// ([`DriverVehicle::envelope_centring_m`]). The trailer's own lag behind the tractor does
    /// not enter: the driver follows the lane with the tractor.
    pub fn from_combination(combination: &crate::vehicle::Combination) -> Self {
        let tractor = combination.tractor();
        let own = Self::from_vehicle(tractor);
        let mass = combination.mass_kg().max(1.0);
        let c_total: f64 = tractor
            .axle_cornering_stiffness_npr()
            .iter()
            .chain(combination.trailer().axle_cornering_stiffness_npr())
            .sum();
        Self {
            mass_kg: mass,
            drag_per_mass_per_m: own.drag_per_mass_per_m * own.mass_kg / mass,
            trailer_wheelbase_m: combination.trailer_wheelbase_m(),
            kingpin_ahead_of_turn_line_m: combination.kingpin_offset_m(),
            trailer_half_width_m: 0.5 * combination.trailer().width_m(),
            cornering_stiffness_total_npr: if c_total > 0.0 {
                c_total
            } else {
                own.cornering_stiffness_total_npr
            },
            ..own
        }
    }

    /// What a driver knows of `vehicle`: its steering ratio and stop, mass, wheel radius,
    /// drag, and its steady-state steering δ = κ·(l + K_us·v²) (seed 004 understeer) from
    /// the linear single-track model with every axle in place
    /// ([`crate::vehicle::Vehicle::steady_state_steering`]): each axle's cornering
    /// stiffness, its steer angle per unit of the reference axle's (multi-axle Ackermann,
    /// seed 003 eq. 4–7) and its tires' pneumatic trail, so that tandem scrub and the
    /// aligning moments enter l and K_us. What the linear model leaves out (camber with
    /// body roll, load transfer) the driver's learned gain takes up.
    pub fn from_vehicle(vehicle: &crate::vehicle::Vehicle) -> Self {
        let x = vehicle.axle_positions_m();
        let c = vehicle.axle_cornering_stiffness_npr();
        let x_cg = vehicle.cg_from_front_axle_m();
        // Axles on both sides of the CG (each with a positive cornering stiffness, checked
        // when the vehicle was built), or no steady state to speak of.
        let straddles_cg = x.iter().any(|&xi| xi < x_cg) && x.iter().any(|&xi| xi >= x_cg);
        let wheelbase = vehicle.wheelbase_m().max(0.5);
        let (l, k_us) = match vehicle.steady_state_steering() {
            Some(s) if straddles_cg => (s.wheelbase_m.max(0.5), s.understeer_rad_per_mps2),
            _ => (wheelbase, 0.0),
        };
        let aero = vehicle.params().aero;
        let mass = vehicle.mass_kg().max(1.0);
        // The low-speed turning line: the mean of the unsteered axles (the last axle when
        // every axle steers).
        let unsteered: Vec<f64> = x
            .iter()
            .zip(&vehicle.params().axles)
            .filter(|(_, a)| !a.steered)
            .map(|(xi, _)| *xi)
            .collect();
        let x_turn = if unsteered.is_empty() {
            x.last().copied().unwrap_or(0.0)
        } else {
            unsteered.iter().sum::<f64>() / unsteered.len() as f64
        };
        let front_m = x_turn + vehicle.front_overhang_m();
        let length_m = if vehicle.length_m() > 0.0 {
            vehicle.length_m()
        } else {
            front_m
        };
        let c_total: f64 = c.iter().sum();
        Self {
            wheelbase_m: l,
            steering_ratio: vehicle.steering_ratio(),
            understeer_gradient_rad_per_mps2: k_us,
            max_steer_wheel_rad: vehicle.max_steer_wheel_rad(),
            mass_kg: mass,
            wheel_radius_m: vehicle.wheel_radius_m(),
            drag_per_mass_per_m: 0.5
                * aero.air_density_kgpm3
                * aero.drag_coefficient
                * aero.frontal_area_m2
                / mass,
            cornering_stiffness_total_npr: if c_total > 0.0 {
                c_total
            } else {
                DriverVehicle::default().cornering_stiffness_total_npr
            },
            envelope_front_m: front_m,
            envelope_rear_m: front_m - length_m,
            envelope_half_width_m: 0.5 * vehicle.width_m(),
            cg_ahead_of_turn_line_m: x_turn - x_cg,
            ..Self::default()
        }
    }
}
