//! What a planner computes for one UAV at one step, and how that step's solve ended.

use crate::geometry::Vec3;
use crate::timing::Elapsed;
use crate::trajectory::Trajectory;
use serde::{Deserialize, Serialize};

/// The outcome of one UAV's solve at one step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolveStatus {
    /// The solver met its optimality tolerance.
    Converged,
    /// The iteration cap was hit; the best iterate is used.
    MaxIterations,
    /// The line search could not decrease the objective further before the tolerance was met;
    /// the best iterate is used.
    Stalled,
    /// The objective stopped decreasing (the native solver's stagnation test: a few steps in a
    /// row each below a relative decrease of 1e-9) though the gradient test was not met, as
    /// at a kink of a penalty; the iterate is used. Not a failure: it met a tolerance.
    Stagnated,
    /// The solver failed (non-finite values, infeasible, error); the planner's backup was used.
    Failed,
    /// A search found no path (search-based planners); the backup was used.
    NoPath,
    /// A condition on which the method's authors end the run held (e.g. `luis_qp`'s current
    /// separation below r_min − 5 cm, or its next position outside the workspace); the run
    /// goes on with the planner's backup or its plan, and the step is recorded as such.
    Aborted,
}

impl SolveStatus {
    /// The value written in the `status` column.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Converged => "converged",
            Self::MaxIterations => "max_iterations",
            Self::Stalled => "stalled",
            Self::Stagnated => "stagnated",
            Self::Failed => "failed",
            Self::NoPath => "no_path",
            Self::Aborted => "aborted",
        }
    }

    /// Whether the step counts as a solver failure in `solver_failures`.
    pub fn is_failure(self) -> bool {
        !matches!(self, Self::Converged | Self::Stagnated)
    }
}

/// What a planner computes for one UAV at one step; the `timing` module wraps it into a
/// [`UavPlan`] with its compute time.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The acceleration to hold for Δ.
    pub input: Vec3,
    /// The predicted trajectory on the scenario's stage grid, starting at the current state.
    pub prediction: Trajectory,
    /// The solver's iterations (Newton or interior-point iterations of an NLP, interior-point
    /// iterations of a QP, node expansions of a search), 0 for a closed-form law.
    pub iterations: u32,
    /// Evaluations of the objective and its gradient in an NLP solve (a line search's trial
    /// points included), 0 where the method has none (QPs, searches, closed forms): with
    /// `iterations`, the solve's work count, which no machine load can change.
    pub evaluations: u32,
    pub status: SolveStatus,
    /// The solver's objective at the returned point (penalized), NaN if none.
    pub objective: f64,
    /// Time of the numerical solve alone, wall and CPU (measured with `timing::time_solver`),
    /// for planners that have one; `None` for closed-form laws.
    pub solver_time: Option<Elapsed>,
    /// Whether the planner planned at this step: solved its problem, ran its search or
    /// evaluated its law on this observation. `false` on a step that only follows an earlier
    /// plan (`luis_qp` and `bvc` between two solves hold the last plan's zero-order-hold
    /// input; `hybrid_astar` between two searches only tracks its path). The per-replan
    /// compute columns are taken over the `true` steps, so that a near-zero hold step does not
    /// stand for the planner's real-time cost. A backup law flown after a failed solve is a
    /// computation on this observation, hence `true`.
    pub replanned: bool,
}

impl Plan {
    /// The plan of a closed-form law (no solver, no iterations) that planned at this step.
    pub fn closed_form(input: Vec3, prediction: Trajectory) -> Self {
        Self {
            input,
            prediction,
            iterations: 0,
            evaluations: 0,
            status: SolveStatus::Converged,
            objective: f64::NAN,
            solver_time: None,
            replanned: true,
        }
    }

    /// The backup law's plan after the planner's own solve failed (`solver_time`: that
    /// solve's time, if one ran at this step).
    pub fn backup(input: Vec3, prediction: Trajectory, solver_time: Option<Elapsed>) -> Self {
        Self {
            input,
            prediction,
            iterations: 0,
            evaluations: 0,
            status: SolveStatus::Failed,
            objective: f64::NAN,
            solver_time,
            replanned: true,
        }
    }
}
