//! Exploration (temporary).
use dvres::audit::*;
use dvres::driver::*;

fn env(k: &str, d: f64) -> f64 { std::env::var(k).ok().and_then(|v| v.parse().ok()).unwrap_or(d) }

#[test]
fn probe() {
    let file = std::env::var("ROAD").unwrap_or("../../road-samples/g31.json".into());
    let text = std::fs::read(&file).expect("road file");
    let road = dvres::road::import(&text, None).expect("road").road;
    let curve = road.curves()[0].clone();
    let mut line = String::new();
    let runs = std::env::var("RUNS").unwrap_or("truck:75,truck:85,heavy_duty:60,bus:80,suv:80,sedan:120".into());
    for item in runs.split(',') {
        let (veh, speed) = item.split_once(':').unwrap();
        let speed: f64 = speed.parse().unwrap();
        let v = dvres::vehicle::classes::builtin(veh).expect("veh");
        let dv = DriverVehicle::from_vehicle(&v);
        let surf = ConditionSurface::new(&road, Condition::Dry);
        let p = PreviewParams { preview_time_s: env("PT", 1.0), gain: env("GAIN", 0.8), understeer_learning_s: env("LEARN", 1.0), integral_time_s: env("TI", 4.0), feedforward_lead_s: env("FF", 0.15), min_preview_m: (1.5 * dv.wheelbase_m).max(6.0), ..PreviewParams::default() };
        let params = DriverParams { lateral: LateralLaw::Preview(p), actuator: ActuatorParams { reaction_delay_s: env("DELAY", 0.02), neuromuscular_lag_s: env("LAG", 0.05), ..ActuatorParams::default() }, ..DriverParams::default() };
        let mut d = PreviewDriver::new(dv, params, SpeedMode::Constant { target_speed_mps: speed / 3.6 }).unwrap();
        let spec = dvres::sim::RunSpec { start_station_m: curve.start_station_m - 100.0_f64.max(speed / 3.6 * 3.0), end_station_m: curve.end_station_m + 50.0, initial_speed_mps: speed / 3.6, ..Default::default() };
        let t = dvres::sim::run(&v, &surf, &mut d, &spec).expect("run");
        if std::env::var("TRACE").is_ok() { for i in (0..t.len()).step_by(100) { eprintln!("  s {:.1} v {:.2} off {:.3} r {:.4} sw {:.1} beta {:.2} head {:.3}", t.station_m[i], t.speed_mps[i], t.lateral_offset_m[i], t.yaw_rate_radps[i], t.steer_wheel_deg[i], t.sideslip_deg[i], 0.0); } }
        let ev = evaluate_run(&t, &surf, &curve, v.width_m(), speed);
        line += &format!("{veh}@{speed}: {:.3} {:?} util {:.2} ltr {:.2} axles {:?}\n", ev.metrics.lateral_deviation_max_m, ev.metrics.outcome, ev.metrics.friction_utilisation_max, ev.metrics.ltr_max, ev.metrics.ltr_max_per_axle.iter().map(|x| (x*100.0).round()/100.0).collect::<Vec<_>>());
    }
    eprintln!("RESULT {line}");
}
