//! The audit report: the JSON contract of DESIGN §7, shared by the CLI, the store and the API.
//!
//! Field names and units are contract; fields may be added, never renamed.

use serde::{Deserialize, Serialize};

use crate::road::Curve;

/// A whole audit: one road, its assumptions, and per curve the results per vehicle × condition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AuditReport {
    /// The road audited.
    pub road: RoadInfo,
    /// The parameters every number below depends on.
    pub assumptions: Assumptions,
    /// Curves in station order.
    pub curves: Vec<CurveReport>,
}

/// The audited road.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RoadInfo {
    /// Name from the road file.
    pub name: String,
    /// Length along the reference line, m.
    pub length_m: f64,
    /// Design speed, km/h, when the file gives one.
    pub design_speed_kmh: Option<f64>,
    /// Posted speed, km/h, when the file gives one.
    pub posted_speed_kmh: Option<f64>,
}

/// The parameters of the audit, echoed so a report stands on its own.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Assumptions {
    /// Side-friction safety margin δ (seed 002 eq. 12). Default 0.182.
    pub safety_margin: f64,
    /// Rollover criterion on |LTR| (seed 003). Default 0.8.
    pub ltr_limit: f64,
    /// Recommended speeds are rounded down to this step, km/h. Default 5.
    pub speed_step_kmh: f64,
    /// Which road roughness was driven: `"ISO 8608 B, seed 0"`, `"measured profile (APL)"`, `"smooth"`.
    pub roughness: String,
    /// Highest speed the limit search tries, km/h; a limit not reached by then is `null`. Default 160.
    pub max_speed_kmh: f64,
    /// Telemetry period T, s (seed 002). 0.01.
    pub telemetry_period_s: f64,
}

/// One curve with its results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveReport {
    /// The curve's geometry and surface (curve_no, stations, direction, radius, superelevation, …).
    #[serde(flatten)]
    pub curve: Curve,
    /// One entry per vehicle × condition, in plan order (vehicles, then conditions).
    pub results: Vec<CurveResult>,
}

/// The answer for one curve × vehicle × surface condition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveResult {
    /// Vehicle class id or custom vehicle name.
    pub vehicle: String,
    /// Surface condition: `measured`, `dry`, `wet`, `slippery`, `icy`.
    pub condition: String,
    /// Lowest criterion speed rounded down to `speed_step_kmh`, km/h.
    pub recommended_speed_kmh: f64,
    /// The criterion that gives `recommended_speed_kmh`.
    pub governing_criterion: Criterion,
    /// Limit speeds per criterion, km/h; `None` when nothing fails up to `max_speed_kmh`.
    pub limits: Limits,
    /// Point-mass speed from e + f = V²/(127 R) with the same μ and margin, km/h.
    pub point_mass_speed_kmh: Option<f64>,
    /// Speed-differential consistency (Lamm et al. 1999) from the operating-speed profile.
    pub consistency: Consistency,
    /// True when the recommended speed is below the posted (or, failing that, design) speed
    /// and the curve, not the vehicle's top speed, sets it.
    pub advisory_needed: bool,
    /// True when no criterion fails up to the top speed searched (the vehicle's top speed,
    /// `assumptions.max_speed_kmh`, or `attainable_speed_kmh` when set): the recommended speed
    /// is that top speed, and
    /// `governing_criterion` names the criterion closest to its limit there.
    #[serde(default)]
    pub top_speed_limited: bool,
    /// The highest speed the vehicle can hold over this curve, km/h, when that is below the
    /// top speed searched (power-limited, e.g. a heavy vehicle up a steep grade): the lowest
    /// speed over the curve window of the constant-speed run at the top, rounded down to
    /// 0.1 km/h, until a run holds ≥ 97 % of its target (`dvres::audit::recommend::attainable_speed_kmh`).
    /// The limit search stops there, so no limit or recommendation exceeds it, and
    /// `top_speed_limited` with this set means nothing fails up to the speed the vehicle can
    /// reach. `None` (default, also for reports written before the field existed) when the
    /// vehicle holds the top speed searched.
    #[serde(default)]
    pub attainable_speed_kmh: Option<f64>,
    /// Metrics of the constant-speed run at the posted speed (or design speed), if any; at the
    /// top speed searched (the vehicle's, or `attainable_speed_kmh`) when that is lower
    /// (`speed_kmh` says which).
    pub at_posted_speed: Option<RunMetrics>,
    /// Closed-loop runs this result needed.
    pub runs: u32,
}

/// Limit speeds, km/h (DESIGN §6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Limits {
    /// Lowest speed with outcome ≥ `slight_side_slip`.
    pub side_slip_kmh: Option<f64>,
    /// Lowest speed with `ltr_max` ≥ `ltr_limit`.
    pub rollover_kmh: Option<f64>,
    /// Lowest speed at which the vehicle's edge leaves the lane.
    pub lane_departure_kmh: Option<f64>,
    /// Highest speed whose friction demand stays within the AASHTO side-friction factor.
    pub comfort_kmh: Option<f64>,
    /// Highest speed with F_RMS ≤ (1 − δ)·F_RMS at the side-friction reference speed (seed
    /// 002 eq. 12): `side_slip_kmh` when that run has a loaded tire or axle at its friction
    /// limit or a spin, else the lowest such speed above it — a rollover alone is no friction
    /// reference (`dvres::audit::recommend` module docs). `None` when nothing fails, also
    /// when no run up to the top speed searched has a friction event.
    pub side_friction_kmh: Option<f64>,
}

/// The criteria a recommended speed can be governed by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Criterion {
    /// F_RMS safety margin against side slip (seed 002 eq. 12).
    SideFriction,
    /// LTR against `ltr_limit` (seed 003).
    Rollover,
    /// Lane departure.
    LaneDeparture,
    /// AASHTO side-friction comfort factor.
    Comfort,
}

/// Design-consistency rating by speed differential (Lamm et al. 1999).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Consistency {
    /// Speed drop ≤ 10 km/h.
    Good,
    /// 10 < drop ≤ 20 km/h.
    Fair,
    /// Drop > 20 km/h.
    Poor,
}

/// What happened in one run, ordered by severity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Nothing noteworthy.
    None,
    /// A tire reached its friction limit; the path stayed in lane.
    SlightSideSlip,
    /// The vehicle's edge left the lane.
    LaneDeparture,
    /// Spin: the vehicle no longer follows its heading.
    LossOfControl,
    /// An axle's |LTR| = 1 held, or roll > 50° (seed 003).
    Rollover,
}

/// Metrics of one closed-loop run over a curve window at T = 0.01 s (DESIGN §6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunMetrics {
    /// Target speed of the run, km/h.
    pub speed_kmh: f64,
    /// Max of the total lateral tire force, N (seed 002 eq. 8, 10).
    pub f_max_n: f64,
    /// RMS of the total lateral tire force, N (seed 002 eq. 11).
    pub f_rms_n: f64,
    /// Max point-mass lateral force at the CG, N (seed 002 eq. 7).
    pub f_lf_n: f64,
    /// Largest per-wheel lateral force, N.
    pub f_wheel_max_n: f64,
    /// The tire with `f_wheel_max_n` (`1L`, `3Ro`, …).
    pub f_wheel_max_wheel: String,
    /// Max |LTR| of the whole vehicle (seed 003 eq. 17).
    pub ltr_max: f64,
    /// RMS of the whole-vehicle LTR.
    pub ltr_rms: f64,
    /// Max |LTR| per axle, front first.
    pub ltr_max_per_axle: Vec<f64>,
    /// Max over tires of √(Fx²+Fy²)/(μ·Fz).
    pub friction_utilisation_max: f64,
    /// Max |a_y| of a body-fixed accelerometer at the CG, m/s².
    pub lateral_accel_max_ms2: f64,
    /// Max |offset| of the CG from the lane centre, m.
    pub lateral_deviation_max_m: f64,
    /// Max |vehicle sideslip angle β|, degrees.
    pub sideslip_max_deg: f64,
    /// Outcome class.
    pub outcome: Outcome,
}
