//! The run loop's contract: rows every T = 0.01 s, every channel filled, labels, termination,
//! determinism, and safety for use from many threads.

use dvres::road::PlaneSurface;
use dvres::sim::open_loop::{OpenLoop, OpenLoopSpec, Signal, SpeedInput};
use dvres::sim::{run, ModelKind, RunSpec, Telemetry, Termination};
use dvres::vehicle::{classes, Vehicle};

/// Rows are recorded at exactly k·T.
const TOL_TIME_S: f64 = 1e-9;
/// A held speed stays within this of its target on a flat straight road, m/s.
const TOL_SPEED_MPS: f64 = 0.05;

fn straight(v: &Vehicle, model: ModelKind) -> Telemetry {
    let mut c = OpenLoop::constant(0.0, v);
    let spec = RunSpec {
        start_station_m: 5.0,
        end_station_m: 105.0,
        initial_speed_mps: 20.0,
        max_time_s: 20.0,
        model,
        ..RunSpec::default()
    };
    run(v, &PlaneSurface::default(), &mut c, &spec).expect("run")
}

#[test]
fn a_straight_run_records_every_channel_every_ten_milliseconds_until_the_end_station() {
    for id in classes::ids() {
        let v = classes::builtin(id).expect("class");
        let t = straight(&v, ModelKind::Full);
        assert_eq!(t.termination, Termination::EndReached, "{id}");
        let n = t.len();
        assert!(
            (n as f64 * 0.01 - 5.0).abs() < 0.1,
            "{id}: {n} rows for 100 m at 20 m/s"
        );
        for (i, ts) in t.t_s.iter().enumerate() {
            assert!((ts - i as f64 * 0.01).abs() < TOL_TIME_S);
        }
        for col in [
            &t.station_m,
            &t.x_m,
            &t.y_m,
            &t.speed_mps,
            &t.lateral_offset_m,
            &t.ay_mps2,
            &t.yaw_rate_radps,
            &t.sideslip_deg,
            &t.roll_deg,
            &t.pitch_deg,
            &t.steer_wheel_deg,
            &t.ltr,
        ] {
            assert_eq!(col.len(), n);
            assert!(col.iter().all(|x| x.is_finite()));
        }
        assert_eq!(t.ltr_axle.len(), v.axle_count());
        assert_eq!(t.tires.len(), v.tire_count());
        assert_eq!(
            t.tires.iter().map(|c| c.label.clone()).collect::<Vec<_>>(),
            v.tire_labels()
        );
        for c in &t.tires {
            for ch in [
                &c.fz_n,
                &c.fy_n,
                &c.fx_n,
                &c.alpha_deg,
                &c.kappa,
                &c.util,
                &c.friction,
            ] {
                assert_eq!(ch.len(), n, "{id} {}", c.label);
            }
        }
        assert!(
            (t.speed_mps[n - 1] - 20.0).abs() < TOL_SPEED_MPS,
            "{id}: speed {}",
            t.speed_mps[n - 1]
        );
        let mut csv = String::new();
        t.write_csv(&mut csv);
        assert_eq!(csv.lines().count(), n + 1);
    }
}

#[test]
fn dual_tires_are_labelled_outer_before_inner() {
    let v = classes::builtin("truck").expect("class");
    assert_eq!(
        v.tire_labels(),
        ["1L", "1R", "2Lo", "2Li", "2Ro", "2Ri", "3Lo", "3Li", "3Ro", "3Ri"]
    );
    assert_eq!(
        classes::builtin("heavy_duty").expect("class").tire_count(),
        16
    );
}

#[test]
fn the_single_track_model_reports_one_tire_per_axle_labelled_by_number() {
    let v = classes::builtin("bus").expect("class");
    let t = straight(&v, ModelKind::SingleTrack);
    assert_eq!(t.termination, Termination::EndReached);
    assert_eq!(
        t.tires.iter().map(|c| c.label.as_str()).collect::<Vec<_>>(),
        ["1", "2"]
    );
    let w: f64 = t.tires.iter().map(|c| c.fz_n[0]).sum();
    assert!((w / (v.mass_kg() * dvres::units::G_MPS2) - 1.0).abs() < 1e-9);
}

#[test]
fn the_same_run_gives_identical_telemetry_and_runs_in_parallel_threads() {
    let v = classes::builtin("suv").expect("class");
    let go = |v: &Vehicle| {
        let spec = OpenLoopSpec {
            steer_wheel_deg: Signal::Sine {
                offset: 0.0,
                amplitude: 30.0,
                frequency_hz: 0.5,
                start_s: 0.2,
            },
            speed: SpeedInput::Hold,
            kp_per_s: 1.0,
            ki_per_s2: 0.3,
        };
        let mut c = OpenLoop::new(spec, v).expect("valid");
        let run_spec = RunSpec {
            start_station_m: 5.0,
            end_station_m: 150.0,
            initial_speed_mps: 25.0,
            ..RunSpec::default()
        };
        run(v, &PlaneSurface::default(), &mut c, &run_spec).expect("run")
    };
    let a = go(&v);
    let handles: Vec<_> = (0..2)
        .map(|_| {
            let v = v.clone();
            std::thread::spawn(move || go(&v))
        })
        .collect();
    for h in handles {
        assert_eq!(h.join().expect("thread"), a);
    }
}

#[test]
fn an_open_loop_target_speed_ramp_is_followed_with_the_engine_and_brakes() {
    let v = classes::builtin("sedan").expect("class");
    let spec = OpenLoopSpec {
        steer_wheel_deg: Signal::Constant { value: 0.0 },
        speed: SpeedInput::Target {
            signal: Signal::Series {
                points: vec![[0.0, 15.0], [4.0, 25.0], [8.0, 25.0], [11.0, 15.0]],
            },
        },
        kp_per_s: 1.0,
        ki_per_s2: 0.3,
    };
    let mut c = OpenLoop::new(spec, &v).expect("valid");
    let run_spec = RunSpec {
        start_station_m: 5.0,
        initial_speed_mps: 15.0,
        max_time_s: 14.0,
        ..RunSpec::default()
    };
    let t = run(&v, &PlaneSurface::default(), &mut c, &run_spec).expect("run");
    let at = |s: f64| t.speed_mps[(s / 0.01) as usize];
    assert!((at(7.5) - 25.0).abs() < 0.5, "accelerated to {}", at(7.5));
    assert!((at(13.5) - 15.0).abs() < 0.5, "braked to {}", at(13.5));
}

#[test]
fn hard_braking_to_a_stop_stays_stable_at_the_largest_step() {
    // The wheel-spin treatment (slip relaxation state + rate-limited brake regularisation)
    // keeps explicit RK4 stable at 10 ms even through lock-up and standstill.
    for id in ["sedan", "truck"] {
        let v = classes::builtin(id).expect("class");
        let spec = OpenLoopSpec {
            steer_wheel_deg: Signal::Constant { value: 0.0 },
            speed: SpeedInput::Target {
                signal: Signal::Step {
                    time_s: 0.5,
                    before: 20.0,
                    after: 0.0,
                },
            },
            kp_per_s: 5.0,
            ki_per_s2: 0.0,
        };
        let mut c = OpenLoop::new(spec, &v).expect("valid");
        let run_spec = RunSpec {
            start_station_m: 5.0,
            initial_speed_mps: 20.0,
            max_time_s: 20.0,
            step_s: 0.01,
            ..RunSpec::default()
        };
        let t = run(&v, &PlaneSurface::default(), &mut c, &run_spec).expect("stable run");
        assert_eq!(t.termination, Termination::Stalled, "{id}");
        let n = t.len() - 1;
        eprintln!(
            "{id}: stopped after {:.2} s, {:.1} m",
            t.t_s[n],
            t.station_m[n] - 5.0
        );
        // No faster than the tires allow (μ = 1 here, plus drag): a stop from 20 m/s takes ≥ 2 s.
        assert!(t.t_s[n] > 2.0, "{id}: {} s", t.t_s[n]);
    }
}
