//! Solving one UAV's NLP through a [`Backend`].
//!
//! [`UavNlp`] is the NLP of eq. (23) in its natural variables x = (σ, ω) as a
//! [`BoxProblem`]: the box bounds of σ and ω, the objective of [`super::objective`] with its
//! gradient and curvature model, and ω marked log-scaled (the native backend searches in ln ω;
//! Ipopt sees ω itself).

use super::instance::Instance;
use super::objective::{evaluate, predict, Workspace};
use crate::cost::stage::{horizon_parts, CostParts};
use crate::cost::Need;
use crate::solver::{Backend, BoxProblem, Outcome, Report};
use crate::timing::{time_solver, Elapsed};
use crate::trajectory::Trajectory;
use nalgebra::DMatrix;

/// One UAV's NLP as a box-constrained problem.
pub struct UavNlp<'a> {
    pub inst: &'a Instance,
    pub ws: &'a mut Workspace,
}

impl BoxProblem for UavNlp<'_> {
    fn dim(&self) -> usize {
        self.ws.dim()
    }

    fn bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        self.inst.params.box_bounds(self.inst.params.horizon.segments, lower, upper);
    }

    fn eval(&mut self, x: &[f64], need: Need, grad: &mut [f64], hess: &mut DMatrix<f64>) -> f64 {
        let f = evaluate(self.inst, x, need, self.ws);
        if need >= Need::Gradient {
            grad.copy_from_slice(self.ws.grad.as_slice());
        }
        if need >= Need::Hessian {
            hess.copy_from(&self.ws.hess);
        }
        f
    }

    fn log_scaled(&self, i: usize) -> bool {
        i == 3 * self.inst.params.horizon.segments
    }
}

/// The optimum of one UAV's NLP and what it cost to find it.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// (σ_1, …, σ_M, ω).
    pub x: Vec<f64>,
    /// Penalized objective of eq. (23) at x.
    pub objective: f64,
    /// Unweighted parts of h·Σ_q L(τ_q) (the unpenalized stage cost) at x.
    pub parts: CostParts,
    /// The unpenalized h·Σ_q L(τ_q) at x.
    pub cost: f64,
    pub report: Report,
    pub prediction: Trajectory,
    /// Time of `backend.solve` alone ([`crate::timing::time_solver`]); zero when the solution
    /// was not made by [`solve_instance`].
    pub solver_time: Elapsed,
}

/// The default starting point: hover (σ = 0 clamped into the box), ω at its upper bound.
pub fn cold_start(inst: &Instance) -> Vec<f64> {
    let b = &inst.params.bounds;
    let m = inst.params.horizon.segments;
    let mut x = vec![0.0; 3 * m + 1];
    for k in 0..m {
        for ax in 0..3 {
            x[3 * k + ax] = 0.0f64.clamp(b.a_min[ax], b.a_max[ax]);
        }
    }
    x[3 * m] = inst.params.penalty.omega_max;
    x
}

/// Solves `inst` from its warm start (or [`cold_start`]) with `backend`. `ws` must fit the
/// instance's sizes; it is reused across calls.
pub fn solve_instance(inst: &Instance, ws: &mut Workspace, backend: &mut dyn Backend) -> Solution {
    let mut x = inst.warm_start.clone().unwrap_or_else(|| cold_start(inst));
    let (report, solver_time) = time_solver(|| backend.solve(&mut UavNlp { inst, ws }, &mut x));
    Solution { solver_time, ..finish(inst, x, report, ws) }
}

/// Builds a [`Solution`] at x: objective, unpenalized cost and its parts, prediction.
pub fn finish(inst: &Instance, x: Vec<f64>, report: Report, ws: &mut Workspace) -> Solution {
    let objective = evaluate(inst, &x, Need::Value, ws);
    let prediction = predict(inst, &x);
    let parts = trajectory_parts(inst, &prediction);
    let cost = parts.weighted(&inst.params.weights);
    let report = Report { objective, ..report };
    Solution { x, objective, parts, cost, report, prediction, solver_time: Elapsed::ZERO }
}

/// h·Σ_q of the unweighted stage-cost parts along `traj` against the instance's neighbours.
pub fn trajectory_parts(inst: &Instance, traj: &Trajectory) -> CostParts {
    let nb: Vec<(&[crate::Vec3], crate::Vec3)> = inst.neighbours.iter().filter_map(|n| n.theta.map(|t| (&n.positions[..], t))).collect();
    horizon_parts(traj, &inst.target.p, &inst.target.v, &nb)
}

/// Whether a solve's outcome is usable as is.
pub fn usable(report: &Report) -> bool {
    report.objective.is_finite() && !matches!(report.outcome, Outcome::NonFinite | Outcome::Failed)
}
