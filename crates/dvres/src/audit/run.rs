//! Running the plan: one closed-loop run per (curve, vehicle, condition, speed), cells on
//! rayon, results in plan order.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use super::limits::{RunCache, SearchBounds};
use super::metrics::{evaluate_run, RunEvaluation};
use super::recommend::{attainable_speed_kmh, consistency, recommend, LimitInputs};
use super::report::{
    Assumptions, AuditReport, Consistency, CurveReport, CurveResult, Outcome, RoadInfo, RunMetrics,
};
use super::{AuditError, AuditOptions, AuditPlan, Condition, ConditionSurface, Progress};
use crate::driver::{PreviewDriver, SpeedMode};
use crate::road::{Curve, Road, Surface};
use crate::sim::{self, RunSpec, SimError, Telemetry};
use crate::units::{kmh_to_mps, mps_to_kmh, TELEMETRY_PERIOD_S};
use crate::vehicle::Vehicle;

/// Upper bound of runs per cell for the progress estimate: 5 criteria × 12 + posted + profile
/// (the attainable-speed runs are few and only on grades; the bound is an estimate).
const RUNS_PER_CELL_BOUND: u64 = 62;
/// Operating-speed desired speed when the road gives neither posted nor design speed, km/h.
const DEFAULT_DESIRED_SPEED_KMH: f64 = 100.0;

/// One closed-loop run through a curve: its telemetry and the window it was evaluated on.
#[derive(Debug, Clone)]
pub struct CurveRun {
    /// The telemetry of the whole run (approach, curve, exit).
    pub telemetry: Telemetry,
    /// The run specification used.
    pub spec: RunSpec,
}

/// Simulates `vehicle` through `curve` of `road` under `mode`, starting at `initial_speed_mps`
/// on the approach (module docs of [`super`]).
pub fn simulate_curve(
    vehicle: &Vehicle,
    road: &dyn Surface,
    curve: &Curve,
    mode: SpeedMode,
    initial_speed_mps: f64,
    options: &AuditOptions,
) -> Result<CurveRun, AuditError> {
    let approach = options
        .approach_min_m
        .max(options.approach_time_s * initial_speed_mps);
    let approach = match mode {
        SpeedMode::OperatingProfile {
            sight_distance_m, ..
        } => approach.max(sight_distance_m + 100.0),
        SpeedMode::Constant { .. } => approach,
    };
    let start = curve.start_station_m - approach;
    let end =
        (curve.end_station_m + options.exit_m).min(road.end_station_m().max(curve.end_station_m));
    let spec = RunSpec {
        start_station_m: start,
        end_station_m: end,
        initial_speed_mps,
        initial_lateral_offset_m: 0.0,
        max_time_s: 3.0 * (end - start) / initial_speed_mps.max(1.0) + 30.0,
        model: options.model,
        ..RunSpec::default()
    };
    let mut driver =
        PreviewDriver::for_vehicle(vehicle, mode).map_err(|source| AuditError::Driver {
            vehicle: vehicle.id().to_string(),
            source,
        })?;
    let telemetry =
        sim::run(vehicle, road, &mut driver, &spec).map_err(|source| AuditError::Sim {
            curve_no: curve.curve_no,
            vehicle: vehicle.id().to_string(),
            speed_kmh: mps_to_kmh(initial_speed_mps),
            source,
        })?;
    Ok(CurveRun { telemetry, spec })
}

/// An evaluation for a run that diverged numerically: it counts as loss of control at every
/// criterion (a vehicle model that blows up is beyond any limit we could certify).
fn diverged_evaluation(speed_kmh: f64, axles: usize) -> RunEvaluation {
    RunEvaluation {
        metrics: RunMetrics {
            speed_kmh,
            f_max_n: f64::INFINITY,
            f_rms_n: f64::INFINITY,
            f_lf_n: f64::INFINITY,
            f_wheel_max_n: f64::INFINITY,
            f_wheel_max_wheel: String::new(),
            ltr_max: 1.0,
            ltr_rms: 1.0,
            ltr_max_per_axle: vec![1.0; axles],
            friction_utilisation_max: 1.0,
            lateral_accel_max_ms2: f64::INFINITY,
            lateral_deviation_max_m: f64::INFINITY,
            sideslip_max_deg: f64::INFINITY,
            outcome: Outcome::LossOfControl,
        },
        friction_demand_mean: f64::INFINITY,
        at_friction_limit: true,
        friction_limit_load_share: 1.0,
        rollover_ltr: 1.0,
        f_rms_inward_n: f64::INFINITY,
        curve_speed_min_kmh: speed_kmh,
        rows: 0,
        termination: sim::Termination::Spin,
    }
}

/// One constant-speed closed-loop run of `vehicle` through `curve` at `speed_kmh`, evaluated
/// (DESIGN §6 metrics over the curve window): the unit of work of the limit-speed search.
pub fn constant_speed_run(
    vehicle: &Vehicle,
    road: &dyn Surface,
    curve: &Curve,
    speed_kmh: f64,
    options: &AuditOptions,
) -> Result<RunEvaluation, AuditError> {
    let v = kmh_to_mps(speed_kmh);
    let mode = SpeedMode::Constant {
        target_speed_mps: v,
    };
    let run = simulate_curve(vehicle, road, curve, mode, v, options)?;
    Ok(evaluate_run(
        &run.telemetry,
        road,
        curve,
        vehicle.width_m(),
        speed_kmh,
    ))
}

/// The reference speed of a curve: posted, else design, km/h.
fn reference_speed_kmh(curve: &Curve) -> Option<f64> {
    curve.posted_speed_kmh.or(curve.design_speed_kmh)
}

/// One cell of the plan: every limit, the recommendation, the run at the posted speed and
/// the consistency run. `on_run` is called after each closed-loop run; `cancel` is checked
/// before each.
pub fn audit_cell(
    road: &dyn Surface,
    curve: &Curve,
    vehicle: &Vehicle,
    condition: Condition,
    options: &AuditOptions,
    on_run: &(dyn Fn() + Sync),
    cancel: &AtomicBool,
) -> Result<CurveResult, AuditError> {
    let surface = ConditionSurface::new(road, condition);
    let width = vehicle.width_m();
    let axles = vehicle.axle_count();
    let run_constant = |speed_kmh: f64| -> Result<RunEvaluation, AuditError> {
        if cancel.load(Ordering::Relaxed) {
            return Err(AuditError::Cancelled);
        }
        let result = constant_speed_run(vehicle, &surface, curve, speed_kmh, options);
        on_run();
        match result {
            Ok(ev) => Ok(ev),
            Err(AuditError::Sim {
                source: SimError::Diverged { .. },
                ..
            }) => Ok(diverged_evaluation(speed_kmh, axles)),
            Err(e) => Err(e),
        }
    };
    let mut cache = RunCache::new(run_constant);

    let friction_min = condition
        .friction()
        .unwrap_or(curve.min_friction_left.min(curve.min_friction_right));
    let rollover_threshold_g = (0..axles)
        .map(|a| vehicle.track_m(a))
        .filter(|t| *t > 0.0)
        .fold(f64::INFINITY, f64::min)
        / (2.0 * vehicle.cg_height_m().max(0.1));
    let mid = 0.5 * (curve.arc_start_station_m + curve.arc_end_station_m);
    let top_kmh = options
        .max_speed_kmh
        .min(mps_to_kmh(vehicle.max_speed_mps()));
    let inputs = LimitInputs {
        radius_m: curve.min_radius_m,
        superelevation: curve.superelevation,
        friction_min,
        rollover_threshold_g: if rollover_threshold_g.is_finite() {
            rollover_threshold_g
        } else {
            1.0
        },
        vehicle_width_m: width,
        lane_width_m: road.centerline(mid).lane_width_m,
        safety_margin: options.safety_margin,
        ltr_limit: options.ltr_limit,
        bounds: SearchBounds {
            min_kmh: options.min_speed_kmh,
            max_kmh: top_kmh.max(options.min_speed_kmh),
            tolerance_kmh: options.tolerance_kmh,
        },
    };
    let mut rec = recommend(&mut cache, &inputs, options.speed_step_kmh)?;
    let reference = reference_speed_kmh(curve);
    if let Some(v) = reference.filter(|v| *v > 0.0) {
        // The posted-speed run (reported below) is evidence for the cap too.
        cache.get(v.min(inputs.bounds.max_kmh))?;
    }
    // A run that could not hold its target is not a run at that speed: the search ends at
    // the speed the vehicle can hold over this curve (power-limited up a grade; recommend.rs
    // module docs), and runs again below it on the shared cache.
    let attainable = attainable_speed_kmh(&mut cache, inputs.bounds)?;
    if let Some(cap) = attainable {
        let capped = LimitInputs {
            bounds: SearchBounds {
                max_kmh: cap,
                ..inputs.bounds
            },
            ..inputs
        };
        rec = recommend(&mut cache, &capped, options.speed_step_kmh)?;
    }
    let search_max_kmh = attainable.unwrap_or(inputs.bounds.max_kmh);

    let at_posted_speed = match reference {
        Some(v) if v > 0.0 => {
            let ev = cache.get(v.min(search_max_kmh))?;
            if ev.metrics.f_rms_n.is_finite() {
                Some(ev.metrics.clone())
            } else {
                None
            }
        }
        _ => None,
    };
    let runs_constant = cache.runs();
    drop(cache);

    // Consistency: a driver of the options' class on its operating-speed profile.
    if cancel.load(Ordering::Relaxed) {
        return Err(AuditError::Cancelled);
    }
    let desired_kmh = reference.unwrap_or(DEFAULT_DESIRED_SPEED_KMH).min(top_kmh);
    let desired = kmh_to_mps(desired_kmh);
    let class = options.driver_class;
    let mode = SpeedMode::OperatingProfile {
        desired_speed_mps: desired,
        class,
        sight_distance_m: options.sight_distance_m,
    };
    let profile = simulate_curve(
        vehicle,
        &surface,
        curve,
        mode,
        desired * class.speed_factor(),
        options,
    );
    on_run();
    let consistency_rating = match profile {
        Ok(run) => speed_drop_kmh(&run.telemetry, curve)
            .map(consistency)
            .unwrap_or(Consistency::Poor),
        Err(AuditError::Sim {
            source: SimError::Diverged { .. },
            ..
        }) => Consistency::Poor,
        Err(e) => return Err(e),
    };

    // A vehicle whose own top speed is below the posted speed needs no curve advisory.
    let advisory_needed =
        !rec.top_speed_limited && reference.is_some_and(|v| rec.recommended_speed_kmh < v);
    Ok(CurveResult {
        vehicle: vehicle.id().to_string(),
        condition: condition.as_str().to_string(),
        recommended_speed_kmh: rec.recommended_speed_kmh,
        governing_criterion: rec.governing_criterion,
        limits: rec.limits,
        point_mass_speed_kmh: super::aashto::point_mass_speed_kmh(
            curve.min_radius_m,
            curve.superelevation,
            friction_min,
            options.safety_margin,
        ),
        consistency: consistency_rating,
        advisory_needed,
        top_speed_limited: rec.top_speed_limited,
        attainable_speed_kmh: attainable,
        at_posted_speed,
        runs: runs_constant + 1,
    })
}

/// Approach speed (highest on the tangent before the curve) minus the lowest speed on the
/// curve's arc, km/h; `None` when the run never reached the arc.
pub fn speed_drop_kmh(telemetry: &Telemetry, curve: &Curve) -> Option<f64> {
    let t = telemetry;
    let approach = (0..t.len())
        .filter(|&i| t.station_m[i] < curve.start_station_m)
        .map(|i| t.speed_mps[i])
        .fold(f64::NEG_INFINITY, f64::max);
    let (a0, a1) = if curve.arc_end_station_m > curve.arc_start_station_m {
        (curve.arc_start_station_m, curve.arc_end_station_m)
    } else {
        (curve.start_station_m, curve.end_station_m)
    };
    let on_arc = (0..t.len())
        .filter(|&i| t.station_m[i] >= a0 && t.station_m[i] <= a1)
        .map(|i| t.speed_mps[i])
        .fold(f64::INFINITY, f64::min);
    (approach.is_finite() && on_arc.is_finite()).then(|| mps_to_kmh(approach - on_arc).max(0.0))
}

/// Audits every curve of `road` for the plan (ARCHITECTURE.md). Cells run in parallel with
/// the `parallel` feature; the report is identical whatever the thread count. `progress` is
/// called after every run; `cancel` is checked before every run.
pub fn run_audit(
    road: &Road,
    plan: &AuditPlan,
    progress: &(dyn Fn(Progress) + Sync),
    cancel: &AtomicBool,
) -> Result<AuditReport, AuditError> {
    plan.options.validate()?;
    if plan.vehicles.is_empty() {
        return Err(AuditError::EmptyPlan("no vehicles"));
    }
    if plan.conditions.is_empty() {
        return Err(AuditError::EmptyPlan("no conditions"));
    }
    let curves = road.curves();
    let cells: Vec<(usize, usize, usize)> = (0..curves.len())
        .flat_map(|c| {
            (0..plan.vehicles.len())
                .flat_map(move |v| (0..plan.conditions.len()).map(move |k| (c, v, k)))
        })
        .collect();
    let total = cells.len() as u64 * RUNS_PER_CELL_BOUND;
    let done = AtomicU64::new(0);
    let on_run = || {
        let d = done.fetch_add(1, Ordering::Relaxed) + 1;
        progress(Progress {
            done: d,
            total: total.max(d),
        });
    };
    let one = |&(c, v, k): &(usize, usize, usize)| {
        audit_cell(
            road,
            &curves[c],
            &plan.vehicles[v],
            plan.conditions[k],
            &plan.options,
            &on_run,
            cancel,
        )
    };
    #[cfg(feature = "parallel")]
    let results: Vec<Result<CurveResult, AuditError>> = {
        use rayon::prelude::*;
        cells.par_iter().map(one).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let results: Vec<Result<CurveResult, AuditError>> = cells.iter().map(one).collect();

    if cancel.load(Ordering::Relaxed) {
        return Err(AuditError::Cancelled);
    }
    let mut per_curve: Vec<Vec<CurveResult>> = vec![Vec::new(); curves.len()];
    for (&(c, _, _), r) in cells.iter().zip(results) {
        per_curve[c].push(r?);
    }
    let d = done.load(Ordering::Relaxed);
    progress(Progress { done: d, total: d });
    let o = &plan.options;
    Ok(AuditReport {
        road: RoadInfo {
            name: road.name().to_string(),
            length_m: road.length_m(),
            design_speed_kmh: road.design_speed_kmh(),
            posted_speed_kmh: road.posted_speed_kmh(),
        },
        assumptions: Assumptions {
            safety_margin: o.safety_margin,
            ltr_limit: o.ltr_limit,
            speed_step_kmh: o.speed_step_kmh,
            roughness: road.roughness_description(),
            max_speed_kmh: o.max_speed_kmh,
            telemetry_period_s: TELEMETRY_PERIOD_S,
        },
        curves: curves
            .iter()
            .cloned()
            .zip(per_curve)
            .map(|(curve, results)| CurveReport { curve, results })
            .collect(),
    })
}
