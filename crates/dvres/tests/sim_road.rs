//! The full vehicle on a real road (the G31 curve of seed 002 §4, `road-samples/g31.json`):
//! closed loop with the preview driver, on the road engineer's `Road` (MQ alignment, cross
//! slope, ISO 8608 class B profile). Nothing here assumes a plane: every wheel finds its own
//! contact through `surface_at`.
//!
//! Closed form for the banked arc: the tires must supply a_y = v²/R − g·e (small angles), which
//! is what the road-plane accelerometer channel `ay_mps2` reports (DESIGN §7).

use dvres::driver::{DriverParams, DriverVehicle, PreviewDriver, SpeedMode};
use dvres::road::{import, Surface};
use dvres::sim::{run, RunSpec, Termination};
use dvres::units::{kmh_to_mps, G_MPS2};
use dvres::vehicle::classes;

/// Mean a_y on the arc vs v²/R − g·e (profile noise and the driver's corrections average out).
const TOL_AY_REL: f64 = 0.05;

#[test]
fn the_suv_drives_the_g31_curve_and_its_tires_supply_v2_over_r_minus_g_e() {
    let road = import(
        include_bytes!("../../../road-samples/g31.json"),
        Some("application/json"),
    )
    .expect("sample road")
    .road;
    let v = classes::builtin("suv").expect("class");
    let speed = kmh_to_mps(80.0);
    let mode = SpeedMode::Constant {
        target_speed_mps: speed,
    };
    let mut driver = PreviewDriver::new(
        DriverVehicle::from_vehicle(&v),
        DriverParams::default(),
        mode,
    )
    .expect("driver");
    let spec = RunSpec {
        start_station_m: 20.0,
        end_station_m: 650.0,
        initial_speed_mps: speed,
        max_time_s: 60.0,
        ..RunSpec::default()
    };
    let t = run(&v, &road, &mut driver, &spec).expect("stable run");
    assert_eq!(t.termination, Termination::EndReached);
    // The arc proper: stations 230–400 m (R 287 m, e 5.4 %).
    let rows: Vec<usize> = (0..t.len())
        .filter(|&i| t.station_m[i] > 230.0 && t.station_m[i] < 400.0)
        .collect();
    assert!(rows.len() > 500);
    let ay = rows.iter().map(|&i| t.ay_mps2[i]).sum::<f64>() / rows.len() as f64;
    let u = rows.iter().map(|&i| t.speed_mps[i]).sum::<f64>() / rows.len() as f64;
    let c = road.centerline(300.0);
    let expected = u * u * c.curvature_per_m - G_MPS2 * c.cross_slope;
    let offset_max = t
        .lateral_offset_m
        .iter()
        .fold(0.0_f64, |m, x| m.max(x.abs()));
    let ltr_max = t.ltr.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    eprintln!("G31 suv 80 km/h: a_y {ay:.3} m/s² (v²/R − g·e = {expected:.3}), max |offset| {offset_max:.3} m, max |LTR| {ltr_max:.3}");
    assert!(
        (ay / expected - 1.0).abs() < TOL_AY_REL,
        "a_y {ay} vs {expected}"
    );
    assert!(
        offset_max < 1.0,
        "the driver keeps the lane: {offset_max} m"
    );
}
