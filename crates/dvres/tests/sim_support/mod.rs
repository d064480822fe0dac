//! Builders shared by the dvres tests and `benches/sim.rs`: a rough test plane, open-loop
//! manoeuvres, and the location of the third-party tire files.
#![allow(dead_code)]

use dvres::road::{CenterlinePoint, PlaneSurface, Surface, SurfacePoint};
use dvres::sim::open_loop::{OpenLoopSpec, Signal, SpeedInput};
use nalgebra::Vector3;

/// A straight plane (like [`PlaneSurface`]) with a deterministic ISO 8608-like random
/// profile on each wheel path: a sum of sinusoids with random phases whose amplitudes follow
/// the displacement PSD `Gd(n) = Gd(n0)·(n/n0)^−2`, n0 = 0.1 cycle/m, between 0.011 and
/// 2.83 cycle/m (ISO 8608's band for vehicle response), sampled every 0.05 m and
/// interpolated by Catmull-Rom cubics (slope continuous). Class C: Gd(n0) = 256e-6 m³. The two tracks (y > 0 left, y < 0
/// right) are independent; between ±`half_track_m` the height blends linearly.
pub struct RoughPlane {
    /// The smooth plane underneath.
    pub plane: PlaneSurface,
    spacing_m: f64,
    left_m: Vec<f64>,
    right_m: Vec<f64>,
    half_track_m: f64,
}

impl RoughPlane {
    /// A class with displacement PSD `gd_n0_m3` at n0, over `length_m`, tracks `half_track_m`
    /// either side of the centre, from a fixed `seed`.
    pub fn new(gd_n0_m3: f64, length_m: f64, half_track_m: f64, seed: u64) -> Self {
        let spacing_m = 0.05;
        let n = (length_m / spacing_m) as usize + 2;
        let mut state = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut rnd = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64) / ((1u64 << 53) as f64)
        };
        let (n_lo, n_hi, k) = (0.011_f64, 2.83_f64, 300);
        let make = |rnd: &mut dyn FnMut() -> f64| {
            let mut track = vec![0.0; n];
            let ratio = (n_hi / n_lo).powf(1.0 / k as f64);
            for i in 0..k {
                let f0 = n_lo * ratio.powi(i);
                let f1 = f0 * ratio;
                let fc = (f0 * f1).sqrt();
                let gd = gd_n0_m3 * (fc / 0.1).powi(-2);
                let amp = (2.0 * gd * (f1 - f0)).sqrt();
                let phase = std::f64::consts::TAU * rnd();
                for (j, z) in track.iter_mut().enumerate() {
                    *z += amp * (std::f64::consts::TAU * fc * j as f64 * spacing_m + phase).sin();
                }
            }
            track
        };
        let left_m = make(&mut rnd);
        let right_m = make(&mut rnd);
        RoughPlane {
            plane: PlaneSurface {
                length_m,
                ..PlaneSurface::default()
            },
            spacing_m,
            left_m,
            right_m,
            half_track_m,
        }
    }

    /// ISO 8608 class C (Gd(n0) = 256e-6 m³).
    pub fn class_c(length_m: f64, seed: u64) -> Self {
        Self::new(256e-6, length_m, 0.8, seed)
    }

    /// Height and slope of a track at `x`: the Catmull-Rom cubic between samples, as the
    /// road's own profiles (`dvres::road::TrackProfile::height_m`).
    fn track(&self, t: &[f64], x: f64) -> (f64, f64) {
        let u = (x / self.spacing_m).clamp(0.0, (t.len() - 2) as f64);
        let i = u.floor() as usize;
        let f = u - i as f64;
        let (a, b) = (t[i], t[i + 1]);
        let before = if i > 0 { t[i - 1] } else { 2.0 * a - b };
        let after = if i + 2 < t.len() {
            t[i + 2]
        } else {
            2.0 * b - a
        };
        let (ta, tb) = (0.5 * (b - before), 0.5 * (after - a));
        let chord = b - a;
        let c2 = 3.0 * chord - 2.0 * ta - tb;
        let c3 = ta + tb - 2.0 * chord;
        let z = a + f * (ta + f * (c2 + f * c3));
        let dz_du = ta + f * (2.0 * c2 + 3.0 * f * c3);
        (z, dz_du / self.spacing_m)
    }
}

impl Surface for RoughPlane {
    fn profile_spacing_m(&self) -> Option<f64> {
        Some(self.spacing_m)
    }
    fn start_station_m(&self) -> f64 {
        0.0
    }
    fn end_station_m(&self) -> f64 {
        self.plane.length_m
    }
    fn centerline(&self, station_m: f64) -> CenterlinePoint {
        self.plane.centerline(station_m)
    }
    fn surface_at(&self, x_m: f64, y_m: f64, hint: f64) -> SurfacePoint {
        let mut p = self.plane.surface_at(x_m, y_m, hint);
        let (zl, sl) = self.track(&self.left_m, x_m);
        let (zr, sr) = self.track(&self.right_m, x_m);
        let w = ((y_m / self.half_track_m + 1.0) / 2.0).clamp(0.0, 1.0);
        let z = zr + (zl - zr) * w;
        let slope_x = sr + (sl - sr) * w;
        let slope_y = if y_m.abs() < self.half_track_m {
            (zl - zr) / (2.0 * self.half_track_m)
        } else {
            0.0
        };
        p.height_m += z;
        p.normal_world = Vector3::new(
            -(self.plane.grade + slope_x),
            self.plane.cross_slope - slope_y,
            1.0,
        )
        .normalize();
        p
    }
}

/// The cornering manoeuvre of the speed and convergence checks: steering-wheel angle ramped
/// from 0 to `sw_deg` degrees in 1 s from t = 0.5 s, speed held by the open-loop PI.
pub fn ramp_steer(sw_deg: f64) -> OpenLoopSpec {
    OpenLoopSpec {
        steer_wheel_deg: Signal::Ramp {
            start_s: 0.5,
            start_value: 0.0,
            rate_per_s: sw_deg,
            end_value: sw_deg,
        },
        speed: SpeedInput::Hold,
        kp_per_s: 1.0,
        ki_per_s2: 0.3,
    }
}

/// Directory of the third-party `.tir` files: `$ROADAUDIT_SHARED_TIR` when set, else
/// `shared/data/tir` beside the clone (`../../../shared/data/tir` from this crate).
pub fn shared_tir_dir() -> std::path::PathBuf {
    std::env::var_os("ROADAUDIT_SHARED_TIR").map_or_else(
        || std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/tir"),
        std::path::PathBuf::from,
    )
}

/// The text of the third-party `.tir` file `name`; panics, naming the path, when it is
/// missing (the tests that read one are ignored by default and fail rather than skip).
pub fn shared_tir(name: &str) -> String {
    let path = shared_tir_dir().join(name);
    std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (set ROADAUDIT_SHARED_TIR)", path.display()))
}
