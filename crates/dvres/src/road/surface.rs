//! The road as a vehicle sees it: what lies under a wheel and where the lane centre runs.
//!
//! [`Surface`] is the single interface between the road model and the vehicle, driver and
//! audit. [`crate::road::Road`] implements it for real alignments; [`PlaneSurface`] is a
//! uniform straight test plane for checks against closed forms.

use nalgebra::Vector3;

/// The road surface under one point of the world plane.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SurfacePoint {
    /// Station of the point's projection on the reference line (lane centre), m.
    pub station_m: f64,
    /// Lateral offset from the reference line, m, positive to the left (ISO 8855).
    pub lateral_offset_m: f64,
    /// Surface height at the point (alignment elevation, cross slope and profile), world frame, m.
    pub height_m: f64,
    /// Unit surface normal in the world frame (z up).
    pub normal_world: Vector3<f64>,
    /// Tire–road friction coefficient μ of the wheel path the point lies in (seed 002 f_l / f_r).
    pub friction: f64,
}

/// The reference line (centre of the travel lane) at one station.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CenterlinePoint {
    /// Station, m.
    pub station_m: f64,
    /// Plan position east / x, world frame, m.
    pub x_m: f64,
    /// Plan position north / y, world frame, m.
    pub y_m: f64,
    /// Elevation of the reference line, m.
    pub z_m: f64,
    /// Heading of the reference line, rad, counter-clockwise from the world x axis.
    pub heading_rad: f64,
    /// Plan curvature κ, 1/m, positive for a left-hand curve.
    pub curvature_per_m: f64,
    /// Cross slope of the travel lane, fraction, positive when the right edge is higher (DESIGN §3).
    pub cross_slope: f64,
    /// Longitudinal grade, rise over run along s (+ uphill).
    pub grade: f64,
    /// Lane width, m.
    pub lane_width_m: f64,
    /// Friction coefficient of the left wheel path.
    pub friction_left: f64,
    /// Friction coefficient of the right wheel path.
    pub friction_right: f64,
}

/// What the vehicle, driver and audit need of a road. Evaluations must be cheap (O(1),
/// table look-ups): they run for every wheel at every integrator stage.
pub trait Surface: Send + Sync {
    /// First station of the road, m.
    fn start_station_m(&self) -> f64;
    /// Last station of the road, m.
    fn end_station_m(&self) -> f64;
    /// The reference line at `station_m`; beyond the road's ends it continues straight and
    /// level along the end tangent, so runs may start before the first station.
    fn centerline(&self, station_m: f64) -> CenterlinePoint;
    /// The surface under world point (`x_m`, `y_m`). `station_hint_m` is a nearby station
    /// (the previous answer for that wheel) from which the projection starts.
    fn surface_at(&self, x_m: f64, y_m: f64, station_hint_m: f64) -> SurfacePoint;
    /// [`Self::surface_at`] for every `(x_m, y_m, station_hint_m)` of `queries`, written to
    /// `out` (same length). A vehicle asks for all its wheels at once, so that the
    /// independent queries run back to back: the default asks one by one, its calls to
    /// `surface_at` dispatched statically for the implementing type. A wrapper around a
    /// `dyn Surface` forwards the whole batch.
    fn surface_at_many(&self, queries: &[(f64, f64, f64)], out: &mut [SurfacePoint]) {
        for (q, o) in queries.iter().zip(out.iter_mut()) {
            *o = self.surface_at(q.0, q.1, q.2);
        }
    }
    /// Spacing of the road's elevation profile under the wheels, m: the unevenness a wheel
    /// meets changes over this distance (a measured or ISO 8608 profile), so the simulation
    /// must resolve it. `None` (the default) for a surface whose height varies only with the
    /// alignment (cross slope and grade over tens of metres); such a road needs no step
    /// subdivision with speed. A `Surface` with roughness must override it.
    fn profile_spacing_m(&self) -> Option<f64> {
        None
    }
}

/// A uniform straight road along the world x axis: constant cross slope, grade and friction,
/// no roughness. Station = x. For analytic checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneSurface {
    /// Cross slope, fraction, positive when the right edge (−y) is higher. Default 0.
    pub cross_slope: f64,
    /// Grade, rise over run along x. Default 0.
    pub grade: f64,
    /// Friction coefficient of both wheel paths. Default 1.0.
    pub friction: f64,
    /// Lane width, m. Default 3.75.
    pub lane_width_m: f64,
    /// Length, m (stations 0 … length). Default 100 km.
    pub length_m: f64,
}

impl Default for PlaneSurface {
    fn default() -> Self {
        Self {
            cross_slope: 0.0,
            grade: 0.0,
            friction: 1.0,
            lane_width_m: 3.75,
            length_m: 100_000.0,
        }
    }
}

impl Surface for PlaneSurface {
    fn start_station_m(&self) -> f64 {
        0.0
    }
    fn end_station_m(&self) -> f64 {
        self.length_m
    }
    fn centerline(&self, station_m: f64) -> CenterlinePoint {
        let s = station_m.clamp(0.0, self.length_m);
        CenterlinePoint {
            station_m: s,
            x_m: s,
            y_m: 0.0,
            z_m: self.grade * s,
            heading_rad: 0.0,
            curvature_per_m: 0.0,
            cross_slope: self.cross_slope,
            grade: self.grade,
            lane_width_m: self.lane_width_m,
            friction_left: self.friction,
            friction_right: self.friction,
        }
    }
    fn surface_at(&self, x_m: f64, y_m: f64, _station_hint_m: f64) -> SurfacePoint {
        // z = grade·x − cross_slope·y: with cross_slope > 0 the right (−y) side is higher.
        let n = Vector3::new(-self.grade, self.cross_slope, 1.0).normalize();
        SurfacePoint {
            station_m: x_m,
            lateral_offset_m: y_m,
            height_m: self.grade * x_m - self.cross_slope * y_m,
            normal_world: n,
            friction: self.friction,
        }
    }
}
