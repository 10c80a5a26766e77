//! DNMPC — the distributed NMPC of Cui, Zeng & Li (Algorithm 1).
//!
//! Each UAV solves its own NLP (eq. 23: 3M + 1 variables σ, ω; box bounds; velocity, obstacle
//! and inter-UAV requirements as exact penalties) against its neighbours' broadcast
//! predictions, warm-started from its previous solution shifted by Δ, and applies σ_1 for Δ.
//! Updates are Jacobi by default (every UAV solves on the same broadcasts, "in parallel" as
//! Algorithm 1 says); the Gauss-Seidel option lets UAV i see the plans UAVs < i made this step.

mod warm_start;

use crate::apf::{self, ApfParams, Envelope};
use crate::error::FieldError;
use crate::ipopt::IpoptSettings;
use crate::nlp::{solve_instance, Instance, NeighbourPrediction, NlpParams, Workspace};
use crate::planner::{Complexity, Observation, Planner, SolveStatus, UavPlan, UavState};
use crate::registry::{parse_params, PlannerEntry};
use crate::scenario::{FormationOffsets, Scenario};
use crate::solver::{Backend, BackendKind, Outcome, Settings};
use serde::{Deserialize, Serialize};
use std::time::Instant;

pub use warm_start::shift_segments;

/// The registry entry.
pub const ENTRY: PlannerEntry = PlannerEntry {
    name: "dnmpc",
    summary: "distributed NMPC of Cui, Zeng & Li (2026): 3M+1 variables, exact penalties, native projected Newton or Ipopt",
    build: |s, p| Ok(Box::new(Dnmpc::new(s, parse_params(p)?)?)),
};

/// Order in which UAVs update within a step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UpdateOrder {
    /// All UAVs solve on the same broadcasts.
    #[default]
    Jacobi,
    /// UAV i sees the plans already made this step by UAVs < i.
    GaussSeidel,
}

/// Parameters of the `dnmpc` planner in an experiment file.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DnmpcParams {
    pub update: UpdateOrder,
    /// `"native"` (default) or `"ipopt"`.
    pub backend: BackendKind,
    /// Settings of the native backend.
    pub solver: Settings,
    /// Settings of the Ipopt backend.
    pub ipopt: IpoptSettings,
    /// Gains of the APF law applied when a UAV's solve fails at a step (Remark 4).
    pub backup: ApfParams,
}

impl DnmpcParams {
    /// A fresh backend of the selected kind for NLPs of `dim` variables.
    fn backend(&self, dim: usize) -> Box<dyn Backend> {
        self.backend.build(dim, self.solver, self.ipopt)
    }
}

/// One UAV's solver state, reused across steps.
struct Agent {
    target: UavState,
    workspace: Workspace,
    backend: Box<dyn Backend>,
    /// Last solution (σ, ω), the source of the shifted warm start.
    last: Option<Vec<f64>>,
}

/// The planner.
pub struct Dnmpc {
    params: DnmpcParams,
    nlp: NlpParams,
    formation: FormationOffsets,
    agents: Vec<Agent>,
    n_obstacles: usize,
    envelope: Envelope,
    last_instances: Vec<Instance>,
}

impl Dnmpc {
    pub fn new(s: &Scenario, params: DnmpcParams) -> Result<Self, FieldError> {
        let nlp = NlpParams::from_scenario(s);
        let agents = s
            .uavs
            .iter()
            .map(|u| Agent {
                target: UavState { p: u.target_position, v: u.target_velocity },
                workspace: Workspace::new(nlp.horizon.stages, nlp.horizon.segments, nlp.h()),
                backend: params.backend(nlp.dim()),
                last: None,
            })
            .collect();
        Ok(Self {
            params,
            nlp,
            formation: s.formation_offsets(),
            agents,
            n_obstacles: s.obstacles.len(),
            envelope: Envelope::from_scenario(s),
            last_instances: Vec::new(),
        })
    }

    /// UAV i's NLP at this step. `fresh[j]` holds plans made earlier this step (Gauss-Seidel).
    fn instance(&self, i: usize, obs: &Observation<'_>, fresh: &[UavPlan]) -> Instance {
        let n = self.nlp.horizon.stages;
        let neighbours = obs.neighbours[i]
            .iter()
            .map(|nb| {
                let traj = match (self.params.update, fresh.get(nb.id)) {
                    (UpdateOrder::GaussSeidel, Some(plan)) => &plan.prediction,
                    _ => &nb.trajectory,
                };
                NeighbourPrediction { positions: traj.p[..n].to_vec(), theta: self.formation.get(i, nb.id) }
            })
            .collect();
        let agent = &self.agents[i];
        let warm_start = agent.last.as_ref().map(|x| {
            shift_segments(x, self.nlp.horizon.segments, self.nlp.horizon.horizon_s, obs_delta(obs, &self.nlp))
        });
        Instance {
            params: self.nlp,
            state: obs.states[i],
            target: agent.target,
            neighbours,
            obstacles: obs.obstacles.to_vec(),
            warm_start,
        }
    }
}

/// The shift of the warm start: one control period.
fn obs_delta(_obs: &Observation<'_>, nlp: &NlpParams) -> f64 {
    nlp.horizon.control_period_s
}

impl Planner for Dnmpc {
    fn plan(&mut self, obs: &Observation<'_>) -> Vec<UavPlan> {
        let n = obs.states.len();
        let mut plans: Vec<UavPlan> = Vec::with_capacity(n);
        let mut instances = Vec::with_capacity(n);
        for i in 0..n {
            let inst = self.instance(i, obs, &plans);
            let agent = &mut self.agents[i];
            let start = Instant::now();
            let sol = solve_instance(&inst, &mut agent.workspace, agent.backend.as_mut());
            let solve_time_s = start.elapsed().as_secs_f64();
            let failed = matches!(sol.report.outcome, Outcome::NonFinite | Outcome::Failed)
                || !sol.x.iter().all(|x| x.is_finite())
                || !sol.objective.is_finite();
            if failed {
                // Remark 4: a failed solve falls back to the artificial potential field; the
                // next step starts cold.
                agent.last = None;
                let (input, prediction) = apf::backup(obs, i, &agent.target, &self.envelope, &self.nlp.horizon, &self.params.backup);
                plans.push(UavPlan { input, prediction, solve_time_s, iterations: sol.report.iterations, status: SolveStatus::Failed, objective: sol.objective });
                instances.push(inst);
                continue;
            }
            let status = match sol.report.outcome {
                Outcome::Converged => SolveStatus::Converged,
                Outcome::MaxIterations => SolveStatus::MaxIterations,
                _ => SolveStatus::Stalled,
            };
            agent.last = Some(sol.x.clone());
            plans.push(UavPlan {
                input: sol.prediction.a[0],
                prediction: sol.prediction,
                solve_time_s,
                iterations: sol.report.iterations,
                status,
                objective: sol.objective,
            });
            instances.push(inst);
        }
        self.last_instances = instances;
        plans
    }

    fn complexity(&self) -> Complexity {
        let m = self.nlp.horizon.segments;
        let n_nbr = self.agents.len().saturating_sub(1);
        // c: kinds of other state constraints — the velocity box.
        let c = 1;
        Complexity {
            decision_vars: 3 * m + 1,
            constraints: 0,
            complexity: ((4 * m + self.n_obstacles + n_nbr + c) as f64).powi(3),
            expression: "(4M + N_obs + N_nbr + c)^3, c = 1".into(),
        }
    }

    fn last_instances(&self) -> Vec<serde_json::Value> {
        self.last_instances.iter().map(|i| serde_json::to_value(i).expect("instances serialize")).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn backend_is_selected_by_name_and_defaults_to_native() {
        let p: DnmpcParams = parse_params(&toml::toml! { backend = "ipopt" }).unwrap();
        assert_eq!(p.backend, BackendKind::Ipopt);
        assert_eq!(p.backend(7).name(), "ipopt");
        let p: DnmpcParams = parse_params(&toml::Table::new()).unwrap();
        assert_eq!(p.backend(7).name(), "native");
        let e = parse_params::<DnmpcParams>(&toml::toml! { backend = "cplex" }).unwrap_err();
        assert_eq!(e.field, "backend");
    }
}
