//! DNMPC — the distributed NMPC of Cui, Zeng & Li (Algorithm 1).
//!
//! Each UAV solves its own NLP (eq. 23: 3M + 1 variables σ, ω; box bounds; velocity, obstacle
//! and inter-UAV requirements as exact penalties) against its neighbours' broadcast
//! predictions, warm-started from its previous solution shifted by Δ, and applies σ_1 for Δ.
//! Updates are Jacobi by default (every UAV solves on the same broadcasts, "in parallel" as
//! Algorithm 1 says); the Gauss-Seidel option lets UAV i see the plans UAVs < i made this step.
//!
//! Jacobi solves are independent given the broadcasts, so they run on `threads` scoped
//! threads, each owning a contiguous chunk of the agents (workspace, backend, warm start):
//! the result is bit-identical to the sequential loop. Each UAV's NLP carries only the
//! obstacles its horizon can reach ([`reach`]) and the neighbours the runner delivered.

mod parallel;
pub mod reach;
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
    /// Threads for Jacobi updates: 0 = the machine's available parallelism, 1 = sequential.
    /// Fewer are used when there are too few UAVs to amortise a thread ([`parallel`]).
    /// Gauss-Seidel updates are sequential by nature and ignore it.
    pub threads: usize,
    /// Give every UAV every obstacle instead of the ones its horizon can reach. Culling is
    /// exact ([`reach`]); this exists to check that in closed loop.
    pub all_obstacles: bool,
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
            obstacles: if self.params.all_obstacles {
                obs.obstacles.to_vec()
            } else {
                reach::reachable_obstacles(obs.obstacles, &obs.states[i], &self.nlp)
            },
            warm_start,
        }
    }
}

/// The shift of the warm start: one control period.
fn obs_delta(_obs: &Observation<'_>, nlp: &NlpParams) -> f64 {
    nlp.horizon.control_period_s
}

/// Everything a UAV's solve reads besides its own agent: shared by the solving threads.
struct SolveContext<'a> {
    obs: &'a Observation<'a>,
    envelope: &'a Envelope,
    nlp: &'a NlpParams,
    backup: &'a ApfParams,
}

impl SolveContext<'_> {
    /// Solves UAV i's NLP with its own workspace and backend; on failure, the APF backup.
    /// `solve_time_s` is the wall time of this solve alone.
    fn solve(&self, i: usize, inst: &Instance, agent: &mut Agent) -> UavPlan {
        let start = Instant::now();
        let sol = solve_instance(inst, &mut agent.workspace, agent.backend.as_mut());
        let solve_time_s = start.elapsed().as_secs_f64();
        let failed = matches!(sol.report.outcome, Outcome::NonFinite | Outcome::Failed)
            || !sol.x.iter().all(|x| x.is_finite())
            || !sol.objective.is_finite();
        if failed {
            // Remark 4: a failed solve falls back to the artificial potential field; the
            // next step starts cold.
            agent.last = None;
            let (input, prediction) = apf::backup(self.obs, i, &agent.target, self.envelope, &self.nlp.horizon, self.backup);
            return UavPlan { input, prediction, solve_time_s, iterations: sol.report.iterations, status: SolveStatus::Failed, objective: sol.objective };
        }
        let status = match sol.report.outcome {
            Outcome::Converged => SolveStatus::Converged,
            Outcome::MaxIterations => SolveStatus::MaxIterations,
            _ => SolveStatus::Stalled,
        };
        agent.last = Some(sol.x.clone());
        UavPlan {
            input: sol.prediction.a[0],
            prediction: sol.prediction,
            solve_time_s,
            iterations: sol.report.iterations,
            status,
            objective: sol.objective,
        }
    }
}

impl Planner for Dnmpc {
    fn plan(&mut self, obs: &Observation<'_>) -> Vec<UavPlan> {
        let n = obs.states.len();
        let mut plans: Vec<UavPlan> = Vec::with_capacity(n);
        let mut instances = Vec::with_capacity(n);
        match self.params.update {
            UpdateOrder::GaussSeidel => {
                for i in 0..n {
                    let inst = self.instance(i, obs, &plans);
                    let ctx = SolveContext { obs, envelope: &self.envelope, nlp: &self.nlp, backup: &self.params.backup };
                    plans.push(ctx.solve(i, &inst, &mut self.agents[i]));
                    instances.push(inst);
                }
            }
            UpdateOrder::Jacobi => {
                instances = (0..n).map(|i| self.instance(i, obs, &[])).collect();
                let ctx = SolveContext { obs, envelope: &self.envelope, nlp: &self.nlp, backup: &self.params.backup };
                let threads = parallel::thread_count(self.params.threads, n);
                plans = parallel::map_chunks(&mut self.agents, &instances, threads, |i, inst, agent| ctx.solve(i, inst, agent));
            }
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

    /// Jacobi steps on 1 and on 3 threads give identical plans (each UAV's solve depends only
    /// on its own agent and the broadcasts).
    #[test]
    fn parallel_jacobi_matches_sequential_bit_for_bit() {
        use crate::obstacle::{snapshots, Obstacle};
        use crate::planner::NeighbourInfo;
        use crate::trajectory::Trajectory;
        let mut s = crate::testing::scenario("five_uav_line.toml");
        let base = s.uavs.clone();
        for k in 1..3 {
            s.uavs.extend(base.iter().map(|u| {
                let mut u = u.clone();
                u.position.x += 10.0 * k as f64;
                u.target_position.x += 10.0 * k as f64;
                u
            }));
        }
        let n = s.n_uavs();
        let build = |threads: usize| Dnmpc::new(&s, DnmpcParams { threads, ..Default::default() }).unwrap();
        let (mut seq, mut par) = (build(1), build(3));
        assert_eq!(parallel::thread_count(3, n), 3);
        let obstacles: Vec<Obstacle> = s.obstacles.iter().map(Obstacle::from_spec).collect();
        let mut states: Vec<UavState> = s.uavs.iter().map(|u| UavState { p: u.position, v: u.velocity }).collect();
        let (dt, h) = (s.horizon.control_period_s, s.stage_step_s());
        for step in 0..15 {
            let snaps = snapshots(&obstacles, step as f64 * dt);
            let neighbours: Vec<Vec<NeighbourInfo>> = (0..n)
                .map(|i| {
                    (0..n)
                        .filter(|&j| j != i)
                        .map(|j| NeighbourInfo { id: j, trajectory: Trajectory::hover(states[j].p, states[j].v, s.horizon.stages, h), age_s: 0.0 })
                        .collect()
                })
                .collect();
            let obs = Observation { step, time_s: step as f64 * dt, states: &states, obstacles: &snaps, neighbours: &neighbours };
            let (a, b) = (seq.plan(&obs), par.plan(&obs));
            for (x, y) in a.iter().zip(&b) {
                assert_eq!((x.input, &x.prediction, x.iterations, x.status), (y.input, &y.prediction, y.iterations, y.status), "step {step}");
            }
            for (st, plan) in states.iter_mut().zip(&a) {
                (st.p, st.v) = crate::dynamics::exact_step(&st.p, &st.v, &plan.input, dt);
            }
        }
    }
}
