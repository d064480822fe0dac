//! The validated road description every format is parsed into (DESIGN §4), before it is
//! interpolated into a [`crate::road::Road`].
//!
//! Channels are lists of `[station_m, value]` at stations of their own, strictly increasing,
//! finite, covering the road. The alignment is always curvature (1/m, + left): a `radius_m`
//! channel is converted sample by sample (`null` → 0) by the importer, because curvature,
//! not radius, is what may be interpolated (a radius interpolated across a tangent's
//! "infinite" radius is meaningless).

use serde::{Deserialize, Serialize};

use super::mq::InterpolationParams;
use super::roughness::RoughnessClass;

/// One scattered channel: `[station_m, value]` samples, stations strictly increasing.
pub type Channel = Vec<[f64; 2]>;

/// Lane width: one value for the whole road or a channel (DESIGN §4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum LaneWidth {
    /// The same width everywhere, m.
    Constant(f64),
    /// `[station_m, width_m]` samples.
    Channel(Channel),
}

impl Default for LaneWidth {
    /// 3.75 m, a standard motorway / main road lane.
    fn default() -> Self {
        LaneWidth::Constant(DEFAULT_LANE_WIDTH_M)
    }
}

/// Lane width assumed when the file gives none, m.
pub const DEFAULT_LANE_WIDTH_M: f64 = 3.75;

/// A measured longitudinal profile per wheel track (DESIGN §4 `profile`), e.g. APL.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeasuredProfile {
    /// Station of the first sample, m.
    pub start_station_m: f64,
    /// Sample spacing, m (> 0).
    pub spacing_m: f64,
    /// Left wheel track elevation, mm.
    pub left_mm: Vec<f64>,
    /// Right wheel track elevation, mm (same length as `left_mm`).
    pub right_mm: Vec<f64>,
    /// The instrument or method (`"APL"`, `"laser profilometer"`, …); default `"measured"`.
    pub source: String,
}

/// Where the road's unevenness comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProfileInput {
    /// A measured profile (replaces generated roughness).
    Measured(MeasuredProfile),
    /// An ISO 8608 random profile (seed 003 eq. 8–13) of this class and seed. The default
    /// when the file says nothing: class B, seed 0.
    Iso8608 {
        /// Roughness class A–H.
        class: RoughnessClass,
        /// Seed of the deterministic generator.
        seed: u64,
    },
    /// No unevenness (`"roughness": null`).
    Smooth,
}

impl Default for ProfileInput {
    fn default() -> Self {
        ProfileInput::Iso8608 {
            class: RoughnessClass::B,
            seed: 0,
        }
    }
}

/// A road as the importers produce it, validated: stations strictly increasing and finite,
/// every channel covering the alignment's station range, values in their legal ranges.
///
/// Build one in code and pass it to [`crate::road::Road::from_spec`], which re-validates it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RoadSpec {
    /// Road name.
    pub name: String,
    /// Design speed, km/h.
    pub design_speed_kmh: Option<f64>,
    /// Posted speed limit, km/h.
    pub posted_speed_kmh: Option<f64>,
    /// Lane width; default 3.75 m.
    pub lane_width_m: LaneWidth,
    /// Plan curvature κ, 1/m, + left. Its first and last stations are the road's range.
    pub curvature_per_m: Channel,
    /// Cross slope, fraction, + when the right edge is higher (DESIGN §3).
    pub cross_slope: Channel,
    /// Grade, rise over run (+ uphill).
    pub grade: Channel,
    /// Friction μ of the left wheel path (seed 002 f_l).
    pub friction_left: Channel,
    /// Friction μ of the right wheel path (seed 002 f_r).
    pub friction_right: Channel,
    /// Profile source; default ISO 8608 B, seed 0.
    pub profile: ProfileInput,
    /// Interpolation; default MQ with the eq. 5 shape parameter.
    pub interpolation: InterpolationParams,
}
