//! IRI by the ASTM E1926 quarter car: the transition matrices against the published test
//! vectors, and whole-run values against the quarter car's frequency response.

use dvres::road::iri::{iri_m_per_km, iri_segments_m_per_km, sinusoid_iri_m_per_km, transition};

/// Required agreement with the test vectors and closed forms.
const TOL_REL: f64 = 0.005;

/// ST and PR for dx = 0.25 m from `data/profile/iri_test_vectors.txt` (numbers only).
#[rustfmt::skip]
const ST_025: [[f64; 4]; 4] = [
    [0.9966071, 0.01091514, -0.002083275, 0.0003190145],
    [-0.5563045, 0.9438768, -0.8324721, 0.05064701],
    [0.02153176, 0.002126764, 0.7508714, 0.008221889],
    [3.335013, 0.3376467, -39.12763, 0.4347564],
];
const PR_025: [f64; 4] = [0.005476206, 1.388777, 0.2275969, 35.79262];

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn transition_matrix_and_input_vector_match_the_astm_test_vectors() {
    let (st, pr) = transition(0.25);
    for r in 0..4 {
        for c in 0..4 {
            assert!(
                rel(st[(r, c)], ST_025[r][c]) < TOL_REL,
                "ST[{r}][{c}] {} vs {}",
                st[(r, c)],
                ST_025[r][c]
            );
        }
        assert!(
            rel(pr[r], PR_025[r]) < TOL_REL,
            "PR[{r}] {} vs {}",
            pr[r],
            PR_025[r]
        );
    }
}

fn sinusoid(amplitude_m: f64, wavelength_m: f64, dx_m: f64, length_m: f64) -> Vec<f64> {
    let n = (length_m / dx_m) as usize + 1;
    (0..n)
        .map(|i| amplitude_m * (2.0 * std::f64::consts::PI * i as f64 * dx_m / wavelength_m).sin())
        .collect()
}

#[test]
fn whole_run_iri_of_a_sinusoid_matches_the_quarter_car_frequency_response() {
    for (amp, wavelength, dx) in [(0.005, 10.0, 0.25), (0.01, 25.0, 0.25), (0.002, 4.0, 0.05)] {
        // Long enough for the start transient (≈ 2 s of body motion) to be < 0.1 %.
        let p = sinusoid(amp, wavelength, dx, 8000.0);
        let got = iri_m_per_km(&p, dx).unwrap();
        let expected = sinusoid_iri_m_per_km(amp, wavelength, dx);
        assert!(
            rel(got, expected) < TOL_REL,
            "λ {wavelength} m: {got} vs {expected}"
        );
    }
}

#[test]
fn a_straight_incline_has_zero_iri() {
    let p: Vec<f64> = (0..4000).map(|i| 0.03 * 0.25 * i as f64).collect();
    let iri = iri_m_per_km(&p, 0.25).unwrap();
    assert!(iri.abs() < 1e-9, "{iri}");
}

#[test]
fn iri_is_reported_per_hundred_metres() {
    let p = sinusoid(0.005, 10.0, 0.25, 1000.0);
    let seg = iri_segments_m_per_km(&p, 0.25, 100.0);
    assert_eq!(seg.len(), 10);
    let expected = sinusoid_iri_m_per_km(0.005, 10.0, 0.25);
    // Each 100 m run carries its own start transient: 3 % is the stated allowance.
    for v in seg {
        assert!(rel(v, expected) < 0.03, "{v} vs {expected}");
    }
}

#[test]
fn a_profile_shorter_than_the_initialisation_length_has_no_iri() {
    assert!(iri_m_per_km(&[0.0; 20], 0.25).is_none());
}
