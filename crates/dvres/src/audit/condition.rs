//! Surface conditions of an audit (DESIGN §6): the road's own friction, or one μ for the
//! whole road laid over its geometry by [`ConditionSurface`].
//!
//! Two assumptions sit between a condition and the μ a tire sees, both echoed in the
//! report's `assumptions.friction`:
//! - **Percentile.** Seed 002 table 2 gives each pavement state's μ as a mean and a standard
//!   deviation. By default the audit drives the mean; with `friction_percentile` = p it
//!   drives `μ_p = μ_mean + z_p·σ` (z_p the standard normal quantile, −1.645 for p = 5),
//!   the pavement a driver meets on the worst p % of the curves of that state.
//! - **Tire class.** The road's μ is a passenger-car tire's; a vehicle's tires reach
//!   [`crate::vehicle::Vehicle::tire_friction_factor`] of it (truck and bus 0.75), so the
//!   surface under them is scaled by that factor ([`ConditionSurface::for_vehicle`]).

use serde::{Deserialize, Serialize};

use crate::road::{CenterlinePoint, Surface, SurfacePoint};

/// A surface condition. `measured` keeps the road's left / right friction channels (split
/// friction included); the others replace both by one coefficient.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Condition {
    /// The road file's `friction_left` / `friction_right` channels.
    Measured,
    /// Dry and normal pavement, μ 0.82 (seed 002 table 2: 0.8188).
    Dry,
    /// Wet pavement, μ 0.6 (seed 000's scale).
    Wet,
    /// Wet and slippery pavement, μ 0.35 (seed 002 table 2: 0.3539).
    Slippery,
    /// Icy pavement, μ 0.1 (seed 000's scale).
    Icy,
}

impl Condition {
    /// Every condition, in report order.
    pub const ALL: [Condition; 5] = [
        Condition::Measured,
        Condition::Dry,
        Condition::Wet,
        Condition::Slippery,
        Condition::Icy,
    ];

    /// The friction coefficient the condition imposes, `None` for `measured`.
    pub fn friction(self) -> Option<f64> {
        match self {
            Condition::Measured => None,
            Condition::Dry => Some(0.82),
            Condition::Wet => Some(0.6),
            Condition::Slippery => Some(0.35),
            Condition::Icy => Some(0.1),
        }
    }

    /// Standard deviation of the condition's μ over pavements of that state, `None` for
    /// `measured` (a survey is a value, not a distribution). Dry 0.0949 and slippery 0.0913
    /// (seed 002 table 2); wet 0.0913 (seed 002 gives that one σ for every wet state of its
    /// table 2); icy 0.0258 (no published spread: the slippery coefficient of variation,
    /// 0.0913 / 0.3539 = 0.258, times μ 0.1).
    pub fn friction_std_dev(self) -> Option<f64> {
        match self {
            Condition::Measured => None,
            Condition::Dry => Some(0.0949),
            Condition::Wet | Condition::Slippery => Some(0.0913),
            Condition::Icy => Some(0.0913 / 0.3539 * 0.1),
        }
    }

    /// The condition's μ at a low percentile of its distribution (module docs):
    /// `mean + z_p·σ` for `Some(p)`, the mean for `None`; never below
    /// [`MIN_PERCENTILE_FRICTION`]. `None` for `measured`.
    pub fn friction_at_percentile(self, percentile: Option<f64>) -> Option<f64> {
        let mean = self.friction()?;
        let (Some(p), Some(sigma)) = (percentile, self.friction_std_dev()) else {
            return Some(mean);
        };
        Some((mean + normal_quantile(p / 100.0) * sigma).max(MIN_PERCENTILE_FRICTION))
    }

    /// The contract name (`measured`, `dry`, `wet`, `slippery`, `icy`).
    pub fn as_str(self) -> &'static str {
        match self {
            Condition::Measured => "measured",
            Condition::Dry => "dry",
            Condition::Wet => "wet",
            Condition::Slippery => "slippery",
            Condition::Icy => "icy",
        }
    }
}

impl std::fmt::Display for Condition {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for Condition {
    type Err = super::AuditError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Condition::ALL
            .into_iter()
            .find(|c| c.as_str() == s.trim())
            .ok_or_else(|| super::AuditError::UnknownCondition(s.to_string()))
    }
}

/// The lowest μ a percentile can take a condition to (a 1st-percentile icy road would
/// otherwise come out at or below zero). 0.05: glare ice at 0 °C.
pub const MIN_PERCENTILE_FRICTION: f64 = 0.05;

/// The standard normal quantile z with Φ(z) = `p`, for 0 < p < 1 (Acklam's rational
/// approximation, relative error below 1.2·10⁻⁹).
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969683028665376e1,
        2.209460984245205e2,
        -2.759285104469687e2,
        1.38357751867269e2,
        -3.066479806614716e1,
        2.506628277459239,
    ];
    const B: [f64; 5] = [
        -5.447609879822406e1,
        1.615858368580409e2,
        -1.556989798598866e2,
        6.680131188771972e1,
        -1.328068155288572e1,
    ];
    const C: [f64; 6] = [
        -7.784894002430293e-3,
        -3.223964580411365e-1,
        -2.400758277161838,
        -2.549732539343734,
        4.374664141464968,
        2.938163982698783,
    ];
    const D: [f64; 4] = [
        7.784695709041462e-3,
        3.224671290700398e-1,
        2.445134137142996,
        3.754408661907416,
    ];
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    const P_LOW: f64 = 0.02425;
    if p < P_LOW {
        tail((-2.0 * p.ln()).sqrt())
    } else if p > 1.0 - P_LOW {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

/// A road under a condition: the geometry of `inner`, friction overridden unless `measured`,
/// then scaled by the tires' friction factor.
#[derive(Clone, Copy)]
pub struct ConditionSurface<'a> {
    inner: &'a dyn Surface,
    friction: Option<f64>,
    factor: f64,
}

impl<'a> ConditionSurface<'a> {
    /// `inner` under `condition` at the condition's mean μ, for passenger-car tires.
    pub fn new(inner: &'a dyn Surface, condition: Condition) -> Self {
        Self::with_friction(inner, condition.friction())
    }

    /// `inner` with one friction coefficient everywhere (`None` keeps the road's own).
    pub fn with_friction(inner: &'a dyn Surface, friction: Option<f64>) -> Self {
        Self {
            inner,
            friction,
            factor: 1.0,
        }
    }

    /// `inner` under `condition` at `percentile` (module docs) as the tires of a vehicle
    /// with friction factor `tire_friction_factor` see it.
    pub fn for_vehicle(
        inner: &'a dyn Surface,
        condition: Condition,
        percentile: Option<f64>,
        tire_friction_factor: f64,
    ) -> Self {
        Self {
            inner,
            friction: condition.friction_at_percentile(percentile),
            factor: tire_friction_factor,
        }
    }

    /// The condition's friction in place of the road's (when it sets one), times the
    /// vehicle's tire factor.
    fn apply_friction(&self, p: &mut SurfacePoint) {
        if let Some(mu) = self.friction {
            p.friction = mu;
        }
        p.friction *= self.factor;
    }
}

impl Surface for ConditionSurface<'_> {
    fn start_station_m(&self) -> f64 {
        self.inner.start_station_m()
    }
    fn end_station_m(&self) -> f64 {
        self.inner.end_station_m()
    }
    fn centerline(&self, station_m: f64) -> CenterlinePoint {
        let mut c = self.inner.centerline(station_m);
        if let Some(mu) = self.friction {
            c.friction_left = mu;
            c.friction_right = mu;
        }
        c.friction_left *= self.factor;
        c.friction_right *= self.factor;
        c
    }
    fn surface_at(&self, x_m: f64, y_m: f64, station_hint_m: f64) -> SurfacePoint {
        let mut p = self.inner.surface_at(x_m, y_m, station_hint_m);
        self.apply_friction(&mut p);
        p
    }
    fn surface_at_many(&self, queries: &[(f64, f64, f64)], out: &mut [SurfacePoint]) {
        self.inner.surface_at_many(queries, out);
        for p in out.iter_mut() {
            self.apply_friction(p);
        }
    }
    fn profile_spacing_m(&self) -> Option<f64> {
        self.inner.profile_spacing_m()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Acklam's approximation is good to 1.2e-9 relative; the tabulated quantiles to 4 digits.
    const TOL_QUANTILE: f64 = 5e-5;

    #[test]
    fn normal_quantile_matches_the_tables() {
        for (p, z) in [
            (0.05, -1.6449),
            (0.01, -2.3263),
            (0.5, 0.0),
            (0.975, 1.9600),
        ] {
            assert!((normal_quantile(p) - z).abs() < TOL_QUANTILE, "p {p}");
        }
    }

    #[test]
    fn the_fifth_percentile_is_the_mean_less_1_645_sigma() {
        let dry = Condition::Dry.friction_at_percentile(Some(5.0)).unwrap();
        assert!((dry - (0.82 - 1.6449 * 0.0949)).abs() < 1e-4);
        assert_eq!(Condition::Dry.friction_at_percentile(None), Some(0.82));
        assert_eq!(Condition::Measured.friction_at_percentile(Some(5.0)), None);
        let icy = Condition::Icy.friction_at_percentile(Some(1.0)).unwrap();
        assert!(icy >= MIN_PERCENTILE_FRICTION);
    }

    #[test]
    fn a_percentile_outside_0_to_50_is_refused() {
        for p in [0.0, 60.0, f64::NAN] {
            let o = crate::audit::AuditOptions {
                friction_percentile: Some(p),
                ..Default::default()
            };
            assert!(o.validate().is_err(), "{p}");
        }
    }

    #[test]
    fn truck_tires_see_three_quarters_of_the_road() {
        let plane = crate::road::PlaneSurface::default();
        let s = ConditionSurface::for_vehicle(&plane, Condition::Wet, None, 0.75);
        assert!((s.surface_at(0.0, 0.0, 0.0).friction - 0.45).abs() < 1e-12);
        assert!((s.centerline(0.0).friction_right - 0.45).abs() < 1e-12);
    }

    #[test]
    fn a_batch_of_surface_queries_answers_what_single_queries_do() {
        let road = crate::road::import(include_bytes!("../../../../road-samples/g31.json"), None)
            .expect("g31")
            .road;
        let queries: Vec<(f64, f64, f64)> = (0..40)
            .map(|k| {
                let c = road.centerline(5.0 + 17.0 * k as f64);
                let d = 1.9 * ((k % 5) as f64 - 2.0);
                let (sh, ch) = c.heading_rad.sin_cos();
                (c.x_m - sh * d, c.y_m + ch * d, c.station_m - 0.1)
            })
            .collect();
        for condition in [Condition::Measured, Condition::Wet] {
            let s = ConditionSurface::for_vehicle(&road, condition, None, 0.75);
            let mut batch = vec![SurfacePoint::default(); queries.len()];
            s.surface_at_many(&queries, &mut batch);
            for (q, b) in queries.iter().zip(&batch) {
                assert_eq!(*b, s.surface_at(q.0, q.1, q.2), "{condition:?} {q:?}");
            }
        }
    }
}
