//! Shared helpers of the validation cases: the steady open-loop circle, closed-form inverses.

use crate::road::{import, PlaneSurface, Road};
use crate::sim::open_loop::{OpenLoop, OpenLoopSpec, Signal, SpeedInput};
use crate::sim::{run_with, ModelKind, RunSpec, SimOptions, Telemetry, Termination};
use crate::vehicle::Vehicle;

/// The G31 road of seed 002 §4 (R 287 m, e 5.4 %, MQ interpolation, ISO 8608 class B
/// profile), as `road-samples/g31.json` gives it. Its georeference turns the world frame by
/// 0.3 rad, which no metric depends on.
pub const G31_JSON: &str = include_str!("../../../../road-samples/g31.json");

/// A steady open-loop circle: the steering wheel ramps to `sw_deg` at `ramp_deg_per_s` from
/// 0.5 s, the speed is held by the open-loop PI, the run lasts `secs`. Spin and off-road
/// limits are lifted (a circle leaves the straight lane by design). Returns the telemetry
/// whatever the termination.
#[allow(clippy::too_many_arguments)]
pub fn circle(
    vehicle: &Vehicle,
    road: &PlaneSurface,
    speed_mps: f64,
    sw_deg: f64,
    ramp_deg_per_s: f64,
    secs: f64,
    model: ModelKind,
    step_s: f64,
) -> Result<Telemetry, String> {
    let spec = OpenLoopSpec {
        steer_wheel_deg: Signal::Ramp {
            start_s: 0.5,
            start_value: 0.0,
            rate_per_s: ramp_deg_per_s,
            end_value: sw_deg,
        },
        speed: SpeedInput::Hold,
        kp_per_s: 2.0,
        ki_per_s2: 1.0,
    };
    let mut c = OpenLoop::new(spec, vehicle)?;
    let run = RunSpec {
        initial_speed_mps: speed_mps,
        max_time_s: secs,
        model,
        step_s,
        ..RunSpec::default()
    };
    let opts = SimOptions {
        off_road_limit_m: 1e9,
        spin_heading_deg: 1e9,
        ..SimOptions::default()
    };
    run_with(vehicle, road, &mut c, &run, &opts).map_err(|e| e.to_string())
}

/// The steady state of a circle run: the mean of the last `rows` rows of a signal.
pub fn tail_mean(signal: &[f64], rows: usize) -> f64 {
    let n = signal.len();
    let from = n.saturating_sub(rows.max(1));
    signal[from..].iter().sum::<f64>() / (n - from).max(1) as f64
}

/// A circle that timed out (reached its steady state) or the reason it did not.
pub fn steady(tel: Telemetry) -> Result<Telemetry, String> {
    match tel.termination {
        Termination::Timeout => Ok(tel),
        other => Err(format!("run ended {other:?} before its steady state")),
    }
}

/// Bisection for the root of a monotonic `f` on [lo, hi] (f(lo), f(hi) of opposite signs);
/// `None` when they are not.
pub fn bisect(mut lo: f64, mut hi: f64, tol: f64, f: impl Fn(f64) -> f64) -> Option<f64> {
    let (mut flo, fhi) = (f(lo), f(hi));
    if flo * fhi > 0.0 || !flo.is_finite() || !fhi.is_finite() {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let fm = f(mid);
        if (fm > 0.0) == (flo > 0.0) {
            lo = mid;
            flo = fm;
        } else {
            hi = mid;
        }
        if hi - lo < tol {
            break;
        }
    }
    Some(0.5 * (lo + hi))
}

/// A road of one curve for the audit's closed-loop runs: a tangent, 60 m spirals (radius and
/// superelevation ramp linearly in the spec), an arc of `arc_m`, and the exit, smooth (no
/// roughness) with friction `mu` on both wheel paths.
pub fn arc_road(
    radius_m: f64,
    superelevation: f64,
    arc_m: f64,
    mu: f64,
    speed_kmh: f64,
) -> Result<Road, String> {
    let t0 = 200.0;
    let s1 = t0 + 60.0;
    let s2 = s1 + arc_m;
    let s3 = s2 + 60.0;
    let end = s3 + 200.0;
    let json = format!(
        r#"{{ "name": "arc R {radius_m} e {superelevation}", "design_speed_kmh": {speed_kmh}, "posted_speed_kmh": {speed_kmh}, "lane_width_m": 3.75,
  "radius_m": [[0, null], [{t0}, null], [{s1}, {radius_m}], [{s2}, {radius_m}], [{s3}, null], [{end}, null]],
  "cross_slope": [[0, -0.02], [{t0}, -0.02], [{s1}, {superelevation}], [{s2}, {superelevation}], [{s3}, -0.02], [{end}, -0.02]],
  "grade": [[0, 0.0], [{end}, 0.0]],
  "friction_left": [[0, {mu}], [{end}, {mu}]], "friction_right": [[0, {mu}], [{end}, {mu}]],
  "roughness": null, "interpolation": {{ "method": "linear" }} }}"#
    );
    import(json.as_bytes(), Some("application/json"))
        .map(|i| i.road)
        .map_err(|e| e.to_string())
}
