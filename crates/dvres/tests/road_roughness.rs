//! ISO 8608 roughness (seed 003 eq. 8–13): generated profiles have their class's PSD, are
//! deterministic per seed, and have the IRI their spectrum implies.

use dvres::road::iri::{iri_m_per_km, system, SPEED_MPS};
use dvres::road::roughness::{
    estimate_gd_n0_m3, generate_tracks, track_coherence, welch_psd, RoughnessClass,
    GENERATED_SPACING_M, N0_CYCLES_PER_M, N_MAX_CYCLES_PER_M, N_MIN_CYCLES_PER_M,
};

/// Fitted G_d(n₀) of a 3 km generated profile vs the class mean (random-phase spectra:
/// the Welch estimate over ~40 bands scatters by a few per cent).
const TOL_GD_REL: f64 = 0.06;
/// IRI of a 10 km generated profile vs the Gaussian prediction from the spectrum.
const TOL_IRI_REL: f64 = 0.03;

#[test]
fn generated_profiles_have_the_psd_of_their_class() {
    for (i, class) in [
        RoughnessClass::A,
        RoughnessClass::B,
        RoughnessClass::C,
        RoughnessClass::D,
        RoughnessClass::H,
    ]
    .into_iter()
    .enumerate()
    {
        let (left, right) = generate_tracks(class, 11 + i as u64, 3000.0);
        for track in [&left, &right] {
            let gd = estimate_gd_n0_m3(track, GENERATED_SPACING_M).unwrap();
            let rel = (gd - class.gd_n0_m3()).abs() / class.gd_n0_m3();
            assert!(
                rel < TOL_GD_REL,
                "class {class:?}: fitted {gd:e} vs {:e}",
                class.gd_n0_m3()
            );
            assert_eq!(RoughnessClass::from_gd_n0_m3(gd), class);
        }
    }
}

#[test]
fn the_psd_falls_with_waviness_two() {
    let (left, _) = generate_tracks(RoughnessClass::C, 3, 4000.0);
    let psd = welch_psd(&left, GENERATED_SPACING_M, 1024);
    let band = |lo: f64, hi: f64| {
        let v: Vec<f64> = psd
            .iter()
            .filter(|(n, _)| *n >= lo && *n < hi)
            .map(|(_, g)| *g)
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    // One decade apart: a w = 2 spectrum drops by 100 (band means at geometric centres).
    let ratio = band(0.1 / 1.26, 0.1 * 1.26) / band(1.0 / 1.26, 1.0 * 1.26);
    assert!((ratio / 100.0 - 1.0).abs() < 0.25, "decade ratio {ratio}");
}

#[test]
fn generation_is_deterministic_per_seed_and_differs_between_seeds() {
    let a = generate_tracks(RoughnessClass::B, 0, 500.0);
    let b = generate_tracks(RoughnessClass::B, 0, 500.0);
    let c = generate_tracks(RoughnessClass::B, 1, 500.0);
    assert_eq!(a, b);
    assert_ne!(a.0, c.0);
}

#[test]
fn track_coherence_is_one_for_long_waves_and_vanishes_for_short_ones() {
    assert!((track_coherence(0.0, 1.6) - 1.0).abs() < 1e-12);
    assert!(track_coherence(0.01, 1.6) > 0.9);
    assert!(track_coherence(2.0, 1.6) < 1e-5);
    let mut prev = 1.0;
    for i in 1..100 {
        let g = track_coherence(0.03 * i as f64, 1.6);
        assert!(g <= prev + 1e-12);
        prev = g;
    }
}

/// Gaussian prediction of the IRI from a G_d spectrum: IRI = √(2/π)·σ, σ² = ∫|H|² G_slope dn,
/// with the 250 mm moving average (k samples) and the zero-order hold of the E1926 filter.
fn predicted_iri_m_per_km(class: RoughnessClass, dx: f64) -> f64 {
    use nalgebra::{Complex, Matrix4, Vector4};
    let (a, b) = system();
    let ac: Matrix4<Complex<f64>> = a.map(|v| Complex::new(v, 0.0));
    let bc: Vector4<Complex<f64>> = b.map(|v| Complex::new(v, 0.0));
    let k = (0.25 / dx).round().max(1.0);
    let sinc = |x: f64| if x.abs() < 1e-12 { 1.0 } else { x.sin() / x };
    let steps = 20_000;
    let (lo, hi) = (N_MIN_CYCLES_PER_M, N_MAX_CYCLES_PER_M);
    let dn = (hi - lo) / steps as f64;
    let g_slope = (2.0 * std::f64::consts::PI * N0_CYCLES_PER_M).powi(2) * class.gd_n0_m3();
    let mut var = 0.0;
    for i in 0..steps {
        let n = lo + (i as f64 + 0.5) * dn;
        let w = 2.0 * std::f64::consts::PI * n;
        let m = Matrix4::<Complex<f64>>::identity() * Complex::new(0.0, w * SPEED_MPS) - ac;
        let h = m.try_inverse().unwrap() * bc;
        let gain = (h[0] - h[2]).norm() * sinc(w * k * dx / 2.0) * sinc(w * dx / 2.0);
        var += gain * gain * g_slope * dn;
    }
    1000.0 * (2.0 / std::f64::consts::PI).sqrt() * var.sqrt()
}

#[test]
fn iri_of_a_generated_profile_matches_the_prediction_from_its_spectrum() {
    let class = RoughnessClass::B;
    let (left, right) = generate_tracks(class, 5, 10_000.0);
    let predicted = predicted_iri_m_per_km(class, GENERATED_SPACING_M);
    for track in [left, right] {
        let iri = iri_m_per_km(&track, GENERATED_SPACING_M).unwrap();
        assert!(
            (iri / predicted - 1.0).abs() < TOL_IRI_REL,
            "IRI {iri} vs predicted {predicted}"
        );
    }
}
