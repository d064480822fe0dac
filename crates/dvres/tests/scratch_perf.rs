use dvres::tire::TireInput;
use dvres::vehicle::classes;
#[test]
fn perf() {
    let v = classes::builtin("suv").unwrap();
    let t = v.tire_model();
    let n = 2_000_000;
    let t0 = std::time::Instant::now();
    let mut s = 0.0;
    for i in 0..n {
        let f = t.forces(&TireInput { fz_n: 4000.0 + (i % 100) as f64, slip_angle_rad: 0.02, slip_ratio: 0.01, camber_rad: 0.01, road_friction: 0.9, speed_mps: 20.0 });
        s += f.fy_n;
    }
    let el = t0.elapsed().as_secs_f64();
    eprintln!("MF forces: {:.1} ns per call ({s})", el / n as f64 * 1e9);
    let t0 = std::time::Instant::now();
    for i in 0..n { s += t.relaxation_length_m(4000.0 + (i % 100) as f64); }
    eprintln!("relax: {:.1} ns per call ({s})", t0.elapsed().as_secs_f64() / n as f64 * 1e9);
}
