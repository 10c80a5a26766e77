//! The one seam through which the closed-loop runner drives any planner.
//!
//! At every control step the runner builds an [`Observation`] — the swarm's states, the
//! obstacles at that instant, and for each UAV the neighbour broadcasts it is allowed to see —
//! and calls [`Planner::plan`]. The planner answers with one [`UavPlan`] per UAV: the input to
//! hold for Δ, its predicted trajectory (which the runner broadcasts), the iteration count and
//! a [`SolveStatus`], wrapped with the compute time that [`crate::timing`] — not the planner —
//! measured. The runner knows nothing else about the planner.
//!
//! To add a planner, implement [`Planner`] and [`PlannerKind`] (its name, summary, parameter
//! type and constructor) and add one line, `PlannerEntry::of::<YourKind>()`, to the registry
//! (`sim::registry::PLANNERS`). The registry parses the parameters (unknown fields rejected),
//! always calls [`PlannerParams::validate`], and records the resolved parameters, defaults
//! filled in, in the run's manifest.

use crate::error::FieldError;
use crate::geometry::Vec3;
use crate::obstacle::ObstacleSnapshot;
use crate::scenario::Scenario;
use crate::trajectory::Trajectory;
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use std::path::PathBuf;

pub use crate::plan::{Plan, SolveStatus};
pub use crate::timing::UavPlan;

/// Position and velocity of one UAV.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UavState {
    #[serde(deserialize_with = "crate::exact_len::vec3")]
    pub p: Vec3,
    #[serde(deserialize_with = "crate::exact_len::vec3")]
    pub v: Vec3,
}

/// One neighbour's broadcast as a receiving UAV sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct NeighbourInfo {
    /// Index of the sending UAV.
    pub id: usize,
    /// Its predicted trajectory p̂_j(τ_q | t), re-indexed to the receiver's current time.
    /// Shared: every receiver of an undelayed broadcast holds the sender's one copy (in a
    /// swarm of 10⁵ UAVs with ~24 neighbours each, a copy per receiver was 3.6 GB a step).
    pub trajectory: std::sync::Arc<Trajectory>,
    /// How old the broadcast is (s): 0 without delay or loss.
    pub age_s: f64,
}

/// What every planner is given at one control step.
#[derive(Debug, Clone, Copy)]
pub struct Observation<'a> {
    pub step: usize,
    pub time_s: f64,
    /// Current states of all UAVs (the planner of UAV i may use only its own in a
    /// distributed method; centralized planners use all).
    pub states: &'a [UavState],
    pub obstacles: &'a [ObstacleSnapshot],
    /// `neighbours[i]`: the broadcasts UAV i may see at this step.
    pub neighbours: &'a [Vec<NeighbourInfo>],
}

/// Problem size of a planner on its scenario, for the complexity columns (paper Table 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Complexity {
    /// Decision variables of one solve (per UAV for distributed planners, joint otherwise).
    pub decision_vars: usize,
    /// Constraints of one solve, bounds on single variables not counted.
    pub constraints: usize,
    /// Table 1's expression evaluated, e.g. (4M + N_obs + N_nbr + c)³.
    pub complexity: f64,
    /// The expression in words, e.g. "(4M + N_obs + N_nbr + c)^3".
    pub expression: String,
}

/// A trajectory planner for the whole swarm.
pub trait Planner: Send {
    /// Plans one control step: one [`UavPlan`] per UAV, in UAV order.
    fn plan(&mut self, obs: &Observation<'_>) -> Vec<UavPlan>;

    /// Problem size on the scenario the planner was built for.
    fn complexity(&self) -> Complexity;

    /// Asks the planner to keep each step's per-UAV NLP instances for
    /// [`Planner::last_instances`] (`run --dump-instances`). Off until asked: a large swarm's
    /// instances would be most of its memory. Planners that solve no such NLP ignore it.
    fn keep_instances(&mut self, _keep: bool) {}

    /// The per-UAV NLP instances of the last step, in the `solve --instance` JSON format, if
    /// [`Planner::keep_instances`] asked for them; empty for planners that solve no such NLP.
    fn last_instances(&self) -> Vec<serde_json::Value> {
        Vec::new()
    }

    /// Why the last [`Planner::plan`] call produced no plans, for planners that can fail
    /// outside their own numerics (an external program that crashed, timed out or answered
    /// garbage). The runner asks after every `plan`; a `Some` ends the run as failed, with
    /// this message and the rows flown so far. In-process planners never fail this way.
    fn failure(&mut self) -> Option<String> {
        None
    }
}

/// What a planner's constructor may need beyond the scenario and its parameters.
#[derive(Debug, Clone, Default)]
pub struct BuildContext {
    /// Folder of the experiment file: relative paths in parameters are relative to it.
    pub base_dir: PathBuf,
    /// A folder for this run's logs (e.g. an external planner's stderr), if the run has one.
    pub run_dir: Option<PathBuf>,
    /// Whether planners that run other programs may be built (`swarmbench run --no-external`).
    pub allow_external: bool,
}

/// A planner's parameter table, as a serde type with `#[serde(deny_unknown_fields, default)]`.
pub trait PlannerParams: Serialize + DeserializeOwned + Default {
    /// Rejects values the planner cannot run with, naming the field (e.g. `backup.k_p`).
    fn validate(&self) -> Result<(), FieldError>;
}

/// A kind of planner: what the registry needs to name, build and describe it.
pub trait PlannerKind {
    /// The `kind` of a `[[planner]]` entry in an experiment file.
    const NAME: &'static str;
    /// One line for `swarmbench list`.
    const SUMMARY: &'static str;
    type Params: PlannerParams;
    /// Builds the planner for `scenario` from validated parameters.
    fn build(scenario: &Scenario, params: Self::Params, ctx: &BuildContext) -> Result<Box<dyn Planner>, FieldError>;
}

/// A planner built by the registry, with the parameters it was built with.
pub struct Built {
    pub planner: Box<dyn Planner>,
    /// Every parameter, defaults filled in (recorded in the manifest).
    pub resolved_params: serde_json::Value,
}

/// Parses, validates and builds: the registry's one path from a parameter table to a planner.
pub type Build = fn(&Scenario, &toml::Table, &BuildContext) -> Result<Built, FieldError>;

/// A registered planner.
#[derive(Clone, Copy)]
pub struct PlannerEntry {
    pub name: &'static str,
    pub summary: &'static str,
    pub build: Build,
}

impl PlannerEntry {
    /// The entry of planner kind `K`.
    pub const fn of<K: PlannerKind>() -> Self {
        Self { name: K::NAME, summary: K::SUMMARY, build: build_kind::<K> }
    }
}

fn build_kind<K: PlannerKind>(s: &Scenario, table: &toml::Table, ctx: &BuildContext) -> Result<Built, FieldError> {
    let params: K::Params = parse_params(table)?;
    params.validate()?;
    let resolved_params = serde_json::to_value(&params).map_err(|e| FieldError::new("params", e.to_string()))?;
    Ok(Built { planner: K::build(s, params, ctx)?, resolved_params })
}

/// Deserializes a parameter table, naming the offending field on error.
pub fn parse_params<T: DeserializeOwned>(table: &toml::Table) -> Result<T, FieldError> {
    serde_path_to_error::deserialize(toml::Value::Table(table.clone()))
        .map_err(|e| FieldError::new(e.path().to_string(), e.into_inner().to_string()))
}
