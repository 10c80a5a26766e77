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

use crate::apf::{self, ApfParams, Envelope};
use crate::backend_choice::BackendKind;
use crate::error::FieldError;
use crate::ipopt::IpoptSettings;
use crate::nlp::{shift_segments, solve_instance, Instance, NeighbourPrediction, NlpParams, Workspace};
use crate::obstacle::ObstacleSnapshot;
use crate::open_panoc::OpenSettings;
use crate::planner::{BuildContext, Complexity, Observation, Plan, Planner, PlannerKind, PlannerParams, SolveStatus, UavPlan, UavState};
use crate::scenario::{FormationOffsets, Scenario};
use crate::solver::{Backend, Outcome, Settings};
use crate::timing::time_uav_with;
use serde::{Deserialize, Serialize};

/// The registry's handle on the planner.
pub struct DnmpcKind;

impl PlannerKind for DnmpcKind {
    const NAME: &'static str = "dnmpc";
    const SUMMARY: &'static str =
        "distributed NMPC of Cui, Zeng & Li (2026): 3M+1 variables, exact penalties, native projected Newton, Ipopt or OpEn PANOC";
    type Params = DnmpcParams;
    fn build(s: &Scenario, params: DnmpcParams, _ctx: &BuildContext) -> Result<Box<dyn Planner>, FieldError> {
        Ok(Box::new(Dnmpc::new(s, params)?))
    }
}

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
    /// `"native"` (default), `"ipopt"` or `"open"` (OpEn's PANOC).
    pub backend: BackendKind,
    /// Settings of the native backend.
    pub solver: Settings,
    /// Settings of the Ipopt backend.
    pub ipopt: IpoptSettings,
    /// Settings of the OpEn PANOC backend (`open = { tolerance, max_iterations, lbfgs_memory,
    /// log_scaled }`).
    pub open: OpenSettings,
    /// Gains of the APF law applied when a UAV's solve fails at a step (Remark 4).
    pub backup: ApfParams,
    /// Threads for Jacobi updates: 0 = the machine's available parallelism, 1 = sequential.
    /// Fewer are used when there are too few UAVs to amortise a thread ([`parallel`]).
    /// Gauss-Seidel updates are sequential by nature and ignore it.
    pub threads: usize,
    /// Give every UAV every obstacle instead of the ones its horizon can reach. Culling is
    /// exact ([`reach`]); this exists to check that in closed loop.
    pub all_obstacles: bool,
    /// Metres added to ξ_pr and to every obstacle's safety radius inside the NLP's penalty
    /// terms (0 by default: the paper's limits). The run's outcome is still graded against
    /// the scenario's limits, so the margin buys distance from them at a cost the benchmark
    /// measures. The APF backup keeps the scenario's limits.
    pub safety_margin_m: f64,
}

impl PlannerParams for DnmpcParams {
    fn validate(&self) -> Result<(), FieldError> {
        self.backend.check_available()?;
        self.solver.validate_at("solver.")?;
        self.ipopt.validate_at("ipopt.")?;
        self.open.validate_at("open.")?;
        self.backup.validate_at("backup.")?;
        NlpParams::validate_safety_margin(self.safety_margin_m)
    }
}

impl DnmpcParams {
    /// A fresh backend of the selected kind for NLPs of `dim` variables.
    fn backend(&self, dim: usize) -> Result<Box<dyn Backend>, FieldError> {
        self.backend.build_with(dim, self.solver, self.ipopt, self.open)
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
    /// The last step's instances, kept only when asked ([`Planner::keep_instances`]): a
    /// swarm's instances are the largest thing it would hold (≈ 13 KB a UAV with 24
    /// neighbours in range, 1.3 GB at 10⁵ UAVs).
    keep_instances: bool,
    last_instances: Vec<Instance>,
    /// The neighbours every UAV planned against so far, for [`Planner::complexity`].
    neighbours_seen: NeighbourTally,
}

/// Running count of the neighbours in the UAVs' NLPs: Σ over steps and UAVs of the UAVs the
/// runner delivered (those in communication range; every other one without a radius), and
/// the number of (step, UAV) samples.
#[derive(Debug, Clone, Copy, Default)]
struct NeighbourTally {
    neighbours: u64,
    samples: u64,
}

impl NeighbourTally {
    fn add(&mut self, obs: &Observation<'_>) {
        self.neighbours += obs.neighbours.iter().map(|nb| nb.len() as u64).sum::<u64>();
        self.samples += obs.neighbours.len() as u64;
    }

    /// The mean neighbours per UAV and step; `all_others` before any step.
    fn mean(&self, all_others: usize) -> f64 {
        if self.samples == 0 {
            all_others as f64
        } else {
            self.neighbours as f64 / self.samples as f64
        }
    }
}

impl Dnmpc {
    pub fn new(s: &Scenario, params: DnmpcParams) -> Result<Self, FieldError> {
        let nlp = NlpParams::from_scenario(s).with_safety_margin(params.safety_margin_m);
        let agents = s
            .uavs
            .iter()
            .map(|u| {
                Ok(Agent {
                    target: UavState { p: u.target_position, v: u.target_velocity },
                    workspace: Workspace::new(nlp.horizon.stages, nlp.horizon.segments, nlp.h()),
                    backend: params.backend(nlp.dim())?,
                    last: None,
                })
            })
            .collect::<Result<_, FieldError>>()?;
        Ok(Self {
            params,
            nlp,
            formation: s.formation_offsets(),
            agents,
            n_obstacles: s.obstacles.len(),
            envelope: Envelope::from_scenario(s),
            keep_instances: false,
            last_instances: Vec::new(),
            neighbours_seen: NeighbourTally::default(),
        })
    }
}

/// Everything a UAV's planning reads besides its own agent: shared by the solving threads.
struct StepContext<'a> {
    obs: &'a Observation<'a>,
    envelope: &'a Envelope,
    nlp: &'a NlpParams,
    params: &'a DnmpcParams,
    formation: &'a FormationOffsets,
    /// This step's obstacles with the safety margin added to their radii (before culling, so
    /// that the reach test sees the radius the NLP penalizes), and their index for culling.
    obstacles: &'a [ObstacleSnapshot],
    reach: reach::ReachIndex<'a>,
}

impl StepContext<'_> {
    /// UAV i's whole planning at this step, timed at the harness boundary: its NLP (neighbour
    /// predictions, culled obstacles, shifted warm start), the solve, and on failure the APF
    /// backup. `fresh[j]` holds plans made earlier this step (Gauss-Seidel). The instance is
    /// returned for `last_instances` if `keep`.
    fn plan(&self, i: usize, agent: &mut Agent, fresh: &[UavPlan], keep: bool) -> (UavPlan, Option<Instance>) {
        time_uav_with(|| {
            let inst = self.instance(i, agent, fresh);
            (self.solve(i, &inst, agent), keep.then_some(inst))
        })
    }

    fn instance(&self, i: usize, agent: &Agent, fresh: &[UavPlan]) -> Instance {
        let (obs, nlp) = (self.obs, self.nlp);
        let n = nlp.horizon.stages;
        let neighbours = obs.neighbours[i]
            .iter()
            .map(|nb| {
                let traj = match (self.params.update, fresh.get(nb.id)) {
                    (UpdateOrder::GaussSeidel, Some(plan)) => &plan.prediction,
                    _ => nb.trajectory.as_ref(),
                };
                NeighbourPrediction { positions: traj.p[..n].to_vec(), theta: self.formation.get(i, nb.id) }
            })
            .collect();
        // The warm start is shifted by one control period.
        let warm_start =
            agent.last.as_ref().map(|x| shift_segments(x, nlp.horizon.segments, nlp.horizon.horizon_s, nlp.horizon.control_period_s));
        Instance { params: *nlp, state: obs.states[i], target: agent.target, neighbours, obstacles: self.obstacles(i), warm_start }
    }

    /// The obstacles of UAV i's NLP: every one, or those its horizon can reach.
    fn obstacles(&self, i: usize) -> Vec<ObstacleSnapshot> {
        if self.params.all_obstacles {
            self.obstacles.to_vec()
        } else {
            self.reach.reachable(&self.obs.states[i], self.nlp)
        }
    }

    /// Solves UAV i's NLP with its own workspace and backend; on failure, the APF backup.
    fn solve(&self, i: usize, inst: &Instance, agent: &mut Agent) -> Plan {
        let sol = solve_instance(inst, &mut agent.workspace, agent.backend.as_mut());
        let failed = matches!(sol.report.outcome, Outcome::NonFinite | Outcome::Failed)
            || !sol.x.iter().all(|x| x.is_finite())
            || !sol.objective.is_finite();
        if failed {
            // Remark 4: a failed solve falls back to the artificial potential field; the
            // next step starts cold.
            agent.last = None;
            let (input, prediction) = apf::backup(self.obs, i, &agent.target, self.envelope, &self.nlp.horizon, &self.params.backup);
            return Plan {
                input,
                prediction,
                iterations: sol.report.iterations,
                evaluations: sol.report.evaluations,
                status: SolveStatus::Failed,
                objective: sol.objective,
                solver_time: Some(sol.solver_time),
                replanned: true,
            };
        }
        let status = match sol.report.outcome {
            Outcome::Converged => SolveStatus::Converged,
            Outcome::MaxIterations => SolveStatus::MaxIterations,
            Outcome::Stagnated => SolveStatus::Stagnated,
            _ => SolveStatus::Stalled,
        };
        agent.last = Some(sol.x.clone());
        Plan {
            input: sol.prediction.a[0],
            prediction: sol.prediction,
            iterations: sol.report.iterations,
            evaluations: sol.report.evaluations,
            status,
            objective: sol.objective,
            solver_time: Some(sol.solver_time),
            replanned: true,
        }
    }
}

impl Planner for Dnmpc {
    fn plan(&mut self, obs: &Observation<'_>) -> Vec<UavPlan> {
        let n = obs.states.len();
        let margin = self.params.safety_margin_m;
        let inflated: Vec<ObstacleSnapshot>;
        let obstacles = if margin > 0.0 {
            inflated = obs.obstacles.iter().map(|o| o.inflated(margin)).collect();
            &inflated[..]
        } else {
            obs.obstacles
        };
        let axes = crate::obstacle::axis_points(obstacles);
        let ctx = StepContext {
            obs,
            envelope: &self.envelope,
            nlp: &self.nlp,
            params: &self.params,
            formation: &self.formation,
            obstacles,
            reach: reach::ReachIndex::new(obstacles, &axes, &self.nlp),
        };
        let keep = self.keep_instances;
        let (plans, instances): (Vec<UavPlan>, Vec<Option<Instance>>) = match self.params.update {
            UpdateOrder::GaussSeidel => {
                let mut plans: Vec<UavPlan> = Vec::with_capacity(n);
                let mut instances = Vec::with_capacity(n);
                for (i, agent) in self.agents.iter_mut().enumerate().take(n) {
                    let (plan, inst) = ctx.plan(i, agent, &plans, keep);
                    plans.push(plan);
                    instances.push(inst);
                }
                (plans, instances)
            }
            UpdateOrder::Jacobi => {
                let threads = parallel::thread_count(self.params.threads, n);
                let ids: Vec<usize> = (0..n).collect();
                parallel::map_chunks(&mut self.agents[..n], &ids, threads, |i, _, agent| ctx.plan(i, agent, &[], keep)).into_iter().unzip()
            }
        };
        self.last_instances = instances.into_iter().flatten().collect();
        self.neighbours_seen.add(obs);
        plans
    }

    /// Table 1's (4M + N_obs + N_nbr + c)³ with N_nbr the neighbours a UAV's NLP actually
    /// carries: the UAVs in communication range, averaged over the UAVs and the steps planned
    /// so far (so a fractional N_nbr with a radius; exactly n − 1 all-to-all, the paper's
    /// set-up). Before the first step, n − 1. N_obs stays the scenario's obstacle count, as in
    /// the paper's expression (culling only drops terms that are exactly zero).
    fn complexity(&self) -> Complexity {
        let m = self.nlp.horizon.segments;
        let n_nbr = self.neighbours_seen.mean(self.agents.len().saturating_sub(1));
        // c: kinds of other state constraints — the velocity box.
        let c = 1;
        Complexity {
            decision_vars: 3 * m + 1,
            constraints: 0,
            complexity: ((4 * m + self.n_obstacles + c) as f64 + n_nbr).powi(3),
            expression: "(4M + N_obs + N_nbr + c)^3, c = 1, N_nbr = mean neighbours in range per UAV and step".into(),
        }
    }

    fn keep_instances(&mut self, keep: bool) {
        self.keep_instances = keep;
    }

    fn last_instances(&self) -> Vec<serde_json::Value> {
        self.last_instances.iter().map(|i| serde_json::to_value(i).expect("instances serialize")).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::parse_params;

    #[test]
    fn backend_is_selected_by_name_and_defaults_to_native() {
        let p: DnmpcParams = parse_params(&toml::toml! { backend = "ipopt" }).unwrap();
        assert_eq!(p.backend, BackendKind::Ipopt);
        #[cfg(feature = "ipopt")]
        assert_eq!(p.backend(7).unwrap().name(), "ipopt");
        #[cfg(not(feature = "ipopt"))]
        assert_eq!(p.validate().unwrap_err().field, "backend");
        let p: DnmpcParams = parse_params(&toml::Table::new()).unwrap();
        assert_eq!(p.backend(7).unwrap().name(), "native");
        let e = parse_params::<DnmpcParams>(&toml::toml! { backend = "cplex" }).unwrap_err();
        assert_eq!(e.field, "backend");
    }

    #[test]
    fn open_backend_is_selected_with_its_settings() {
        let p: DnmpcParams = parse_params(&toml::toml! { backend = "open"
        open = { tolerance = 1e-6, lbfgs_memory = 5 } })
        .unwrap();
        assert_eq!(p.backend, BackendKind::Open);
        assert_eq!(p.open, OpenSettings { tolerance: 1e-6, lbfgs_memory: 5, ..OpenSettings::default() });
        #[cfg(feature = "open")]
        assert_eq!(p.backend(7).unwrap().name(), "open");
        #[cfg(not(feature = "open"))]
        {
            let e = p.validate().unwrap_err();
            assert_eq!(e.field, "backend");
            assert!(e.reason.contains("`open` cargo feature"), "{e}");
        }
        let p: DnmpcParams = parse_params(&toml::toml! { open = { lbfgs_memory = 0 } }).unwrap();
        assert_eq!(p.validate().unwrap_err().field, "open.lbfgs_memory");
    }
}
