//! Open-loop manoeuvres: a steering-wheel-angle signal of time and a speed input, as a
//! [`Controller`]. Serde (de)serialisable so the CLI can take the spec as JSON:
//!
//! ```json
//! { "steer_wheel_deg": { "kind": "ramp", "start_s": 1.0, "start_value": 0.0, "rate_per_s": 20.0, "end_value": 90.0 },
//!   "speed": { "mode": "target", "signal": { "kind": "constant", "value": 13.9 } } }
//! ```
//!
//! Signals: `constant`, `ramp` (from `start_value` at `start_s` at `rate_per_s` until
//! `end_value`), `step` (`before` until `time_s`, then `after`), `sine` (`offset + amplitude·
//! sin(2π·f·(t − start_s))` after `start_s`), `series` (`[[t, value], …]`, linear
//! interpolation, held beyond both ends).
//!
//! Speed: `hold` keeps the speed of the first observation, `target` follows a speed signal
//! (m/s), both through a PI with the target's rate as feed-forward, on the longitudinal
//! acceleration turned into drive or brake torque
//! (`τ = (m·(v̇_ref + k_p·e + k_i·∫e) + ½ρCdA·v² + f_r·m·g)·R0`), and `coast` applies no torque.

use serde::{Deserialize, Serialize};

use super::{Command, Controller, Observation};
use crate::road::Surface;
use crate::units::G_MPS2;
use crate::vehicle::Vehicle;

/// A scalar signal of time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Signal {
    /// Constant value.
    Constant {
        /// The value.
        value: f64,
    },
    /// `start_value` until `start_s`, then changing at `rate_per_s` up to `end_value`.
    Ramp {
        /// Start time, s.
        start_s: f64,
        /// Value before and at the start.
        start_value: f64,
        /// Rate, units per second (sign sets the direction).
        rate_per_s: f64,
        /// Final value, held once reached.
        end_value: f64,
    },
    /// `before` until `time_s`, then `after`.
    Step {
        /// Step time, s.
        time_s: f64,
        /// Value before the step.
        before: f64,
        /// Value after the step.
        after: f64,
    },
    /// `offset` until `start_s`, then `offset + amplitude·sin(2π·frequency_hz·(t − start_s))`.
    Sine {
        /// Mean value.
        offset: f64,
        /// Amplitude.
        amplitude: f64,
        /// Frequency, Hz.
        frequency_hz: f64,
        /// Start time, s.
        start_s: f64,
    },
    /// Time series `[[t_s, value], …]` with increasing times, linearly interpolated.
    Series {
        /// The points.
        points: Vec<[f64; 2]>,
    },
}

impl Signal {
    /// The value at time `t_s`.
    pub fn value(&self, t_s: f64) -> f64 {
        match self {
            Signal::Constant { value } => *value,
            Signal::Ramp {
                start_s,
                start_value,
                rate_per_s,
                end_value,
            } => {
                if t_s <= *start_s {
                    return *start_value;
                }
                let v = start_value + rate_per_s * (t_s - start_s);
                if *rate_per_s >= 0.0 {
                    v.min(*end_value)
                } else {
                    v.max(*end_value)
                }
            }
            Signal::Step {
                time_s,
                before,
                after,
            } => {
                if t_s < *time_s {
                    *before
                } else {
                    *after
                }
            }
            Signal::Sine {
                offset,
                amplitude,
                frequency_hz,
                start_s,
            } => {
                if t_s < *start_s {
                    *offset
                } else {
                    offset
                        + amplitude * (std::f64::consts::TAU * frequency_hz * (t_s - start_s)).sin()
                }
            }
            Signal::Series { points } => {
                let Some(first) = points.first() else {
                    return 0.0;
                };
                if t_s <= first[0] {
                    return first[1];
                }
                for w in points.windows(2) {
                    let (a, b) = (w[0], w[1]);
                    if t_s <= b[0] {
                        let span = b[0] - a[0];
                        return if span > 0.0 {
                            a[1] + (b[1] - a[1]) * (t_s - a[0]) / span
                        } else {
                            b[1]
                        };
                    }
                }
                points[points.len() - 1][1]
            }
        }
    }

    /// Checks finiteness and, for a series, increasing times.
    pub fn validate(&self) -> Result<(), String> {
        let finite = |xs: &[f64]| xs.iter().all(|x| x.is_finite());
        let ok = match self {
            Signal::Constant { value } => finite(&[*value]),
            Signal::Ramp {
                start_s,
                start_value,
                rate_per_s,
                end_value,
            } => finite(&[*start_s, *start_value, *rate_per_s, *end_value]),
            Signal::Step {
                time_s,
                before,
                after,
            } => finite(&[*time_s, *before, *after]),
            Signal::Sine {
                offset,
                amplitude,
                frequency_hz,
                start_s,
            } => finite(&[*offset, *amplitude, *frequency_hz, *start_s]),
            Signal::Series { points } => {
                !points.is_empty()
                    && points.iter().all(|p| finite(p))
                    && points.windows(2).all(|w| w[1][0] >= w[0][0])
            }
        };
        if ok {
            Ok(())
        } else {
            Err("signal values must be finite; series times non-decreasing and non-empty".into())
        }
    }
}

/// Longitudinal input of an open-loop manoeuvre.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "snake_case", deny_unknown_fields)]
pub enum SpeedInput {
    /// Keep the speed of the first observation (PI). Default.
    #[default]
    Hold,
    /// Follow a target speed signal, m/s (PI).
    Target {
        /// Target speed over time, m/s.
        signal: Signal,
    },
    /// No drive or brake torque.
    Coast,
}

/// An open-loop manoeuvre: steering-wheel angle and speed over time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OpenLoopSpec {
    /// Steering-wheel angle over time, degrees, positive left. Required.
    pub steer_wheel_deg: Signal,
    /// Speed input. Default `hold`.
    #[serde(default)]
    pub speed: SpeedInput,
    /// Proportional gain of the speed PI, (m/s²)/(m/s). Default 1.0.
    #[serde(default = "default_kp")]
    pub kp_per_s: f64,
    /// Integral gain of the speed PI, (m/s²)/m. Default 0.3.
    #[serde(default = "default_ki")]
    pub ki_per_s2: f64,
}

fn default_kp() -> f64 {
    1.0
}
fn default_ki() -> f64 {
    0.3
}

/// The open-loop controller built from a spec for one vehicle.
#[derive(Debug, Clone)]
pub struct OpenLoop {
    spec: OpenLoopSpec,
    mass_kg: f64,
    radius_m: f64,
    drag_half_rho_cda: f64,
    rolling: f64,
    hold_speed_mps: Option<f64>,
    integral: f64,
}

impl OpenLoop {
    /// The controller for `vehicle`. Errors when a signal is not finite.
    pub fn new(spec: OpenLoopSpec, vehicle: &Vehicle) -> Result<Self, String> {
        spec.steer_wheel_deg.validate()?;
        if let SpeedInput::Target { signal } = &spec.speed {
            signal.validate()?;
        }
        if !(spec.kp_per_s.is_finite()
            && spec.ki_per_s2.is_finite()
            && spec.kp_per_s >= 0.0
            && spec.ki_per_s2 >= 0.0)
        {
            return Err("speed PI gains must be finite and ≥ 0".into());
        }
        Ok(OpenLoop {
            spec,
            mass_kg: vehicle.mass_kg(),
            radius_m: vehicle.wheel_radius_m(),
            drag_half_rho_cda: vehicle.drag_half_rho_cda,
            rolling: vehicle.rolling_resistance,
            hold_speed_mps: None,
            integral: 0.0,
        })
    }

    /// Constant steering-wheel angle (degrees) at the initial speed: the steady-cornering rig.
    pub fn constant(steer_wheel_deg: f64, vehicle: &Vehicle) -> Self {
        OpenLoop {
            spec: OpenLoopSpec {
                steer_wheel_deg: Signal::Constant {
                    value: steer_wheel_deg,
                },
                speed: SpeedInput::Hold,
                kp_per_s: default_kp(),
                ki_per_s2: default_ki(),
            },
            mass_kg: vehicle.mass_kg(),
            radius_m: vehicle.wheel_radius_m(),
            drag_half_rho_cda: vehicle.drag_half_rho_cda,
            rolling: vehicle.rolling_resistance,
            hold_speed_mps: None,
            integral: 0.0,
        }
    }
}

impl Controller for OpenLoop {
    fn command(&mut self, obs: &Observation, _road: &dyn Surface, dt_s: f64) -> Command {
        let steer = self.spec.steer_wheel_deg.value(obs.t_s).to_radians();
        // Target speed and its rate (feed-forward, so a ramp is not followed with a lag the
        // integral would then overshoot).
        let target = match &self.spec.speed {
            SpeedInput::Coast => None,
            SpeedInput::Hold => Some((*self.hold_speed_mps.get_or_insert(obs.speed_mps), 0.0)),
            SpeedInput::Target { signal } => {
                let v0 = signal.value(obs.t_s);
                Some((v0, (signal.value(obs.t_s + dt_s) - v0) / dt_s.max(1e-6)))
            }
        };
        let (drive, brake) = match target {
            None => (0.0, 0.0),
            Some((v_ref, a_ref)) => {
                let e = v_ref - obs.speed_mps;
                self.integral = (self.integral + e * dt_s).clamp(-20.0, 20.0);
                let a_cmd = a_ref + self.spec.kp_per_s * e + self.spec.ki_per_s2 * self.integral;
                let v = obs.speed_mps;
                let f = self.mass_kg * a_cmd
                    + self.drag_half_rho_cda * v * v.abs()
                    + self.rolling * self.mass_kg * G_MPS2;
                let tau = f * self.radius_m;
                if tau >= 0.0 {
                    (tau, 0.0)
                } else {
                    (0.0, -tau)
                }
            }
        };
        Command {
            steer_wheel_rad: steer,
            drive_torque_nm: drive,
            brake_torque_nm: brake,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOL: f64 = 1e-12;

    #[test]
    fn signals_take_their_closed_form_values() {
        let ramp = Signal::Ramp {
            start_s: 1.0,
            start_value: 0.0,
            rate_per_s: 10.0,
            end_value: 25.0,
        };
        assert!((ramp.value(0.5) - 0.0).abs() < TOL);
        assert!((ramp.value(2.0) - 10.0).abs() < TOL);
        assert!((ramp.value(10.0) - 25.0).abs() < TOL);
        let sine = Signal::Sine {
            offset: 1.0,
            amplitude: 2.0,
            frequency_hz: 0.25,
            start_s: 0.0,
        };
        assert!((sine.value(1.0) - 3.0).abs() < TOL);
        let series = Signal::Series {
            points: vec![[0.0, 0.0], [1.0, 10.0], [3.0, 30.0]],
        };
        assert!((series.value(2.0) - 20.0).abs() < TOL);
        assert!((series.value(5.0) - 30.0).abs() < TOL);
        let step = Signal::Step {
            time_s: 1.0,
            before: -1.0,
            after: 4.0,
        };
        assert!((step.value(0.99) + 1.0).abs() < TOL && (step.value(1.0) - 4.0).abs() < TOL);
    }

    #[test]
    fn a_spec_round_trips_through_json() {
        let text = r#"{"steer_wheel_deg":{"kind":"series","points":[[0,0],[2,45]]},"speed":{"mode":"target","signal":{"kind":"constant","value":13.9}}}"#;
        let spec: OpenLoopSpec = serde_json::from_str(text).expect("valid spec");
        assert_eq!(spec.kp_per_s, 1.0);
        let back: OpenLoopSpec =
            serde_json::from_str(&serde_json::to_string(&spec).expect("ser")).expect("de");
        assert_eq!(back, spec);
    }
}
