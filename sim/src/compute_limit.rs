//! A per-run safety net on the planner's own compute (`max_planner_cpu_s` of an experiment
//! file): a planner that cannot keep up at some swarm size is stopped once its CPU time over the
//! run passes a stated limit, rather than left to fly its whole time cap, so that a benchmark
//! over many sizes finishes in a known time.
//!
//! What it counts: the CPU time the planner's steps booked at the timing boundary (per UAV for a
//! distributed planner, once per step for a joint one; an external program's own CPU time
//! included), never the harness's work (tables, part files, figures) and never time the planner
//! spent descheduled. So a CPU hog on the machine does not move it, and set at ≥ 10× a run's
//! expected cost it does not decide a run that the planner can fly.
//!
//! What a stopped run is: **not completed**. Its `failure` text starts with [`NOT_COMPLETED`],
//! its outcome is `not_completed` (unless it had collided, intruded or needed its backup plan
//! before: those were observed), and every table and figure counts it on its own, never as a
//! planner failure and never dropped. The limit is checked between steps, from the second on,
//! so a stopped run has at least one step of rows and may overshoot the limit by one step.

/// How every stopped run's `failure` text begins.
pub const NOT_COMPLETED: &str = "not completed: the planner's CPU time reached max_planner_cpu_s";

/// Whether a `failure` text (a summary cell or a record's) is that of a run the limit stopped.
pub fn is_not_completed(failure: &str) -> bool {
    failure.starts_with(NOT_COMPLETED)
}

/// The planner's CPU time over a run, against its limit.
#[derive(Debug, Clone, Copy)]
pub struct ComputeLimit {
    limit_s: f64,
    used_s: f64,
}

impl ComputeLimit {
    /// A limit of `limit_s` seconds of the planner's CPU time.
    pub fn new(limit_s: f64) -> Self {
        Self { limit_s, used_s: 0.0 }
    }

    /// Books one step's CPU time (a non-finite reading books nothing).
    pub fn add(&mut self, cpu_s: f64) {
        if cpu_s.is_finite() {
            self.used_s += cpu_s;
        }
    }

    /// The failure text if the limit has passed, naming where the run stopped: at simulated
    /// time `t_s` (step `step`) of the scenario's `time_cap_s`.
    pub fn check(&self, t_s: f64, step: usize, time_cap_s: f64) -> Option<String> {
        (self.used_s > self.limit_s).then(|| not_completed_text(self.limit_s, self.used_s, t_s, step, time_cap_s))
    }
}

/// The CPU time of one step's plans: the sum over the UAVs' plans, or a joint plan's once (each
/// UAV's plan carries the whole joint solve's time).
pub fn step_cpu_s(plans: &[planners::UavPlan]) -> f64 {
    match plans.first() {
        Some(p) if p.is_joint() => p.compute_cpu_s(),
        _ => plans.iter().map(|p| p.compute_cpu_s()).filter(|c| c.is_finite()).sum(),
    }
}

/// The `failure` text of a run stopped at `used_s` of the planner's CPU time by a limit of
/// `limit_s`.
pub fn not_completed_text(limit_s: f64, used_s: f64, t_s: f64, step: usize, time_cap_s: f64) -> String {
    format!(
        "{NOT_COMPLETED} = {limit_s} s: stopped after {used_s:.1} s of the planner's CPU time at simulated t = {t_s:.2} s (step \
         {step}) of the scenario's time_cap_s = {time_cap_s} s; the harness's safety net, not a verdict on the planner"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_limit_fires_only_once_the_booked_cpu_time_passes_it_and_says_so() {
        let mut c = ComputeLimit::new(1.0);
        c.add(0.6);
        c.add(f64::NAN);
        assert!(c.check(1.0, 25, 40.0).is_none());
        c.add(0.6);
        let text = c.check(1.0, 25, 40.0).expect("1.2 s is past 1 s");
        assert!(is_not_completed(&text), "{text}");
        assert!(text.contains("after 1.2 s") && text.contains("step 25") && text.contains("time_cap_s = 40 s"), "{text}");
        assert!(!is_not_completed("planner `x` at step 3: UAV 0's plan is not consistent"));
    }
}
