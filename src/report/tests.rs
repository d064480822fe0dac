//! Renderer checks on a hand-built report.
