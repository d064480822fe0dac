//! The road model: from what a road agency measures to continuous functions of station.

pub mod curve;
pub mod surface;

pub use curve::{Curve, Direction};
pub use surface::{CenterlinePoint, PlaneSurface, Surface, SurfacePoint};
