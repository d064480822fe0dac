//! A horizontal curve found on the road: entry transition + arc(s) + exit transition.

use serde::{Deserialize, Serialize};

/// Which way a curve turns, seen in the travel direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Curvature > 0.
    Left,
    /// Curvature < 0.
    Right,
}

/// One horizontal curve, as found by curve segmentation and as reported (DESIGN §6–7, contract
/// names). Compound curves (two radii, same direction) are one curve with the sharpest radius.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Curve {
    /// 1, 2, … along the road.
    pub curve_no: u32,
    /// Start of the entry transition, m.
    pub start_station_m: f64,
    /// End of the exit transition, m.
    pub end_station_m: f64,
    /// Turning direction.
    pub direction: Direction,
    /// Smallest radius along the curve, m (unsigned).
    pub min_radius_m: f64,
    /// Cross slope at the sharpest point signed toward the curve's inside (negative = adverse).
    pub superelevation: f64,
    /// True when `superelevation` < 0 somewhere on the arc.
    pub adverse_superelevation: bool,
    /// Start of the circular arc(s), m.
    pub arc_start_station_m: f64,
    /// End of the circular arc(s), m.
    pub arc_end_station_m: f64,
    /// Length of the circular arc(s), m.
    pub arc_length_m: f64,
    /// Length of the entry transition (spiral), m; 0 when the arc starts abruptly.
    pub entry_transition_m: f64,
    /// Length of the exit transition (spiral), m.
    pub exit_transition_m: f64,
    /// Deflection angle (total heading change), degrees, unsigned.
    pub deflection_deg: f64,
    /// Smallest friction coefficient of the left wheel path over the curve.
    pub min_friction_left: f64,
    /// Smallest friction coefficient of the right wheel path over the curve.
    pub min_friction_right: f64,
    /// Smallest grade over the curve (rise over run).
    pub grade_min: f64,
    /// Largest grade over the curve.
    pub grade_max: f64,
    /// Posted speed of the road at the curve, km/h, if the file gives one.
    pub posted_speed_kmh: Option<f64>,
    /// Design speed of the road at the curve, km/h, if the file gives one.
    pub design_speed_kmh: Option<f64>,
    /// IRI over the curve (ASTM E1926), m/km, mean of both wheel tracks, when a profile exists.
    pub iri_m_per_km: Option<f64>,
    /// ISO 8608 class estimated from the profile PSD over the curve (`"A"` … `"H"`).
    pub iso8608_class: Option<String>,
}
