//! `luis_nlp` — the paper's "NMPC [22]" baseline (Table 2): a stagewise distributed NMPC in
//! the spirit of Luis & Schoellig (RA-L 2019), as the paper runs it (ERRATA, "Baselines").
//!
//! Per UAV and step: the 3N accelerations of every stage are the decision variables (no
//! control parameterization), boxed by the scenario's acceleration bounds; the velocity box,
//! obstacle clearance and inter-UAV separation are HARD path constraints at every node
//! ([`layout`]); the cost is h·Σ_q L(τ_q) with the paper's stage cost L, so the harness's
//! average trajectory cost compares like with like. Ipopt solves it with exact first and
//! second derivatives ([`problem`]). Updates are Jacobi: every UAV solves on the broadcasts
//! of the observation.
//!
//! Warm start: the previous solution shifted by one stage (last input held), and — if the
//! previous solve succeeded on a problem of the same shape — its multipliers shifted alike,
//! with Ipopt's warm-start options.
//!
//! Failure: if Ipopt does not end with success/acceptable, or returns non-finite values, the
//! step is recorded as [`SolveStatus::Failed`] and the UAV applies the paper's backup
//! (Remark 4), the artificial potential field of [`crate::apf`]; its roll-out is the prediction
//! and the next step's warm start.

pub mod layout;
pub mod problem;
#[cfg(test)]
mod tests;

use crate::apf::{self, ApfParams, Envelope};
use crate::dynamics::clamp_box;
use crate::error::FieldError;
use crate::geometry::Vec3;
use crate::ipopt::{self, HessianMode, Multipliers, Options};
use crate::planner::{BuildContext, Complexity, Observation, Plan, Planner, PlannerKind, PlannerParams, SolveStatus, UavPlan, UavState};
use crate::scenario::{FormationOffsets, Scenario};
use crate::timing::{time_solver, time_uav};
use layout::Layout;
use problem::{Neighbour, StageNlp, StageProblem};
use serde::{Deserialize, Serialize};

/// The registry's handle on the planner.
pub struct LuisNlpKind;

impl PlannerKind for LuisNlpKind {
    const NAME: &'static str = "luis_nlp";
    const SUMMARY: &'static str =
        "stagewise DMPC after Luis & Schoellig (2019) as the paper's NMPC [22]: 3N inputs, hard path constraints, Ipopt exact Hessian";
    type Params = LuisNlpParams;
    fn build(s: &Scenario, params: LuisNlpParams, _ctx: &BuildContext) -> Result<Box<dyn Planner>, FieldError> {
        Ok(Box::new(LuisNlp::new(s, params)?))
    }
}

/// Parameters of the `luis_nlp` planner in an experiment file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LuisNlpParams {
    /// Ipopt `tol`.
    pub tol: f64,
    /// Ipopt `max_iter`.
    pub max_iter: i32,
    /// Warm-start Ipopt's multipliers (shifted) as well as the inputs.
    pub warm_start_multipliers: bool,
    /// Gains of the APF law applied when a solve fails (Remark 4).
    pub backup: ApfParams,
}

impl Default for LuisNlpParams {
    fn default() -> Self {
        Self { tol: 1e-8, max_iter: 200, warm_start_multipliers: true, backup: ApfParams::default() }
    }
}

impl PlannerParams for LuisNlpParams {
    fn validate(&self) -> Result<(), FieldError> {
        if !(self.tol.is_finite() && self.tol > 0.0) {
            return Err(FieldError::new("tol", format!("expected a positive finite tolerance, got {}", self.tol)));
        }
        if self.max_iter < 1 {
            return Err(FieldError::new("max_iter", format!("expected at least 1 iteration, got {}", self.max_iter)));
        }
        self.backup.validate_at("backup.")
    }
}

/// One UAV's state across steps.
struct Agent {
    target: UavState,
    /// Last applied plan's inputs (solution or fallback), the source of the warm start.
    last_inputs: Option<Vec<f64>>,
    /// Multipliers of the last successful solve and the layout they belong to.
    last_multipliers: Option<(Layout, Multipliers)>,
}

/// The planner.
pub struct LuisNlp {
    params: LuisNlpParams,
    scenario: Scenario,
    formation: FormationOffsets,
    agents: Vec<Agent>,
}

impl LuisNlp {
    pub fn new(s: &Scenario, params: LuisNlpParams) -> Result<Self, FieldError> {
        let agents = s
            .uavs
            .iter()
            .map(|u| Agent { target: UavState { p: u.target_position, v: u.target_velocity }, last_inputs: None, last_multipliers: None })
            .collect();
        Ok(Self { params, scenario: s.clone(), formation: s.formation_offsets(), agents })
    }

    fn stages(&self) -> usize {
        self.scenario.horizon.stages
    }

    /// UAV i's NLP at this step.
    fn problem(&self, i: usize, obs: &Observation<'_>) -> StageProblem {
        let (n, h) = (self.stages(), self.scenario.stage_step_s());
        let neighbours = obs.neighbours[i]
            .iter()
            .filter(|nb| !nb.trajectory.p.is_empty() && nb.trajectory.p.len() == nb.trajectory.a.len() + 1)
            .map(|nb| Neighbour {
                positions: (0..=n).map(|q| nb.trajectory.position_at(q as f64 * h)).collect(),
                theta: self.formation.get(i, nb.id),
            })
            .collect();
        StageProblem {
            stages: n,
            h,
            p0: obs.states[i].p,
            v0: obs.states[i].v,
            p_tgt: self.agents[i].target.p,
            v_tgt: self.agents[i].target.v,
            weights: self.scenario.weights,
            bounds: self.scenario.bounds,
            xi_pr: self.scenario.safety.xi_pr,
            neighbours,
            obstacles: obs.obstacles.to_vec(),
        }
    }

    /// The previous inputs advanced by one stage (last held) and clipped to the box; zeros
    /// (clipped) without a previous plan.
    fn shifted_inputs(&self, i: usize) -> Vec<f64> {
        let n = self.stages();
        let b = &self.scenario.bounds;
        let mut x = vec![0.0; 3 * n];
        for q in 0..n {
            let a = match &self.agents[i].last_inputs {
                Some(old) => {
                    let k = (q + 1).min(n - 1);
                    Vec3::new(old[3 * k], old[3 * k + 1], old[3 * k + 2])
                }
                None => Vec3::zeros(),
            };
            let a = clamp_box(&a, &b.a_min, &b.a_max);
            x[3 * q..3 * q + 3].copy_from_slice(a.as_slice());
        }
        x
    }

    /// UAV i's plan (untimed: [`Planner::plan`] times each UAV).
    fn solve_one(&mut self, i: usize, obs: &Observation<'_>) -> Plan {
        let mut nlp = StageNlp::new(self.problem(i, obs));
        let mut x = self.shifted_inputs(i);
        let warm = match (&self.agents[i].last_multipliers, self.params.warm_start_multipliers) {
            (Some((layout, m)), true) if *layout == nlp.layout => {
                Some(Multipliers { g: layout.shift_rows(&m.g), x_l: shift_stages(&m.x_l), x_u: shift_stages(&m.x_u) })
            }
            _ => None,
        };
        let opts = Options { tol: self.params.tol, max_iter: self.params.max_iter, hessian: HessianMode::Exact, extra: Vec::new() };
        let (sol, solver_time) = time_solver(|| ipopt::solve(&mut nlp, &mut x, warm.as_ref(), &opts));
        let ok = sol.status.is_success() && sol.objective.is_finite() && x.iter().all(|v| v.is_finite());
        let b = self.scenario.bounds;
        if !ok {
            let env = Envelope::from_scenario(&self.scenario);
            let (input, prediction) = apf::backup(obs, i, &self.agents[i].target, &env, &self.scenario.horizon, &self.params.backup);
            let agent = &mut self.agents[i];
            agent.last_multipliers = None;
            agent.last_inputs = Some(prediction.a.iter().flat_map(|a| a.iter().copied().collect::<Vec<_>>()).collect());
            return Plan {
                input,
                prediction,
                iterations: sol.iterations,
                evaluations: sol.evaluations,
                status: SolveStatus::Failed,
                objective: f64::NAN,
                solver_time: Some(solver_time),
                replanned: true,
            };
        }
        let (inputs, status) = (x, SolveStatus::Converged);
        // Ipopt may leave the box by its bound relaxation (1e-8): clip what is applied.
        let inputs: Vec<f64> = inputs
            .chunks(3)
            .flat_map(|a| clamp_box(&Vec3::new(a[0], a[1], a[2]), &b.a_min, &b.a_max).iter().copied().collect::<Vec<_>>())
            .collect();
        let prediction = nlp.trajectory(&inputs);
        let objective = if ok { nlp.cost(&inputs) } else { f64::NAN };
        let agent = &mut self.agents[i];
        agent.last_multipliers = ok.then_some((nlp.layout, sol.multipliers));
        agent.last_inputs = Some(inputs);
        Plan {
            input: prediction.a[0],
            prediction,
            iterations: sol.iterations,
            evaluations: sol.evaluations,
            status,
            objective,
            solver_time: Some(solver_time),
            replanned: true,
        }
    }
}

/// Per-variable multipliers advanced by one stage (3 values), the last stage's kept.
fn shift_stages(v: &[f64]) -> Vec<f64> {
    let n = v.len() / 3;
    (0..v.len()).map(|k| v[3 * (k / 3 + 1).min(n - 1) + k % 3]).collect()
}

impl Planner for LuisNlp {
    fn plan(&mut self, obs: &Observation<'_>) -> Vec<UavPlan> {
        (0..obs.states.len()).map(|i| time_uav(|| self.solve_one(i, obs))).collect()
    }

    fn complexity(&self) -> Complexity {
        let n = self.stages();
        let n_nbr = self.agents.len().saturating_sub(1);
        let layout = Layout { stages: n, obstacles: self.scenario.obstacles.len(), neighbours: n_nbr };
        Complexity {
            decision_vars: 3 * n,
            constraints: layout.rows(),
            complexity: ((15 * n + 4 * n_nbr) as f64).powi(3),
            expression: "(15N + 4 N_nbr)^3 (paper Table 2); constraints = Ipopt rows 3N + (N-1)(N_obs + N_nbr), velocity rows two-sided"
                .into(),
        }
    }
}
