//! What the runner records at every step for every UAV, and for the run as a whole.

use planners::cost::stage::CostParts;
use planners::{Complexity, SolveStatus, UavState, Vec3};

/// One UAV at one control step.
#[derive(Debug, Clone, PartialEq)]
pub struct StepRecord {
    pub step: usize,
    pub time_s: f64,
    pub uav: usize,
    /// True state at the start of the step (what the metrics use).
    pub state: UavState,
    /// The state the planner was given (equal to `state` on a perfectly measured plant).
    pub measured: UavState,
    /// Input applied over the step (after the actuator box).
    pub input: Vec3,
    /// Whether the planner's input had to be saturated or replaced (non-finite).
    pub input_saturated: bool,
    /// Reference roll φ_c and pitch θ_c of eq. (2)–(3), rad.
    pub phi_c: f64,
    pub theta_c: f64,
    /// Compute time of this UAV's plan at the harness's one boundary
    /// (`planners::timing`): from the start of its planning on the observation to its plan,
    /// problem building, solve and fallback included; the joint step's time if
    /// `joint_timing`.
    pub compute_time_s: f64,
    /// CPU time of the same span: the planning thread's (`CLOCK_THREAD_CPUTIME_ID`), or an
    /// external program's threads' over its step. Unlike `compute_time_s`, time the OS gave
    /// the core to another process is not in it.
    pub compute_cpu_time_s: f64,
    /// Whether `compute_time_s` is a centralized planner's joint time (the same for every UAV).
    pub joint_timing: bool,
    /// Whether the planner planned at this step rather than follow an earlier plan
    /// (`planners::Plan::replanned`).
    pub replanned: bool,
    /// Seconds of the numerical solve alone, NaN for planners without one.
    pub solver_time_s: f64,
    /// CPU seconds of the same solve, NaN for planners without one.
    pub solver_cpu_time_s: f64,
    /// Wall time of the planner's whole `plan` call at this step (all UAVs; the same value in
    /// every UAV's record of the step).
    pub step_wall_time_s: f64,
    pub iterations: u32,
    /// Objective and gradient evaluations of the step's NLP solve (`planners::Plan::evaluations`).
    pub evaluations: u32,
    pub status: SolveStatus,
    /// The planner's own objective (penalized for the NMPC planners), NaN if none.
    pub objective: f64,
    /// J_i(t) = h·Σ_q L(τ_q) of the plan made at this step, against the broadcasts the UAV saw.
    pub trajectory_cost: f64,
    /// J_i(t) with the z components dropped (the paper's planar trajectory cost).
    pub planar_trajectory_cost: f64,
    /// J_i(t) of the same plan against the committed joint plan: the neighbours' predictions
    /// from the plans they made at this step instead of their broadcasts
    /// (`runner::joint_plan_cost_parts`). Equals `trajectory_cost` for a single UAV.
    pub joint_plan_cost: f64,
    /// The unweighted parts of J_i(t).
    pub parts: CostParts,
    /// Smallest horizontal distance to an obstacle's axis (∞ without obstacles).
    pub min_obstacle_distance: f64,
    /// Smallest (distance to the axis − that obstacle's safety radius).
    pub min_obstacle_clearance: f64,
    /// Smallest 3-D distance to a UAV in communication range (∞ if none is).
    pub min_neighbour_distance: f64,
    /// Horizontal distance to every obstacle's axis, in obstacle order (empty when the run
    /// does not record predictions).
    pub obstacle_distances: Vec<f64>,
    /// 3-D distance to every UAV in communication range (every other UAV without a radius),
    /// in UAV order, self omitted (empty when the run does not record predictions).
    pub neighbour_distances: Vec<f64>,
    /// Predicted positions at the N + 1 nodes of the plan (empty when not recorded).
    pub prediction: Vec<Vec3>,
}

impl StepRecord {
    /// The record with its clock readings zeroed (wall and CPU), the work counts kept.
    pub fn without_times(&self) -> StepRecord {
        StepRecord {
            compute_time_s: 0.0,
            compute_cpu_time_s: 0.0,
            solver_time_s: 0.0,
            solver_cpu_time_s: 0.0,
            step_wall_time_s: 0.0,
            ..self.clone()
        }
    }
}

/// Everything one closed-loop run produced.
#[derive(Debug, Clone)]
pub struct RunRecord {
    /// The `planner` column: the experiment entry's label.
    pub planner: String,
    pub scenario: String,
    pub seed: u64,
    pub n_uavs: usize,
    pub control_period_s: f64,
    pub reached: bool,
    pub t_final_s: f64,
    pub steps: usize,
    /// The step records, steps in order and each step's in UAV order: every UAV's, or only
    /// those of the UAVs the run was asked to keep (`runner::RunOptions::keep`), the others
    /// having gone to the run's observer as they were recorded.
    pub records: Vec<StepRecord>,
    /// Per step, the smallest `min_neighbour_distance` over every UAV: the closest pair in
    /// communication range (∞ if none is), kept for every run.
    pub closest_pair_m: Vec<f64>,
    /// States after the last step.
    pub final_states: Vec<UavState>,
    pub complexity: Complexity,
    /// Why the run stopped early, if it failed (an external planner crashed, timed out, …):
    /// `records` then hold the steps flown before.
    pub failure: Option<String>,
}

impl RunRecord {
    /// Whether `records` hold every UAV's record at every step.
    pub fn has_every_record(&self) -> bool {
        self.records.len() == self.steps * self.n_uavs
    }
}
