//! Compute time that means the same for every planner: per replan (the real-time question:
//! how long does a UAV wait for a plan when it asks for one?) and per second of flight (the
//! cost question: what share of a computer does planning take?).
//!
//! A planner that holds an earlier plan between solves (`luis_qp`, `bvc`) or only tracks a
//! path between searches (`hybrid_astar`) reports those steps as not replanned
//! (`planners::Plan::replanned`); their near-zero compute time enters the duty, where it is
//! real, but not the per-replan statistics, where it would stand for a solve that never ran.

use crate::order_statistics::ValueColumn;
use crate::records::StepRecord;

/// A run's compute profile (the summary's per-replan and duty columns).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComputeProfile {
    /// UAV-steps where the planner planned.
    pub replans: usize,
    /// Mean, 99th percentile (nearest rank) and maximum of the compute time over those
    /// UAV-steps; NaN without any.
    pub per_replan_mean_s: f64,
    pub per_replan_p99_s: f64,
    pub per_replan_max_s: f64,
    /// Mean over UAVs of (Σ over the run's steps of the UAV's compute time) ÷ flight time.
    /// A centralized planner's record carries the step's joint time on every UAV, so this is
    /// Σ over steps of the joint time ÷ flight time: the joint solve counts once per step, as
    /// the duty of the one computer that plans for every UAV. NaN for a run of no flight time.
    pub duty: f64,
}

/// The compute profile, taken record by record.
#[derive(Debug, Default)]
pub struct ComputeTally {
    planned: ValueColumn,
    total_s: f64,
}

impl ComputeTally {
    /// A tally whose per-replan column spills after `limit` values ([`ValueColumn::with_limit`]).
    pub fn with_limit(limit: usize) -> Self {
        Self { planned: ValueColumn::with_limit(limit), total_s: 0.0 }
    }

    pub fn push(&mut self, r: &StepRecord) -> std::io::Result<()> {
        self.total_s += r.compute_time_s;
        if r.replanned {
            self.planned.push(r.compute_time_s)?;
        }
        Ok(())
    }

    /// The profile of a run of `n_uavs` UAVs over `t_final_s` of flight.
    pub fn profile(self, t_final_s: f64, n_uavs: usize) -> std::io::Result<ComputeProfile> {
        let flight = t_final_s * n_uavs as f64;
        let planned = self.planned.stats()?;
        Ok(ComputeProfile {
            replans: planned.count,
            per_replan_mean_s: planned.mean,
            per_replan_p99_s: planned.p99,
            per_replan_max_s: planned.max,
            duty: if flight > 0.0 { self.total_s / flight } else { f64::NAN },
        })
    }
}
