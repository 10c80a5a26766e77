//! Compute time that means the same for every planner: per replan (the real-time question:
//! how long does a UAV wait for a plan when it asks for one?) and per second of flight (the
//! cost question: what share of a computer does planning take?).
//!
//! A planner that holds an earlier plan between solves (`luis_qp`, `bvc`) or only tracks a
//! path between searches (`hybrid_astar`) reports those steps as not replanned
//! (`planners::Plan::replanned`); their near-zero compute time enters the duty, where it is
//! real, but not the per-replan statistics, where it would stand for a solve that never ran.
//!
//! Each figure comes on two clocks (`planners::timing`): wall time, which a loaded machine
//! inflates by descheduling, and the thread's CPU time, which it does not; and beside them the
//! work per replan (solver iterations and objective/gradient evaluations), which no machine
//! changes. Compute-cost verdicts read CPU time and work; the real-time question (a plan
//! within Δ) reads wall time.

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
    /// Mean and median of the CPU time over the same UAV-steps; NaN without any.
    pub per_replan_cpu_mean_s: f64,
    pub per_replan_cpu_median_s: f64,
    /// Mean solver iterations and objective/gradient evaluations over the same UAV-steps.
    pub iterations_per_replan: f64,
    pub evaluations_per_replan: f64,
    /// [`Self::duty`] on the CPU clock.
    pub cpu_duty: f64,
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
    planned_cpu: ValueColumn,
    total_s: f64,
    total_cpu_s: f64,
    iterations: f64,
    evaluations: f64,
}

impl ComputeTally {
    /// A tally whose per-replan columns spill after `limit` values ([`ValueColumn::with_limit`]).
    pub fn with_limit(limit: usize) -> Self {
        Self {
            planned: ValueColumn::with_limit(limit),
            planned_cpu: ValueColumn::with_limit(limit),
            total_s: 0.0,
            total_cpu_s: 0.0,
            iterations: 0.0,
            evaluations: 0.0,
        }
    }

    pub fn push(&mut self, r: &StepRecord) -> std::io::Result<()> {
        self.total_s += r.compute_time_s;
        self.total_cpu_s += r.compute_cpu_time_s;
        if r.replanned {
            self.planned.push(r.compute_time_s)?;
            self.planned_cpu.push(r.compute_cpu_time_s)?;
            self.iterations += f64::from(r.iterations);
            self.evaluations += f64::from(r.evaluations);
        }
        Ok(())
    }

    /// The profile of a run of `n_uavs` UAVs over `t_final_s` of flight.
    pub fn profile(self, t_final_s: f64, n_uavs: usize) -> std::io::Result<ComputeProfile> {
        let flight = t_final_s * n_uavs as f64;
        let planned = self.planned.stats()?;
        let cpu = self.planned_cpu.stats()?;
        let per_replan = |sum: f64| if planned.count == 0 { f64::NAN } else { sum / planned.count as f64 };
        let per_flight = |sum: f64| if flight > 0.0 { sum / flight } else { f64::NAN };
        Ok(ComputeProfile {
            replans: planned.count,
            per_replan_mean_s: planned.mean,
            per_replan_p99_s: planned.p99,
            per_replan_max_s: planned.max,
            per_replan_cpu_mean_s: cpu.mean,
            per_replan_cpu_median_s: cpu.median,
            iterations_per_replan: per_replan(self.iterations),
            evaluations_per_replan: per_replan(self.evaluations),
            cpu_duty: per_flight(self.total_cpu_s),
            duty: per_flight(self.total_s),
        })
    }
}
