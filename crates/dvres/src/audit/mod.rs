//! The audit: per curve × vehicle × condition metrics, limit speeds and a recommended speed.

pub mod report;

pub use report::{
    Assumptions, AuditReport, Consistency, Criterion, CurveReport, CurveResult, Limits, Outcome,
    RoadInfo, RunMetrics,
};
