//! The solver-backend seam: one trait that the native solver and Ipopt both implement, so an
//! NMPC planner can be run with `backend = "native"` or `backend = "ipopt"` on the same NLP
//! (same objective code, same gradient).

use super::log_scaled::LogScaled;
use super::projected_newton::{BoxProblem, ProjectedNewton, Report, Settings};

/// Solves box-constrained NLPs.
pub trait Backend: Send {
    /// The name written in results (`native`, `ipopt`).
    fn name(&self) -> &'static str;
    /// Minimises `prob` from `x` (natural coordinates); `x` holds the result.
    fn solve(&mut self, prob: &mut dyn BoxProblem, x: &mut [f64]) -> Report;
}

/// The native backend: projected Newton, in log coordinates for the log-scaled variables.
#[derive(Debug, Clone)]
pub struct Native {
    solver: ProjectedNewton,
    y: Vec<f64>,
}

impl Native {
    pub fn new(dim: usize, settings: Settings) -> Self {
        Self { solver: ProjectedNewton::new(dim, settings), y: vec![0.0; dim] }
    }
}

impl Backend for Native {
    fn name(&self) -> &'static str {
        "native"
    }

    fn solve(&mut self, prob: &mut dyn BoxProblem, x: &mut [f64]) -> Report {
        let mut scaled = LogScaled::new(prob);
        let mut lo = vec![0.0; x.len()];
        let mut hi = vec![0.0; x.len()];
        scaled.inner.bounds(&mut lo, &mut hi);
        for i in 0..x.len() {
            x[i] = x[i].clamp(lo[i], hi[i]);
        }
        let mut y = std::mem::take(&mut self.y);
        scaled.to_inner(x, &mut y);
        let report = self.solver.solve(&mut scaled, &mut y);
        scaled.to_natural(&y, x);
        self.y = y;
        report
    }
}
