//! # roadaudit — the service around the dvres engine
//!
//! HTTP API ([`api`]), SQLite store ([`store`]), durable audit jobs ([`jobs`]), report
//! renderers ([`report`]) and the command line ([`cli`]). All physics lives in [`dvres`].
#![deny(missing_docs)]

pub mod api;
pub mod cli;
pub mod jobs;
pub mod report;
pub mod store;
