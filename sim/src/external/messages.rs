//! The protocol's messages, one JSON object per line, each tagged by its `type`.
//!
//! Harness → planner: [`Request`] (`hello`, then one `step` per control step, then `bye`).
//! Planner → harness: [`Reply`] (`hello` once, one `plan` per `step`, or `error` at any time).
//! The JSON Schema of every message is in `sim/protocol/`; `docs/external-planners.md`
//! describes the exchange. Indices are 0-based throughout (UAV `i` is `uavs[i]`),
//! vectors are `[x, y, z]` (obstacle axes `[x, y]`), units SI.
//!
//! The request side borrows the harness's own types where their JSON form is already the
//! protocol's (`UavState` is `{"p", "v"}`, `ObstacleSnapshot` is `{"center", "velocity",
//! "radius"}`), so a step costs one serialization and no copies. Replies are parsed strictly:
//! unknown fields are errors, so a misspelt `solve_time_s` is reported instead of ignored.

use planners::geometry::Vec3;
use planners::obstacle::ObstacleSnapshot;
use planners::planner::{Complexity, SolveStatus, UavState};
use planners::scenario::{Bounds, Motion, ObstaclePenalty, Penalty, Scenario, Termination, Vehicle, Weights};
use serde::{Deserialize, Serialize};

/// The protocol version this harness speaks; a planner answering another one is refused.
pub const PROTOCOL_VERSION: u32 = 1;

/// A message from the harness to the planner.
#[derive(Debug, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Request<'a> {
    Hello(Box<Hello>),
    Step(StepRequest<'a>),
    Bye(Bye),
}

/// A message from the planner to the harness (parsed by [`super::session::parse_reply`], which
/// reads `type` first so that errors can name the field inside the message).
#[derive(Debug)]
pub enum Reply {
    Hello(HelloReply),
    Plan(PlanReply),
    /// The planner gives up; the run fails with this message.
    Error(ErrorReply),
}

/// A program's name and version.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Software {
    pub name: String,
    pub version: String,
}

/// The first message: what stays constant over the run.
#[derive(Debug, Serialize)]
pub struct Hello {
    pub protocol: u32,
    pub harness: Software,
    /// The run's `planner` label (the experiment entry's `label`, or its kind).
    pub label: String,
    pub scenario: ScenarioConstants,
    /// The experiment entry's `[planner.params.params]` table, passed through unchanged.
    pub params: serde_json::Value,
}

/// The scenario as a planner needs it: everything but the plant's disturbance.
#[derive(Debug, Serialize)]
pub struct ScenarioConstants {
    pub name: String,
    pub n_uavs: usize,
    pub horizon: HorizonMsg,
    pub termination: Termination,
    pub bounds: Bounds,
    pub weights: Weights,
    pub penalty: Penalty,
    pub obstacle_penalty: ObstaclePenalty,
    pub xi_pr: f64,
    pub vehicle: Vehicle,
    /// Start and target of every UAV.
    pub uavs: Vec<UavSpecMsg>,
    /// θ_ij for every pair that carries a formation cost (resolved from the scenario's
    /// `[formation]`, `from_targets` expanded).
    pub formation: Vec<OffsetMsg>,
    /// The obstacles at t = 0 with their motion; each step also sends where they are.
    pub obstacles: Vec<ObstacleMsg>,
    /// A UAV receives only the UAVs within this 3-D distance; `null` = all-to-all.
    pub communication_radius_m: Option<f64>,
}

/// The horizon with its derived stage length h = T/N.
#[derive(Debug, Serialize)]
pub struct HorizonMsg {
    pub horizon_s: f64,
    pub stages: usize,
    /// h = T/N, s: predictions are on the grid τ_q = t + q·h, q = 0..N.
    pub stage_s: f64,
    pub control_period_s: f64,
    pub segments: usize,
}

#[derive(Debug, Serialize)]
pub struct UavSpecMsg {
    pub start: UavState,
    pub target: UavState,
}

/// θ_ij: the desired position of UAV `i` relative to UAV `j`.
#[derive(Debug, Serialize)]
pub struct OffsetMsg {
    pub i: usize,
    pub j: usize,
    pub theta: Vec3,
}

#[derive(Debug, Serialize)]
pub struct ObstacleMsg {
    pub center: [f64; 2],
    pub radius: f64,
    /// `null` for a static obstacle.
    pub motion: Option<Motion>,
}

/// One control step: what every UAV's planner may see (the runner's `Observation`).
#[derive(Debug, Serialize)]
pub struct StepRequest<'a> {
    pub step: usize,
    pub time_s: f64,
    /// Measured state of every UAV.
    pub uavs: &'a [UavState],
    /// Every obstacle now, to be predicted at constant velocity.
    pub obstacles: &'a [ObstacleSnapshot],
    /// `neighbours[i]`: the broadcasts UAV `i` received.
    pub neighbours: Vec<Vec<NeighbourMsg<'a>>>,
}

/// One received broadcast: the sender's predicted trajectory re-indexed to now
/// (`p[q]` is its predicted position at τ_q = t + q·h).
#[derive(Debug, Serialize)]
pub struct NeighbourMsg<'a> {
    pub id: usize,
    pub age_s: f64,
    pub p: &'a [Vec3],
    pub v: &'a [Vec3],
    pub a: &'a [Vec3],
}

/// The last message; the planner should exit.
#[derive(Debug, Serialize)]
pub struct Bye {
    /// `finished` after the last step, `aborted` when the harness stops early.
    pub reason: ByeReason,
}

#[derive(Debug, Clone, Copy, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ByeReason {
    Finished,
    Aborted,
}

/// The planner's answer to `hello`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HelloReply {
    pub protocol: u32,
    pub planner: Software,
    /// Problem size for the complexity columns; zeros if absent.
    #[serde(default)]
    pub complexity: Option<Complexity>,
}

/// The answer to one `step`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanReply {
    /// Must echo the request's `step`.
    pub step: usize,
    /// One plan per UAV, in UAV order.
    pub uavs: Vec<UavReply>,
    /// The planner's own compute time for the whole step, s (e.g. one joint solve). If absent,
    /// the sum of the UAVs' `solve_time_s` stands for it.
    #[serde(default)]
    pub solve_time_s: Option<f64>,
}

/// One UAV's plan.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UavReply {
    /// The acceleration to hold for Δ, m/s².
    pub input: [f64; 3],
    pub prediction: PredictionMsg,
    pub status: SolveStatus,
    #[serde(default)]
    pub iterations: u32,
    /// Objective and gradient evaluations of the UAV's solve, if it counts them.
    #[serde(default)]
    pub evaluations: u32,
    /// The planner's own time for this UAV, s.
    #[serde(default)]
    pub solve_time_s: Option<f64>,
    /// The solver's objective, if it has one.
    #[serde(default)]
    pub objective: Option<f64>,
    /// Whether the planner planned at this step (`false`: it only followed an earlier plan;
    /// `planners::Plan::replanned`). Absent means it did.
    #[serde(default = "planned")]
    pub replanned: bool,
}

fn planned() -> bool {
    true
}

/// A predicted trajectory on the stage grid: N inputs, and optionally the N + 1 positions and
/// velocities. Without `p` and `v` the harness rolls `a` out from the measured state with
/// forward Euler (the NMPC planners' prediction model).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PredictionMsg {
    pub a: Vec<[f64; 3]>,
    #[serde(default)]
    pub p: Option<Vec<[f64; 3]>>,
    #[serde(default)]
    pub v: Option<Vec<[f64; 3]>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ErrorReply {
    pub message: String,
}

impl ScenarioConstants {
    pub fn from_scenario(s: &Scenario) -> Self {
        let n = s.n_uavs();
        let offsets = s.formation_offsets();
        let formation = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .filter_map(|(i, j)| offsets.get(i, j).map(|theta| OffsetMsg { i, j, theta }))
            .collect();
        Self {
            name: s.name.clone(),
            n_uavs: n,
            horizon: HorizonMsg {
                horizon_s: s.horizon.horizon_s,
                stages: s.horizon.stages,
                stage_s: s.stage_step_s(),
                control_period_s: s.horizon.control_period_s,
                segments: s.horizon.segments,
            },
            termination: s.termination,
            bounds: s.bounds,
            weights: s.weights,
            penalty: s.penalty,
            obstacle_penalty: s.obstacle_penalty,
            xi_pr: s.safety.xi_pr,
            vehicle: s.vehicle,
            uavs: s
                .uavs
                .iter()
                .map(|u| UavSpecMsg {
                    start: UavState { p: u.position, v: u.velocity },
                    target: UavState { p: u.target_position, v: u.target_velocity },
                })
                .collect(),
            formation,
            obstacles: s.obstacles.iter().map(|o| ObstacleMsg { center: o.center, radius: o.radius, motion: o.motion.clone() }).collect(),
            communication_radius_m: s.communication.radius_m,
        }
    }
}
