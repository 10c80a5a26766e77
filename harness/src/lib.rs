//! # harness — runs planners in closed loop and reports on them
//!
//! The crate follows the pipeline of one `swarmbench run`:
//!
//! - [`experiment`] reads an experiment file (a scenario, its family and sweep, the planners to
//!   run on it) and expands it into runs;
//! - [`execute`] flies each run through the one closed loop of the `sim` crate
//!   (`sim::runner`);
//! - [`columns`] is the schema of every results column: name, unit, meaning;
//! - [`results`] writes the runs' rows as CSV, Parquet and
//!   Markdown, with the outcome rates and paired comparisons over them, into an
//!   all-or-nothing results folder with its manifest, and merges and compares such folders;
//! - [`render`] draws the figures and writes REPORT.md and the trajectory exports;
//! - [`solvers`] is the solver-backend comparison (`swarmbench solvers ...`);
//! - [`platform`] holds the process-level services: CPU pinning, peak RSS, fault injection and
//!   the standard streams;
//! - [`cli`] is the `swarmbench` command line.

pub mod cli;
pub mod columns;
pub mod error;
pub mod execute;
pub mod experiment;
pub mod platform;
pub mod render;
pub mod results;
pub mod signals;
pub mod solvers;

#[cfg(test)]
mod module_graph;
