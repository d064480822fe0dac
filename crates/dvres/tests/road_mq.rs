//! Windowed MQ interpolation (seed 002 eq. 1–5): passes through its samples, reproduces a
//! smooth function between them, does not overshoot a step, stays well conditioned on a
//! 100 km channel.

use dvres::road::mq::{Interpolant, InterpolationMethod, InterpolationParams};

/// Interpolation error allowed at the samples themselves (rounding of 26×26 solves).
const TOL_AT_SAMPLES: f64 = 1e-8;
/// Largest error between samples on a 200 m-wavelength sine sampled every 5 m.
const TOL_SMOOTH: f64 = 2e-4;
/// Overshoot allowed on a step, relative to the step height.
const TOL_OVERSHOOT_REL: f64 = 1e-12;

fn mq() -> InterpolationParams {
    InterpolationParams::default()
}

fn jittered_stations(n: usize, spacing_m: f64) -> Vec<f64> {
    // Deterministic jitter in ±30 % of the spacing.
    (0..n)
        .map(|i| {
            let j = ((i as f64 * 12.9898).sin() * 43758.5453).fract();
            i as f64 * spacing_m + if i == 0 { 0.0 } else { 0.3 * spacing_m * j }
        })
        .collect()
}

#[test]
fn mq_interpolant_passes_through_every_sample_including_window_overlaps() {
    let xs = jittered_stations(400, 5.0);
    let ys: Vec<f64> = xs
        .iter()
        .map(|s| (s / 37.0).sin() + 0.3 * (s / 11.0).cos())
        .collect();
    let f = Interpolant::new(&xs, &ys, &mq()).unwrap();
    assert_eq!(f.method(), InterpolationMethod::Mq);
    for (x, y) in xs.iter().zip(&ys) {
        assert!(
            (f.value_at(*x) - y).abs() < TOL_AT_SAMPLES,
            "at {x}: {} vs {y}",
            f.value_at(*x)
        );
    }
}

#[test]
fn mq_reproduces_a_smooth_function_between_samples_better_than_linear() {
    let wavelength = 200.0;
    let g = |s: f64| (2.0 * std::f64::consts::PI * s / wavelength).sin();
    let xs: Vec<f64> = (0..=600).map(|i| 5.0 * i as f64).collect();
    let ys: Vec<f64> = xs.iter().map(|&s| g(s)).collect();
    let f = Interpolant::new(&xs, &ys, &mq()).unwrap();
    let lin = Interpolant::new(
        &xs,
        &ys,
        &InterpolationParams {
            method: InterpolationMethod::Linear,
            shape_parameter_m: None,
        },
    )
    .unwrap();
    let (mut err_mq, mut err_lin) = (0.0f64, 0.0f64);
    for i in 0..6000 {
        let s = 0.5 * i as f64 + 0.25;
        err_mq = err_mq.max((f.value_at(s) - g(s)).abs());
        err_lin = err_lin.max((lin.value_at(s) - g(s)).abs());
    }
    // Linear interpolation's error bound h²/8·max|g''| = 25/8·(2π/200)².
    let lin_bound = 25.0 / 8.0 * (2.0 * std::f64::consts::PI / wavelength).powi(2);
    assert!(
        err_lin <= lin_bound * 1.0001,
        "linear {err_lin} vs bound {lin_bound}"
    );
    assert!(err_mq < TOL_SMOOTH, "MQ max error {err_mq}");
    assert!(
        err_mq < err_lin / 5.0,
        "MQ {err_mq} should beat linear {err_lin} by 5x"
    );
}

#[test]
fn mq_does_not_overshoot_a_tangent_to_arc_step_in_curvature() {
    let kappa = 1.0 / 300.0;
    let xs: Vec<f64> = (0..=80).map(|i| 5.0 * i as f64).collect();
    let ys: Vec<f64> = xs
        .iter()
        .map(|&s| if s < 200.0 { 0.0 } else { kappa })
        .collect();
    for shape in [None, Some(2.0), Some(25.0)] {
        let p = InterpolationParams {
            method: InterpolationMethod::Mq,
            shape_parameter_m: shape,
        };
        let f = Interpolant::new(&xs, &ys, &p).unwrap();
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..=4000 {
            let v = f.value_at(0.1 * i as f64);
            lo = lo.min(v);
            hi = hi.max(v);
        }
        assert!(
            hi <= kappa * (1.0 + TOL_OVERSHOOT_REL),
            "shape {shape:?}: max {hi}"
        );
        assert!(
            lo >= -kappa * TOL_OVERSHOOT_REL,
            "shape {shape:?}: min {lo}"
        );
    }
}

#[test]
fn a_plateau_between_sparse_design_samples_stays_flat() {
    // The G31 layout: key points only, κ = 1/287 at 210 and 420 m, tangent elsewhere.
    let xs = [0.0, 150.0, 210.0, 420.0, 480.0, 700.0];
    let k = 1.0 / 287.0;
    let ys = [0.0, 0.0, k, k, 0.0, 0.0];
    let f = Interpolant::new(&xs, &ys, &mq()).unwrap();
    for i in 0..=210 {
        let s = 210.0 + i as f64;
        assert!(
            (f.value_at(s) - k).abs() <= k * TOL_OVERSHOOT_REL,
            "at {s}: {}",
            f.value_at(s)
        );
    }
}

#[test]
fn linear_method_is_exactly_piecewise_linear() {
    let xs = [0.0, 10.0, 30.0];
    let ys = [1.0, 3.0, -1.0];
    let p = InterpolationParams {
        method: InterpolationMethod::Linear,
        shape_parameter_m: None,
    };
    let f = Interpolant::new(&xs, &ys, &p).unwrap();
    assert!((f.value_at(5.0) - 2.0).abs() < 1e-15);
    assert!((f.value_at(20.0) - 1.0).abs() < 1e-15);
}

#[test]
fn a_hundred_kilometre_channel_sampled_every_five_metres_stays_well_conditioned() {
    let xs = jittered_stations(20_001, 5.0);
    let ys: Vec<f64> = xs.iter().map(|s| 0.003 * (s / 400.0).sin()).collect();
    let f = Interpolant::new(&xs, &ys, &mq()).unwrap();
    let shapes = f.shape_parameters_m();
    assert!(shapes.len() > 1000, "{} windows", shapes.len());
    assert!(
        shapes.iter().all(|r| (2.5..=6.6).contains(r)),
        "shape parameters outside [h/2, h]"
    );
    for (x, y) in xs.iter().zip(&ys).step_by(7) {
        assert!(
            (f.value_at(*x) - y).abs() < TOL_AT_SAMPLES * 0.003,
            "at {x}"
        );
    }
}
