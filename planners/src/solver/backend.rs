//! The solver-backend seam: one trait that the native solver, Ipopt and OpEn implement, so an
//! NMPC planner can be run with `backend = "native"`, `"ipopt"` or `"open"` on the same NLP
//! (same objective code, same gradient).

use super::log_scaled::{LogBuffers, LogScaled};
use super::projected_newton::{BoxProblem, ProjectedNewton, Report, Settings};

/// Solves box-constrained NLPs.
pub trait Backend: Send {
    /// The name written in results (`native`, `ipopt`, `open`).
    fn name(&self) -> &'static str;
    /// Minimises `prob` from `x` (natural coordinates); `x` holds the result.
    fn solve(&mut self, prob: &mut dyn BoxProblem, x: &mut [f64]) -> Report;
}

/// The native backend: projected Newton, in log coordinates for the log-scaled variables.
///
/// Every buffer a solve needs (the solver's, the log-scaling wrapper's, the bounds and the
/// point in log coordinates) is allocated in [`Native::new`] for one dimension, so
/// [`Backend::solve`] allocates nothing (`planners/tests/it/no_alloc.rs` checks it).
#[derive(Debug, Clone)]
pub struct Native {
    solver: ProjectedNewton,
    scaling: LogBuffers,
    y: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl Native {
    pub fn new(dim: usize, settings: Settings) -> Self {
        Self {
            solver: ProjectedNewton::new(dim, settings),
            scaling: LogBuffers::new(dim),
            y: vec![0.0; dim],
            lo: vec![0.0; dim],
            hi: vec![0.0; dim],
        }
    }
}

impl Backend for Native {
    fn name(&self) -> &'static str {
        "native"
    }

    fn solve(&mut self, prob: &mut dyn BoxProblem, x: &mut [f64]) -> Report {
        assert_eq!(x.len(), self.y.len(), "native backend built for another dimension");
        let Self { solver, scaling, y, lo, hi } = self;
        let mut scaled = LogScaled::new(prob, scaling);
        scaled.inner.bounds(lo, hi);
        for i in 0..x.len() {
            x[i] = x[i].clamp(lo[i], hi[i]);
        }
        scaled.to_inner(x, y);
        let report = solver.solve(&mut scaled, y);
        scaled.to_natural(y, x);
        report
    }
}
