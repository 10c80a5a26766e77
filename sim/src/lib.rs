//! # sim — the one closed loop of swarmbench
//!
//! Every flight, whether a benchmark run or a planner's test, goes through [`runner::run`]:
//! the runner observes through the [`plant`], delivers neighbour broadcasts through the
//! [`comm`] model, asks the planner (found in the one [`registry`]) for plans through the
//! `planners::Planner` seam, saturates and applies the inputs, and records every step
//! ([`records`]); [`metrics`] reduces a run to its summary row ([`cell`] values, with no
//! table library). The crate has no Polars or plotters dependency, so planner tests build
//! and fly quickly; the `harness` crate adds files, tables, figures, the report and the CLI.

pub mod arrival;
pub mod cell;
pub mod comm;
pub mod compute;
pub mod compute_limit;
pub mod deadlock;
pub mod descriptive;
pub mod error;
pub mod export;
pub mod external;
pub mod formation_error;
pub mod metrics;
pub mod obstacle_proximity;
pub mod order_statistics;
pub mod outcome;
pub mod plan_check;
pub mod plant;
pub mod records;
pub mod registry;
pub mod runner;
pub mod safety;
pub mod samples;
pub mod scenarios;
#[cfg(test)]
mod synthetic;
pub mod tracking;

pub use error::{Error, Result};
