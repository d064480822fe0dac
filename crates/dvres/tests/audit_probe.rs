//! Exploration (temporary).
use dvres::audit::*;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

#[test]
fn probe() {
    let file = std::env::var("ROAD").unwrap_or("../../road-samples/g31.json".into());
    let text = std::fs::read(&file).expect("road file");
    let road = dvres::road::import(&text, None).expect("road").road;
    let opts = AuditOptions::default();
    let cancel = AtomicBool::new(false);
    let vehs = std::env::var("VEH").unwrap_or("suv,sedan,bus,truck,heavy_duty".into());
    let conds = std::env::var("COND").unwrap_or("dry,icy".into());
    for curve in road.curves() {
        eprintln!("curve {} R {:.0} e {:.3}", curve.curve_no, curve.min_radius_m, curve.superelevation);
        for veh in vehs.split(',') {
            for cond in conds.split(',') {
                let cond: Condition = cond.parse().unwrap();
                let v = dvres::vehicle::classes::builtin(veh).expect("veh");
                let t0 = Instant::now();
                let r = audit_cell(&road, curve, &v, cond, &opts, &|| {}, &cancel);
                match r {
                    Ok(r) => eprintln!("{veh} {cond}: rec {} {:?} {:?} pm {:?} {:?} runs {} took {:?}\n   posted dev {:?} out {:?}", r.recommended_speed_kmh, r.governing_criterion, r.limits, r.point_mass_speed_kmh.map(|v| v.round()), r.consistency, r.runs, t0.elapsed(), r.at_posted_speed.as_ref().map(|m| m.lateral_deviation_max_m), r.at_posted_speed.as_ref().map(|m| m.outcome)),
                    Err(e) => eprintln!("{veh} {cond}: {e}"),
                }
            }
        }
    }
}
