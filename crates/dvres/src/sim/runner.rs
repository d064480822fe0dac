//! The run loop shared by the full and single-track models.
// Negated comparisons (`!(x > 0.0)`) are deliberate here: they also reject NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use nalgebra::{Quaternion, UnitQuaternion};
use serde::{Deserialize, Serialize};

use super::integrator::{Integrator, IntegratorKind, System};
use super::{
    Command, Controller, ModelKind, Observation, RunSpec, SimError, Telemetry, Termination,
    TireChannels,
};
use crate::road::Surface;
use crate::units::{G_MPS2, TELEMETRY_PERIOD_S};
use crate::vehicle::body::{FullLayout, FullModel, FullWork};
use crate::vehicle::single_track::{SingleTrackModel, SingleTrackWork};
use crate::vehicle::Vehicle;

/// Speed beyond which a state counts as runaway, m/s.
const RUNAWAY_SPEED_MPS: f64 = 150.0;
/// Body angular rate beyond which a state counts as runaway, rad/s.
const RUNAWAY_RATE_RADPS: f64 = 50.0;
/// Depth of the CG below the road surface that counts as runaway, m.
const RUNAWAY_DEPTH_M: f64 = 0.5;

/// Options of a run beyond the [`RunSpec`] contract (defaults are what [`run`] uses).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimOptions {
    /// Integration method. Default RK4.
    pub integrator: IntegratorKind,
    /// |lateral offset| of the CG beyond which the run ends `OffRoad`, m. Default 15.
    pub off_road_limit_m: f64,
    /// |roll| beyond which the run ends `Rollover`, degrees. Default 50 (seed 003).
    pub rollover_roll_deg: f64,
    /// |heading error| beyond which the run ends `Spin`, degrees. Default 90.
    pub spin_heading_deg: f64,
    /// |sideslip β| beyond which the run ends `Spin`, degrees. Default 45.
    pub spin_sideslip_deg: f64,
    /// Forward speed below which the run ends `Stalled` (after 1 s), m/s. Default 0.3.
    pub stall_speed_mps: f64,
    /// Speed above which the step shrinks on a road with an elevation profile, m/s: each
    /// telemetry period uses `step_s / ceil(|v| / this)` so that a wheel travels at most
    /// `step_s × this` per step (0.25 m at the defaults, so the integrator's stages sample
    /// the profile every 0.125 m) — the road profile's short wavelengths (ISO 8608 band up to
    /// 2.83 cycle/m) need it (table in [`crate::sim::integrator`]). A surface without a profile
    /// ([`Surface::profile_spacing_m`] `None`) keeps `step_s` at every speed: its height
    /// changes over tens of metres, and the one fast mode that speed brings, the slip lag of
    /// a lightly loaded tire (eigenvalue v/σ), is held inside RK4's reach by the full model
    /// ([`FullModel::set_step_s`]). Default 25; `f64::INFINITY` disables.
    /// Halving `step_s` halves every step, so the convergence check stays meaningful.
    pub step_reference_speed_mps: f64,
    /// Full model: apply the tires' aligning moments Mz to the body. Default true; false
    /// skips the Magic Formula's Mz equations (faster screening).
    pub aligning_moment: bool,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            integrator: IntegratorKind::Rk4,
            off_road_limit_m: 15.0,
            rollover_roll_deg: 50.0,
            spin_heading_deg: 90.0,
            spin_sideslip_deg: 45.0,
            stall_speed_mps: 0.3,
            aligning_moment: true,
            step_reference_speed_mps: 25.0,
        }
    }
}

/// What the loop needs of a model at a telemetry instant.
struct Kin {
    x_m: f64,
    y_m: f64,
    z_m: f64,
    yaw_rad: f64,
    roll_rad: f64,
    pitch_rad: f64,
    vx: f64,
    vy: f64,
    yaw_rate: f64,
    ax: f64,
    ay: f64,
}

trait Plant: System {
    /// Holds new controls; `work` holds the evaluation at this instant (for slow updates).
    fn set_controls(&mut self, cmd: &Command, speed_mps: f64, work: &Self::Work);
    fn kin(&self, state: &[f64], work: &Self::Work) -> Kin;
    /// Appends this row's LTR and tire channels.
    fn push_tires(&self, work: &Self::Work, kin: &Kin, tel: &mut Telemetry);
    fn channels(&self) -> (usize, Vec<TireChannels>);
    /// The integrator step about to be used, s (the full model floors its slip lags by it).
    fn set_step_s(&mut self, _step_s: f64) {}
}

impl Plant for FullModel<'_> {
    fn set_controls(&mut self, cmd: &Command, speed_mps: f64, work: &FullWork) {
        FullModel::set_controls(
            self,
            cmd.steer_wheel_rad,
            cmd.drive_torque_nm,
            cmd.brake_torque_nm,
            speed_mps,
        );
        self.update_relaxation(work);
    }
    fn set_step_s(&mut self, step_s: f64) {
        FullModel::set_step_s(self, step_s);
    }
    fn kin(&self, x: &[f64], w: &FullWork) -> Kin {
        let uq = UnitQuaternion::new_normalize(Quaternion::new(x[6], x[3], x[4], x[5]));
        let (roll, pitch, yaw) = uq.euler_angles();
        Kin {
            x_m: x[0],
            y_m: x[1],
            z_m: x[2],
            yaw_rad: yaw,
            roll_rad: roll,
            pitch_rad: pitch,
            vx: x[FullLayout::VEL],
            vy: x[FullLayout::VEL + 1],
            // Yaw rate about the world vertical, body rates rotated.
            yaw_rate: (uq * nalgebra::Vector3::new(x[10], x[11], x[12])).z,
            ax: w.accel_road.0,
            ay: w.accel_road.1,
        }
    }
    fn push_tires(&self, w: &FullWork, _kin: &Kin, tel: &mut Telemetry) {
        let v = self.vehicle();
        let (mut l_all, mut r_all) = (0.0, 0.0);
        let mut per_axle = [(0.0_f64, 0.0_f64); 16];
        for (k, t) in w.tires.iter().enumerate() {
            let slot = v.tire_slot(k);
            let (axle, left) = (slot.0, slot.1);
            if left {
                l_all += t.fz_n;
                if axle < 16 {
                    per_axle[axle].0 += t.fz_n;
                }
            } else {
                r_all += t.fz_n;
                if axle < 16 {
                    per_axle[axle].1 += t.fz_n;
                }
            }
            let ch = &mut tel.tires[k];
            ch.fz_n.push(t.fz_n);
            ch.fy_n.push(t.fy_n);
            ch.fx_n.push(t.fx_n);
            ch.alpha_deg.push(t.alpha_rad.to_degrees());
            ch.kappa.push(t.kappa);
            let cap = t.friction * t.fz_n;
            ch.util.push(if cap > 0.0 {
                t.fx_n.hypot(t.fy_n) / cap
            } else {
                0.0
            });
            ch.friction.push(t.friction);
        }
        tel.ltr.push(ltr(l_all, r_all));
        for (a, col) in tel.ltr_axle.iter_mut().enumerate() {
            let (l, r) = per_axle.get(a).copied().unwrap_or((0.0, 0.0));
            col.push(ltr(l, r));
        }
    }
    fn channels(&self) -> (usize, Vec<TireChannels>) {
        let v = self.vehicle();
        let tires = (0..v.tire_labels().len())
            .map(|k| {
                let (axle, left, label) = v.tire_slot(k);
                TireChannels {
                    label: label.to_string(),
                    axle: axle + 1,
                    left,
                    ..TireChannels::default()
                }
            })
            .collect();
        (v.axle_count(), tires)
    }
}

impl Plant for SingleTrackModel<'_> {
    fn set_controls(&mut self, cmd: &Command, speed_mps: f64, _work: &SingleTrackWork) {
        SingleTrackModel::set_controls(
            self,
            cmd.steer_wheel_rad,
            cmd.drive_torque_nm,
            cmd.brake_torque_nm,
            speed_mps,
        );
    }
    fn kin(&self, x: &[f64], w: &SingleTrackWork) -> Kin {
        Kin {
            x_m: x[0],
            y_m: x[1],
            z_m: f64::NAN,
            yaw_rad: x[2],
            roll_rad: 0.0,
            pitch_rad: 0.0,
            vx: x[3],
            vy: x[4],
            yaw_rate: x[5],
            ax: w.accel_body.x,
            ay: w.accel_body.y,
        }
    }
    fn push_tires(&self, w: &SingleTrackWork, kin: &Kin, tel: &mut Telemetry) {
        let v = self.vehicle();
        // Rigid-vehicle LTR estimate 2·h·a_y/(T·g) (no roll DOF in this model).
        let h = v.cg_height_m();
        let mut t_mean = 0.0;
        for (a, o) in w.axles.iter().enumerate() {
            let track = v.track_m(a);
            t_mean += track / w.axles.len() as f64;
            tel.ltr_axle[a].push((2.0 * h * kin.ay / (track * G_MPS2)).clamp(-1.0, 1.0));
            let ch = &mut tel.tires[a];
            ch.fz_n.push(o.fz_n);
            ch.fy_n.push(o.fy_n);
            ch.fx_n.push(o.fx_n);
            ch.alpha_deg.push(o.alpha_rad.to_degrees());
            ch.kappa.push(0.0);
            let cap = o.friction * o.fz_n;
            ch.util.push(if cap > 0.0 {
                o.fx_n.hypot(o.fy_n) / cap
            } else {
                0.0
            });
            ch.friction.push(o.friction);
        }
        tel.ltr
            .push((2.0 * h * kin.ay / (t_mean * G_MPS2)).clamp(-1.0, 1.0));
    }
    fn channels(&self) -> (usize, Vec<TireChannels>) {
        let n = self.vehicle().axle_count();
        (
            n,
            (0..n)
                .map(|a| TireChannels {
                    label: format!("{}", a + 1),
                    axle: a + 1,
                    left: false,
                    ..TireChannels::default()
                })
                .collect(),
        )
    }
}

/// (ΣFz_R − ΣFz_L)/(ΣFz_R + ΣFz_L), seed 003 eq. 17; 0 when nothing touches the ground.
fn ltr(left_n: f64, right_n: f64) -> f64 {
    let s = left_n + right_n;
    if s > 0.0 {
        (right_n - left_n) / s
    } else {
        0.0
    }
}

fn wrap_pi(a: f64) -> f64 {
    let mut x = (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    if x < -std::f64::consts::PI {
        x += std::f64::consts::TAU;
    }
    x
}

/// One closed-loop run with the default [`SimOptions`] (ARCHITECTURE `sim::run`).
pub fn run(
    vehicle: &Vehicle,
    road: &dyn Surface,
    controller: &mut dyn Controller,
    spec: &RunSpec,
) -> Result<Telemetry, SimError> {
    run_with(vehicle, road, controller, spec, &SimOptions::default())
}

/// One closed-loop run with explicit options (integrator, termination thresholds).
pub fn run_with(
    vehicle: &Vehicle,
    road: &dyn Surface,
    controller: &mut dyn Controller,
    spec: &RunSpec,
    opts: &SimOptions,
) -> Result<Telemetry, SimError> {
    let period = TELEMETRY_PERIOD_S;
    if !(spec.step_s > 0.0 && spec.step_s <= period) {
        return Err(SimError::InvalidSpec(format!(
            "step_s = {} must lie in (0, 0.01] s",
            spec.step_s
        )));
    }
    let n_sub = (period / spec.step_s).round() as usize;
    if ((n_sub as f64) * spec.step_s - period).abs() > 1e-9 {
        return Err(SimError::InvalidSpec(format!(
            "step_s = {} must divide T = 0.01 s",
            spec.step_s
        )));
    }
    let start = spec.start_station_m.max(road.start_station_m());
    let end = spec.end_station_m.min(road.end_station_m());
    if !(end > start) {
        return Err(SimError::InvalidSpec(format!(
            "end station {end} m must lie beyond the start station {start} m"
        )));
    }
    let speed_ok = spec.initial_speed_mps.is_finite() && spec.initial_speed_mps >= 0.0;
    let time_ok = spec.max_time_s > 0.0;
    if !speed_ok || !spec.initial_lateral_offset_m.is_finite() || !time_ok {
        return Err(SimError::InvalidSpec(
            "initial speed ≥ 0, finite offset and max_time_s > 0 required".into(),
        ));
    }
    match spec.model {
        ModelKind::Full => {
            let mut model = FullModel::new(vehicle, road);
            model.set_aligning_moment(opts.aligning_moment);
            let state =
                model.initial_state(start, spec.initial_lateral_offset_m, spec.initial_speed_mps);
            let work = FullWork::new(vehicle, start);
            drive(
                &mut model,
                state,
                work,
                road,
                controller,
                spec,
                opts,
                n_sub,
                start,
                end,
                vehicle.mass_kg(),
            )
        }
        ModelKind::SingleTrack => {
            let mut model = SingleTrackModel::new(vehicle, road);
            let state =
                model.initial_state(start, spec.initial_lateral_offset_m, spec.initial_speed_mps);
            let work = SingleTrackWork::new(vehicle, start);
            drive(
                &mut model,
                state,
                work,
                road,
                controller,
                spec,
                opts,
                n_sub,
                start,
                end,
                vehicle.mass_kg(),
            )
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn drive<P: Plant>(
    model: &mut P,
    mut state: Vec<f64>,
    mut work: P::Work,
    road: &dyn Surface,
    controller: &mut dyn Controller,
    spec: &RunSpec,
    opts: &SimOptions,
    n_sub: usize,
    start: f64,
    end: f64,
    mass_kg: f64,
) -> Result<Telemetry, SimError> {
    let period = TELEMETRY_PERIOD_S;
    let dt = spec.step_s;
    let mut integ = Integrator::new(opts.integrator, state.len());
    let mut scratch = vec![0.0; state.len()];
    let (n_axles, tires) = model.channels();
    // Reserve for the expected duration (distance / speed, capped by max time).
    let expected_s = if spec.initial_speed_mps > 1.0 {
        ((end - start) / spec.initial_speed_mps * 1.2).min(spec.max_time_s)
    } else {
        spec.max_time_s.min(60.0)
    };
    let rows = ((expected_s / period) as usize + 2).min(200_000);
    let mut tel = Telemetry {
        ltr_axle: vec![Vec::with_capacity(rows); n_axles],
        tires: tires
            .into_iter()
            .map(|mut c| {
                c.fz_n.reserve(rows);
                c.fy_n.reserve(rows);
                c.fx_n.reserve(rows);
                c.alpha_deg.reserve(rows);
                c.kappa.reserve(rows);
                c.util.reserve(rows);
                c.friction.reserve(rows);
                c
            })
            .collect(),
        mass_kg,
        ..Telemetry::default()
    };
    for col in [
        &mut tel.t_s,
        &mut tel.station_m,
        &mut tel.x_m,
        &mut tel.y_m,
        &mut tel.speed_mps,
        &mut tel.lateral_offset_m,
        &mut tel.ay_mps2,
        &mut tel.yaw_rate_radps,
        &mut tel.sideslip_deg,
        &mut tel.roll_deg,
        &mut tel.pitch_deg,
        &mut tel.steer_wheel_deg,
        &mut tel.ltr,
    ] {
        col.reserve(rows);
    }
    let profiled = road.profile_spacing_m().is_some();
    let mut hint = start;
    let mut cmd = Command::default();
    let mut row: u64 = 0;
    // The first observation needs the model's outputs at the initial state. Afterwards each
    // row's outputs come from the first stage of its own step (`Integrator::begin`, at the
    // exact state with the row's command held), and the driver observes the accelerations of
    // the previous step's last stage (its state is the new one to O(h²)): four model
    // evaluations per RK4 step, none extra for telemetry.
    model.derivatives(0.0, &state, &mut scratch, &mut work);
    loop {
        let t = row as f64 * period;
        if let Some(i) = state.iter().position(|v| !v.is_finite()) {
            return Err(SimError::Diverged {
                t_s: t,
                what: format!("state component {i} is {}", state[i]),
            });
        }
        let k = model.kin(&state, &work);
        let speed = k.vx.hypot(k.vy);
        if speed > RUNAWAY_SPEED_MPS {
            return Err(SimError::Diverged {
                t_s: t,
                what: format!("speed {speed:.1} m/s exceeds {RUNAWAY_SPEED_MPS} m/s"),
            });
        }
        let sp = road.surface_at(k.x_m, k.y_m, hint);
        hint = sp.station_m;
        if k.z_m.is_finite() && k.z_m < sp.height_m - RUNAWAY_DEPTH_M {
            return Err(SimError::Diverged {
                t_s: t,
                what: format!(
                    "body CG {:.2} m below the road surface",
                    sp.height_m - k.z_m
                ),
            });
        }
        if !k.yaw_rate.is_finite() || k.yaw_rate.abs() > RUNAWAY_RATE_RADPS || !k.ay.is_finite() {
            return Err(SimError::Diverged {
                t_s: t,
                what: format!("yaw rate {:.2} rad/s, a_y {:.2} m/s²", k.yaw_rate, k.ay),
            });
        }
        let cl = road.centerline(sp.station_m);
        let heading_err = wrap_pi(k.yaw_rad - cl.heading_rad);
        let beta = if k.vx.abs() > 0.5 {
            k.vy.atan2(k.vx.abs())
        } else {
            0.0
        };

        let termination = if sp.station_m >= end {
            Some(Termination::EndReached)
        } else if k.roll_rad.abs().to_degrees() > opts.rollover_roll_deg {
            Some(Termination::Rollover)
        } else if heading_err.abs().to_degrees() > opts.spin_heading_deg
            || (k.vx.abs() > 1.0 && beta.abs().to_degrees() > opts.spin_sideslip_deg)
        {
            Some(Termination::Spin)
        } else if sp.lateral_offset_m.abs() > opts.off_road_limit_m {
            Some(Termination::OffRoad)
        } else if t >= spec.max_time_s {
            Some(Termination::Timeout)
        } else if t >= 1.0 && k.vx < opts.stall_speed_mps {
            Some(Termination::Stalled)
        } else {
            None
        };
        // On the last row the command is held: its outputs are those of the state reached.
        if termination.is_none() {
            let obs = Observation {
                t_s: t,
                station_m: sp.station_m,
                lateral_offset_m: sp.lateral_offset_m,
                heading_error_rad: heading_err,
                speed_mps: k.vx,
                lateral_velocity_mps: k.vy,
                yaw_rate_radps: k.yaw_rate,
                ay_mps2: k.ay,
                ax_mps2: k.ax,
                x_m: k.x_m,
                y_m: k.y_m,
                yaw_rad: k.yaw_rad,
                steer_wheel_rad: cmd.steer_wheel_rad,
            };
            cmd = controller.command(&obs, road, period);
            if !(cmd.steer_wheel_rad.is_finite()
                && cmd.drive_torque_nm.is_finite()
                && cmd.brake_torque_nm.is_finite())
            {
                return Err(SimError::Diverged {
                    t_s: t,
                    what: format!("controller command is not finite: {cmd:?}"),
                });
            }
            model.set_controls(&cmd, k.vx, &work);
        }
        // Speed-dependent subdivision on a profiled road (`SimOptions::step_reference_speed_mps`).
        let split = if profiled
            && opts.step_reference_speed_mps.is_finite()
            && opts.step_reference_speed_mps > 0.0
        {
            ((speed / opts.step_reference_speed_mps).ceil() as usize).clamp(1, 8)
        } else {
            1
        };
        let h = dt / split as f64;
        model.set_step_s(h);
        // The row's outputs: the first stage of its step, at this state and command.
        integ.begin(&*model, t, &state, &mut work);
        let out = model.kin(&state, &work);
        if !out.ay.is_finite() {
            return Err(SimError::Diverged {
                t_s: t,
                what: format!("a_y {:.2} m/s² with the new command", out.ay),
            });
        }
        tel.t_s.push(t);
        tel.station_m.push(sp.station_m);
        tel.x_m.push(k.x_m);
        tel.y_m.push(k.y_m);
        tel.speed_mps.push(k.vx);
        tel.lateral_offset_m.push(sp.lateral_offset_m);
        tel.ay_mps2.push(out.ay);
        tel.yaw_rate_radps.push(k.yaw_rate);
        tel.sideslip_deg.push(beta.to_degrees());
        tel.roll_deg.push(k.roll_rad.to_degrees());
        tel.pitch_deg.push(k.pitch_rad.to_degrees());
        tel.steer_wheel_deg.push(cmd.steer_wheel_rad.to_degrees());
        model.push_tires(&work, &out, &mut tel);
        if let Some(term) = termination {
            tel.termination = term;
            return Ok(tel);
        }
        integ.finish(&*model, t, h, &mut state, &mut work);
        for j in 1..n_sub * split {
            integ.step(&*model, t + j as f64 * h, h, &mut state, &mut work);
        }
        row += 1;
    }
}
