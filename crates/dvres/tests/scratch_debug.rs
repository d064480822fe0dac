use dvres::road::PlaneSurface;
use dvres::sim::{open_loop::{OpenLoop, OpenLoopSpec, Signal, SpeedInput}, run_with, RunSpec, SimOptions};
use dvres::vehicle::classes;
#[test]
fn debug() {
    for (id, v0, sw, secs) in [("heavy_duty", 7.0, 630.0, 15.0), ("heavy_duty", 9.0, 630.0, 15.0), ("heavy_duty", 10.0, 630.0, 15.0), ("heavy_duty", 7.0, 180.0, 15.0), ("heavy_duty", 11.0, 180.0, 15.0)] {
        let v = classes::builtin(id).unwrap();
        let road = PlaneSurface::default();
        let spec = OpenLoopSpec { steer_wheel_deg: Signal::Ramp { start_s: 1.0, start_value: 0.0, rate_per_s: sw / 3.0, end_value: sw }, speed: SpeedInput::Hold, kp_per_s: 1.0, ki_per_s2: 0.3 };
        let mut c = OpenLoop::new(spec, &v).unwrap();
        let run = RunSpec { initial_speed_mps: v0, max_time_s: secs, ..RunSpec::default() };
        let opts = SimOptions { off_road_limit_m: 1e6, spin_heading_deg: 1e9, ..SimOptions::default() };
        match run_with(&v, &road, &mut c, &run, &opts) {
            Ok(t) => { let n = t.len()-1; let ay = t.speed_mps[n]*t.yaw_rate_radps[n];
               eprintln!("{id} v {v0} sw {sw}: term {:?} t {:.1} speed {:.2} ay_acc {:.3} v*r {:.3} R {:.1} roll {:.2} deg ({:.2} deg/g) ltr {:.3} ltr_axles {:?} beta {:.2}", t.termination, t.t_s[n], t.speed_mps[n], t.ay_mps2[n], ay, t.speed_mps[n]/t.yaw_rate_radps[n], t.roll_deg[n], t.roll_deg[n]/(ay/9.80665), t.ltr[n], t.ltr_axle.iter().map(|a| (a[n]*1000.0).round()/1000.0).collect::<Vec<_>>(), t.sideslip_deg[n]); }
            Err(e) => eprintln!("{id} ERR {e}"),
        }
    }
}
