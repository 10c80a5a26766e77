//! The metrics of a run (definitions in ERRATA, "Metrics"; the columns that hold them are
//! `harness::columns`). Graded safety is [`crate::safety`], the outcome [`crate::outcome`],
//! deadlock [`crate::deadlock`], makespan and path ratio [`crate::arrival`], compute per
//! replan and duty [`crate::compute`]; this module gathers them into one [`Summary`].

use crate::arrival::Arrival;
use crate::compute::ComputeTally;
use crate::deadlock::Stall;
use crate::descriptive::{mean, percentile};
use crate::order_statistics::ValueColumn;
use crate::outcome::{classify, Outcome, OutcomeFacts};
use crate::records::{RunRecord, StepRecord};
use crate::safety::{Grading, Safety, SafetySample};
use crate::tracking::Tracker;
use planners::cost::stage::CostParts;
use planners::neighbours::min_pair_distance;
use planners::{Scenario, Vec3};

/// Per-run metrics.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    pub planner: String,
    pub scenario: String,
    pub n_uavs: usize,
    pub seed: u64,
    pub reached: bool,
    /// collision, intrusion, solver_failure, not_completed, deadlock, timeout or success ([`crate::outcome`]).
    pub outcome: Outcome,
    /// Start of the stall that ended the run ([`crate::deadlock`]); the column holds NaN for
    /// `None`.
    pub deadlock_time_s: Option<f64>,
    pub t_final_s: f64,
    /// When the last UAV first reached its target, `None` (NaN in the column) if the run did
    /// not ([`crate::arrival`]).
    pub makespan_s: Option<f64>,
    /// Mean over UAVs of flown path ÷ straight line ([`crate::arrival`]).
    pub path_length_ratio: f64,
    pub steps: usize,
    /// Mean over steps and UAVs of J_i(t), each plan against the broadcasts its UAV saw.
    pub avg_trajectory_cost: f64,
    /// Mean over steps and UAVs of J_i(t) against the committed joint plan: each plan against
    /// the plans the other UAVs made at the same step (`StepRecord::joint_plan_cost`).
    pub avg_joint_plan_cost: f64,
    /// Σ_k J_i(t_k)·Δ, averaged over UAVs.
    pub accumulated_trajectory_cost: f64,
    /// Mean of J_i(t) with the z components dropped.
    pub avg_planar_trajectory_cost: f64,
    /// Per-UAV compute time per step at the harness's timing boundary (`compute_time_s` of the
    /// step records): mean, median, max, p99.
    pub avg_step_time_s: f64,
    pub median_step_time_s: f64,
    pub max_step_time_s: f64,
    pub p99_step_time_s: f64,
    /// Compute per replan and duty ([`crate::compute`]).
    pub replans: usize,
    pub compute_per_replan_mean_s: f64,
    pub compute_per_replan_p99_s: f64,
    pub compute_per_replan_max_s: f64,
    pub compute_duty: f64,
    /// The same per replan and duty on the CPU clock, and the work per replan
    /// ([`crate::compute`]): what a loaded machine does not change.
    pub compute_per_replan_cpu_mean_s: f64,
    pub compute_per_replan_cpu_median_s: f64,
    pub compute_cpu_duty: f64,
    pub iterations_per_replan: f64,
    pub evaluations_per_replan: f64,
    /// Mean and median of the solver-only time (`solver_time_s`), NaN for planners without one.
    pub avg_solver_time_s: f64,
    pub median_solver_time_s: f64,
    /// Mean of the solver-only CPU time (`solver_cpu_time_s`), NaN without one.
    pub avg_solver_cpu_time_s: f64,
    /// Mean over steps of the wall time of the planner's whole `plan` call (all UAVs).
    pub avg_step_wall_time_s: f64,
    pub p99_step_wall_time_s: f64,
    pub min_obstacle_distance: f64,
    /// min over samples of (distance to the axis − that obstacle's safety radius); < 0 is a
    /// violation. Differs from `min_obstacle_distance − r` when radii differ.
    pub min_obstacle_clearance: f64,
    pub min_inter_uav_distance: f64,
    /// The graded-safety figures ([`crate::safety::Grading`]; its `min_obstacle_clearance` is
    /// the field above) and the grade.
    pub min_separation_margin_m: f64,
    pub min_contact_margin_m: f64,
    pub separation_violation_depth_m: f64,
    pub separation_violation_duration_s: f64,
    pub obstacle_violation_depth_m: f64,
    pub obstacle_violation_duration_s: f64,
    pub safety_tolerance_m: f64,
    pub safety: Safety,
    pub rms_formation_error: f64,
    pub control_effort: f64,
    /// Σ over UAVs and steps of the unweighted parts of J_i(t_k), times Δ.
    pub j_tgt: f64,
    pub j_form: f64,
    pub j_ctrl: f64,
    pub decision_vars: usize,
    pub constraints: usize,
    pub complexity: f64,
    pub solver_failures: usize,
    pub saturated_inputs: usize,
    pub mean_iterations: f64,
    /// The scenario's `[plant]` kind: `double_integrator` or `quadrotor`.
    pub plant: String,
    /// Mean and max over steps and UAVs of the one-step plan-vs-flight error
    /// ([`crate::tracking`]): 0 on the undisturbed double integrator, the model mismatch on
    /// the quadrotor.
    pub tracking_error_mean_m: f64,
    pub tracking_error_max_m: f64,
    /// Why the run stopped early (an external planner failed), on one line; empty if it did not.
    pub failure: String,
}

impl Summary {
    /// The summary with every clock reading zeroed (wall and CPU times), the work counts
    /// kept: what two flights of a deterministic planner must share bit for bit, whatever
    /// the machine's load.
    pub fn without_times(&self) -> Summary {
        Summary {
            avg_step_time_s: 0.0,
            median_step_time_s: 0.0,
            max_step_time_s: 0.0,
            p99_step_time_s: 0.0,
            compute_per_replan_mean_s: 0.0,
            compute_per_replan_p99_s: 0.0,
            compute_per_replan_max_s: 0.0,
            compute_duty: 0.0,
            compute_per_replan_cpu_mean_s: 0.0,
            compute_per_replan_cpu_median_s: 0.0,
            compute_cpu_duty: 0.0,
            avg_solver_time_s: 0.0,
            median_solver_time_s: 0.0,
            avg_solver_cpu_time_s: 0.0,
            avg_step_wall_time_s: 0.0,
            p99_step_wall_time_s: 0.0,
            ..self.clone()
        }
    }
}

/// Reduces a run that holds every UAV's record at every step to its summary row: the
/// records fed to a [`RunTally`] step by step, as the runner's streaming observers do.
pub fn summarize(run: &RunRecord, scenario: &Scenario) -> Summary {
    // The records are in memory already: the time columns need not spill.
    let mut tally = RunTally::with_limit(scenario, run.n_uavs, run.control_period_s, usize::MAX);
    for step in run.records.chunks(run.n_uavs.max(1)) {
        tally.push_step(step).expect("a column without a limit never spills, so never fails");
    }
    tally.finish(run).expect("a column without a limit never spills, so never fails")
}

/// The summary of a run, taken step by step, in memory bounded by the UAVs: the sums, minima
/// and per-UAV state are kept; the per-UAV-step times, whose medians and percentiles are
/// reported exactly, go to [`ValueColumn`]s that spill to disk past their limit; one scalar
/// per step is kept for the wall times and the safety grading.
#[derive(Debug)]
pub struct RunTally<'s> {
    scenario: &'s Scenario,
    dt: f64,
    formation: planners::scenario::FormationOffsets,
    times: ValueColumn,
    solver_times: ValueColumn,
    solver_cpu: (f64, usize),
    compute: ComputeTally,
    wall: Vec<f64>,
    safety_samples: Vec<SafetySample>,
    min_obs: f64,
    min_sep: f64,
    fe_sum: f64,
    fe_n: usize,
    /// UAV-steps taken: the count of the four means below.
    records: usize,
    cost_sum: f64,
    joint_cost_sum: f64,
    planar_cost_sum: f64,
    iterations_sum: f64,
    accumulated_cost: f64,
    control_effort: f64,
    parts: CostParts,
    solver_failures: usize,
    saturated_inputs: usize,
    unusable_steps: usize,
    arrival: Arrival,
    stall: Stall,
    tracker: Tracker,
}

impl<'s> RunTally<'s> {
    pub fn new(scenario: &'s Scenario, n_uavs: usize, control_period_s: f64) -> Self {
        Self::with_limit(scenario, n_uavs, control_period_s, crate::order_statistics::IN_MEMORY_VALUES)
    }

    /// A tally whose time columns spill past `limit` values each (tests spill small runs).
    pub fn with_limit(scenario: &'s Scenario, n_uavs: usize, control_period_s: f64, limit: usize) -> Self {
        let targets: Vec<Vec3> = scenario.uavs.iter().map(|u| u.target_position).collect();
        let tol = scenario.termination.tolerance_m;
        Self {
            scenario,
            dt: control_period_s,
            formation: scenario.formation_offsets(),
            times: ValueColumn::with_limit(limit),
            solver_times: ValueColumn::with_limit(limit),
            solver_cpu: (0.0, 0),
            compute: ComputeTally::with_limit(limit),
            wall: Vec::new(),
            safety_samples: Vec::new(),
            min_obs: f64::INFINITY,
            min_sep: f64::INFINITY,
            fe_sum: 0.0,
            fe_n: 0,
            records: 0,
            cost_sum: 0.0,
            joint_cost_sum: 0.0,
            planar_cost_sum: 0.0,
            iterations_sum: 0.0,
            accumulated_cost: 0.0,
            control_effort: 0.0,
            parts: CostParts::default(),
            solver_failures: 0,
            saturated_inputs: 0,
            unusable_steps: 0,
            arrival: Arrival::new(&targets, tol),
            stall: Stall::new(&targets, tol),
            tracker: Tracker::new(n_uavs, control_period_s),
        }
    }

    /// Takes one step's records, one per UAV in UAV order.
    pub fn push_step(&mut self, step: &[StepRecord]) -> std::io::Result<()> {
        let Some(first) = step.first() else { return Ok(()) };
        let dt = self.dt;
        let mut clearance = f64::INFINITY;
        for r in step {
            self.times.push(r.compute_time_s)?;
            if !r.solver_time_s.is_nan() {
                self.solver_times.push(r.solver_time_s)?;
            }
            if !r.solver_cpu_time_s.is_nan() {
                self.solver_cpu.0 += r.solver_cpu_time_s;
                self.solver_cpu.1 += 1;
            }
            self.compute.push(r)?;
            self.min_obs = self.min_obs.min(r.min_obstacle_distance);
            clearance = clearance.min(r.min_obstacle_clearance);
            self.records += 1;
            self.cost_sum += r.trajectory_cost;
            self.joint_cost_sum += r.joint_plan_cost;
            self.planar_cost_sum += r.planar_trajectory_cost;
            self.iterations_sum += r.iterations as f64;
            self.accumulated_cost += r.trajectory_cost * dt;
            self.control_effort += r.input.norm_squared() * dt;
            self.parts.add(&r.parts.scaled(dt));
            self.solver_failures += usize::from(r.status.is_failure());
            self.saturated_inputs += usize::from(r.input_saturated);
            self.unusable_steps += usize::from(crate::outcome::is_unusable_plan(r.status));
        }
        self.wall.push(first.step_wall_time_s);
        let states: Vec<planners::UavState> = step.iter().map(|r| r.state).collect();
        self.sample(first.time_s, &states, clearance);
        self.tracker.push_step(step, |_| {});
        Ok(())
    }

    /// One position sample: a step's start, or the final state.
    fn sample(&mut self, time_s: f64, states: &[planners::UavState], clearance: f64) {
        // Exact, through the spatial grid: O(n) per sample for a swarm in formation.
        let points: Vec<Vec3> = states.iter().map(|u| u.p).collect();
        let sep = min_pair_distance(&points);
        self.min_sep = self.min_sep.min(sep);
        self.safety_samples.push(SafetySample { time_s, min_separation_m: sep, min_obstacle_clearance_m: clearance });
        crate::formation_error::add_sample_error(states, &self.formation, &mut self.fe_sum, &mut self.fe_n);
        self.arrival.push(time_s, states);
        self.stall.push(time_s, states);
    }

    /// The summary, once the run has ended (`run` gives its identity, end and final states;
    /// its records are not read).
    pub fn finish(mut self, run: &RunRecord) -> std::io::Result<Summary> {
        let scenario = self.scenario;
        // The final sample's obstacle clearance is computed here (the runner records steps only).
        let final_snaps = final_obstacles(run, scenario);
        let axes = planners::obstacle::axis_points(&final_snaps);
        let proximity = crate::obstacle_proximity::ObstacleProximity::new(&final_snaps, &axes);
        let mut clearance = f64::INFINITY;
        for state in &run.final_states {
            let (d, c) = proximity.nearest(&state.p);
            self.min_obs = self.min_obs.min(d);
            clearance = clearance.min(c);
        }
        self.sample(run.t_final_s, &run.final_states, clearance);
        let grading = Grading::of(&self.safety_samples, &scenario.safety);
        let safety = grading.safety();
        let deadlock = self.stall.deadlock_time_s(run.reached);
        let tracking = self.tracker.finish(&run.final_states, run.steps, |_| {});
        let times = self.times.stats()?;
        let solver = self.solver_times.stats()?;
        let compute = self.compute.profile(run.t_final_s, run.n_uavs)?;
        self.wall.sort_by(f64::total_cmp);
        let outcome = classify(&OutcomeFacts {
            reached: run.reached,
            safety,
            stopped_early: run.failure.as_deref().is_some_and(|f| !crate::compute_limit::is_not_completed(f)),
            not_completed: run.failure.as_deref().is_some_and(crate::compute_limit::is_not_completed),
            unusable_steps: self.unusable_steps,
            deadlocked: deadlock.is_some(),
        });
        let per_record = |sum: f64| if self.records == 0 { f64::NAN } else { sum / self.records as f64 };
        Ok(Summary {
            planner: run.planner.clone(),
            scenario: run.scenario.clone(),
            n_uavs: run.n_uavs,
            seed: run.seed,
            reached: run.reached,
            outcome,
            deadlock_time_s: deadlock,
            t_final_s: run.t_final_s,
            makespan_s: self.arrival.makespan_s(run.reached),
            path_length_ratio: self.arrival.path_length_ratio(),
            steps: run.steps,
            avg_trajectory_cost: per_record(self.cost_sum),
            avg_joint_plan_cost: per_record(self.joint_cost_sum),
            accumulated_trajectory_cost: self.accumulated_cost / run.n_uavs as f64,
            avg_planar_trajectory_cost: per_record(self.planar_cost_sum),
            avg_step_time_s: times.mean,
            median_step_time_s: times.median,
            max_step_time_s: times.max,
            p99_step_time_s: times.p99,
            replans: compute.replans,
            compute_per_replan_mean_s: compute.per_replan_mean_s,
            compute_per_replan_p99_s: compute.per_replan_p99_s,
            compute_per_replan_max_s: compute.per_replan_max_s,
            compute_duty: compute.duty,
            compute_per_replan_cpu_mean_s: compute.per_replan_cpu_mean_s,
            compute_per_replan_cpu_median_s: compute.per_replan_cpu_median_s,
            compute_cpu_duty: compute.cpu_duty,
            iterations_per_replan: compute.iterations_per_replan,
            evaluations_per_replan: compute.evaluations_per_replan,
            avg_solver_time_s: solver.mean,
            median_solver_time_s: solver.median,
            avg_solver_cpu_time_s: if self.solver_cpu.1 == 0 { f64::NAN } else { self.solver_cpu.0 / self.solver_cpu.1 as f64 },
            avg_step_wall_time_s: mean(self.wall.iter().copied()),
            p99_step_wall_time_s: percentile(&self.wall, 99.0),
            min_obstacle_distance: self.min_obs,
            min_obstacle_clearance: grading.min_obstacle_clearance,
            min_inter_uav_distance: self.min_sep,
            min_separation_margin_m: grading.min_separation_margin_m,
            min_contact_margin_m: grading.min_contact_margin_m,
            separation_violation_depth_m: grading.separation_violation_depth_m,
            separation_violation_duration_s: grading.separation_violation_duration_s,
            obstacle_violation_depth_m: grading.obstacle_violation_depth_m,
            obstacle_violation_duration_s: grading.obstacle_violation_duration_s,
            safety_tolerance_m: grading.tolerance_m,
            safety,
            rms_formation_error: if self.fe_n == 0 { f64::NAN } else { (self.fe_sum / self.fe_n as f64).sqrt() },
            control_effort: self.control_effort,
            j_tgt: self.parts.target,
            j_form: self.parts.formation,
            j_ctrl: self.parts.control,
            decision_vars: run.complexity.decision_vars,
            constraints: run.complexity.constraints,
            complexity: run.complexity.complexity,
            solver_failures: self.solver_failures,
            saturated_inputs: self.saturated_inputs,
            mean_iterations: per_record(self.iterations_sum),
            plant: scenario.plant.kind().to_string(),
            tracking_error_mean_m: tracking.0,
            tracking_error_max_m: tracking.1,
            // One line per cell (a failure may quote a program's stderr): lines joined by " | ".
            failure: run.failure.as_deref().map(|f| f.lines().map(str::trim).collect::<Vec<_>>().join(" | ")).unwrap_or_default(),
        })
    }
}

/// The obstacles at the run's final time.
fn final_obstacles(run: &RunRecord, scenario: &Scenario) -> Vec<planners::obstacle::ObstacleSnapshot> {
    planners::obstacle::snapshots(
        &scenario.obstacles.iter().map(planners::obstacle::Obstacle::from_spec).collect::<Vec<_>>(),
        run.t_final_s,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synthetic;

    /// Two UAVs flying parallel lines 0.5 m apart, 2 m in +x at 0.5 m/s (Δ = 0.04 s), with UAV
    /// 2 pulled to `gap` m from UAV 1 at sample 20 only.
    fn parallel(gap: f64) -> Summary {
        let s = synthetic::scenario(&[
            (Vec3::new(0.0, 0.0, 1.0), Vec3::new(2.0, 0.0, 1.0)),
            (Vec3::new(0.0, 0.5, 1.0), Vec3::new(2.0, 0.5, 1.0)),
        ]);
        let mut p = synthetic::straight(&s, 0.5, 101);
        p[20][1].y = gap;
        summarize(&synthetic::run(&s, &p, true, |_| (1e-3, true)), &s)
    }

    #[test]
    fn a_graze_within_the_tolerance_is_a_success_but_not_strict() {
        let f = parallel(0.35 - 1e-4);
        assert_eq!(f.safety, Safety::Graze);
        assert_eq!(f.outcome, Outcome::Success);
        assert!(!f.outcome.is_strict_success(f.safety));
        assert!((f.min_separation_margin_m + 1e-4).abs() < 1e-9 && (f.separation_violation_depth_m - 1e-4).abs() < 1e-9);
        // One violating sample, the next clear: one control period.
        assert!((f.separation_violation_duration_s - 0.04).abs() < 1e-9, "{}", f.separation_violation_duration_s);
        assert_eq!((f.obstacle_violation_depth_m, f.obstacle_violation_duration_s), (0.0, 0.0));
        assert_eq!(f.safety_tolerance_m, planners::scenario::Safety::DEFAULT_TOLERANCE_M);
        let clear = parallel(0.5);
        assert_eq!((clear.safety, clear.outcome), (Safety::Clear, Outcome::Success));
        assert!(clear.outcome.is_strict_success(clear.safety));
    }

    #[test]
    fn an_intrusion_of_10_cm_and_a_contact() {
        let f = parallel(0.25);
        assert_eq!((f.safety, f.outcome), (Safety::Intrusion, Outcome::Intrusion));
        assert!((f.separation_violation_depth_m - 0.1).abs() < 1e-9);
        assert!((f.min_contact_margin_m - (0.25 - 2.0 * 0.0685)).abs() < 1e-9);
        // Centres 0.1 m apart: bodies of radius 0.0685 m overlap.
        let c = parallel(0.1);
        assert_eq!((c.safety, c.outcome), (Safety::Contact, Outcome::Collision));
        assert!(c.min_contact_margin_m < 0.0);
    }

    #[test]
    fn obstacle_violations_use_the_same_tolerance() {
        let mut s = synthetic::scenario(&[(Vec3::new(0.0, 0.0, 1.0), Vec3::new(2.0, 0.0, 1.0))]);
        s.obstacles.push(planners::scenario::ObstacleSpec { center: [1.0, 0.5 - 0.02], radius: 0.5, motion: None });
        let p = synthetic::straight(&s, 0.5, 101);
        let f = summarize(&synthetic::run(&s, &p, true, |_| (1e-3, true)), &s);
        // Straight under the 0.5 m safety radius, 2 cm inside it at x = 1.
        assert!((f.min_obstacle_clearance + 0.02).abs() < 1e-9, "{}", f.min_obstacle_clearance);
        assert!((f.obstacle_violation_depth_m - 0.02).abs() < 1e-9);
        assert!(f.obstacle_violation_duration_s > 0.0);
        assert_eq!((f.safety, f.outcome), (Safety::Intrusion, Outcome::Intrusion));
        // No contact with obstacles: their physical extent is not in the scenario.
        assert_eq!(f.min_contact_margin_m, f64::INFINITY);
        s.safety.tolerance_m = 0.05;
        let g = summarize(&synthetic::run(&s, &p, true, |_| (1e-3, true)), &s);
        assert_eq!((g.safety, g.outcome, g.safety_tolerance_m), (Safety::Graze, Outcome::Success, 0.05));
    }

    /// Head-on from ±1 m at 0.5 m/s, stopping 0.4 m apart (sample 40, t = 1.6 s) and staying
    /// there for `rest` samples.
    fn head_on(rest: usize, reached: bool) -> Summary {
        let s = synthetic::scenario(&[
            (Vec3::new(-1.0, 0.0, 1.0), Vec3::new(1.0, 0.0, 1.0)),
            (Vec3::new(1.0, 0.0, 1.0), Vec3::new(-1.0, 0.0, 1.0)),
        ]);
        let mut p = synthetic::straight(&s, 0.5, 41);
        let stop = p[40].clone();
        p.extend(std::iter::repeat_n(stop, rest));
        summarize(&synthetic::run(&s, &p, reached, |_| (1e-3, true)), &s)
    }

    #[test]
    fn a_deadlocked_pair_is_a_deadlock_not_a_timeout() {
        let f = head_on(100, false);
        assert_eq!((f.outcome, f.safety), (Outcome::Deadlock, Safety::Clear));
        assert!((f.deadlock_time_s.unwrap() - 1.6).abs() < 1e-9, "{:?}", f.deadlock_time_s);
        assert_eq!(f.makespan_s, None);
        // At rest for 1.2 s only before the cap: a timeout.
        let g = head_on(30, false);
        assert_eq!(g.outcome, Outcome::Timeout);
        assert_eq!(g.deadlock_time_s, None);
    }

    #[test]
    fn makespan_and_path_ratio_of_a_straight_flight() {
        // 2 m and 1 m at 0.5 m/s; the runner stops at the first sample with both within
        // 0.05 m: UAV 1 at 1.96 m, t = 98·0.04 = 3.92 s (3.88 s leaves 0.06 m).
        let s = synthetic::scenario(&[
            (Vec3::new(0.0, 0.0, 1.0), Vec3::new(2.0, 0.0, 1.0)),
            (Vec3::new(0.0, 1.0, 1.0), Vec3::new(1.0, 1.0, 1.0)),
        ]);
        let p = synthetic::straight(&s, 0.5, 99);
        let f = summarize(&synthetic::run(&s, &p, true, |_| (1e-3, true)), &s);
        assert!((f.makespan_s.unwrap() - 3.92).abs() < 1e-9, "{:?}", f.makespan_s);
        // Flown 1.96 of 2 m and 1 of 1 m.
        assert!((f.path_length_ratio - 0.5 * (1.96 / 2.0 + 1.0)).abs() < 1e-9, "{}", f.path_length_ratio);
        assert_eq!(f.outcome, Outcome::Success);
    }

    #[test]
    fn compute_per_replan_leaves_out_the_hold_steps() {
        let s = synthetic::scenario(&[
            (Vec3::new(0.0, 0.0, 1.0), Vec3::new(2.0, 0.0, 1.0)),
            (Vec3::new(0.0, 1.0, 1.0), Vec3::new(2.0, 1.0, 1.0)),
        ]);
        let p = synthetic::straight(&s, 0.5, 101);
        // A QP every 5th step (2 ms), holds in between (1 µs).
        let run = synthetic::run(&s, &p, true, |k| if k % 5 == 0 { (2e-3, true) } else { (1e-6, false) });
        let f = summarize(&run, &s);
        assert_eq!(f.steps, 100);
        assert_eq!(f.replans, 100 / 5 * 2);
        assert!((f.compute_per_replan_mean_s - 2e-3).abs() < 1e-15, "{}", f.compute_per_replan_mean_s);
        assert_eq!((f.compute_per_replan_p99_s, f.compute_per_replan_max_s), (2e-3, 2e-3));
        // The median over every step sees only holds.
        assert_eq!(f.median_step_time_s, 1e-6);
        // Per UAV: (20·2 ms + 80·1 µs) over 4 s of flight.
        assert!((f.compute_duty - (20.0 * 2e-3 + 80.0 * 1e-6) / 4.0).abs() < 1e-12, "{}", f.compute_duty);
    }
}
