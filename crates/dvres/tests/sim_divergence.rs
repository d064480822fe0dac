//! A NaN or runaway state ends the run with `SimError::Diverged` naming the time and the
//! state — never a panic, never a silent telemetry full of NaN.

use dvres::road::{CenterlinePoint, PlaneSurface, Surface, SurfacePoint};
use dvres::sim::open_loop::OpenLoop;
use dvres::sim::{run, Command, Controller, ModelKind, Observation, RunSpec, SimError};
use dvres::vehicle::classes;

/// A plane whose surface misbehaves beyond `from_m`: NaN height, or a 5 m wall.
struct BrokenRoad {
    plane: PlaneSurface,
    from_m: f64,
    wall: bool,
}

impl Surface for BrokenRoad {
    fn start_station_m(&self) -> f64 {
        0.0
    }
    fn end_station_m(&self) -> f64 {
        1000.0
    }
    fn centerline(&self, s: f64) -> CenterlinePoint {
        self.plane.centerline(s)
    }
    fn surface_at(&self, x: f64, y: f64, hint: f64) -> SurfacePoint {
        let mut p = self.plane.surface_at(x, y, hint);
        if x > self.from_m {
            p.height_m = if self.wall { 5.0 } else { f64::NAN };
        }
        p
    }
}

fn spec(model: ModelKind) -> RunSpec {
    RunSpec {
        start_station_m: 10.0,
        end_station_m: 900.0,
        initial_speed_mps: 20.0,
        max_time_s: 30.0,
        model,
        ..RunSpec::default()
    }
}

#[test]
fn a_nan_road_height_ends_the_run_with_diverged_at_the_time_it_happened() {
    let v = classes::builtin("suv").expect("class");
    let road = BrokenRoad {
        plane: PlaneSurface::default(),
        from_m: 50.0,
        wall: false,
    };
    let mut c = OpenLoop::constant(0.0, &v);
    match run(&v, &road, &mut c, &spec(ModelKind::Full)) {
        Err(SimError::Diverged { t_s, what }) => {
            // The front wheels reach x = 50 m about 1.9 s after the start at 20 m/s.
            assert!(t_s > 1.5 && t_s < 2.5, "t = {t_s} s ({what})");
            assert!(!what.is_empty());
        }
        other => panic!("expected Diverged, got {other:?}"),
    }
}

#[test]
fn a_runaway_state_is_diverged_not_a_panic() {
    let v = classes::builtin("suv").expect("class");
    let road = BrokenRoad {
        plane: PlaneSurface::default(),
        from_m: 50.0,
        wall: true,
    };
    let mut c = OpenLoop::constant(0.0, &v);
    let err =
        run(&v, &road, &mut c, &spec(ModelKind::Full)).expect_err("a 5 m wall is not drivable");
    match err {
        SimError::Diverged { t_s, what } => assert!(t_s > 1.0 && t_s < 3.0, "t = {t_s} s ({what})"),
        other => panic!("expected Diverged, got {other:?}"),
    }
}

/// A controller that returns NaN after one second.
struct NanDriver;
impl Controller for NanDriver {
    fn command(&mut self, obs: &Observation, _road: &dyn Surface, _dt_s: f64) -> Command {
        Command {
            steer_wheel_rad: if obs.t_s > 1.0 { f64::NAN } else { 0.0 },
            ..Command::default()
        }
    }
}

#[test]
fn a_nan_command_is_diverged_in_both_models() {
    let v = classes::builtin("sedan").expect("class");
    for model in [ModelKind::Full, ModelKind::SingleTrack] {
        let err = run(&v, &PlaneSurface::default(), &mut NanDriver, &spec(model))
            .expect_err("NaN command");
        assert!(
            matches!(err, SimError::Diverged { t_s, .. } if (t_s - 1.01).abs() < 0.011),
            "{model:?}: {err}"
        );
    }
}

#[test]
fn a_step_that_does_not_divide_the_telemetry_period_is_rejected() {
    let v = classes::builtin("sedan").expect("class");
    let mut c = OpenLoop::constant(0.0, &v);
    let bad = RunSpec {
        step_s: 0.003,
        ..spec(ModelKind::Full)
    };
    assert!(matches!(
        run(&v, &PlaneSurface::default(), &mut c, &bad),
        Err(SimError::InvalidSpec(_))
    ));
}
