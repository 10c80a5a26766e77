//! The outcome of a run (the `outcome` column): one of `collision`, `intrusion`,
//! `solver_failure`, `not_completed`, `deadlock`, `timeout`, `success`, so that rates over many runs can be
//! counted and compared (`harness::results::stats`). The other summary columns keep the
//! details: `safety` and the margins, depths and durations of [`crate::safety`], `reached`,
//! `deadlock_time_s`, `solver_failures`, `failure`.
//!
//! Definitions, checked in this order (the first that holds is the outcome):
//! 1. `collision` — physical contact: two UAVs' bodies overlap (safety grade `contact`: their
//!    centres closer than twice `safety.vehicle_radius_m`). First because it is the worst
//!    result whatever else happened, and it is observable in every run.
//! 2. `intrusion` — a safety limit (ξ_pr between UAVs, an obstacle's safety radius) was
//!    violated deeper than `safety.tolerance_m` with the bodies apart (grade `intrusion`). A
//!    violation within the tolerance (grade `graze`) does not count here and does not keep a
//!    run from `success`; [`Outcome::is_strict_success`] also asks for grade `clear`.
//! 3. `solver_failure` — the run stopped early on a planner error (the `failure` column), or at
//!    least one UAV-step has a status that means the planner produced no usable plan of its own:
//!    `failed` (solver error, backup flown), `no_path` (search found nothing, backup flown) or
//!    `aborted` (a condition on which the method's authors end the run). `max_iterations`,
//!    `stalled` and `stagnated` do not count: the planner flies its best iterate, by design
//!    (the first two are still counted in `solver_failures`). Before `deadlock` and `timeout`
//!    because a run that needed its backup did not show the planner's own behaviour, whether
//!    or not it then arrived; one such step is enough, because a share threshold would be a
//!    free parameter without a source.
//! 4. `not_completed` — the harness's safety net stopped the run: the planner's CPU time passed
//!    the experiment's `max_planner_cpu_s` ([`crate::compute_limit`]). No verdict on the
//!    planner: it is neither a failure nor a success, and tables count it on its own. After
//!    the three above because what was observed before the stop stands.
//! 5. `deadlock` — the targets were not reached and the swarm was at rest short of them until
//!    the end ([`crate::deadlock`]). Before `timeout`: it says why the time ran out.
//! 6. `timeout` — not every UAV was within `tolerance_m` of its target before `time_cap_s`.
//! 7. `success` — otherwise: targets reached, no contact, no intrusion, every step planned by
//!    the planner.

use crate::safety::Safety;
use planners::SolveStatus;

/// The outcome of one run (see the module documentation for the definitions and precedence).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Outcome {
    Success,
    Collision,
    Intrusion,
    Timeout,
    Deadlock,
    SolverFailure,
    NotCompleted,
}

impl Outcome {
    /// Every outcome, in the order the rate tables list them.
    pub const ALL: [Outcome; 7] = [
        Outcome::Success,
        Outcome::Collision,
        Outcome::Intrusion,
        Outcome::Timeout,
        Outcome::Deadlock,
        Outcome::SolverFailure,
        Outcome::NotCompleted,
    ];

    /// Every outcome in the order [`classify`] checks them, the first that holds winning.
    pub const PRECEDENCE: [Outcome; 7] = [
        Outcome::Collision,
        Outcome::Intrusion,
        Outcome::SolverFailure,
        Outcome::NotCompleted,
        Outcome::Deadlock,
        Outcome::Timeout,
        Outcome::Success,
    ];

    /// The value written in the `outcome` column.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Success => "success",
            Self::Collision => "collision",
            Self::Intrusion => "intrusion",
            Self::Timeout => "timeout",
            Self::Deadlock => "deadlock",
            Self::SolverFailure => "solver_failure",
            Self::NotCompleted => "not_completed",
        }
    }

    /// Parses an `outcome` cell.
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|o| o.as_str() == s)
    }

    /// [`Self::PRECEDENCE`] as text: `collision > intrusion > … > success`.
    pub fn precedence_text() -> String {
        Self::PRECEDENCE.map(Self::as_str).join(" > ")
    }

    /// A strict success: a `success` whose safety grade is `clear` (not even a graze).
    pub fn is_strict_success(self, safety: Safety) -> bool {
        self == Self::Success && safety == Safety::Clear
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
    /// The run's safety grade ([`crate::safety::Grading::safety`]).
    pub safety: Safety,
    /// Whether the run stopped early on a planner error.
    pub stopped_early: bool,
    /// Whether the compute safety net stopped the run ([`crate::compute_limit`]).
    pub not_completed: bool,
    /// UAV-steps whose status is [`is_unusable_plan`].
    pub unusable_steps: usize,
    /// Whether the run is deadlocked ([`crate::deadlock`]).
    pub deadlocked: bool,
}

/// The outcome, in the documented precedence.
pub fn classify(f: &OutcomeFacts) -> Outcome {
    match f.safety {
        Safety::Contact => Outcome::Collision,
        Safety::Intrusion => Outcome::Intrusion,
        Safety::Clear | Safety::Graze if f.stopped_early || f.unusable_steps > 0 => Outcome::SolverFailure,
        Safety::Clear | Safety::Graze if f.not_completed => Outcome::NotCompleted,
        Safety::Clear | Safety::Graze if !f.reached && f.deadlocked => Outcome::Deadlock,
        Safety::Clear | Safety::Graze if !f.reached => Outcome::Timeout,
        Safety::Clear | Safety::Graze => Outcome::Success,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok() -> OutcomeFacts {
        OutcomeFacts {
            reached: true,
            safety: Safety::Clear,
            stopped_early: false,
            not_completed: false,
            unusable_steps: 0,
            deadlocked: false,
        }
    }

    #[test]
    fn each_definition_and_the_precedence() {
        assert_eq!(classify(&ok()), Outcome::Success);
        assert_eq!(classify(&OutcomeFacts { safety: Safety::Graze, ..ok() }), Outcome::Success);
        assert_eq!(classify(&OutcomeFacts { safety: Safety::Intrusion, ..ok() }), Outcome::Intrusion);
        assert_eq!(classify(&OutcomeFacts { safety: Safety::Contact, ..ok() }), Outcome::Collision);
        assert_eq!(classify(&OutcomeFacts { reached: false, ..ok() }), Outcome::Timeout);
        assert_eq!(classify(&OutcomeFacts { reached: false, deadlocked: true, ..ok() }), Outcome::Deadlock);
        assert_eq!(classify(&OutcomeFacts { unusable_steps: 1, ..ok() }), Outcome::SolverFailure);
        assert_eq!(classify(&OutcomeFacts { stopped_early: true, reached: false, ..ok() }), Outcome::SolverFailure);
        let stopped = OutcomeFacts { not_completed: true, reached: false, ..ok() };
        assert_eq!(classify(&stopped), Outcome::NotCompleted);
        // What was observed before the safety net stopped the run stands.
        assert_eq!(classify(&OutcomeFacts { unusable_steps: 1, ..stopped }), Outcome::SolverFailure);
        assert_eq!(classify(&OutcomeFacts { safety: Safety::Intrusion, ..stopped }), Outcome::Intrusion);
        assert_eq!(classify(&OutcomeFacts { safety: Safety::Graze, deadlocked: true, ..stopped }), Outcome::NotCompleted);
        // Precedence: collision > intrusion > solver_failure > deadlock > timeout > success.
        let all_bad = OutcomeFacts {
            reached: false,
            safety: Safety::Contact,
            stopped_early: true,
            not_completed: true,
            unusable_steps: 3,
            deadlocked: true,
        };
        assert_eq!(classify(&all_bad), Outcome::Collision);
        assert_eq!(classify(&OutcomeFacts { safety: Safety::Intrusion, ..all_bad }), Outcome::Intrusion);
        assert_eq!(classify(&OutcomeFacts { safety: Safety::Graze, ..all_bad }), Outcome::SolverFailure);
        let stuck = OutcomeFacts { stopped_early: false, not_completed: false, unusable_steps: 0, ..all_bad };
        assert_eq!(classify(&OutcomeFacts { safety: Safety::Graze, ..stuck }), Outcome::Deadlock);
        assert_eq!(Outcome::precedence_text(), "collision > intrusion > solver_failure > not_completed > deadlock > timeout > success");
        assert!(Outcome::Success.is_strict_success(Safety::Clear));
        assert!(!Outcome::Success.is_strict_success(Safety::Graze) && !Outcome::Timeout.is_strict_success(Safety::Clear));
    }

    #[test]
    fn statuses_that_count_as_unusable() {
        assert!(is_unusable_plan(SolveStatus::Failed) && is_unusable_plan(SolveStatus::NoPath) && is_unusable_plan(SolveStatus::Aborted));
        assert!(!is_unusable_plan(SolveStatus::Converged) && !is_unusable_plan(SolveStatus::MaxIterations));
        assert!(!is_unusable_plan(SolveStatus::Stalled) && !is_unusable_plan(SolveStatus::Stagnated));
        for o in Outcome::ALL {
            assert_eq!(Outcome::parse(o.as_str()), Some(o));
            assert!(Outcome::PRECEDENCE.contains(&o));
        }
    }
}
