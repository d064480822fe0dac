//! Steady cornering of the full and single-track models against closed forms and seeds.
//!
//! Every run here is open loop on a straight [`PlaneSurface`]: a constant (ramped-in)
//! steering-wheel angle at a held speed, so the vehicle drives a circle. The run's spin and
//! off-road limits are lifted (a circle leaves the straight lane by design).

use dvres::road::PlaneSurface;
use dvres::sim::open_loop::{OpenLoop, OpenLoopSpec, Signal, SpeedInput};
use dvres::sim::{run_with, ModelKind, RunSpec, SimOptions, Telemetry, Termination};
use dvres::tire::{CarcassParams, LinearTire};
use dvres::units::G_MPS2;
use dvres::vehicle::{classes, TireSpec, Vehicle, VehicleParams};

/// Linear range: understeer gradient and yaw-rate gain vs the linear bicycle model.
const TOL_LINEAR_REL: f64 = 0.05;
/// Very stiff suspension: LTR vs 2·h·a_y/(T·g).
const TOL_LTR_REL: f64 = 0.03;

/// Steady circle: ramp to `sw_deg` over 1 s, hold `speed`, run `secs`; last row is steady.
fn circle(
    v: &Vehicle,
    road: &PlaneSurface,
    speed: f64,
    sw_deg: f64,
    secs: f64,
    model: ModelKind,
    step: f64,
) -> Telemetry {
    let spec = OpenLoopSpec {
        steer_wheel_deg: Signal::Ramp {
            start_s: 0.5,
            start_value: 0.0,
            rate_per_s: sw_deg,
            end_value: sw_deg,
        },
        speed: SpeedInput::Hold,
        kp_per_s: 2.0,
        ki_per_s2: 1.0,
    };
    let mut c = OpenLoop::new(spec, v).expect("valid manoeuvre");
    let run = RunSpec {
        initial_speed_mps: speed,
        max_time_s: secs,
        model,
        step_s: step,
        ..RunSpec::default()
    };
    let opts = SimOptions {
        off_road_limit_m: 1e9,
        spin_heading_deg: 1e9,
        ..SimOptions::default()
    };
    let tel = run_with(v, road, &mut c, &run, &opts).expect("stable run");
    assert_eq!(
        tel.termination,
        Termination::Timeout,
        "{}: ended {:?}",
        v.id(),
        tel.termination
    );
    tel
}

fn last(t: &Telemetry) -> usize {
    t.len() - 1
}

/// Linear tires (per tire Cα, no trail) with the class's carcass.
fn with_linear_tires(p: &mut VehicleParams, base: &Vehicle, c_alpha_npr: f64, vertical_scale: f64) {
    let t = base.tire_model();
    p.tire = TireSpec::Linear(LinearTire {
        cornering_stiffness_npr: c_alpha_npr,
        longitudinal_stiffness_n: 1.0e5,
        pneumatic_trail_m: 0.0,
        carcass: CarcassParams {
            unloaded_radius_m: t.unloaded_radius_m(),
            vertical_stiffness_npm: t.vertical_stiffness_npm() * vertical_scale,
            vertical_damping_nspm: t.vertical_damping_nspm() * vertical_scale.sqrt(),
            relaxation_length_m: 0.5,
            nominal_load_n: t.nominal_load_n(),
        },
    });
}

#[test]
fn linear_range_understeer_gradient_and_yaw_gain_match_the_bicycle_model() {
    let base = classes::builtin("sedan").expect("class");
    let mut p = base.params().clone();
    let c_tire = 60_000.0;
    with_linear_tires(&mut p, &base, c_tire, 1.0);
    let v = Vehicle::from_params(p, None).expect("valid");
    let (m, l) = (v.mass_kg(), v.wheelbase_m());
    let a = v.cg_from_front_axle_m();
    let b = l - a;
    let (cf, cr) = (2.0 * c_tire, 2.0 * c_tire);
    // Bicycle model: δ = l/R + K·a_y with K = m/l·(b/C_f − a/C_r), gain r/δ = v/(l + K·v²).
    let k_bicycle = m / l * (b / cf - a / cr);
    for speed in [15.0, 25.0] {
        let tel = circle(
            &v,
            &PlaneSurface::default(),
            speed,
            20.0,
            8.0,
            ModelKind::Full,
            0.0025,
        );
        let n = last(&tel);
        let r = tel.yaw_rate_radps[n];
        let u = tel.speed_mps[n];
        let ay = u * r;
        let mut delta = [0.0; 2];
        v.axle_steer_angles(20.0_f64.to_radians(), &mut delta);
        let k_meas = (delta[0] - l * r / u) / ay;
        let gain = r / delta[0];
        let gain_bicycle = u / (l + k_bicycle * u * u);
        eprintln!(
            "sedan linear tires {speed} m/s: K = {:.5} rad/(m/s²) (bicycle {:.5}), r/δ = {:.4} 1/s (bicycle {:.4})",
            k_meas, k_bicycle, gain, gain_bicycle
        );
        assert!(
            (k_meas / k_bicycle - 1.0).abs() < TOL_LINEAR_REL,
            "understeer gradient {k_meas} vs {k_bicycle}"
        );
        assert!(
            (gain / gain_bicycle - 1.0).abs() < TOL_LINEAR_REL,
            "yaw gain {gain} vs {gain_bicycle}"
        );
    }
}

#[test]
fn with_a_very_stiff_suspension_the_steady_ltr_is_two_h_ay_over_t_g() {
    let base = classes::builtin("sedan").expect("class");
    let mut p = base.params().clone();
    for a in &mut p.axles {
        a.spring_npm *= 200.0;
        a.damper_nspm *= 14.0;
    }
    with_linear_tires(&mut p, &base, 60_000.0, 200.0);
    let v = Vehicle::from_params(p, None).expect("valid");
    let tel = circle(
        &v,
        &PlaneSurface::default(),
        20.0,
        30.0,
        6.0,
        ModelKind::Full,
        0.0005,
    );
    let n = last(&tel);
    let ay = tel.speed_mps[n] * tel.yaw_rate_radps[n];
    let expected = 2.0 * v.cg_height_m() * ay / (v.track_m(0) * G_MPS2);
    eprintln!(
        "stiff sedan: a_y {ay:.3} m/s², LTR {:.4}, 2·h·a_y/(T·g) = {expected:.4}, roll {:.3}°",
        tel.ltr[n], tel.roll_deg[n]
    );
    assert!(
        (tel.ltr[n] / expected - 1.0).abs() < TOL_LTR_REL,
        "LTR {} vs {expected}",
        tel.ltr[n]
    );
}

#[test]
fn roll_gradients_of_the_classes_are_reported_and_plausible() {
    // (class, speed m/s, steering-wheel angle °, plausible roll-gradient band deg/g)
    let cases = [
        ("sedan", 20.0, 30.0, (3.0, 7.0)),
        ("suv", 20.0, 30.0, (3.0, 7.0)),
        ("bus", 15.0, 90.0, (3.0, 10.0)),
        ("truck", 15.0, 90.0, (4.0, 12.0)),
        ("heavy_duty", 7.0, 180.0, (10.0, 40.0)),
    ];
    for (id, speed, sw, (lo, hi)) in cases {
        let v = classes::builtin(id).expect("class");
        let tel = circle(
            &v,
            &PlaneSurface::default(),
            speed,
            sw,
            8.0,
            ModelKind::Full,
            0.0025,
        );
        let n = last(&tel);
        let ay_g = tel.speed_mps[n] * tel.yaw_rate_radps[n] / G_MPS2;
        let gradient = tel.roll_deg[n] / ay_g;
        eprintln!(
            "{id}: roll gradient {gradient:.2} deg/g (a_y {:.3} g, roll {:.2}°, LTR {:.3})",
            ay_g, tel.roll_deg[n], tel.ltr[n]
        );
        assert!(
            gradient > lo && gradient < hi,
            "{id}: roll gradient {gradient:.2} deg/g outside {lo}–{hi}"
        );
    }
}

#[test]
fn seed_001_single_track_circles_match_the_steady_state_of_its_equations_within_2_percent() {
    // The validation page's seed 001 group: each circle against the steady state of seed 001
    // eq. 1–5 (±2 %, `TOL_CLOSED_FORM_REL`) and against the seed's published radii
    // (`TOL_PUBLISHED_REL`, whose reason is the seed's unstated steering ratio and rounding).
    let g = dvres::validation::seed001::group(dvres::validation::ValidationOptions::default());
    let closed_form: Vec<_> = g
        .rows
        .iter()
        .filter(|r| r.source.starts_with("steady state"))
        .collect();
    assert_eq!(closed_form.len(), 4, "four circles against the closed form");
    for r in &g.rows {
        eprintln!(
            "{}: ours {} vs {} ({}) {:?}",
            r.case, r.ours, r.reference, r.source, r.verdict
        );
        assert!(
            r.verdict != dvres::validation::Verdict::Fail,
            "{}: {} vs {} ({})",
            r.case,
            r.ours,
            r.reference,
            r.source
        );
    }
    assert_eq!(
        dvres::validation::seed001::TOL_CLOSED_FORM_REL,
        0.02,
        "the closed-form tolerance the page states"
    );
    let (lin180, brush180) = (
        radius_of(&g, "linear", "180"),
        radius_of(&g, "brush", "180"),
    );
    assert!(
        brush180 > lin180,
        "the brush circle is the larger (seed 001)"
    );
    let (lin40, brush40) = (radius_of(&g, "linear", "40"), radius_of(&g, "brush", "40"));
    assert!(
        (brush40 / lin40 - 1.0).abs() < 0.02,
        "40°: no significant difference (seed 001)"
    );
}

/// Our radius of the seed 001 circle with `tire` tires at δ_sw `sw` from the validation rows.
fn radius_of(g: &dvres::validation::Group, tire: &str, sw: &str) -> f64 {
    g.rows
        .iter()
        .find(|r| {
            r.case.contains(&format!("{tire} tires")) && r.case.contains(&format!("δ_sw {sw}°"))
        })
        .and_then(|r| r.ours.number())
        .expect("a circle row")
}

/// Seed 003 table 5: steady-cornering LTR of the 79 t vehicle by steering-wheel angle (rows,
/// [`TABLE5_SW_DEG`]) and speed (columns, [`TABLE5_SPEEDS_MPS`]); 1.00 marks a rollover.
const TABLE5_LTR: [[f64; 6]; 7] = [
    [0.06, 0.14, 0.24, 0.27, 0.34, 0.48],
    [0.08, 0.21, 0.34, 0.42, 0.52, 0.73],
    [0.14, 0.27, 0.45, 0.57, 0.70, 1.00],
    [0.17, 0.32, 0.56, 0.72, 1.00, 1.00],
    [0.20, 0.39, 0.69, 1.00, 1.00, 1.00],
    [0.23, 0.46, 0.80, 1.00, 1.00, 1.00],
    [0.26, 0.51, 1.00, 1.00, 1.00, 1.00],
];
/// Speeds of table 5, m/s.
const TABLE5_SPEEDS_MPS: [f64; 6] = [5.0, 7.0, 9.0, 10.0, 11.0, 13.0];
/// Steering-wheel angles of table 5, degrees.
const TABLE5_SW_DEG: [f64; 7] = [180.0, 270.0, 360.0, 450.0, 540.0, 630.0, 720.0];
/// RMS error over the 29 cells where the seed's vehicle stays upright: as close as the
/// seed's own response surface fits them (eq. 20, SSE 0.0266 over 29 points → RMS 0.030).
const TABLE5_RMS_TOL: f64 = 0.03;
/// Largest error of one upright cell: [`TABLE5_CELL_ABS`] + [`TABLE5_CELL_REL`] × the
/// seed's value.
fn table5_cell_tol(seed: f64) -> f64 {
    TABLE5_CELL_ABS + TABLE5_CELL_REL * seed
}
/// The table rounds to 0.01 and the seed drove on a class C road (< 0.02 on a steady LTR,
/// `vehicles/README.md`); our run is on a smooth plane.
const TABLE5_CELL_ABS: f64 = 0.03;
/// At a fixed steering-wheel angle the LTR scales with a_y, and a_y per steering-wheel angle
/// with the steering gear, which the seed does not publish (ours: a constant ratio with
/// multi-axle Ackermann): the largest lateral-acceleration error of its own model against its
/// test is 10.1 %
/// (seed 003 §"Model validation").
const TABLE5_CELL_REL: f64 = 0.1;
/// Where the seed's vehicle rolls over, ours rolls over too or is at least this near lift-off.
const TABLE5_ROLLOVER_LTR: f64 = 0.9;

/// Seed 003's cornering test: speed held by the PI, steering wheel ramped to `sw_deg` over 3 s
/// (its stage 2, 25–28 s), then held; steady LTR = the mean |LTR| of the last second, or 1
/// when the run ends in a rollover (roll > 50°, as the seed).
fn table5_cell(v: &Vehicle, speed: f64, sw_deg: f64) -> f64 {
    let spec = OpenLoopSpec {
        steer_wheel_deg: Signal::Ramp {
            start_s: 1.0,
            start_value: 0.0,
            rate_per_s: sw_deg / 3.0,
            end_value: sw_deg,
        },
        speed: SpeedInput::Hold,
        kp_per_s: 2.0,
        ki_per_s2: 1.0,
    };
    let mut c = OpenLoop::new(spec, v).expect("valid");
    let run = RunSpec {
        initial_speed_mps: speed,
        max_time_s: 14.0,
        ..RunSpec::default()
    };
    let opts = SimOptions {
        off_road_limit_m: 1e9,
        spin_heading_deg: 1e9,
        ..SimOptions::default()
    };
    let tel = run_with(v, &PlaneSurface::default(), &mut c, &run, &opts).expect("stable run");
    match tel.termination {
        Termination::Rollover => 1.0,
        Termination::Timeout => {
            let last_s = tel.len() - 100;
            tel.ltr[last_s..].iter().map(|l| l.abs()).sum::<f64>() / 100.0
        }
        other => panic!("{speed} m/s {sw_deg}°: ended {other:?}"),
    }
}

#[test]
fn heavy_duty_reproduces_seed_003_table_5_and_rolls_over_where_the_seed_does() {
    let v = classes::builtin("heavy_duty").expect("class");
    let (mut sq, mut n) = (0.0, 0);
    for (row, &sw) in TABLE5_LTR.iter().zip(TABLE5_SW_DEG.iter()) {
        let mut line = format!("{sw:>4}°");
        for (&seed, &speed) in row.iter().zip(TABLE5_SPEEDS_MPS.iter()) {
            let ours = table5_cell(&v, speed, sw);
            line += &format!("  {ours:.2}/{seed:.2}");
            if seed < 1.0 {
                assert!(
                    (ours - seed).abs() < table5_cell_tol(seed),
                    "{speed} m/s {sw}°: LTR {ours:.3} vs table 5 {seed}"
                );
                sq += (ours - seed).powi(2);
                n += 1;
            } else {
                assert!(
                    ours >= TABLE5_ROLLOVER_LTR,
                    "{speed} m/s {sw}°: the seed rolls over, ours LTR {ours:.3}"
                );
            }
        }
        eprintln!("{line}   (ours/seed)");
    }
    let rms = (sq / n as f64).sqrt();
    eprintln!("RMS error over {n} upright cells: {rms:.4}");
    assert!(rms < TABLE5_RMS_TOL, "RMS {rms:.4}");
}

/// What the driver knows of the vehicle's steady-state steering (the linear N-axle
/// single-track model with tandem scrub and pneumatic trail,
/// `Vehicle::steady_state_steering`) predicts the path curvature the full model drives at
/// 40 km/h and a_y 0.5 m/s², for every class (Magic Formula tires, aligning moments on);
/// figures at `STEADY_STEERING_TOL_REL`.
#[test]
fn the_drivers_steady_state_steering_predicts_the_full_models_circle() {
    use dvres::validation::assumptions::{steady_steering_ratio, STEADY_STEERING_TOL_REL};
    let mut misses = Vec::new();
    for id in classes::ids() {
        let v = classes::builtin(id).expect("class");
        match steady_steering_ratio(&v, 40.0) {
            Ok(ratio) if (ratio - 1.0).abs() <= STEADY_STEERING_TOL_REL => {}
            other => misses.push(format!("{id}: {other:?}")),
        }
    }
    assert!(
        misses.is_empty(),
        "curvature over the prediction: {misses:?}"
    );
}
