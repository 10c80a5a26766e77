//! # harness — runs planners in closed loop and reports on them
//!
//! [`experiment`] reads an experiment file (a scenario and the planners to run on it), and
//! [`execute`] flies each run through the one closed loop of the `sim` crate (runner, plant,
//! communication model, records and metrics, re-exported here under their own names);
//! [`tables`] and [`output`] write CSV, Parquet, Markdown and the [`manifest`], [`figures`]
//! draws the PNG/SVG figures, [`report`] writes REPORT.md, and [`cli`] is the `swarmbench`
//! command line.

pub mod cli;
pub mod compare_rows;
pub mod cpu_pinning;
pub mod error;
pub mod execute;
pub mod experiment;
pub mod experiment_figures;
pub mod families;
pub mod family_figures;
pub mod fault;
pub mod figures;
pub mod locate;
pub mod lock;
pub mod manifest;
pub mod output;
pub mod paths;
pub mod report;
pub mod rss;
pub mod scenario_gen;
pub mod shard;
pub mod solvers;
pub mod staging;
pub mod stats;
pub mod stdout;
pub mod tables;
pub mod trajectory_export;

pub use sim::{comm, metrics, outcome, plant, records, registry, runner};
