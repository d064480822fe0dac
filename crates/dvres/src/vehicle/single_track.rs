//! The single-track (bicycle) model of seed 001 §3, generalised to N axles.
//!
//! States `[x, y, ψ, v_x, v_y, r]` (world position of the CG, yaw, body-frame velocity, yaw
//! rate). Each axle i is one "tire" at `xᵢ` ahead of the CG with the mean road-wheel angle
//! δᵢ of its wheels (seed 003 eq. 4–7 averaged; a car's front axle gets δ_sw/ratio):
//!
//! - seed 001 eq. 1: `m·(v̇_y + r·v_x) = Σ Fᵢ·cos δᵢ` (+ the in-plane weight on a bank),
//! - seed 001 eq. 2: `J_z·ṙ = Σ xᵢ·Fᵢ·cos δᵢ`,
//! - seed 001 eq. 4 with this crate's sign convention: `αᵢ = δᵢ − atan((v_y + r·xᵢ)/v_x)`, so
//!   `Fᵢ = +Cᵢ·αᵢ` (eq. 3) for the linear tire, and for the brush tire (eq. 5)
//!   `Fᵢ = Cᵢ·tan αᵢ·f(λ)`, `λ = μ·Fzᵢ/(2·Cᵢ·|tan αᵢ|)`, `f = λ(2−λ)` for λ ≤ 1, else 1.
//! - longitudinal: `m·(v̇_x − r·v_y) = (T_drive − T_brake)/R0 − f_r·m·g − ½ρCdA·v_x² − Σ Fᵢ sin δᵢ`.
//!
//! Axle loads are the static ones (no load transfer, as seed 001 states). Cᵢ is per axle
//! (all its tires): from `single_track.axle_cornering_stiffness_npr` or the tire model's Cα at
//! the static load times the axle's tire count. The yaw inertia is `single_track.yaw_inertia_kgm2`
//! (default the sprung Izz).

use nalgebra::Vector3;

use super::params::AxleTireKind;
use super::plant::{Kinematics, Plant, TireChannel, TireSample};
use super::{Vehicle, MAX_AXLES};
use crate::ode::System;
use crate::road::Surface;
use crate::units::G_MPS2;

/// Speed below which slip angles are computed with this floor, m/s.
const V_LOW_MPS: f64 = 0.5;

/// Seed 001 eq. 5 (brush tire), with this crate's sign convention (`F` has the sign of α).
pub fn brush_axle_force_n(cornering_stiffness_npr: f64, alpha_rad: f64, fz_n: f64, mu: f64) -> f64 {
    let t = alpha_rad.clamp(-1.5, 1.5).tan();
    if t == 0.0 || fz_n <= 0.0 || mu <= 0.0 {
        return 0.0;
    }
    let lambda = mu * fz_n / (2.0 * cornering_stiffness_npr * t.abs());
    let f = if lambda <= 1.0 {
        lambda * (2.0 - lambda)
    } else {
        1.0
    };
    cornering_stiffness_npr * t * f
}

/// Steady-state steering of the linear single-track model with every axle in place: the
/// reference axle's road-wheel angle δ = κ·(l + K_us·v²) that holds path curvature κ at
/// speed v ([`Vehicle::steady_state_steering`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyStateSteering {
    /// Effective wheelbase l, m: δ/κ at walking speed. The geometric wheelbase for two axles;
    /// longer with a tandem, whose axles scrub against each other.
    pub wheelbase_m: f64,
    /// Understeer gradient K_us, rad of road-wheel angle per m/s² of lateral acceleration
    /// (positive: understeer).
    pub understeer_rad_per_mps2: f64,
}

/// Slip angle at which the tires' pneumatic trail is taken (central difference), rad.
const TRAIL_SLIP_RAD: f64 = 1e-3;
/// Reference axle's road-wheel angle at which the axles' steer ratios are taken, rad: small
/// enough that the Ackermann geometry's second-order terms vanish in f64.
const STEER_PROBE_RAD: f64 = 1e-6;

impl Vehicle {
    /// The linear steady state of the N-axle single-track model (seed 001 §3): axle i at dᵢ
    /// ahead of the CG with cornering stiffness Cᵢ ([`Vehicle::axle_cornering_stiffness_npr`]),
    /// road-wheel angle sᵢ·δ (sᵢ its mean steer per unit of the reference axle's, seed 003
    /// eq. 4–7) and its tires' pneumatic trail tᵢ = −∂Mz/∂α / ∂Fy/∂α at α = 0 and the static
    /// load (0 for tire models without an aligning moment). With αᵢ = sᵢ·δ − β − dᵢ·κ, the
    /// lateral balance Σ Cᵢαᵢ = m·v²·κ and the yaw balance Σ Cᵢ(dᵢ − tᵢ)αᵢ = 0 (the aligning
    /// moments −tᵢ·Fᵢ included) give δ = κ·(l + K_us·v²) with, for eᵢ = dᵢ − tᵢ,
    ///
    /// `l = (ΣCd·ΣCe − ΣC·ΣCed) / (ΣCs·ΣCe − ΣC·ΣCes)`, `K_us = m·ΣCe / (ΣCs·ΣCe − ΣC·ΣCes)`.
    ///
    /// For two axles without trail this is l = a + b and K_us = m/l·(b/C_f − a/C_r) (seed 004).
    /// `None` when no axle steers or the result is not a positive wheelbase.
    pub fn steady_state_steering(&self) -> Option<SteadyStateSteering> {
        let n = self.axles.len().min(MAX_AXLES);
        let mut steer = [0.0_f64; MAX_AXLES];
        self.axle_steer_angles(
            STEER_PROBE_RAD * self.params.steering.ratio,
            &mut steer[..n],
        );
        let x_cg = self.params.cg_from_front_axle_m;
        let (mut s0, mut s1, mut e0, mut e1, mut d0, mut d1) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for (i, axle) in self.axles.iter().enumerate().take(n) {
            let c = self.st_stiffness_npr[i];
            let d = x_cg - axle.x_from_front_m;
            let e =
                d - self.pneumatic_trail_m(axle.static_load_n / (2 * axle.tires_per_side) as f64);
            let si = steer[i] / STEER_PROBE_RAD;
            s0 += c;
            s1 += c * d;
            e0 += c * e;
            e1 += c * e * d;
            d0 += c * si;
            d1 += c * e * si;
        }
        let den = d0 * e0 - s0 * d1;
        let wheelbase_m = (s1 * e0 - s0 * e1) / den;
        let understeer_rad_per_mps2 = self.mass_kg * e0 / den;
        (wheelbase_m.is_finite() && wheelbase_m > 0.0 && understeer_rad_per_mps2.is_finite())
            .then_some(SteadyStateSteering {
                wheelbase_m,
                understeer_rad_per_mps2,
            })
    }

    /// Pneumatic trail −∂Mz/∂α / ∂Fy/∂α of one tire at α = 0, κ = 0, no camber, load `fz_n`
    /// and 20 m/s (above the Magic Formula's low-speed fade), m; 0 when the tire model gives
    /// no aligning moment or no side force.
    fn pneumatic_trail_m(&self, fz_n: f64) -> f64 {
        let at = |alpha: f64| {
            self.tire.forces(&crate::tire::TireInput {
                fz_n,
                slip_angle_rad: alpha,
                slip_ratio: 0.0,
                camber_rad: 0.0,
                road_friction: 1.0,
                speed_mps: 20.0,
            })
        };
        let (plus, minus) = (at(TRAIL_SLIP_RAD), at(-TRAIL_SLIP_RAD));
        let dfy = plus.fy_n - minus.fy_n;
        let trail = -(plus.mz_nm - minus.mz_nm) / dfy;
        if dfy.abs() > 0.0 && trail.is_finite() {
            trail
        } else {
            0.0
        }
    }
}

/// Per-axle outputs of the latest evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxleOutput {
    /// Axle normal load, N.
    pub fz_n: f64,
    /// Axle lateral force (wheel frame), N.
    pub fy_n: f64,
    /// Axle longitudinal force, N.
    pub fx_n: f64,
    /// Slip angle, rad.
    pub alpha_rad: f64,
    /// Friction used.
    pub friction: f64,
}

/// Workspace of the single-track model.
#[derive(Debug, Clone)]
pub struct SingleTrackWork {
    /// Per-axle outputs.
    pub axles: Vec<AxleOutput>,
    /// Body-frame non-gravity acceleration (accelerometer), m/s².
    pub accel_body: Vector3<f64>,
    /// Road station hint.
    pub station_m: f64,
}

impl SingleTrackWork {
    /// Workspace for `v` starting at `station_m`.
    pub fn new(v: &Vehicle, station_m: f64) -> Self {
        SingleTrackWork {
            axles: vec![AxleOutput::default(); v.axles.len()],
            accel_body: Vector3::zeros(),
            station_m,
        }
    }
}

/// The single-track model on a road, with the controls currently held.
pub struct SingleTrackModel<'a> {
    v: &'a Vehicle,
    road: &'a dyn Surface,
    /// Body-frame x of each axle (ahead of the whole-vehicle CG +), m.
    x_axle_m: Vec<f64>,
    /// Held steer angles (cos, sin, δ) per axle.
    steer: Vec<(f64, f64, f64)>,
    /// Held drive and brake torque, N·m (both ≥ 0).
    drive_nm: f64,
    brake_nm: f64,
    /// Sum of the static axle loads, N (shares the longitudinal force out by load).
    static_weight_n: f64,
}

impl<'a> SingleTrackModel<'a> {
    /// State dimension.
    pub const DIM: usize = 6;

    /// The model of `v` on `road`.
    pub fn new(v: &'a Vehicle, road: &'a dyn Surface) -> Self {
        let xcg = v.params.cg_from_front_axle_m;
        SingleTrackModel {
            v,
            road,
            x_axle_m: v.axles.iter().map(|a| xcg - a.x_from_front_m).collect(),
            steer: vec![(1.0, 0.0, 0.0); v.axles.len()],
            drive_nm: 0.0,
            brake_nm: 0.0,
            static_weight_n: v.axles.iter().map(|a| a.static_load_n).sum(),
        }
    }

    /// Holds new controls (see `FullModel::set_controls`).
    pub fn set_controls(
        &mut self,
        steer_wheel_rad: f64,
        drive_torque_nm: f64,
        brake_torque_nm: f64,
        speed_mps: f64,
    ) {
        let mut d = [0.0_f64; MAX_AXLES];
        let n = self.v.axles.len().min(MAX_AXLES);
        self.v.axle_steer_angles(steer_wheel_rad, &mut d[..n]);
        for (k, s) in self.steer.iter_mut().enumerate().take(n) {
            *s = (d[k].cos(), d[k].sin(), d[k]);
        }
        self.drive_nm = drive_torque_nm
            .max(0.0)
            .min(self.v.drive.max_torque_nm(speed_mps));
        self.brake_nm = brake_torque_nm.max(0.0).min(self.v.brakes.max_total_nm());
    }

    /// The vehicle simulated.
    pub fn vehicle(&self) -> &'a Vehicle {
        self.v
    }

    /// Initial state on the lane at (`station_m`, `lateral_offset_m`) heading along the road.
    pub fn initial_state(&self, station_m: f64, lateral_offset_m: f64, speed_mps: f64) -> Vec<f64> {
        let c = self.road.centerline(station_m);
        let (sh, ch) = c.heading_rad.sin_cos();
        vec![
            c.x_m - sh * lateral_offset_m,
            c.y_m + ch * lateral_offset_m,
            c.heading_rad,
            speed_mps,
            0.0,
            0.0,
        ]
    }
}

impl System for SingleTrackModel<'_> {
    type Work = SingleTrackWork;

    fn derivatives(&self, _t_s: f64, x: &[f64], dx: &mut [f64], w: &mut SingleTrackWork) {
        let v = self.v;
        let (psi, vx, vy, r) = (x[2], x[3], x[4], x[5]);
        let (sp, cp) = psi.sin_cos();
        let surf = self.road.surface_at(x[0], x[1], w.station_m);
        w.station_m = surf.station_m;
        let n = surf.normal_world;
        // In-plane weight on a banked / graded plane, rotated to body axes.
        let gxw = G_MPS2 * n.z * n.x;
        let gyw = G_MPS2 * n.z * n.y;
        let gx = cp * gxw + sp * gyw;
        let gy = -sp * gxw + cp * gyw;
        let mu = v.st_friction.unwrap_or(surf.friction);
        let vx_eff = vx.abs().max(V_LOW_MPS) * if vx < 0.0 { -1.0 } else { 1.0 };
        let (mut fy_sum, mut fx_from_fy, mut mz) = (0.0, 0.0, 0.0);
        for (i, a) in v.axles.iter().enumerate() {
            let (c, s, delta) = self.steer[i];
            let xa = self.x_axle_m[i];
            let alpha = delta - ((vy + r * xa) / vx_eff).atan();
            let fz = a.static_load_n * n.z;
            let ci = v.st_stiffness_npr[i];
            let fy = match v.st_tire {
                AxleTireKind::Linear => ci * alpha,
                AxleTireKind::Brush => brush_axle_force_n(ci, alpha, fz, mu),
            };
            fy_sum += fy * c;
            fx_from_fy -= fy * s;
            mz += xa * fy * c;
            w.axles[i] = AxleOutput {
                fz_n: fz,
                fy_n: fy,
                fx_n: 0.0,
                alpha_rad: alpha,
                friction: mu,
            };
        }
        let m = v.mass_kg;
        let brake = self.brake_nm * (vx / 0.5).tanh();
        let rolling = v.rolling_resistance * m * G_MPS2 * n.z * (vx / 0.5).tanh();
        let f_long = (self.drive_nm - brake) / v.r0_m - rolling;
        // Share the longitudinal force over the axles by static load (telemetry only).
        for (o, a) in w.axles.iter_mut().zip(&v.axles) {
            o.fx_n = f_long * a.static_load_n / self.static_weight_n;
        }
        let drag = v.drag_half_rho_cda * vx * vx.abs();
        let ax_ng = (f_long + fx_from_fy - drag) / m;
        let ay_ng = fy_sum / m;
        w.accel_body = Vector3::new(ax_ng, ay_ng, 0.0);
        dx[0] = vx * cp - vy * sp;
        dx[1] = vx * sp + vy * cp;
        dx[2] = r;
        dx[3] = ax_ng + gx + r * vy;
        dx[4] = ay_ng + gy - r * vx;
        dx[5] = mz / v.st_yaw_inertia_kgm2;
    }
}

impl Plant for SingleTrackModel<'_> {
    fn hold_controls(
        &mut self,
        steer_wheel_rad: f64,
        drive_torque_nm: f64,
        brake_torque_nm: f64,
        speed_mps: f64,
        _work: &SingleTrackWork,
    ) {
        self.set_controls(steer_wheel_rad, drive_torque_nm, brake_torque_nm, speed_mps);
    }

    fn kinematics(&self, x: &[f64], w: &SingleTrackWork) -> Kinematics {
        Kinematics {
            x_m: x[0],
            y_m: x[1],
            z_m: f64::NAN,
            yaw_rad: x[2],
            roll_rad: 0.0,
            pitch_rad: 0.0,
            vx_mps: x[3],
            vy_mps: x[4],
            yaw_rate_radps: x[5],
            ax_mps2: w.accel_body.x,
            ay_mps2: w.accel_body.y,
        }
    }

    /// The rigid-vehicle LTR estimate `2·h·a_y/(T·g)` per axle and with the mean track for
    /// the whole vehicle (no roll DOF in this model); one channel per axle.
    fn sample(
        &self,
        w: &SingleTrackWork,
        kin: &Kinematics,
        ltr_axle: &mut [f64],
        tires: &mut [TireSample],
    ) -> f64 {
        let v = self.v;
        let h = v.cg_height_m();
        let mut t_mean = 0.0;
        for (a, (o, (col, out))) in w
            .axles
            .iter()
            .zip(ltr_axle.iter_mut().zip(tires.iter_mut()))
            .enumerate()
        {
            let track = v.track_m(a);
            t_mean += track / w.axles.len() as f64;
            *col = (2.0 * h * kin.ay_mps2 / (track * G_MPS2)).clamp(-1.0, 1.0);
            *out = TireSample::new(o.fz_n, o.fx_n, o.fy_n, o.alpha_rad, 0.0, o.friction);
        }
        (2.0 * h * kin.ay_mps2 / (t_mean * G_MPS2)).clamp(-1.0, 1.0)
    }

    fn channels(&self) -> (usize, Vec<TireChannel>) {
        let n = self.v.axle_count();
        let channels = (0..n)
            .map(|a| TireChannel {
                label: format!("{}", a + 1),
                axle: a + 1,
                left: false,
            })
            .collect();
        (n, channels)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tire::{CarcassParams, LinearTire};
    use crate::vehicle::classes;
    use crate::vehicle::TireSpec;

    /// Closed forms against the same arithmetic in another order: roundoff only.
    const CLOSED_FORM_REL: f64 = 1e-9;

    /// `id` on linear tires of Cα 60 kN/rad and pneumatic trail `trail_m`.
    fn on_linear_tires(id: &str, trail_m: f64) -> Vehicle {
        let base = classes::builtin(id).expect("class");
        let mut p = base.params().clone();
        p.tire = TireSpec::Linear(LinearTire {
            cornering_stiffness_npr: 60_000.0,
            longitudinal_stiffness_n: 1.0e5,
            pneumatic_trail_m: trail_m,
            carcass: CarcassParams {
                unloaded_radius_m: base.tire_model().unloaded_radius_m(),
                ..CarcassParams::default()
            },
        });
        Vehicle::from_params(p, None).expect("vehicle")
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= CLOSED_FORM_REL * b.abs().max(1e-12)
    }

    #[test]
    fn two_axles_give_the_wheelbase_and_the_trail_shifted_understeer_gradient() {
        for trail_m in [0.0, 0.04] {
            let v = on_linear_tires("sedan", trail_m);
            let s = v.steady_state_steering().expect("steers");
            let c = v.axle_cornering_stiffness_npr();
            let a = v.cg_from_front_axle_m();
            let l = v.axle_positions_m()[1];
            let b = l - a;
            // Each axle's force acts the trail behind its axle: K = m/l·((b+t)/C_f − (a−t)/C_r).
            let k = v.mass_kg() / l * ((b + trail_m) / c[0] - (a - trail_m) / c[1]);
            assert!(close(s.wheelbase_m, l), "{} vs {l}", s.wheelbase_m);
            assert!(
                close(s.understeer_rad_per_mps2, k),
                "{} vs {k}",
                s.understeer_rad_per_mps2
            );
        }
    }

    #[test]
    fn a_rear_tandem_lengthens_the_wheelbase_by_its_scrub() {
        // Front axle C_f at a ahead of the CG, two equal rear axles C_r/2 at the tandem
        // centre ± s/2: l_eff = l + (C_f + C_r)·s²/(4·C_f·l), K_us as for two axles.
        let v = on_linear_tires("truck", 0.0);
        let x = v.axle_positions_m();
        let c = v.axle_cornering_stiffness_npr();
        assert_eq!(x.len(), 3, "the truck has a rear tandem");
        assert!(close(c[1], c[2]), "equal tandem axles");
        let (cf, cr) = (c[0], c[1] + c[2]);
        let l = 0.5 * (x[1] + x[2]);
        let spread = x[2] - x[1];
        let a = v.cg_from_front_axle_m();
        let b = l - a;
        let s = v.steady_state_steering().expect("steers");
        let l_eff = l + (cf + cr) * spread * spread / (4.0 * cf * l);
        let k = v.mass_kg() / l * (b / cf - a / cr);
        assert!(close(s.wheelbase_m, l_eff), "{} vs {l_eff}", s.wheelbase_m);
        assert!(
            close(s.understeer_rad_per_mps2, k),
            "{} vs {k}",
            s.understeer_rad_per_mps2
        );
    }
}
