//! Exploration (temporary).
use dvres::audit::*;
use dvres::driver::SpeedMode;
use std::time::Instant;

#[test]
fn probe() {
    let text = std::fs::read("../../road-samples/g31.json").expect("g31");
    let road = dvres::road::import(&text, Some("application/json")).expect("road").road;
    let curve = road.curves()[0].clone();
    eprintln!("{curve:?}");
    let v = dvres::vehicle::classes::builtin("suv").expect("suv");
    let opts = AuditOptions::default();
    for speed in [80.0, 120.0] {
        let t0 = Instant::now();
        let surf = ConditionSurface::new(&road, Condition::Dry);
        let run = simulate_curve(&v, &surf, &curve, SpeedMode::Constant { target_speed_mps: speed / 3.6 }, speed / 3.6, &opts);
        match run {
            Ok(r) => {
                let ev = evaluate_run(&r.telemetry, &surf, &curve, v.width_m(), speed);
                eprintln!("{speed}: {:?} rows {} {:?} demand {:.4} took {:?}", r.telemetry.termination, r.telemetry.len(), ev.metrics, ev.friction_demand_mean, t0.elapsed());
                let t = &r.telemetry;
                for i in (0..t.len()).step_by(100) { eprintln!("  s {:.1} v {:.2} off {:.3} ay {:.2} sw {:.1} ltr {:.3}", t.station_m[i], t.speed_mps[i], t.lateral_offset_m[i], t.ay_mps2[i], t.steer_wheel_deg[i], t.ltr[i]); }
            }
            Err(e) => eprintln!("{speed}: {e}"),
        }
    }
}
