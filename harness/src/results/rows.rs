//! The rows of a run's tables: its summary row and the identifying cells of its step rows,
//! column names from the schema ([`crate::columns`]).

use super::entry::RunIdentity;
use crate::columns::summary as S;
use crate::experiment::families::FamilyTag;
use sim::cell::{Cell, Row};
use sim::metrics::Summary;

/// The summary row of a run, in the schema's column order ([`S::ALL`]; the family's columns
/// are added by [`FamilyTag::tag`](crate::experiment::families::FamilyTag::tag)).
pub fn summary_row(id: &RunIdentity, summary: &Summary) -> Row {
    let f = |n: &str, x: f64| (n.to_string(), Cell::F64(x));
    let i = |n: &str, x: usize| (n.to_string(), Cell::I64(x as i64));
    let none = crate::results::repeats::Spread::NONE;
    let (wall, cpu) = id.timing.map_or((none, none), |t| (t.per_replan_wall, t.per_replan_cpu));
    let mut row: Row = vec![(S::PLANNER.name.into(), Cell::Str(summary.planner.clone()))];
    row.extend(id.sweep.clone());
    row.push(i(S::RUN.name, id.run));
    row.extend([
        (S::SCENARIO.name.into(), Cell::Str(summary.scenario.clone())),
        i(S::N_UAVS.name, summary.n_uavs),
        i(S::SEED.name, summary.seed as usize),
        (S::REACHED.name.into(), Cell::Bool(summary.reached)),
        (S::OUTCOME.name.into(), Cell::Str(summary.outcome.as_str().into())),
        (S::SAFETY.name.into(), Cell::Str(summary.safety.as_str().into())),
        f(S::DEADLOCK_TIME_S.name, summary.deadlock_time_s.unwrap_or(f64::NAN)),
        f(S::T_FINAL_S.name, summary.t_final_s),
        f(S::MAKESPAN_S.name, summary.makespan_s.unwrap_or(f64::NAN)),
        f(S::PATH_LENGTH_RATIO.name, summary.path_length_ratio),
        i(S::STEPS.name, summary.steps),
        f(S::AVG_TRAJECTORY_COST.name, summary.avg_trajectory_cost),
        f(S::AVG_JOINT_PLAN_COST.name, summary.avg_joint_plan_cost),
        f(S::ACCUMULATED_TRAJECTORY_COST.name, summary.accumulated_trajectory_cost),
        f(S::AVG_PLANAR_TRAJECTORY_COST.name, summary.avg_planar_trajectory_cost),
        f(S::AVG_STEP_TIME_S.name, summary.avg_step_time_s),
        f(S::MEDIAN_STEP_TIME_S.name, summary.median_step_time_s),
        f(S::MAX_STEP_TIME_S.name, summary.max_step_time_s),
        f(S::P99_STEP_TIME_S.name, summary.p99_step_time_s),
        i(S::REPLANS.name, summary.replans),
        f(S::COMPUTE_PER_REPLAN_MEAN_S.name, summary.compute_per_replan_mean_s),
        f(S::COMPUTE_PER_REPLAN_P99_S.name, summary.compute_per_replan_p99_s),
        f(S::COMPUTE_PER_REPLAN_MAX_S.name, summary.compute_per_replan_max_s),
        f(S::COMPUTE_DUTY.name, summary.compute_duty),
        f(S::COMPUTE_PER_REPLAN_CPU_MEAN_S.name, summary.compute_per_replan_cpu_mean_s),
        f(S::COMPUTE_PER_REPLAN_CPU_MEDIAN_S.name, summary.compute_per_replan_cpu_median_s),
        f(S::COMPUTE_CPU_DUTY.name, summary.compute_cpu_duty),
        f(S::ITERATIONS_PER_REPLAN.name, summary.iterations_per_replan),
        f(S::EVALUATIONS_PER_REPLAN.name, summary.evaluations_per_replan),
        f(S::AVG_SOLVER_TIME_S.name, summary.avg_solver_time_s),
        f(S::MEDIAN_SOLVER_TIME_S.name, summary.median_solver_time_s),
        f(S::AVG_SOLVER_CPU_TIME_S.name, summary.avg_solver_cpu_time_s),
        f(S::AVG_STEP_WALL_TIME_S.name, summary.avg_step_wall_time_s),
        f(S::P99_STEP_WALL_TIME_S.name, summary.p99_step_wall_time_s),
        f(S::MIN_OBSTACLE_DISTANCE.name, summary.min_obstacle_distance),
        f(S::MIN_OBSTACLE_CLEARANCE.name, summary.min_obstacle_clearance),
        f(S::MIN_INTER_UAV_DISTANCE.name, summary.min_inter_uav_distance),
        f(S::MIN_SEPARATION_MARGIN_M.name, summary.min_separation_margin_m),
        f(S::MIN_CONTACT_MARGIN_M.name, summary.min_contact_margin_m),
        f(S::SEPARATION_VIOLATION_DEPTH_M.name, summary.separation_violation_depth_m),
        f(S::SEPARATION_VIOLATION_DURATION_S.name, summary.separation_violation_duration_s),
        f(S::OBSTACLE_VIOLATION_DEPTH_M.name, summary.obstacle_violation_depth_m),
        f(S::OBSTACLE_VIOLATION_DURATION_S.name, summary.obstacle_violation_duration_s),
        f(S::SAFETY_TOLERANCE_M.name, summary.safety_tolerance_m),
        f(S::RMS_FORMATION_ERROR.name, summary.rms_formation_error),
        f(S::CONTROL_EFFORT.name, summary.control_effort),
        f(S::J_TGT.name, summary.j_tgt),
        f(S::J_FORM.name, summary.j_form),
        f(S::J_CTRL.name, summary.j_ctrl),
        i(S::DECISION_VARS.name, summary.decision_vars),
        i(S::CONSTRAINTS.name, summary.constraints),
        f(S::COMPLEXITY.name, summary.complexity),
        i(S::SOLVER_FAILURES.name, summary.solver_failures),
        i(S::SATURATED_INPUTS.name, summary.saturated_inputs),
        f(S::MEAN_ITERATIONS.name, summary.mean_iterations),
        f(S::PEAK_RSS_MIB.name, id.peak_rss_mib()),
        i(S::TIMING_REPEATS.name, id.timing.map_or(1, |t| t.repeats)),
        f(S::COMPUTE_PER_REPLAN_MEAN_LO_S.name, wall.lo),
        f(S::COMPUTE_PER_REPLAN_MEAN_HI_S.name, wall.hi),
        f(S::COMPUTE_PER_REPLAN_CPU_MEAN_LO_S.name, cpu.lo),
        f(S::COMPUTE_PER_REPLAN_CPU_MEAN_HI_S.name, cpu.hi),
        (S::PLANT.name.into(), Cell::Str(summary.plant.clone())),
        f(S::TRACKING_ERROR_MEAN_M.name, summary.tracking_error_mean_m),
        f(S::TRACKING_ERROR_MAX_M.name, summary.tracking_error_max_m),
        (S::FAILURE.name.into(), Cell::Str(summary.failure.clone())),
    ]);
    row
}

/// The identifying cells of a run's step rows (`steps.parquet`, [`crate::results::step_table`]):
/// `planner`, the sweep column, `run` and `seed`; a family member's columns go before `run`.
pub fn step_identity(planner: &str, run: usize, sweep: Option<(String, Cell)>, seed: u64, family: Option<&FamilyTag>) -> Row {
    let mut row: Row = vec![(S::PLANNER.name.into(), Cell::Str(planner.to_string()))];
    row.extend(sweep);
    row.push((S::RUN.name.into(), Cell::I64(run as i64)));
    row.push((S::SEED.name.into(), Cell::I64(seed as i64)));
    match family {
        Some(t) => t.tag(row),
        None => row,
    }
}
