//! Native solvers for the small box-constrained programs of the NMPC planners.

pub mod projected_newton;

pub use projected_newton::{BoxProblem, ProjectedNewton, Report, Settings};
