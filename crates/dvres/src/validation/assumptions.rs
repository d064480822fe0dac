//! Audit assumptions: the friction the tires are given (tire class, measured-channel
//! conversion, percentile), Lamm's design consistency, the driver's steering delays, the
//! damping of the driver–vehicle loop, the driver's steady-state steering and the
//! interpolation each channel actually gets. Each case checks the assumption's arithmetic
//! against its source and shows what it changes in a closed-loop result.

use super::support::{arc_road, bisect};
use super::{CaseRow, Group, Tolerance, ValidationOptions, Value};
use crate::audit::condition::normal_quantile;
use crate::audit::lamm::{ccr_section_gon_per_km, design_consistency, v85_kmh, CCR_CONSTANT};
use crate::audit::metrics::EvaluatedVehicle;
use crate::audit::{
    audit_cell, evaluate_run, AuditOptions, AuditVehicleRef, Condition, ConditionSurface,
};
use crate::driver::{DriverClass, DriverParams, DriverVehicle, PreviewDriver, SpeedMode};
use crate::road::{import, FrictionMeasure, InterpolationUsed, PlaneSurface, Surface};
use crate::sim::{self, RunSpec, SimOptions, Termination};
use crate::tire::burckhardt::BurckhardtSet;
use crate::units::kmh_to_mps;
use crate::vehicle::classes;

/// The conversion factors of `road::friction` are printed to 4 significant decimals; the
/// Burckhardt ratio they round must agree to that rounding (5e-5 relative).
const TOL_FACTOR_ROUNDING: f64 = 5e-5;
/// Tabulated normal quantiles have 4 decimals.
const TOL_QUANTILE: f64 = 5e-5;
/// The curve found on the G31 grid (2.5 m curvature grid, segmentation thresholds) starts and
/// ends within a grid step or two of the design table's stations; over its 330 m that moves
/// CCR_S by up to 2 %.
const TOL_CCR_SEGMENTED: f64 = 0.02;
/// V85 moves by a fifth of the CCR error at G31's CCR (8.01·CCR / (8270 + 8.01·CCR) = 0.15).
const TOL_V85_SEGMENTED: f64 = 0.005;
/// The lane-edge excess a failed or diverged run counts as, m (any positive value marks the
/// departure; a finite one keeps the bisection's sign test working).
const RUN_FAILED_EXCESS_M: f64 = 10.0;
/// Bisection of a lane-departure limit, km/h.
const LIMIT_BISECTION_KMH: f64 = 0.5;

/// The group of the page.
pub fn group(_options: ValidationOptions) -> Group {
    let mut rows = Vec::new();
    rows.extend(measured_conversion());
    rows.extend(percentile());
    rows.extend(tire_class());
    rows.extend(lamm_g31());
    rows.extend(driver_delays());
    rows.extend(loop_damping());
    rows.extend(steady_steering());
    Group {
        title: "Audit assumptions".into(),
        method: "Friction by tire class (truck / bus tires reach 0.75 of the passenger-car μ, \
                 an assumption on the truck-tire traction data of `vehicle::TireClass`), \
                 device readings converted to peak μ by the ratio peak / value at the \
                 device's slip on Burckhardt's wet asphalt (seed 000), the low \
                 percentile of a condition's μ (seed 002 table 2 spreads), Lamm et al. (1999) \
                 CCR_S and V85 on the G31 curve, the steering delays of the limit runs' \
                 test driver against a human driver class on one curve, and the damping of \
                 the driver–vehicle loop of every class: held speed on a straight level \
                 road from a 0.3 m offset, the largest offset after 20 s; and the driver's \
                 steady-state steering δ = κ·(l + K_us·v²) from the linear N-axle \
                 single-track model (tandem scrub, pneumatic trail) against the full \
                 model's open-loop circle at a_y 0.5 m/s²."
            .into(),
        quick_note: None,
        rows,
    }
}

/// Source column of the tire-class rows: the factor is a named assumption
/// (`vehicle::TireClass` gives the measurements behind it).
const TIRE_CLASS_SOURCE: &str = "tire-class assumption (vehicle::TireClass)";

/// `peak_mu_per_reading` of each device against the Burckhardt wet-asphalt ratio it rounds.
fn measured_conversion() -> Vec<CaseRow> {
    let wet = BurckhardtSet::WetAsphalt;
    FrictionMeasure::ALL
        .into_iter()
        .filter_map(|m| m.device_slip().map(|slip| (m, slip)))
        .map(|(m, slip)| {
            // A skid number is 100 × μ; SFC and GN are fractions.
            let per_reading = if m == FrictionMeasure::Sn64 {
                0.01
            } else {
                1.0
            };
            let ratio = per_reading * wet.peak_mu() / wet.mu(slip);
            let ours = m.peak_mu_per_reading();
            CaseRow::scored(
                format!("{}: peak μ per reading (slip {slip:.3})", m.as_str()),
                "seed 000 Burckhardt wet asphalt, μ_peak / μ(slip)",
                Value::num(ratio, "", 6),
                Value::num(ours, "", 6),
                Tolerance::Relative(TOL_FACTOR_ROUNDING),
            )
        })
        .collect()
}

/// The 5th percentile of dry and slippery μ (seed 002 table 2).
fn percentile() -> Vec<CaseRow> {
    let mut rows = vec![CaseRow::scored(
        "z of the 5th percentile",
        "standard normal table",
        Value::num(-1.6449, "", 4),
        Value::num(normal_quantile(0.05), "", 4),
        Tolerance::Absolute(TOL_QUANTILE),
    )];
    for (c, mean, sigma) in [
        (Condition::Dry, 0.8188, 0.0949),
        (Condition::Slippery, 0.3539, 0.0913),
    ] {
        let ours = c.friction_at_percentile(Some(5.0)).unwrap_or(f64::NAN);
        // The conditions' means are seed 002's rounded to 2 decimals (0.82, 0.35).
        let reference = c.friction().unwrap_or(mean) - 1.6449 * sigma;
        rows.push(
            CaseRow::scored(
                format!("{c}: μ at the 5th percentile"),
                "seed 002 table 2: mean − 1.645·σ",
                Value::num(reference, "", 4),
                Value::num(ours, "", 4),
                Tolerance::Absolute(TOL_QUANTILE),
            )
            .with_note(format!("seed 002 table 2 {c}: mean {mean}, σ {sigma}")),
        );
    }
    rows
}

/// The truck on one curve with passenger-car tires and with its own class factor.
fn tire_class() -> Vec<CaseRow> {
    let case = "truck, R 250 m, e 0, slippery: side-slip limit";
    let road = match arc_road(250.0, 0.0, 150.0, 0.35, 80.0) {
        Ok(r) => r,
        Err(e) => return vec![CaseRow::error(case, TIRE_CLASS_SOURCE, e)],
    };
    let Some(truck) = classes::builtin("truck") else {
        return vec![CaseRow::error(case, TIRE_CLASS_SOURCE, "no truck class")];
    };
    let mut passenger = truck.params().clone();
    passenger.tire_friction_factor = Some(1.0);
    let passenger = match crate::vehicle::Vehicle::from_params(passenger, None) {
        Ok(v) => v,
        Err(e) => return vec![CaseRow::error(case, TIRE_CLASS_SOURCE, e.to_string())],
    };
    let options = AuditOptions {
        traces: false,
        ..AuditOptions::default()
    };
    let never = std::sync::atomic::AtomicBool::new(false);
    let curve = &road.curves()[0];
    let limit = |v: &crate::vehicle::Vehicle| {
        audit_cell(
            &road,
            curve,
            v,
            Condition::Slippery,
            &options,
            &|| {},
            &never,
        )
        .map(|r| r.limits.side_slip_kmh)
    };
    let mut rows = vec![CaseRow::scored(
        "truck tires: μ seen on dry pavement",
        "0.75 × 0.82 (tire-class assumption, vehicle::TireClass)",
        Value::num(0.75 * 0.82, "", 4),
        Value::num(
            ConditionSurface::for_vehicle(
                &road,
                Condition::Dry,
                None,
                truck.tire_friction_factor(),
            )
            .centerline(road.start_station_m())
            .friction_left,
            "",
            4,
        ),
        Tolerance::Absolute(1e-12),
    )];
    match (limit(&passenger), limit(&truck)) {
        (Ok(p), Ok(t)) => rows.push(
            CaseRow::info(
                case,
                "passenger-car tires (factor 1) → truck tires (0.75)",
                Value::num(p.unwrap_or(f64::NAN), "km/h", 0),
                Value::num(t.unwrap_or(f64::NAN), "km/h", 0),
            )
            .with_note(
                "point mass on a flat curve: V = √(f·g·R), 105 km/h at f 0.35 and 91 km/h at \
                 0.75 × 0.35; the closed-loop limit adds load transfer and the tire's load \
                 sensitivity",
            ),
        ),
        (Err(e), _) | (_, Err(e)) => {
            rows.push(CaseRow::error(case, TIRE_CLASS_SOURCE, e.to_string()))
        }
    }
    rows
}

/// Lamm's CCR_S and V85 of the G31 curve found on the road, against the design table.
fn lamm_g31() -> Vec<CaseRow> {
    let source =
        "Lamm et al. 1999: CCR_S = (L1/2R + Lc/R + L2/2R)/L·63700, V85 = 1e6/(8270 + 8.01·CCR_S)";
    let road = match import(
        super::support::G31_JSON.as_bytes(),
        Some("application/json"),
    ) {
        Ok(i) => i.road,
        Err(e) => return vec![CaseRow::error("G31 CCR_S", source, e.to_string())],
    };
    let Some(curve) = road.curves().first() else {
        return vec![CaseRow::error("G31 CCR_S", source, "no curve found")];
    };
    // The design table: spirals 150–210 and 420–480 m, arc 210–420 m at R 287 m.
    let ccr_table = (60.0 / 574.0 + 210.0 / 287.0 + 60.0 / 574.0) / 330.0 * CCR_CONSTANT;
    let section = ccr_section_gon_per_km(road.curves(), road.length_m());
    let d = design_consistency(curve, section);
    let mut rows = vec![
        CaseRow::scored(
            "G31 curve: CCR_S",
            source,
            Value::num(ccr_table, "gon/km", 1),
            Value::num(d.ccr_gon_per_km, "gon/km", 1),
            Tolerance::Relative(TOL_CCR_SEGMENTED),
        ),
        CaseRow::scored(
            "G31 curve: V85",
            source,
            Value::num(v85_kmh(ccr_table), "km/h", 1),
            Value::num(d.v85_kmh, "km/h", 1),
            Tolerance::Relative(TOL_V85_SEGMENTED),
        ),
        CaseRow::info(
            "G31 curve: criterion I, V85 − V_d (80 km/h)",
            "Lamm et al. 1999: ≤ 10 good, ≤ 20 fair, > 20 poor",
            Value::text("—"),
            Value::text(format!(
                "{:.1} km/h, {:?}",
                d.criterion_1_kmh.unwrap_or(f64::NAN),
                d.rating
            )),
        )
        .with_note(
            "drivers run the G31 curve's alignment at about 103 km/h (V85) while it was \
             designed for 80 km/h: criterion I rates the design poor; seed 002 recommends \
             75 km/h on the same curve",
        ),
    ];
    let methods: Vec<String> = road
        .channel_interpolations()
        .iter()
        .map(|c| format!("{} {}", c.channel, method_name(c.method)))
        .collect();
    rows.push(CaseRow::scored(
        "G31 channels: interpolation that ran",
        "road::mq (3–7 samples: MQ throughout; 2: linear)",
        Value::text(
            "curvature_per_m mq, cross_slope mq, grade linear, friction_left linear, friction_right linear",
        ),
        Value::text(methods.join(", ")),
        Tolerance::Same,
    ));
    rows
}

fn method_name(m: InterpolationUsed) -> &'static str {
    match m {
        InterpolationUsed::Linear => "linear",
        InterpolationUsed::Mq => "mq",
        InterpolationUsed::MqEndCubics => "mq_end_cubics",
    }
}

/// The lane-departure limit of the sedan on a tight curve with the test driver's delays
/// (0.02 s + 0.05 s) and the normal class's human delays (0.15 s + 0.1 s).
fn driver_delays() -> Vec<CaseRow> {
    let case = "sedan, R 120 m, e 0.06, dry: lane-departure limit";
    let source = "McRuer et al. 1977: human delay 0.1–0.3 s";
    let road = match arc_road(120.0, 0.06, 100.0, 0.82, 60.0) {
        Ok(r) => r,
        Err(e) => return vec![CaseRow::error(case, source, e)],
    };
    let Some(sedan) = classes::builtin("sedan") else {
        return vec![CaseRow::error(case, source, "no sedan class")];
    };
    let curve = road.curves()[0].clone();
    let held = sedan.with_held_drive();
    let evaluated = EvaluatedVehicle::new(&sedan);
    let surface = ConditionSurface::new(&road, Condition::Dry);
    let excess = |params: DriverParams, speed_kmh: f64| -> f64 {
        let v = kmh_to_mps(speed_kmh);
        let mode = SpeedMode::Constant {
            target_speed_mps: v,
        };
        let Ok(mut driver) = PreviewDriver::new(DriverVehicle::from_vehicle(&held), params, mode)
        else {
            return RUN_FAILED_EXCESS_M;
        };
        let spec = RunSpec {
            start_station_m: curve.start_station_m - 150.0,
            end_station_m: curve.end_station_m + 30.0,
            initial_speed_mps: v,
            max_time_s: 120.0,
            ..RunSpec::default()
        };
        match sim::run(&held, &surface, &mut driver, &spec) {
            Ok(tel) => evaluate_run(&tel, &surface, &curve, &evaluated, speed_kmh)
                .metrics
                .lane_edge_excess_m
                .min(RUN_FAILED_EXCESS_M),
            Err(_) => RUN_FAILED_EXCESS_M,
        }
    };
    let test = DriverParams::default();
    let human = DriverParams::for_class(DriverClass::Normal);
    let limit = |p: DriverParams| bisect(30.0, 160.0, LIMIT_BISECTION_KMH, |v| excess(p, v));
    let (lt, lh) = (limit(test), limit(human));
    let show = |l: Option<f64>| Value::num(l.unwrap_or(f64::NAN), "km/h", 1);
    vec![
        CaseRow::info(
            format!("{case}, test driver (0.02 s + 0.05 s)"),
            "held-speed limit runs",
            Value::text("—"),
            show(lt),
        ),
        CaseRow::info(
            format!("{case}, normal driver (0.15 s + 0.10 s)"),
            source,
            Value::text("—"),
            show(lh),
        ),
        CaseRow::scored(
            format!("{case}: longer delays do not raise it"),
            "a dead time only removes phase margin",
            Value::text("true"),
            Value::text(match (lt, lh) {
                (Some(t), Some(h)) => (h <= t + LIMIT_BISECTION_KMH).to_string(),
                _ => "no limit found".to_string(),
            }),
            Tolerance::Same,
        ),
    ]
}

/// Initial offset of the loop-damping runs, m.
pub const WEAVE_OFFSET0_M: f64 = 0.3;
/// Time after which their weave is read, s (three to four periods of the path-following
/// loop at 80–100 km/h).
pub const WEAVE_SETTLE_S: f64 = 20.0;
/// Largest offset allowed after [`WEAVE_SETTLE_S`], m: a quarter of the initial offset.
/// With the driver's prediction over its preview alone (`lag_preview_multiple` 0) the 79 t
/// vehicle weaves 1.17 m at 80 km/h and rolls over at 100 km/h, the bus 0.30 m and the truck
/// 0.24 m at 100 km/h; with the default horizon the largest is 0.009 m (the truck at
/// 60 km/h).
pub const WEAVE_SETTLED_TOL_M: f64 = 0.25 * WEAVE_OFFSET0_M;

/// The largest |offset| from the lane centre after [`WEAVE_SETTLE_S`] of `vehicle` (held
/// drive, the audit's limit-run driver) held at `speed_kmh` on a straight, level, smooth road
/// from [`WEAVE_OFFSET0_M`], m; infinite when the run ends before the road does (rollover,
/// spin, off the road) or cannot start.
pub fn straight_road_weave_m(vehicle: AuditVehicleRef<'_>, speed_kmh: f64) -> f64 {
    let held = vehicle.with_held_drive();
    let held = held.as_ref();
    let v = kmh_to_mps(speed_kmh);
    let Ok(mut driver) = held.driver(SpeedMode::Constant {
        target_speed_mps: v,
    }) else {
        return f64::INFINITY;
    };
    let duration_s = WEAVE_SETTLE_S + 10.0;
    let spec = RunSpec {
        start_station_m: 0.0,
        end_station_m: duration_s * v,
        initial_speed_mps: v,
        initial_lateral_offset_m: WEAVE_OFFSET0_M,
        max_time_s: 2.0 * duration_s,
        ..RunSpec::default()
    };
    let road = PlaneSurface::default();
    match held.simulate(&road, &mut driver, &spec, &SimOptions::default()) {
        Ok(t) if t.termination == Termination::EndReached => t
            .t_s
            .iter()
            .zip(&t.lateral_offset_m)
            .filter(|(t, _)| **t > WEAVE_SETTLE_S)
            .map(|(_, y)| y.abs())
            .fold(0.0, f64::max),
        _ => f64::INFINITY,
    }
}

/// Speeds of the loop-damping rows, km/h.
const WEAVE_SPEEDS_KMH: [f64; 2] = [80.0, 100.0];

/// The weave ([`straight_road_weave_m`]) of every built-in class and the
/// tractor-semitrailer at each of `speeds_kmh`: (vehicle id, speed km/h, weave m), the
/// vehicles in [`classes::ids`] order, then the combination.
pub fn straight_road_weaves(speeds_kmh: &[f64]) -> Vec<(String, f64, f64)> {
    let rigid: Vec<_> = classes::ids()
        .iter()
        .filter_map(|id| classes::builtin(id))
        .collect();
    let combination = classes::builtin_combination("tractor_semitrailer");
    let vehicles = rigid
        .iter()
        .map(AuditVehicleRef::from)
        .chain(combination.as_ref().map(AuditVehicleRef::from));
    let mut weaves = Vec::new();
    for vehicle in vehicles {
        for &kmh in speeds_kmh {
            weaves.push((
                vehicle.id().to_string(),
                kmh,
                straight_road_weave_m(vehicle, kmh),
            ));
        }
    }
    weaves
}

/// The weave of every built-in class and the tractor-semitrailer at [`WEAVE_SPEEDS_KMH`].
fn loop_damping() -> Vec<CaseRow> {
    let source = "a damped loop: the offset decays";
    straight_road_weaves(&WEAVE_SPEEDS_KMH)
        .into_iter()
        .map(|(id, kmh, weave)| {
            CaseRow::scored(
                format!(
                    "{id} at {kmh} km/h, straight road from {WEAVE_OFFSET0_M} m: offset after \
                     {WEAVE_SETTLE_S} s"
                ),
                source,
                Value::num(0.0, "m", 3),
                Value::num(weave, "m", 3),
                Tolerance::Absolute(WEAVE_SETTLED_TOL_M),
            )
        })
        .collect()
}

/// Lateral acceleration of the steady-steering circles, m/s² (the linear range).
pub const STEADY_STEERING_AY_MPS2: f64 = 0.5;
/// Largest miss of the full model's path curvature against the driver's prediction at
/// 40 km/h, relative. Measured 0.95 (truck) to 0.99 of the prediction; a two-axle
/// equivalent without the tandem's scrub or the tires' trail gave 0.85 (heavy_duty) and
/// 0.87 (truck).
pub const STEADY_STEERING_TOL_REL: f64 = 0.08;
/// Speeds of the steady-steering rows, km/h: scored at the first, shown at the others
/// (what the linear model leaves out, camber with body roll among it, grows with v²; the
/// driver's learned gain takes it up while cornering).
const STEADY_STEERING_SPEEDS_KMH: [f64; 3] = [40.0, 80.0, 100.0];

/// The full model's steady path curvature over the curvature the driver's steady-state
/// steering predicts, for `vehicle` (held drive) at `speed_kmh`: the steering wheel is set
/// to δ = κ·(l + K_us·v²)·ratio for κ = a_y/v² at [`STEADY_STEERING_AY_MPS2`] (ramped in over
/// 1 s), the speed held, and the yaw rate over the speed read after 10 s. `Err` when the run
/// does not reach its steady state.
pub fn steady_steering_ratio(
    vehicle: &crate::vehicle::Vehicle,
    speed_kmh: f64,
) -> Result<f64, String> {
    let held = vehicle.with_held_drive();
    let v = kmh_to_mps(speed_kmh);
    let dv = DriverVehicle::from_vehicle(&held);
    let kappa = STEADY_STEERING_AY_MPS2 / (v * v);
    let sw_deg =
        (crate::driver::road_wheel_angle_rad(kappa, v, &dv) * dv.steering_ratio).to_degrees();
    let t = super::support::steady(super::support::circle(
        &held,
        &PlaneSurface::default(),
        v,
        sw_deg,
        sw_deg.abs(),
        10.0,
        sim::ModelKind::Full,
        RunSpec::default().step_s,
    )?)?;
    Ok(super::support::tail_mean(&t.yaw_rate_radps, 10) / v / kappa)
}

/// The driver's steady-state steering against the full model for every built-in class.
fn steady_steering() -> Vec<CaseRow> {
    let source = "full model's open-loop circle";
    let mut rows = Vec::new();
    for id in classes::ids() {
        let Some(v) = classes::builtin(id) else {
            continue;
        };
        for (k, kmh) in STEADY_STEERING_SPEEDS_KMH.into_iter().enumerate() {
            let case = format!(
                "{id} at {kmh} km/h, a_y {STEADY_STEERING_AY_MPS2} m/s²: path curvature over \
                 the driver's steady-state prediction"
            );
            rows.push(match steady_steering_ratio(&v, kmh) {
                Ok(ratio) if k == 0 => CaseRow::scored(
                    case,
                    source,
                    Value::num(1.0, "", 3),
                    Value::num(ratio, "", 3),
                    Tolerance::Relative(STEADY_STEERING_TOL_REL),
                ),
                Ok(ratio) => CaseRow::info(
                    case,
                    source,
                    Value::num(1.0, "", 3),
                    Value::num(ratio, "", 3),
                ),
                Err(e) => CaseRow::error(case, source, e),
            });
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validation::Verdict;

    #[test]
    fn every_scored_assumption_case_passes() {
        let g = group(ValidationOptions { quick: true });
        for r in &g.rows {
            eprintln!(
                "{} | {} | {} | {:?}",
                r.case, r.reference, r.ours, r.verdict
            );
        }
        let failed: Vec<_> = g
            .rows
            .iter()
            .filter(|r| r.verdict == Verdict::Fail)
            .collect();
        assert!(failed.is_empty(), "{failed:#?}");
        assert!(g.scored() >= 8);
    }
}
