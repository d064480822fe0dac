//! The same input gives a byte-identical report whatever the thread count (DESIGN §2): the
//! plan runs on rayon pools of 1 and 2 threads and the JSON must match byte for byte.
//! Also: progress ends at done = total, and a set cancel flag stops the audit.

#![cfg(feature = "parallel")]
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use dvres::audit::{
    run_audit, AuditError, AuditIntegrator, AuditOptions, AuditPlan, Condition, Progress,
};
use dvres::road::{import, Road, TravelDirection};
use dvres::vehicle::classes;

/// Two short curves (left, then right) so the plan has several cells.
fn two_curves() -> Road {
    let json = r#"{ "name": "two curves", "design_speed_kmh": 70, "posted_speed_kmh": 70, "lane_width_m": 3.5,
  "radius_m": [[0, null], [150, null], [190, 200.0], [260, 200.0], [300, null], [450, null], [490, -250.0], [560, -250.0], [600, null], [750, null]],
  "cross_slope": [[0, -0.02], [150, -0.02], [190, 0.05], [260, 0.05], [300, -0.02], [450, -0.02], [490, -0.05], [560, -0.05], [600, -0.02], [750, -0.02]],
  "grade": [[0, 0.0], [750, 0.0]],
  "friction_left": [[0, 0.7], [750, 0.7]], "friction_right": [[0, 0.7], [750, 0.7]],
  "roughness": { "iso8608_class": "B", "seed": 3 }, "interpolation": { "method": "linear" } }"#;
    import(json.as_bytes(), Some("application/json"))
        .expect("road")
        .road
}

fn plan() -> AuditPlan {
    AuditPlan {
        directions: TravelDirection::both(),
        vehicles: vec![classes::builtin("suv").expect("suv").into()],
        conditions: vec![Condition::Dry, Condition::Wet],
        options: AuditOptions::default(),
    }
}

fn report_json(road: &Road, threads: usize) -> (String, Progress) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    let last = std::sync::Mutex::new(Progress::default());
    let progress = |p: Progress| {
        if let Ok(mut l) = last.lock() {
            if p.done >= l.done {
                *l = p;
            }
        }
    };
    let report = pool
        .install(|| run_audit(road, &plan(), &progress, &AtomicBool::new(false)))
        .expect("audit");
    let p = *last.lock().expect("lock");
    (serde_json::to_string(&report).expect("json"), p)
}

#[test]
fn report_json_is_byte_identical_on_one_and_two_threads() {
    let road = two_curves();
    assert_eq!(road.curves().len(), 2);
    let (one, p1) = report_json(&road, 1);
    let (two, p2) = report_json(&road, 2);
    assert_eq!(one, two, "reports differ between 1 and 2 threads");
    assert_eq!(p1.done, p1.total, "progress ends at total");
    assert_eq!(p1.done, p2.done, "same number of runs");
    assert!(p1.done > 0);
}

#[test]
fn a_set_cancel_flag_stops_the_audit_with_cancelled() {
    let road = two_curves();
    let cancel = AtomicBool::new(false);
    let runs = AtomicU64::new(0);
    let progress = |_: Progress| {
        if runs.fetch_add(1, Ordering::Relaxed) >= 2 {
            cancel.store(true, Ordering::Relaxed);
        }
    };
    let err = run_audit(&road, &plan(), &progress, &cancel).expect_err("cancelled");
    assert_eq!(err, AuditError::Cancelled);
    // Every cell checks the flag before each run: few runs happen after it is set.
    assert!(
        runs.load(Ordering::Relaxed) < 12,
        "{} runs",
        runs.load(Ordering::Relaxed)
    );
}

/// ROS2 against RK4: recommended speeds within one speed step, the truck on both curves.
#[test]
fn a_ros2_audit_recommends_within_one_step_of_rk4_and_says_so() {
    let road = two_curves();
    let audit = |integrator| {
        let plan = AuditPlan {
            directions: vec![TravelDirection::Increasing],
            vehicles: vec![classes::builtin("truck").expect("truck").into()],
            conditions: vec![Condition::Dry],
            options: AuditOptions {
                integrator,
                ..AuditOptions::default()
            },
        };
        run_audit(&road, &plan, &|_| {}, &AtomicBool::new(false)).expect("audit")
    };
    let rk4 = audit(AuditIntegrator::Rk4);
    let ros2 = audit(AuditIntegrator::Ros2);
    let step = AuditOptions::default().speed_step_kmh;
    for (a, b) in rk4.curves.iter().zip(&ros2.curves) {
        for (x, y) in a.results.iter().zip(&b.results) {
            let (va, vb) = (x.recommended_speed_kmh, y.recommended_speed_kmh);
            assert!(
                (va - vb).abs() <= step,
                "curve {}: rk4 {va} km/h, ros2 {vb} km/h",
                a.curve.curve_no
            );
        }
    }
    let names_ros2 =
        |r: &dvres::audit::AuditReport| r.assumptions.notes.iter().any(|n| n.contains("ROS2"));
    assert!(
        names_ros2(&ros2),
        "the ROS2 audit's assumptions do not say so"
    );
    assert!(!names_ros2(&rk4), "the RK4 audit's assumptions name ROS2");
}
