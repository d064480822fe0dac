//! The vehicle classes against each other on one sharp curve (R 60 m, e 4 %, 40 m
//! transitions): heavy vehicles reach the rollover criterion (LTR ≥ 0.8, seed 003) at lower
//! speeds than cars, and a car on ice is held back by side friction (seed 002 eq. 12).

use std::sync::atomic::AtomicBool;

use dvres::audit::{audit_cell, AuditOptions, Condition, Criterion, CurveResult};
use dvres::road::{import, Road};
use dvres::vehicle::classes;

fn sharp_curve() -> Road {
    let json = r#"{ "name": "sharp curve R 60", "design_speed_kmh": 50, "posted_speed_kmh": 50, "lane_width_m": 3.5,
  "radius_m": [[0, null], [200, null], [240, 60.0], [300, 60.0], [340, null], [600, null]],
  "cross_slope": [[0, -0.02], [200, -0.02], [240, 0.04], [300, 0.04], [340, -0.02], [600, -0.02]],
  "grade": [[0, 0.0], [600, 0.0]],
  "friction_left": [[0, 0.8], [600, 0.8]], "friction_right": [[0, 0.8], [600, 0.8]],
  "roughness": null, "interpolation": { "method": "linear" } }"#;
    import(json.as_bytes(), Some("application/json")).expect("road").road
}

fn cell(road: &Road, vehicle: &str, condition: Condition) -> CurveResult {
    let v = classes::builtin(vehicle).expect("class");
    audit_cell(road, &road.curves()[0], &v, condition, &AuditOptions::default(), &|| {}, &AtomicBool::new(false))
        .expect("audit runs")
}

/// A rollover limit that is not reached below the top of the search counts as above it.
fn rollover_or_top(r: &CurveResult) -> f64 {
    r.limits.rollover_kmh.unwrap_or(f64::INFINITY)
}

#[test]
fn heavy_duty_and_truck_reach_the_rollover_criterion_at_lower_speeds_than_sedan_and_suv() {
    let road = sharp_curve();
    let sedan = cell(&road, "sedan", Condition::Dry);
    let suv = cell(&road, "suv", Condition::Dry);
    let heavy = cell(&road, "heavy_duty", Condition::Dry);
    let truck = cell(&road, "truck", Condition::Dry);
    let cars = rollover_or_top(&sedan).min(rollover_or_top(&suv));
    let heavy_kmh = heavy.limits.rollover_kmh.expect("the 79 t vehicle reaches LTR 0.8 below its top speed");
    assert!(heavy_kmh < cars, "heavy_duty {heavy_kmh} vs cars {cars}");
    assert!(rollover_or_top(&truck) < cars, "truck {:?} vs cars {cars}", truck.limits.rollover_kmh);
    // Heavy vehicles roll before they slide; cars slide first.
    assert!(heavy_kmh < heavy.limits.side_slip_kmh.unwrap_or(f64::INFINITY));
    assert!(sedan.limits.side_slip_kmh.unwrap_or(f64::INFINITY) < rollover_or_top(&sedan));
}

#[test]
fn bus_transfers_more_load_than_the_cars_at_the_posted_speed() {
    let road = sharp_curve();
    let ltr = |v: &str| cell(&road, v, Condition::Dry).at_posted_speed.expect("posted run").ltr_max;
    let (bus, sedan, suv) = (ltr("bus"), ltr("sedan"), ltr("suv"));
    assert!(bus > sedan && bus > suv, "LTR at 50 km/h: bus {bus:.3}, sedan {sedan:.3}, suv {suv:.3}");
}

#[test]
fn suv_on_an_icy_sharp_curve_is_governed_by_side_friction() {
    let road = sharp_curve();
    let icy = cell(&road, "suv", Condition::Icy);
    assert_eq!(icy.governing_criterion, Criterion::SideFriction, "{icy:?}");
    let dry = cell(&road, "suv", Condition::Dry);
    assert!(icy.recommended_speed_kmh < dry.recommended_speed_kmh);
}
