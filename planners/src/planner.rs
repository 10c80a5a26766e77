//! The one seam through which the closed-loop runner drives any planner.
//!
//! At every control step the runner builds an [`Observation`] — the swarm's states, the
//! obstacles at that instant, and for each UAV the neighbour broadcasts it is allowed to see —
//! and calls [`Planner::plan`]. The planner answers with one [`UavPlan`] per UAV: the input to
//! hold for Δ, its predicted trajectory (which the runner broadcasts), the wall time of that
//! UAV's own solve, the iteration count and a [`SolveStatus`]. The runner knows nothing else
//! about the planner. To add a planner, implement this trait and add one line to
//! [`crate::registry::PLANNERS`].

use crate::geometry::Vec3;
use crate::obstacle::ObstacleSnapshot;
use crate::trajectory::Trajectory;
use serde::{Deserialize, Serialize};

/// Position and velocity of one UAV.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UavState {
    #[serde(deserialize_with = "crate::exact_len::vec3")]
    pub p: Vec3,
    #[serde(deserialize_with = "crate::exact_len::vec3")]
    pub v: Vec3,
}

/// One neighbour's broadcast as a receiving UAV sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct NeighbourInfo {
    /// Index of the sending UAV.
    pub id: usize,
    /// Its predicted trajectory p̂_j(τ_q | t), re-indexed to the receiver's current time.
    pub trajectory: Trajectory,
    /// How old the broadcast is (s): 0 without delay or loss.
    pub age_s: f64,
}

/// What every planner is given at one control step.
#[derive(Debug, Clone, Copy)]
pub struct Observation<'a> {
    pub step: usize,
    pub time_s: f64,
    /// Current states of all UAVs (the planner of UAV i may use only its own in a
    /// distributed method; centralized planners use all).
    pub states: &'a [UavState],
    pub obstacles: &'a [ObstacleSnapshot],
    /// `neighbours[i]`: the broadcasts UAV i may see at this step.
    pub neighbours: &'a [Vec<NeighbourInfo>],
}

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
    /// The solver failed (non-finite values, infeasible, error); the planner's backup was used.
    Failed,
    /// A search found no path (search-based planners); the backup was used.
    NoPath,
}

impl SolveStatus {
    /// The value written in the `status` column.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Converged => "converged",
            Self::MaxIterations => "max_iterations",
            Self::Stalled => "stalled",
            Self::Failed => "failed",
            Self::NoPath => "no_path",
        }
    }

    /// Whether the step counts as a solver failure in `solver_failures`.
    pub fn is_failure(self) -> bool {
        !matches!(self, Self::Converged)
    }
}

/// One UAV's answer at one step.
#[derive(Debug, Clone, PartialEq)]
pub struct UavPlan {
    /// The acceleration to hold for Δ.
    pub input: Vec3,
    /// The predicted trajectory on the scenario's stage grid, starting at the current state.
    pub prediction: Trajectory,
    /// Wall time of this UAV's own solve (s); centralized planners report the joint solve.
    pub solve_time_s: f64,
    pub iterations: u32,
    pub status: SolveStatus,
    /// The solver's objective at the returned point (penalized), NaN if none.
    pub objective: f64,
}

/// Problem size of a planner on its scenario, for the complexity columns (paper Table 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Complexity {
    /// Decision variables of one solve (per UAV for distributed planners, joint otherwise).
    pub decision_vars: usize,
    /// Constraints of one solve, bounds on single variables not counted.
    pub constraints: usize,
    /// Table 1's expression evaluated, e.g. (4M + N_obs + N_nbr + c)³.
    pub complexity: f64,
    /// The expression in words, e.g. "(4M + N_obs + N_nbr + c)^3".
    pub expression: String,
}

/// A trajectory planner for the whole swarm.
pub trait Planner: Send {
    /// Plans one control step: one [`UavPlan`] per UAV, in UAV order.
    fn plan(&mut self, obs: &Observation<'_>) -> Vec<UavPlan>;

    /// Problem size on the scenario the planner was built for.
    fn complexity(&self) -> Complexity;

    /// The per-UAV NLP instances of the last step, in the `solve --instance` JSON format;
    /// empty for planners that solve no such NLP.
    fn last_instances(&self) -> Vec<serde_json::Value> {
        Vec::new()
    }
}
