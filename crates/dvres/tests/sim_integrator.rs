//! Integrator choice by measurement, and the DESIGN §5 convergence requirement: halving
//! the step changes F_RMS and LTR_max of a cornering run by < 0.5 %.
//!
//! Run with `--nocapture` to see the accuracy-versus-cost table (error against RK4 at
//! 1 ms, wall time per simulated second).

use crate::sim_support;

use dvres::road::{PlaneSurface, Surface};
use dvres::sim::open_loop::OpenLoop;
use dvres::sim::{run_with, IntegratorKind, RunSpec, SimOptions, Telemetry};
use dvres::vehicle::{classes, Vehicle};
use sim_support::RoughPlane;

/// DESIGN §5: relative change of F_RMS and LTR_max when the step is halved.
const TOL_CONVERGENCE: f64 = 0.005;

/// F_RMS of the total lateral tire force (seed 002 eq. 11) and LTR_max after `from_s`.
fn metrics(t: &Telemetry, from_s: f64) -> (f64, f64) {
    let rows: Vec<usize> = (0..t.len()).filter(|&i| t.t_s[i] >= from_s).collect();
    let f_rms =
        (rows.iter().map(|&i| t.total_fy_n(i).powi(2)).sum::<f64>() / rows.len() as f64).sqrt();
    let ltr_max = rows.iter().map(|&i| t.ltr[i].abs()).fold(0.0, f64::max);
    (f_rms, ltr_max)
}

/// A step-steer-like cornering run: ramp to `sw_deg` in 1 s from t = 0.5 s, hold speed.
#[allow(clippy::too_many_arguments)]
fn corner(
    v: &Vehicle,
    road: &dyn Surface,
    speed: f64,
    sw_deg: f64,
    secs: f64,
    step: f64,
    kind: IntegratorKind,
    fixed_step: bool,
) -> (Telemetry, f64) {
    let spec = sim_support::ramp_steer(sw_deg);
    let mut c = OpenLoop::new(spec, v).expect("valid manoeuvre");
    let run = RunSpec {
        start_station_m: 10.0,
        initial_speed_mps: speed,
        step_s: step,
        max_time_s: secs,
        ..RunSpec::default()
    };
    let opts = SimOptions {
        integrator: kind,
        off_road_limit_m: 1e6,
        step_reference_speed_mps: if fixed_step {
            f64::INFINITY
        } else {
            SimOptions::default().step_reference_speed_mps
        },
        ..SimOptions::default()
    };
    let t0 = std::time::Instant::now();
    let tel = run_with(v, road, &mut c, &run, &opts).expect("stable run");
    (tel, t0.elapsed().as_secs_f64() / secs)
}

fn table(name: &str, v: &Vehicle, road: &dyn Surface, speed: f64, sw: f64, secs: f64) {
    let (reference, _) = corner(v, road, speed, sw, secs, 0.001, IntegratorKind::Rk4, true);
    let (f_ref, l_ref) = metrics(&reference, 1.0);
    eprintln!("{name}: reference RK4 1 ms: F_RMS {f_ref:.1} N, LTR_max {l_ref:.4}");
    for (kind, step) in [
        (IntegratorKind::Rk4, 0.0025),
        (IntegratorKind::Rk4, 0.005),
        (IntegratorKind::Rk4, 0.01),
        (IntegratorKind::Heun, 0.001),
        (IntegratorKind::Heun, 0.0025),
        (IntegratorKind::Heun, 0.005),
        (IntegratorKind::Ros2, 0.005),
        (IntegratorKind::Ros2, 0.01),
    ] {
        let (tel, wall) = corner(v, road, speed, sw, secs, step, kind, true);
        let (f, l) = metrics(&tel, 1.0);
        eprintln!(
            "  {kind:?} {:.1} ms: ΔF_RMS {:+.4} %, ΔLTR_max {:+.4} %, {:.2} ms wall per simulated s ({:.0}× real time)",
            step * 1e3,
            (f / f_ref - 1.0) * 100.0,
            (l / l_ref - 1.0) * 100.0,
            wall * 1e3,
            1.0 / wall
        );
    }
}

#[test]
fn accuracy_versus_cost_of_the_integrators_is_measured() {
    let suv = classes::builtin("suv").expect("class");
    table(
        "suv smooth 25 m/s 40°",
        &suv,
        &PlaneSurface::default(),
        25.0,
        40.0,
        4.0,
    );
    table(
        "suv ISO C 25 m/s 40°",
        &suv,
        &RoughPlane::class_c(400.0, 1),
        25.0,
        40.0,
        4.0,
    );
    table(
        "suv ISO C 50 m/s 10°",
        &suv,
        &RoughPlane::class_c(400.0, 1),
        50.0,
        10.0,
        4.0,
    );
    let hd = classes::builtin("heavy_duty").expect("class");
    table(
        "heavy_duty ISO C 7 m/s 630°",
        &hd,
        &RoughPlane::class_c(400.0, 2),
        7.0,
        630.0,
        6.0,
    );
}

fn halving(v: &Vehicle, road: &dyn Surface, speed: f64, sw: f64, secs: f64) {
    let default_step = RunSpec::default().step_s;
    let (a, _) = corner(
        v,
        road,
        speed,
        sw,
        secs,
        default_step,
        IntegratorKind::Rk4,
        false,
    );
    let (b, _) = corner(
        v,
        road,
        speed,
        sw,
        secs,
        default_step / 2.0,
        IntegratorKind::Rk4,
        false,
    );
    let (fa, la) = metrics(&a, 1.0);
    let (fb, lb) = metrics(&b, 1.0);
    let (df, dl) = ((fa / fb - 1.0).abs(), (la / lb - 1.0).abs());
    eprintln!(
        "{}: halving {default_step} s: ΔF_RMS {:.4} %, ΔLTR_max {:.4} %",
        v.id(),
        df * 100.0,
        dl * 100.0
    );
    assert!(
        df < TOL_CONVERGENCE,
        "{}: F_RMS changes by {:.3} %",
        v.id(),
        df * 100.0
    );
    assert!(
        dl < TOL_CONVERGENCE,
        "{}: LTR_max changes by {:.3} %",
        v.id(),
        dl * 100.0
    );
}

#[test]
fn halving_the_step_changes_f_rms_and_ltr_max_by_less_than_half_a_percent_smooth() {
    halving(
        &classes::builtin("suv").expect("class"),
        &PlaneSurface::default(),
        25.0,
        40.0,
        4.0,
    );
    halving(
        &classes::builtin("truck").expect("class"),
        &PlaneSurface::default(),
        20.0,
        60.0,
        4.0,
    );
}

#[test]
fn halving_the_step_changes_f_rms_and_ltr_max_by_less_than_half_a_percent_on_a_class_c_road() {
    // 45 m/s: the default step is subdivided (travel per step ≤ 0.25 m).
    halving(
        &classes::builtin("suv").expect("class"),
        &RoughPlane::class_c(600.0, 3),
        45.0,
        10.0,
        4.0,
    );
    halving(
        &classes::builtin("suv").expect("class"),
        &RoughPlane::class_c(400.0, 1),
        25.0,
        40.0,
        4.0,
    );
    halving(
        &classes::builtin("heavy_duty").expect("class"),
        &RoughPlane::class_c(400.0, 2),
        7.0,
        630.0,
        6.0,
    );
}

/// The wheel spin–slip rate that the convergence page reports against its closed form: on a
/// linear tire (Cκ load-independent) each station's ω_n = √(n·Cκ·R0²/(J·σκ)), n tires on
/// the station (2 on a dual), σκ half the relaxation length; the largest over the axles.
#[test]
fn spin_slip_rate_matches_the_closed_form_on_a_linear_tire() {
    use dvres::tire::LinearTire;
    use dvres::vehicle::TireSpec;
    let mut p = classes::builtin("truck").expect("truck").params().clone();
    let tire = LinearTire::default();
    p.tire = TireSpec::Linear(tire);
    let v = Vehicle::from_params(p.clone(), None).expect("truck on linear tires");
    let (c_kappa, r0) = (
        tire.longitudinal_stiffness_n,
        tire.carcass.unloaded_radius_m,
    );
    let sigma = (0.5 * tire.carcass.relaxation_length_m).max(0.05);
    let expected = p
        .axles
        .iter()
        .map(|a| {
            let n = if a.dual_spacing_m.is_some() { 2.0 } else { 1.0 };
            (n * c_kappa * r0 * r0 / (a.wheel_inertia_kgm2 * sigma)).sqrt()
        })
        .fold(0.0, f64::max);
    let got = v.spin_slip_rate_radps();
    assert!(
        ((got - expected) / expected).abs() < 1e-6,
        "{got} rad/s vs {expected} rad/s"
    );
}

/// ROS2 at 10 ms against RK4 at 1 ms on a smooth-road corner: F_RMS and LTR_max.
const TOL_ROS2_SMOOTH: f64 = 0.005;

#[test]
fn ros2_at_the_default_step_corners_like_rk4_at_one_millisecond_on_a_smooth_road() {
    for (id, speed, sw) in [("suv", 25.0, 40.0), ("truck", 20.0, 60.0)] {
        let v = classes::builtin(id).expect("class");
        let road = PlaneSurface::default();
        let (reference, _) = corner(&v, &road, speed, sw, 4.0, 0.001, IntegratorKind::Rk4, true);
        let (ros2, _) = corner(&v, &road, speed, sw, 4.0, 0.01, IntegratorKind::Ros2, true);
        let ((f_ref, l_ref), (f, l)) = (metrics(&reference, 1.0), metrics(&ros2, 1.0));
        let (df, dl) = ((f / f_ref - 1.0).abs(), (l / l_ref - 1.0).abs());
        assert!(
            df < TOL_ROS2_SMOOTH,
            "{id}: F_RMS off by {:.3} %",
            df * 100.0
        );
        assert!(
            dl < TOL_ROS2_SMOOTH,
            "{id}: LTR_max off by {:.3} %",
            dl * 100.0
        );
    }
}
