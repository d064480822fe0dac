//! Linear (seed 001 eq. 3), brush (seed 001 eq. 5) and Burckhardt (seed 000) tires against
//! their closed forms.

use dvres::tire::{
    BrushTire, BurckhardtSet, BurckhardtSurface, BurckhardtTire, LinearTire, TireInput, TireModel,
};

const TOL_SMALL_SLIP: f64 = 0.01;
const TOL_SATURATION: f64 = 0.01;
const TOL_CLOSED: f64 = 1e-9;
const FZ_N: f64 = 4500.0;

fn input(alpha: f64, kappa: f64, mu: f64) -> TireInput {
    TireInput {
        fz_n: FZ_N,
        slip_angle_rad: alpha,
        slip_ratio: kappa,
        camber_rad: 0.0,
        road_friction: mu,
        speed_mps: 20.0,
    }
}

#[test]
fn linear_tire_is_exactly_seed_001_eq_3() {
    let t = LinearTire::default();
    for alpha in [-0.3, -0.01, 0.02, 0.5] {
        let f = t.forces(&input(alpha, 0.0, 1.0));
        assert!((f.fy_n - 45_000.0 * alpha).abs() <= TOL_CLOSED * 45_000.0);
    }
    let f = t.forces(&input(0.0, 0.3, 1.0));
    assert!((f.fx_n - 90_000.0 * 0.3).abs() <= TOL_CLOSED * 90_000.0);
    let mut off = input(0.1, 0.1, 1.0);
    off.fz_n = 0.0;
    assert_eq!(t.forces(&off).fy_n, 0.0);
}

#[test]
fn brush_equals_linear_at_a_tenth_of_a_degree() {
    let brush = BrushTire::default();
    let linear = LinearTire::default();
    let alpha = 0.1f64.to_radians();
    for mu in [0.3, 1.2] {
        let b = brush.forces(&input(alpha, 0.0, mu)).fy_n;
        let l = linear.forces(&input(alpha, 0.0, mu)).fy_n;
        assert!(
            (b - l).abs() / l < TOL_SMALL_SLIP,
            "μ {mu}: brush {b}, linear {l}"
        );
    }
}

#[test]
fn brush_follows_seed_001_eq_5_and_saturates_at_mu_fz() {
    let brush = BrushTire::default();
    let mu = 1.2;
    // at λ = 1, i.e. tan α = μFz/(2Cα), Fy = Cα·tan α = μFz/2
    let tan_alpha = mu * FZ_N / (2.0 * 45_000.0);
    let f = brush.forces(&input(tan_alpha.atan(), 0.0, mu)).fy_n;
    assert!((f - mu * FZ_N / 2.0).abs() < TOL_CLOSED * mu * FZ_N, "{f}");
    // λ = 0.5: Fy = Cα·tan α·λ(2 − λ) with tan α = μFz/(2Cα·0.5)
    let tan_alpha = mu * FZ_N / 45_000.0;
    let f = brush.forces(&input(tan_alpha.atan(), 0.0, mu)).fy_n;
    let closed = 45_000.0 * tan_alpha * 0.5 * 1.5;
    assert!((f - closed).abs() < TOL_CLOSED * closed, "{f} vs {closed}");
    // α → 90°: μ·Fz, never above it
    let f = brush.forces(&input(89.9f64.to_radians(), 0.0, mu)).fy_n;
    assert!((f - mu * FZ_N).abs() / (mu * FZ_N) < TOL_SATURATION, "{f}");
    let f = brush
        .forces(&input(-std::f64::consts::FRAC_PI_2, 0.0, mu))
        .fy_n;
    assert!((f + mu * FZ_N).abs() / (mu * FZ_N) < TOL_SATURATION, "{f}");
    for i in 0..=90 {
        for j in -10..=10 {
            let g = brush.forces(&input((i as f64).to_radians(), j as f64 * 0.1, mu));
            assert!(g.fx_n.hypot(g.fy_n) <= mu * FZ_N * (1.0 + 1e-12));
        }
    }
}

#[test]
fn brush_combined_slip_reduces_side_force() {
    let brush = BrushTire::default();
    let alpha = 3f64.to_radians();
    let pure = brush.forces(&input(alpha, 0.0, 0.9)).fy_n;
    let comb = brush.forces(&input(alpha, -0.1, 0.9));
    assert!(
        comb.fy_n < pure && comb.fy_n > 0.0 && comb.fx_n < 0.0,
        "{comb:?}"
    );
}

#[test]
fn burckhardt_peaks_match_the_closed_form_of_each_published_set() {
    // dμ/dλ = C1·C2·e^(−C2λ) − C3 = 0 → λ* = ln(C1C2/C3)/C2; printed values (3 decimals)
    const TOL_PRINTED: f64 = 5e-4;
    let expected = [
        (BurckhardtSet::DryAsphalt, 0.170, 1.170),
        (BurckhardtSet::WetAsphalt, 0.131, 0.801),
        (BurckhardtSet::Snow, 0.060, 0.190),
        (BurckhardtSet::Ice, 1.0, 0.050),
        (BurckhardtSet::DryCobblestone, 0.400, 1.001),
        (BurckhardtSet::WetCobblestone, 0.140, 0.380),
    ];
    for (set, slip, mu) in expected {
        assert!(
            (set.peak_slip() - slip).abs() < TOL_PRINTED,
            "{set:?} λ* {}",
            set.peak_slip()
        );
        assert!(
            (set.peak_mu() - mu).abs() < TOL_PRINTED + 1e-3,
            "{set:?} μ* {}",
            set.peak_mu()
        );
        // the slope vanishes at the peak (unless the peak is at the range end)
        if slip < 1.0 {
            let h = 1e-6;
            let d_at_peak = (set.mu(set.peak_slip() + h) - set.mu(set.peak_slip() - h)) / (2.0 * h);
            assert!(d_at_peak.abs() < 1e-4, "{set:?} slope {d_at_peak}");
        }
    }
}

#[test]
fn burckhardt_limit_values_are_zero_at_no_slip_and_mu_of_one_at_lock() {
    for set in BurckhardtSet::ALL {
        let (c1, c2, c3) = set.coefficients();
        assert_eq!(set.mu(0.0), 0.0);
        let lock = c1 * (1.0 - (-c2).exp()) - c3;
        assert!((set.mu(1.0) - lock).abs() < TOL_CLOSED);
        assert_eq!(set.mu(5.0), set.mu(1.0), "held beyond the fitted range");
    }
    let t = BurckhardtTire {
        surface: BurckhardtSurface::Fixed(BurckhardtSet::DryAsphalt),
        ..BurckhardtTire::default()
    };
    let f = t.forces(&input(0.0, -1.0, 1.0));
    assert!(
        (f.fx_n + 0.7601 * FZ_N).abs() < 1e-3 * FZ_N,
        "locked wheel {f:?}"
    );
}

#[test]
fn burckhardt_scaled_to_the_road_peaks_at_road_mu_times_fz_in_any_direction() {
    let t = BurckhardtTire::default();
    let lam = BurckhardtSet::DryAsphalt.peak_slip();
    for mu in [0.35, 0.82] {
        let fx = t.forces(&input(0.0, lam, mu)).fx_n;
        assert!((fx - mu * FZ_N).abs() < TOL_CLOSED * FZ_N, "{fx}");
        let fy = t.forces(&input(lam.atan(), 0.0, mu)).fy_n;
        assert!((fy - mu * FZ_N).abs() < 1e-6 * FZ_N, "{fy}");
        // combined: magnitude μ(λ_res)·Fz along the slip direction
        let (k, ta) = (0.6 * lam, 0.8 * lam);
        let f = t.forces(&input(ta.atan(), k, mu));
        assert!((f.fx_n.hypot(f.fy_n) - mu * FZ_N).abs() < 1e-6 * FZ_N);
        assert!((f.fy_n / f.fx_n - ta / k).abs() < 1e-9);
    }
    let nearest = BurckhardtTire {
        surface: BurckhardtSurface::NearestSet,
        ..BurckhardtTire::default()
    };
    assert_eq!(nearest.curve_for(0.2).0, BurckhardtSet::Snow);
    assert_eq!(nearest.curve_for(0.8).0, BurckhardtSet::WetAsphalt);
}

#[test]
fn simple_models_round_trip_through_json() {
    let models = [
        TireModel::Linear(LinearTire::default()),
        TireModel::Brush(BrushTire::default()),
        TireModel::Burckhardt(BurckhardtTire::default()),
    ];
    for m in models {
        let json = serde_json::to_string(&m).expect("serialises");
        let back: TireModel = serde_json::from_str(&json).expect("deserialises");
        assert_eq!(back, m, "{json}");
    }
    let from_text: TireModel =
        serde_json::from_str(r#"{"model":"brush","cornering_stiffness_npr":50000}"#)
            .expect("defaults fill the rest");
    assert_eq!(from_text.cornering_stiffness_npr(1000.0), 50_000.0);
}

#[test]
fn invalid_simple_tire_parameters_are_rejected_by_name() {
    let bad: TireModel = serde_json::from_str(r#"{"model":"linear","cornering_stiffness_npr":-5}"#)
        .expect("syntactically valid");
    let err = bad.validate().expect_err("negative stiffness");
    assert!(err.to_string().contains("cornering_stiffness_npr"), "{err}");
    let bad: TireModel =
        serde_json::from_str(r#"{"model":"brush","carcass":{"unloaded_radius_m":0.0}}"#)
            .expect("syntactically valid");
    assert!(bad.validate().is_err());
    assert!(TireModel::Burckhardt(BurckhardtTire::default())
        .validate()
        .is_ok());
}
