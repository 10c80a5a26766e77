//! Solving one UAV's NLP with the native projected Newton method.
//!
//! The solver works in y = (σ, s) with s = ln ω: the objective's dependence on ω spans
//! ω^(−1.5) ≈ 1e9 to 1 over ω ∈ [1e-6, 1], and in s it is smooth and well scaled, so the
//! stiff lower end of ω no longer stalls the Newton iteration. The objective, its gradient and
//! its curvature are those of [`super::objective`], mapped by the chain rule
//! (∂/∂s = ω ∂/∂ω, ∂²/∂s² = ω² ∂²/∂ω² + ω ∂/∂ω).

use super::instance::Instance;
use super::objective::{evaluate, predict, Workspace};
use crate::cost::stage::{horizon_parts, CostParts};
use crate::cost::Need;
use crate::solver::projected_newton::{BoxProblem, Outcome, ProjectedNewton, Report};
use crate::trajectory::Trajectory;
use nalgebra::DMatrix;

/// The NLP in (σ, ln ω).
struct LogOmega<'a> {
    inst: &'a Instance,
    ws: &'a mut Workspace,
    x: Vec<f64>,
}

impl BoxProblem for LogOmega<'_> {
    fn dim(&self) -> usize {
        self.ws.dim()
    }

    fn bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        let b = &self.inst.params.bounds;
        let m = self.inst.params.horizon.segments;
        for k in 0..m {
            for ax in 0..3 {
                lower[3 * k + ax] = b.a_min[ax];
                upper[3 * k + ax] = b.a_max[ax];
            }
        }
        lower[3 * m] = self.inst.params.penalty.omega_min.ln();
        upper[3 * m] = self.inst.params.penalty.omega_max.ln();
    }

    fn eval(&mut self, y: &[f64], need: Need, grad: &mut [f64], hess: &mut DMatrix<f64>) -> f64 {
        let iw = y.len() - 1;
        self.x[..iw].copy_from_slice(&y[..iw]);
        let omega = y[iw].exp();
        self.x[iw] = omega;
        let f = evaluate(self.inst, &self.x, need, self.ws);
        if need >= Need::Gradient {
            grad.copy_from_slice(self.ws.grad.as_slice());
            grad[iw] = omega * self.ws.grad[iw];
        }
        if need >= Need::Hessian {
            hess.copy_from(&self.ws.hess);
            for k in 0..iw {
                hess[(k, iw)] *= omega;
                hess[(iw, k)] *= omega;
            }
            hess[(iw, iw)] = omega * omega * self.ws.hess[(iw, iw)] + omega * self.ws.grad[iw];
        }
        f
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

/// Solves `inst` from its warm start (or [`cold_start`]). `ws` and `solver` must fit the
/// instance's sizes; they are reused across calls so a solve allocates only its result.
pub fn solve_instance(inst: &Instance, ws: &mut Workspace, solver: &mut ProjectedNewton) -> Solution {
    let x0 = inst.warm_start.clone().unwrap_or_else(|| cold_start(inst));
    let iw = x0.len() - 1;
    let mut y = x0.clone();
    y[iw] = x0[iw].clamp(inst.params.penalty.omega_min, inst.params.penalty.omega_max).ln();
    let report = {
        let mut prob = LogOmega { inst, ws, x: x0 };
        solver.solve(&mut prob, &mut y)
    };
    let mut x = y;
    x[iw] = x[iw].exp();
    finish(inst, x, report, ws)
}

/// Builds a [`Solution`] at x: objective, unpenalized cost and its parts, prediction.
pub fn finish(inst: &Instance, x: Vec<f64>, report: Report, ws: &mut Workspace) -> Solution {
    let objective = evaluate(inst, &x, Need::Value, ws);
    let prediction = predict(inst, &x);
    let parts = trajectory_parts(inst, &prediction);
    let cost = parts.weighted(&inst.params.weights);
    let report = Report { objective, ..report };
    Solution { x, objective, parts, cost, report, prediction }
}

/// h·Σ_q of the unweighted stage-cost parts along `traj` against the instance's neighbours.
pub fn trajectory_parts(inst: &Instance, traj: &Trajectory) -> CostParts {
    let nb: Vec<(&[crate::Vec3], crate::Vec3)> =
        inst.neighbours.iter().filter_map(|n| n.theta.map(|t| (&n.positions[..], t))).collect();
    horizon_parts(traj, &inst.target.p, &inst.target.v, &nb)
}

/// Whether a solve's outcome is usable as is.
pub fn usable(report: &Report) -> bool {
    report.objective.is_finite() && report.outcome != Outcome::NonFinite
}
