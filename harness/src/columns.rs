//! The column schema: every column of `summary.csv` / `summary.parquet` (one row per run) and
//! of `steps.parquet` (one row per UAV and step), each once, with its name, unit and meaning.
//! Rows, Markdown tables, statistics, claims and the generated column reference
//! (`docs/columns.md`, [`reference`]) all read the names from here.
//!
//! One term for timing: a UAV's **compute time** is the time one UAV's plan takes at the
//! harness's one timing boundary (`planners/src/timing.rs`: problem building,
//! neighbour/obstacle preparation, solve, tracker and fallback; the joint step for centralized
//! planners). The `*_step_time_s` summary columns are statistics of it over a run's steps.

/// One column of a results table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Column {
    pub name: &'static str,
    /// The unit of its values, `""` for none (text, flags, counts).
    pub unit: &'static str,
    pub description: &'static str,
}

const fn col(name: &'static str, unit: &'static str, description: &'static str) -> Column {
    Column { name, unit, description }
}

/// The columns of `summary.csv` (and `summary.parquet`, `summary.md`).
pub mod summary {
    use super::{col, Column};

    pub const PLANNER: Column = col("planner", "", "the planner entry's label");
    pub const SCENARIO_FILE: Column =
        col("scenario_file", "", "the swept column of a sweep over whole scenario files (`parameter = \"scenario\"`): the file as written");
    pub const FAMILY: Column = col("family", "", "the scenario family's kind (experiments with a `[family]`)");
    pub const INSTANCE: Column = col("instance", "", "the family member's index (experiments with a `[family]`)");
    pub const REJECTED_DRAWS: Column =
        col("rejected_draws", "", "draws the family rejected before this member was accepted (experiments with a `[family]`)");
    pub const RUN: Column = col("run", "", "index of the run in the experiment's expansion (shards keep it)");
    pub const SCENARIO: Column = col("scenario", "", "the scenario's name");
    pub const N_UAVS: Column = col("n_uavs", "", "number of UAVs");
    pub const SEED: Column = col("seed", "", "the run's seed");
    pub const REACHED: Column = col("reached", "", "all UAVs within `tolerance_m` of their targets before `time_cap_s`");
    pub const OUTCOME: Column = col(
        "outcome",
        "",
        "the first that holds of `collision` (bodies in contact), `intrusion` (a safety limit violated deeper than \
         `safety_tolerance_m`), `solver_failure`, `not_completed` (stopped by `max_planner_cpu_s`: no verdict on the planner), \
         `deadlock`, `timeout`, `success` (docs/statistics)",
    );
    pub const DEADLOCK_TIME_S: Column = col(
        "deadlock_time_s",
        "s",
        "when the stall that ended a run short of its targets began: from then to the end, every UAV not within \
         `tolerance_m` of its target moved slower than 0.05 m/s, for at least 2 s; NaN if none (docs/statistics)",
    );
    pub const T_FINAL_S: Column = col("t_final_s", "s", "simulated time at the run's end");
    pub const MAKESPAN_S: Column = col(
        "makespan_s",
        "s",
        "time at which the last UAV first came within `tolerance_m` of its target, over the samples; NaN if the run \
         did not reach its targets",
    );
    pub const PATH_LENGTH_RATIO: Column = col(
        "path_length_ratio",
        "",
        "mean over UAVs of the flown path length (through the samples, arrived or not) ÷ the straight-line start–target \
         distance; UAVs starting within `tolerance_m` of their targets are left out (NaN if all are)",
    );
    pub const STEPS: Column = col("steps", "", "control steps flown");
    pub const AVG_TRAJECTORY_COST: Column = col(
        "avg_trajectory_cost",
        "",
        "mean over steps and UAVs of J_i(t) = h·Σ_q L_i(τ_q), the unpenalized stage cost of the plan made at that step, \
         evaluated by the harness from the planner's prediction and the broadcasts the UAV saw",
    );
    pub const AVG_JOINT_PLAN_COST: Column = col(
        "avg_joint_plan_cost",
        "",
        "the same mean with each plan evaluated against the committed joint plan: the neighbours' predictions from the \
         plans they made at that same step instead of their (shifted, possibly delayed) broadcasts",
    );
    pub const ACCUMULATED_TRAJECTORY_COST: Column = col("accumulated_trajectory_cost", "", "Σ_k J_i(t_k)·Δ averaged over UAVs");
    pub const AVG_PLANAR_TRAJECTORY_COST: Column =
        col("avg_planar_trajectory_cost", "", "`avg_trajectory_cost` with the z components dropped (Fig. 12)");
    pub const AVG_STEP_TIME_S: Column = col("avg_step_time_s", "s", "mean over steps and UAVs of a UAV's compute time");
    pub const MEDIAN_STEP_TIME_S: Column = col("median_step_time_s", "s", "median over steps and UAVs of a UAV's compute time");
    pub const MAX_STEP_TIME_S: Column = col("max_step_time_s", "s", "maximum over steps and UAVs of a UAV's compute time");
    pub const P99_STEP_TIME_S: Column = col("p99_step_time_s", "s", "99th percentile over steps and UAVs of a UAV's compute time");
    pub const REPLANS: Column = col(
        "replans",
        "",
        "UAV-steps where the planner planned (solved, searched or evaluated its law) rather than follow an earlier \
         plan (`replanned` of the step rows)",
    );
    pub const COMPUTE_PER_REPLAN_MEAN_S: Column =
        col("compute_per_replan_mean_s", "s", "mean of a UAV's compute time over the `replans` UAV-steps; NaN without any");
    pub const COMPUTE_PER_REPLAN_P99_S: Column =
        col("compute_per_replan_p99_s", "s", "99th percentile (nearest rank) of a UAV's compute time over the `replans` UAV-steps");
    pub const COMPUTE_PER_REPLAN_MAX_S: Column =
        col("compute_per_replan_max_s", "s", "maximum of a UAV's compute time over the `replans` UAV-steps");
    pub const COMPUTE_DUTY: Column = col(
        "compute_duty",
        "",
        "mean over UAVs of (Σ over all steps of the UAV's compute time) ÷ `t_final_s`: the share of a computer that \
         planning takes; a centralized planner's joint time counts once per step (the one computer's duty)",
    );
    pub const COMPUTE_PER_REPLAN_CPU_MEAN_S: Column = col(
        "compute_per_replan_cpu_mean_s",
        "s",
        "`compute_per_replan_mean_s` on the CPU clock: the planning thread's CPU time (an external program's, plus the \
         harness's side of the round trip), which time given to other processes does not inflate; compute-cost \
         verdicts read it (docs/timing)",
    );
    pub const COMPUTE_PER_REPLAN_CPU_MEDIAN_S: Column =
        col("compute_per_replan_cpu_median_s", "s", "median of a UAV's CPU time over the `replans` UAV-steps; NaN without any");
    pub const COMPUTE_CPU_DUTY: Column = col("compute_cpu_duty", "", "`compute_duty` on the CPU clock");
    pub const ITERATIONS_PER_REPLAN: Column = col(
        "iterations_per_replan",
        "",
        "mean solver iterations (node expansions for a search) over the `replans` UAV-steps: work, which no machine load changes",
    );
    pub const EVALUATIONS_PER_REPLAN: Column = col(
        "evaluations_per_replan",
        "",
        "mean objective-and-gradient evaluations of the NLP solve over the `replans` UAV-steps; 0 for planners without an NLP",
    );
    pub const AVG_SOLVER_TIME_S: Column = col(
        "avg_solver_time_s",
        "s",
        "mean of the numerical solve alone (NLP/QP solve, A* search) within the compute time; NaN for planners without one",
    );
    pub const MEDIAN_SOLVER_TIME_S: Column =
        col("median_solver_time_s", "s", "median of the numerical solve alone; NaN for planners without one");
    pub const AVG_SOLVER_CPU_TIME_S: Column =
        col("avg_solver_cpu_time_s", "s", "mean CPU time of the numerical solve alone; NaN for planners without one");
    pub const AVG_STEP_WALL_TIME_S: Column =
        col("avg_step_wall_time_s", "s", "mean over steps of the wall time of the planner's whole `plan` call (all UAVs)");
    pub const P99_STEP_WALL_TIME_S: Column =
        col("p99_step_wall_time_s", "s", "99th percentile over steps of the wall time of the whole `plan` call (all UAVs)");
    pub const MIN_OBSTACLE_DISTANCE: Column =
        col("min_obstacle_distance", "m", "minimum horizontal distance to an obstacle axis over all step samples and the final state");
    pub const MIN_OBSTACLE_CLEARANCE: Column = col(
        "min_obstacle_clearance",
        "m",
        "the obstacle margin: minimum over samples of (horizontal distance to the axis − that obstacle's safety radius); \
         below 0 is inside the safety radius",
    );
    pub const MIN_INTER_UAV_DISTANCE: Column =
        col("min_inter_uav_distance", "m", "minimum 3-D distance between two UAVs, exact over all pairs and samples");
    pub const MIN_SEPARATION_MARGIN_M: Column =
        col("min_separation_margin_m", "m", "`min_inter_uav_distance` − ξ_pr (the scenario's `safety.xi_pr`); below 0 is inside ξ_pr");
    pub const MIN_CONTACT_MARGIN_M: Column = col(
        "min_contact_margin_m",
        "m",
        "`min_inter_uav_distance` − 2·`safety.vehicle_radius_m`; below 0 the bodies overlap. Between UAVs only: an \
         obstacle's `radius` is a safety radius, and its physical extent is not in the scenario",
    );
    pub const SEPARATION_VIOLATION_DEPTH_M: Column =
        col("separation_violation_depth_m", "m", "depth of the deepest ξ_pr violation, −`min_separation_margin_m` if negative, else 0");
    pub const SEPARATION_VIOLATION_DURATION_S: Column = col(
        "separation_violation_duration_s",
        "s",
        "longest continuous time inside ξ_pr: from the first violating sample of a stretch to the next sample that is \
         not (the run's end if none); 0 if none",
    );
    pub const OBSTACLE_VIOLATION_DEPTH_M: Column =
        col("obstacle_violation_depth_m", "m", "depth of the deepest obstacle violation, −`min_obstacle_clearance` if negative, else 0");
    pub const OBSTACLE_VIOLATION_DURATION_S: Column =
        col("obstacle_violation_duration_s", "s", "longest continuous time inside an obstacle's safety radius, timed as the separation's");
    pub const SAFETY_TOLERANCE_M: Column = col(
        "safety_tolerance_m",
        "m",
        "the run's one safety tolerance (`safety.tolerance_m`, default 1 mm), for ξ_pr and obstacle radii alike",
    );
    pub const SAFETY: Column = col(
        "safety",
        "",
        "`clear` (every margin ≥ 0), `graze` (worst violation depth ≤ `safety_tolerance_m`), `intrusion` (deeper, \
         bodies apart) or `contact` (bodies overlap)",
    );
    pub const RMS_FORMATION_ERROR: Column =
        col("rms_formation_error", "m", "square root of the mean over samples and unordered pairs of ‖p_i − p_j − θ_ij‖²");
    pub const CONTROL_EFFORT: Column = col("control_effort", "m²/s³", "Σ_i Σ_k ‖a_i,k‖²Δ");
    pub const J_TGT: Column = col("j_tgt", "", "the unweighted target part of J_i(t_k), times Δ, summed over steps and UAVs");
    pub const J_FORM: Column = col("j_form", "", "the unweighted formation part of J_i(t_k), times Δ, summed over steps and UAVs");
    pub const J_CTRL: Column = col("j_ctrl", "", "the unweighted control part of J_i(t_k), times Δ, summed over steps and UAVs");
    pub const DECISION_VARS: Column = col("decision_vars", "", "decision variables per problem, from the planner");
    pub const CONSTRAINTS: Column = col("constraints", "", "constraints per problem, from the planner");
    pub const COMPLEXITY: Column = col("complexity", "", "Table 1's complexity expression evaluated, from the planner");
    pub const SOLVER_FAILURES: Column = col(
        "solver_failures",
        "",
        "UAV-steps whose status is neither `converged` nor `stagnated` (the native solver's stop when the objective no \
         longer falls at a penalty's kink)",
    );
    pub const SATURATED_INPUTS: Column = col("saturated_inputs", "", "inputs the actuator box had to clip");
    pub const MEAN_ITERATIONS: Column = col("mean_iterations", "", "mean solver iterations per UAV-step");
    pub const PEAK_RSS_MIB: Column = col(
        "peak_rss_mib",
        "MiB",
        "the process's VmHWM read after the run (a process high-water mark: with `parallel = false` and runs in ascending \
         size it is the run's own peak or an earlier larger one)",
    );
    pub const TIMING_REPEATS: Column = col(
        "timing_repeats",
        "",
        "flights of this run whose clocks the timing columns summarize: 1, or the `[timing]` mode's repeats, each timing \
         column then the median over them (docs/timing)",
    );
    pub const COMPUTE_PER_REPLAN_MEAN_LO_S: Column = col(
        "compute_per_replan_mean_lo_s",
        "s",
        "low end of the 95 % percentile-bootstrap interval of `compute_per_replan_mean_s` over the repeats; NaN when flown once",
    );
    pub const COMPUTE_PER_REPLAN_MEAN_HI_S: Column =
        col("compute_per_replan_mean_hi_s", "s", "high end of the same interval; NaN when flown once");
    pub const COMPUTE_PER_REPLAN_CPU_MEAN_LO_S: Column = col(
        "compute_per_replan_cpu_mean_lo_s",
        "s",
        "low end of the 95 % percentile-bootstrap interval of `compute_per_replan_cpu_mean_s` over the repeats; NaN when flown once",
    );
    pub const COMPUTE_PER_REPLAN_CPU_MEAN_HI_S: Column =
        col("compute_per_replan_cpu_mean_hi_s", "s", "high end of the same interval; NaN when flown once");
    pub const PLANT: Column = col("plant", "", "the scenario's plant");
    pub const TRACKING_ERROR_MEAN_M: Column = col("tracking_error_mean_m", "m", "mean one-step plan-vs-flight position error");
    pub const TRACKING_ERROR_MAX_M: Column = col("tracking_error_max_m", "m", "maximum one-step plan-vs-flight position error");
    pub const FAILURE: Column = col("failure", "", "why the run stopped early (an external planner's error), empty otherwise");

    /// The columns in order. The swept parameter's column (named by the parameter's last path
    /// segment, e.g. `segments`, or [`SCENARIO_FILE`]) follows `planner`, and a family's three
    /// columns follow it, before `run`.
    pub const ALL: &[Column] = &[
        PLANNER,
        FAMILY,
        INSTANCE,
        REJECTED_DRAWS,
        RUN,
        SCENARIO,
        N_UAVS,
        SEED,
        REACHED,
        OUTCOME,
        SAFETY,
        DEADLOCK_TIME_S,
        T_FINAL_S,
        MAKESPAN_S,
        PATH_LENGTH_RATIO,
        STEPS,
        AVG_TRAJECTORY_COST,
        AVG_JOINT_PLAN_COST,
        ACCUMULATED_TRAJECTORY_COST,
        AVG_PLANAR_TRAJECTORY_COST,
        AVG_STEP_TIME_S,
        MEDIAN_STEP_TIME_S,
        MAX_STEP_TIME_S,
        P99_STEP_TIME_S,
        REPLANS,
        COMPUTE_PER_REPLAN_MEAN_S,
        COMPUTE_PER_REPLAN_P99_S,
        COMPUTE_PER_REPLAN_MAX_S,
        COMPUTE_DUTY,
        COMPUTE_PER_REPLAN_CPU_MEAN_S,
        COMPUTE_PER_REPLAN_CPU_MEDIAN_S,
        COMPUTE_CPU_DUTY,
        ITERATIONS_PER_REPLAN,
        EVALUATIONS_PER_REPLAN,
        AVG_SOLVER_TIME_S,
        MEDIAN_SOLVER_TIME_S,
        AVG_SOLVER_CPU_TIME_S,
        AVG_STEP_WALL_TIME_S,
        P99_STEP_WALL_TIME_S,
        MIN_OBSTACLE_DISTANCE,
        MIN_OBSTACLE_CLEARANCE,
        MIN_INTER_UAV_DISTANCE,
        MIN_SEPARATION_MARGIN_M,
        MIN_CONTACT_MARGIN_M,
        SEPARATION_VIOLATION_DEPTH_M,
        SEPARATION_VIOLATION_DURATION_S,
        OBSTACLE_VIOLATION_DEPTH_M,
        OBSTACLE_VIOLATION_DURATION_S,
        SAFETY_TOLERANCE_M,
        RMS_FORMATION_ERROR,
        CONTROL_EFFORT,
        J_TGT,
        J_FORM,
        J_CTRL,
        DECISION_VARS,
        CONSTRAINTS,
        COMPLEXITY,
        SOLVER_FAILURES,
        SATURATED_INPUTS,
        MEAN_ITERATIONS,
        PEAK_RSS_MIB,
        TIMING_REPEATS,
        COMPUTE_PER_REPLAN_MEAN_LO_S,
        COMPUTE_PER_REPLAN_MEAN_HI_S,
        COMPUTE_PER_REPLAN_CPU_MEAN_LO_S,
        COMPUTE_PER_REPLAN_CPU_MEAN_HI_S,
        PLANT,
        TRACKING_ERROR_MEAN_M,
        TRACKING_ERROR_MAX_M,
        FAILURE,
    ];
}

/// The columns of `steps.parquet`.
pub mod step {
    use super::{col, Column};

    pub const STEP: Column = col("step", "", "the control step's index");
    pub const TIME_S: Column = col("time_s", "s", "simulated time at the step's start");
    pub const UAV: Column = col("uav", "", "the UAV (1-based)");
    pub const P_X: Column = col("p_x", "m", "position at the step's start, x");
    pub const P_Y: Column = col("p_y", "m", "position at the step's start, y");
    pub const P_Z: Column = col("p_z", "m", "position at the step's start, z");
    pub const V_X: Column = col("v_x", "m/s", "velocity at the step's start, x");
    pub const V_Y: Column = col("v_y", "m/s", "velocity at the step's start, y");
    pub const V_Z: Column = col("v_z", "m/s", "velocity at the step's start, z");
    pub const A_X: Column = col("a_x", "m/s²", "applied input (acceleration), x");
    pub const A_Y: Column = col("a_y", "m/s²", "applied input (acceleration), y");
    pub const A_Z: Column = col("a_z", "m/s²", "applied input (acceleration), z");
    pub const INPUT_SATURATED: Column = col("input_saturated", "", "the actuator box clipped the input");
    pub const PHI_C_RAD: Column = col("phi_c_rad", "rad", "commanded roll");
    pub const THETA_C_RAD: Column = col("theta_c_rad", "rad", "commanded pitch");
    pub const COMPUTE_TIME_S: Column = col("compute_time_s", "s", "the UAV's compute time for this step (wall clock)");
    pub const COMPUTE_CPU_TIME_S: Column = col(
        "compute_cpu_time_s",
        "s",
        "the same span on the CPU clock (the planning thread's, or the external program's plus the harness's side)",
    );
    pub const JOINT_TIMING: Column =
        col("joint_timing", "", "the compute time is one joint solve shared by every UAV of the step (centralized planners)");
    pub const REPLANNED: Column = col(
        "replanned",
        "",
        "the planner planned at this step; false where it only followed an earlier plan (luis_qp and bvc between two \
         solves, hybrid_astar between two searches)",
    );
    pub const SOLVER_TIME_S: Column =
        col("solver_time_s", "s", "the numerical solve alone within the compute time; NaN for planners without one");
    pub const SOLVER_CPU_TIME_S: Column = col("solver_cpu_time_s", "s", "the numerical solve alone on the CPU clock; NaN without one");
    pub const STEP_WALL_TIME_S: Column = col("step_wall_time_s", "s", "wall time of the planner's whole `plan` call (all UAVs)");
    pub const ITERATIONS: Column = col("iterations", "", "solver iterations (node expansions for a search)");
    pub const EVALUATIONS: Column = col("evaluations", "", "objective-and-gradient evaluations of the NLP solve; 0 without one");
    pub const STATUS: Column = col("status", "", "the solver's status (docs/statistics)");
    pub const OBJECTIVE: Column = col("objective", "", "the solver's objective (penalized)");
    pub const TRAJECTORY_COST: Column = col("trajectory_cost", "", "J_i(t) of the plan made at this step");
    pub const JOINT_PLAN_COST: Column = col("joint_plan_cost", "", "J_i(t) against the committed joint plan");
    pub const PLANAR_TRAJECTORY_COST: Column = col("planar_trajectory_cost", "", "J_i(t) with the z components dropped");
    pub const J_TGT: Column = col("j_tgt", "", "the unweighted target part of J_i(t)");
    pub const J_FORM: Column = col("j_form", "", "the unweighted formation part of J_i(t)");
    pub const J_CTRL: Column = col("j_ctrl", "", "the unweighted control part of J_i(t)");
    pub const MIN_OBSTACLE_DISTANCE: Column = col("min_obstacle_distance", "m", "horizontal distance to the nearest obstacle axis");
    pub const MIN_NEIGHBOUR_DISTANCE: Column = col("min_neighbour_distance", "m", "distance to the nearest other UAV");
    pub const OBSTACLE_DISTANCES: Column = col("obstacle_distances", "m", "list: horizontal distance to every obstacle axis");
    pub const NEIGHBOUR_DISTANCES: Column = col(
        "neighbour_distances",
        "m",
        "list: distance to every UAV in communication range (all others without a radius), in order, self omitted",
    );
    pub const PRED_X: Column = col("pred_x", "m", "list: the plan's N + 1 predicted positions, x");
    pub const PRED_Y: Column = col("pred_y", "m", "list: the plan's N + 1 predicted positions, y");
    pub const PRED_Z: Column = col("pred_z", "m", "list: the plan's N + 1 predicted positions, z");

    /// The columns in order, after the summary's identifying columns `planner`, the sweep
    /// column, the family's three, `run` and `seed`.
    pub const ALL: &[Column] = &[
        STEP,
        TIME_S,
        UAV,
        P_X,
        P_Y,
        P_Z,
        V_X,
        V_Y,
        V_Z,
        A_X,
        A_Y,
        A_Z,
        INPUT_SATURATED,
        PHI_C_RAD,
        THETA_C_RAD,
        COMPUTE_TIME_S,
        COMPUTE_CPU_TIME_S,
        JOINT_TIMING,
        REPLANNED,
        SOLVER_TIME_S,
        SOLVER_CPU_TIME_S,
        STEP_WALL_TIME_S,
        ITERATIONS,
        EVALUATIONS,
        STATUS,
        OBJECTIVE,
        TRAJECTORY_COST,
        JOINT_PLAN_COST,
        PLANAR_TRAJECTORY_COST,
        J_TGT,
        J_FORM,
        J_CTRL,
        MIN_OBSTACLE_DISTANCE,
        MIN_NEIGHBOUR_DISTANCE,
        OBSTACLE_DISTANCES,
        NEIGHBOUR_DISTANCES,
        PRED_X,
        PRED_Y,
        PRED_Z,
    ];
}

/// The column reference page (`docs/columns.md`), generated from this schema.
pub fn reference() -> String {
    let table = |cols: &[Column]| -> String {
        let mut t = String::from("| column | unit | meaning |\n|---|---|---|\n");
        for c in cols {
            t += &format!("| `{}` | {} | {} |\n", c.name, c.unit, c.description);
        }
        t
    };
    format!(
        "# Results columns\n\n\
         Generated from `harness/src/columns.rs` by `harness::columns::reference`; a test fails when this page is stale.\n\n\
         A UAV's **compute time** is the time one UAV's plan takes at the harness's one timing boundary \
         (`planners/src/timing.rs`: problem building, neighbour and obstacle preparation, solve, tracker and fallback; \
         the joint step for centralized planners). The `*_step_time_s` summary columns are statistics of it over a \
         run's steps, and `compute_time_s` is its value at one step.\n\n\
         ## `summary.csv`, `summary.parquet`\n\n\
         One row per run. The swept parameter's column, if any, follows `planner` (named by the parameter's last path \
         segment, e.g. `segments`, or `{}` for a sweep over scenario files); the family's three columns come before `run` \
         in experiments with a `[family]`.\n\n{}\n\
         ## `steps.parquet`\n\n\
         One row per UAV and step: `{}`, the sweep column, the family's columns, `{}` and `{}` as in the summary, then:\n\n{}",
        summary::SCENARIO_FILE.name,
        table(summary::ALL),
        summary::PLANNER.name,
        summary::RUN.name,
        summary::SEED.name,
        table(step::ALL),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_column_is_named_once_per_table_with_a_description() {
        for cols in [summary::ALL, step::ALL] {
            for (k, c) in cols.iter().enumerate() {
                assert!(!c.description.is_empty() && !c.description.contains('|'), "{c:?}");
                assert!(cols[..k].iter().all(|d| d.name != c.name), "{} twice", c.name);
            }
        }
    }

    #[test]
    fn docs_columns_md_is_current() {
        let page = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/columns.md");
        let expected = reference();
        if std::fs::read_to_string(&page).ok().as_deref() != Some(expected.as_str()) {
            let fresh = std::env::temp_dir().join("swarmbench-columns.md");
            std::fs::write(&fresh, &expected).unwrap();
            panic!("{} is stale: the schema gives {} (cp it there)", page.display(), fresh.display());
        }
    }
}
