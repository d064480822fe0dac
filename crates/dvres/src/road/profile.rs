//! Longitudinal profiles per wheel track — measured (DESIGN §4 `profile`, e.g. APL) or
//! generated (ISO 8608, [`super::roughness`]) — as the heights the wheels roll over.
//!
//! A measured profile is an elevation record in mm; it may carry the absolute elevation of
//! the road (hundreds of metres). The alignment already supplies elevation from the grade,
//! so each track is **detrended** (its least-squares straight line removed) before it is
//! added to the surface: what remains is unevenness. IRI and PSD are insensitive to that
//! line, so they are computed on the same detrended tracks. Outside the profile's range the
//! road is smooth (height 0). Stored as `f32` metres: 100 km at 0.1 m is 8 MB, and f32
//! resolves 0.1 µm on detrended unevenness.

use super::roughness::{generate_tracks, RoughnessClass, GENERATED_SPACING_M};
use super::spec::MeasuredProfile;

/// Heights of the two wheel tracks at a uniform spacing, m, relative to the alignment.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackProfile {
    start_m: f64,
    spacing_m: f64,
    inv_spacing_m: f64,
    left_m: Vec<f32>,
    right_m: Vec<f32>,
}

fn detrend_m(values_mm: &[f64]) -> Vec<f32> {
    let n = values_mm.len() as f64;
    let um = (n - 1.0) / 2.0;
    let mean = values_mm.iter().sum::<f64>() / n;
    let suu: f64 = (0..values_mm.len()).map(|i| (i as f64 - um).powi(2)).sum();
    let slope = if suu > 0.0 {
        values_mm
            .iter()
            .enumerate()
            .map(|(i, z)| (i as f64 - um) * (z - mean))
            .sum::<f64>()
            / suu
    } else {
        0.0
    };
    values_mm
        .iter()
        .enumerate()
        .map(|(i, z)| ((z - mean - slope * (i as f64 - um)) * 1e-3) as f32)
        .collect()
}

impl TrackProfile {
    /// From a measured profile (mm → m, each track detrended).
    pub fn from_measured(p: &MeasuredProfile) -> Self {
        Self {
            start_m: p.start_station_m,
            spacing_m: p.spacing_m,
            inv_spacing_m: 1.0 / p.spacing_m,
            left_m: detrend_m(&p.left_mm),
            right_m: detrend_m(&p.right_mm),
        }
    }

    /// An ISO 8608 profile of `class` and `seed` from `start_m` over `length_m` (+ a margin
    /// of 50 m before and after, so runs that start before the road feel the same roughness).
    pub fn generated(class: RoughnessClass, seed: u64, start_m: f64, length_m: f64) -> Self {
        const MARGIN_M: f64 = 50.0;
        let (l, r) = generate_tracks(class, seed, length_m + 2.0 * MARGIN_M);
        Self {
            start_m: start_m - MARGIN_M,
            spacing_m: GENERATED_SPACING_M,
            inv_spacing_m: 1.0 / GENERATED_SPACING_M,
            left_m: l.into_iter().map(|v| v as f32).collect(),
            right_m: r.into_iter().map(|v| v as f32).collect(),
        }
    }

    /// Station of the first sample, m.
    pub fn start_m(&self) -> f64 {
        self.start_m
    }

    /// Sample spacing, m.
    pub fn spacing_m(&self) -> f64 {
        self.spacing_m
    }

    /// Station of the last sample, m.
    pub fn end_m(&self) -> f64 {
        self.start_m + self.spacing_m * (self.left_m.len().saturating_sub(1)) as f64
    }

    /// Height of the left (`left = true`) or right track at `station_m`, m; 0 outside the profile.
    ///
    /// Between samples the height is the Catmull-Rom cubic through the four nearest samples:
    /// it passes through every sample and its slope is continuous. A wheel at speed v feels
    /// the slope as vertical velocity v·dz/ds; joining samples by straight lines would turn
    /// that into a step at every sample (every 4 ms at 90 km/h and 0.1 m spacing), which a
    /// fixed-step integrator resolves only to first order, so the peak load transfer would
    /// not converge under step halving (DESIGN §5).
    #[inline]
    pub fn height_m(&self, station_m: f64, left: bool) -> f64 {
        let track = if left { &self.left_m } else { &self.right_m };
        let u = (station_m - self.start_m) * self.inv_spacing_m;
        if u.is_nan() || u < 0.0 || track.len() < 2 {
            return 0.0;
        }
        let i = u as usize;
        if i >= track.len() - 1 {
            return if i == track.len() - 1 && u == i as f64 {
                track[i] as f64
            } else {
                0.0
            };
        }
        let t = u - i as f64;
        let a = track[i] as f64;
        let b = track[i + 1] as f64;
        // Catmull-Rom: the tangent at a sample is the central difference of its neighbours;
        // at the profile's ends the missing neighbour is the chord's extrapolation.
        let before = if i > 0 {
            track[i - 1] as f64
        } else {
            2.0 * a - b
        };
        let after = if i + 2 < track.len() {
            track[i + 2] as f64
        } else {
            2.0 * b - a
        };
        let (ta, tb) = (0.5 * (b - before), 0.5 * (after - a));
        let chord = b - a;
        a + t * (ta + t * (3.0 * chord - 2.0 * ta - tb + t * (ta + tb - 2.0 * chord)))
    }

    /// The samples of one track between two stations (clipped to the profile), m.
    pub fn track_slice_m(&self, left: bool, from_m: f64, to_m: f64) -> Vec<f64> {
        let track = if left { &self.left_m } else { &self.right_m };
        if track.is_empty() {
            return Vec::new();
        }
        let i0 = ((from_m - self.start_m) / self.spacing_m).ceil().max(0.0) as usize;
        let i1 = (((to_m - self.start_m) / self.spacing_m).floor().max(-1.0) + 1.0) as usize;
        let i1 = i1.min(track.len());
        if i0 >= i1 {
            return Vec::new();
        }
        track[i0..i1].iter().map(|&v| v as f64).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f32 storage of heights of order 1 m, relative to the f64 arithmetic.
    const STORAGE_TOL_M: f64 = 1e-6;

    fn profile(heights_m: impl Fn(f64) -> f64, n: usize, spacing_m: f64) -> TrackProfile {
        let track: Vec<f32> = (0..n)
            .map(|i| heights_m(i as f64 * spacing_m) as f32)
            .collect();
        TrackProfile {
            start_m: 0.0,
            spacing_m,
            inv_spacing_m: 1.0 / spacing_m,
            left_m: track.clone(),
            right_m: track,
        }
    }

    #[test]
    fn passes_through_samples_and_is_zero_outside() {
        let p = profile(|s| (3.0 * s).sin(), 40, 0.1);
        for i in 0..40 {
            let s = i as f64 * 0.1;
            assert!(
                (p.height_m(s, true) - (3.0 * s).sin()).abs() < STORAGE_TOL_M,
                "{s}"
            );
        }
        assert_eq!(p.height_m(-0.01, true), 0.0);
        assert_eq!(p.height_m(3.95, false), 0.0);
    }

    #[test]
    fn reproduces_a_parabola_between_interior_samples() {
        // Central differences are exact on a parabola, so the cubic Hermite is too.
        let z = |s: f64| 0.05 * s * s - 0.2 * s + 0.1;
        let p = profile(z, 30, 0.25);
        for k in 0..=200 {
            let s = 0.25 + k as f64 * (6.25 - 0.5) / 200.0;
            assert!((p.height_m(s, true) - z(s)).abs() < STORAGE_TOL_M, "{s}");
        }
    }

    #[test]
    fn slope_is_continuous_across_samples() {
        // A rough sequence: the one-sided slopes at each interior sample agree to the
        // finite-difference error, while straight lines between samples would jump.
        let p = profile(|s| ((s * 37.0).sin() * 7.0).fract() * 0.01, 50, 0.1);
        let eps = 1e-6;
        let mut largest_jump = 0.0f64;
        for i in 2..47 {
            let s = i as f64 * 0.1;
            let left_slope = (p.height_m(s, true) - p.height_m(s - eps, true)) / eps;
            let right_slope = (p.height_m(s + eps, true) - p.height_m(s, true)) / eps;
            largest_jump = largest_jump.max((left_slope - right_slope).abs());
        }
        assert!(largest_jump < 1e-3, "slope jump {largest_jump}");
    }
}
