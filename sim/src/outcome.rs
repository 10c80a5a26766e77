//! The outcome of a run: one of `success`, `collision`, `timeout`, `solver_failure` (the
//! `outcome` column), so that rates over many runs can be counted and compared
//! (`harness::results::stats`). The other summary columns (`reached`, `solver_failures`,
//! `min_inter_uav_distance`, `min_obstacle_clearance`, `failure`) keep the details.
//!
//! Definitions, checked in this order (the first that holds is the outcome):
//! 1. `collision` — some sample's inter-UAV separation is below ξ_pr, or its obstacle clearance
//!    (distance to the axis − safety radius) is below −[`OBSTACLE_CLEARANCE_TOLERANCE_M`].
//!    First because a violated safety distance is the worst result whatever else happened, and
//!    it is observable in every run.
//! 2. `solver_failure` — the run stopped early on a planner error (the `failure` column), or at
//!    least one UAV-step has a status that means the planner produced no usable plan of its own:
//!    `failed` (solver error, backup flown), `no_path` (search found nothing, backup flown) or
//!    `aborted` (a condition on which the method's authors end the run). `max_iterations`,
//!    `stalled` and `stagnated` do not count: the planner flies its best iterate, by design
//!    (the first two are still counted in `solver_failures`). Before `timeout` because a run that needed its backup did
//!    not show the planner's own behaviour, whether or not it then arrived; one such step is
//!    enough, because a share threshold would be a free parameter without a source.
//! 3. `timeout` — not every UAV was within `tolerance_m` of its target before `time_cap_s`.
//! 4. `success` — otherwise: targets reached, no collision, every step planned by the planner.

use crate::records::RunRecord;
use planners::SolveStatus;

/// How far (m) a UAV may enter an obstacle's safety radius before the run counts as a
/// collision. The safety radius is itself a margin around the obstacle, and the paper's
/// obstacle term is a soft repulsion (eq. 18) that lets UAVs graze it: ERRATA ("Metrics")
/// expects 0.47–0.49 m to the axis for r = 0.5 m, i.e. up to 3 cm inside, and DNMPC here
/// reaches 2.3 cm (paper scenario) to 4 cm (generated scaling grids). 5 cm (10 % of the
/// paper's radius) admits that designed grazing and counts anything deeper. Inter-UAV
/// separation has no tolerance: ξ_pr is the paper's hard limit. Recorded in manifest.json.
pub const OBSTACLE_CLEARANCE_TOLERANCE_M: f64 = 0.05;

/// The outcome of one run (see the module documentation for the definitions and precedence).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Outcome {
    Success,
    Collision,
    Timeout,
    SolverFailure,
}

impl Outcome {
    /// Every outcome, in the order the rate tables list them.
    pub const ALL: [Outcome; 4] = [Outcome::Success, Outcome::Collision, Outcome::Timeout, Outcome::SolverFailure];

    /// The value written in the `outcome` column.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Success => "success",
            Self::Collision => "collision",
            Self::Timeout => "timeout",
            Self::SolverFailure => "solver_failure",
        }
    }

    /// Parses an `outcome` cell.
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|o| o.as_str() == s)
    }
}

/// Whether a step's status means the planner had no usable plan of its own (see the module
/// documentation).
pub fn is_unusable_plan(status: SolveStatus) -> bool {
    matches!(status, SolveStatus::Failed | SolveStatus::NoPath | SolveStatus::Aborted)
}

/// The facts the outcome is decided on, taken from the summary and the records.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutcomeFacts {
    pub reached: bool,
    pub min_inter_uav_distance: f64,
    pub min_obstacle_clearance: f64,
    pub xi_pr: f64,
    /// Whether the run stopped early on a planner error.
    pub stopped_early: bool,
    /// UAV-steps whose status is [`is_unusable_plan`].
    pub unusable_steps: usize,
}

impl OutcomeFacts {
    pub fn of(run: &RunRecord, min_inter_uav_distance: f64, min_obstacle_clearance: f64, xi_pr: f64) -> Self {
        Self {
            reached: run.reached,
            min_inter_uav_distance,
            min_obstacle_clearance,
            xi_pr,
            stopped_early: run.failure.is_some(),
            unusable_steps: run.records.iter().filter(|r| is_unusable_plan(r.status)).count(),
        }
    }
}

/// The outcome, in the documented precedence.
pub fn classify(f: &OutcomeFacts) -> Outcome {
    // `<` on NaN is false: a run without samples cannot be called a collision.
    if f.min_inter_uav_distance < f.xi_pr || f.min_obstacle_clearance < -OBSTACLE_CLEARANCE_TOLERANCE_M {
        Outcome::Collision
    } else if f.stopped_early || f.unusable_steps > 0 {
        Outcome::SolverFailure
    } else if !f.reached {
        Outcome::Timeout
    } else {
        Outcome::Success
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok() -> OutcomeFacts {
        OutcomeFacts {
            reached: true,
            min_inter_uav_distance: 0.5,
            min_obstacle_clearance: -0.02,
            xi_pr: 0.35,
            stopped_early: false,
            unusable_steps: 0,
        }
    }

    #[test]
    fn each_definition_and_the_precedence() {
        assert_eq!(classify(&ok()), Outcome::Success);
        // The tolerance is a strict bound on the clearance; separation has none.
        assert_eq!(classify(&OutcomeFacts { min_obstacle_clearance: -0.049, ..ok() }), Outcome::Success);
        assert_eq!(classify(&OutcomeFacts { min_obstacle_clearance: -0.051, ..ok() }), Outcome::Collision);
        assert_eq!(classify(&OutcomeFacts { min_inter_uav_distance: 0.3499, ..ok() }), Outcome::Collision);
        assert_eq!(classify(&OutcomeFacts { min_inter_uav_distance: 0.35, ..ok() }), Outcome::Success);
        assert_eq!(classify(&OutcomeFacts { reached: false, ..ok() }), Outcome::Timeout);
        assert_eq!(classify(&OutcomeFacts { unusable_steps: 1, ..ok() }), Outcome::SolverFailure);
        assert_eq!(classify(&OutcomeFacts { stopped_early: true, reached: false, ..ok() }), Outcome::SolverFailure);
        // Precedence: collision > solver_failure > timeout.
        let all_bad = OutcomeFacts { reached: false, min_inter_uav_distance: 0.1, stopped_early: true, unusable_steps: 3, ..ok() };
        assert_eq!(classify(&all_bad), Outcome::Collision);
        assert_eq!(classify(&OutcomeFacts { min_inter_uav_distance: 0.5, ..all_bad }), Outcome::SolverFailure);
        // A single UAV has no pair: its separation is +∞ and never a collision.
        assert_eq!(classify(&OutcomeFacts { min_inter_uav_distance: f64::INFINITY, ..ok() }), Outcome::Success);
    }

    #[test]
    fn statuses_that_count_as_unusable() {
        assert!(is_unusable_plan(SolveStatus::Failed) && is_unusable_plan(SolveStatus::NoPath) && is_unusable_plan(SolveStatus::Aborted));
        assert!(!is_unusable_plan(SolveStatus::Converged) && !is_unusable_plan(SolveStatus::MaxIterations));
        assert!(!is_unusable_plan(SolveStatus::Stalled) && !is_unusable_plan(SolveStatus::Stagnated));
        for o in Outcome::ALL {
            assert_eq!(Outcome::parse(o.as_str()), Some(o));
        }
    }
}
