//! Surface conditions of an audit (DESIGN §6): the road's own friction, or one μ for the
//! whole road laid over its geometry by [`ConditionSurface`].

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

/// A road under a condition: the geometry of `inner`, friction overridden unless `measured`.
#[derive(Clone, Copy)]
pub struct ConditionSurface<'a> {
    inner: &'a dyn Surface,
    friction: Option<f64>,
}

impl<'a> ConditionSurface<'a> {
    /// `inner` under `condition`.
    pub fn new(inner: &'a dyn Surface, condition: Condition) -> Self {
        Self {
            inner,
            friction: condition.friction(),
        }
    }

    /// `inner` with one friction coefficient everywhere (`None` keeps the road's own).
    pub fn with_friction(inner: &'a dyn Surface, friction: Option<f64>) -> Self {
        Self { inner, friction }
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
        c
    }
    fn surface_at(&self, x_m: f64, y_m: f64, station_hint_m: f64) -> SurfacePoint {
        let mut p = self.inner.surface_at(x_m, y_m, station_hint_m);
        if let Some(mu) = self.friction {
            p.friction = mu;
        }
        p
    }
    fn profile_spacing_m(&self) -> Option<f64> {
        self.inner.profile_spacing_m()
    }
}
