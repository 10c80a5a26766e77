//! CNMPC — the centralized counterpart of DNMPC (the paper's Table 2 "CNMPC").
//!
//! One NLP per step over all UAVs' segments σ (3M per UAV) and one penalty variable ω
//! ([`joint`]): the same stage terms and exact penalties as DNMPC, but the formation and
//! collision terms see the other UAVs' predictions from the same decision vector instead of
//! broadcasts, so the pairs are coupled inside the horizon. Solved through the [`Backend`]
//! chosen by the `backend` parameter (native projected Newton in ln ω), warm-started from the
//! previous joint solution shifted by Δ. Every UAV reports the joint step's compute time
//! ([`crate::timing::time_joint`]), iterations, status and objective (the paper's convention
//! for centralized planners).
//!
//! Backup (Remark 4): if the solve fails (non-finite objective or gradient, or a non-finite
//! input), every UAV reports `Failed` for that step and applies the APF law
//! ([`crate::apf::backup`]); the next step starts cold. Other NMPC planners follow the same rule.

mod joint;
mod nlp;
mod params;
mod stage_map;

pub use joint::{evaluate, Joint, JointWorkspace};
pub use nlp::{cold_start, predictions, shifted, JointNlp};
pub use params::CnmpcParams;

use crate::apf::{self, Envelope};
use crate::error::FieldError;
use crate::nlp::NlpParams;
use crate::obstacle::ObstacleSnapshot;
use crate::planner::{BuildContext, Complexity, Observation, Plan, Planner, PlannerKind, SolveStatus, UavPlan, UavState};
use crate::scenario::{FormationOffsets, Scenario};
use crate::solver::{Backend, Outcome, Report};
use crate::timing::{time_joint, time_solver, Elapsed};

/// The registry's handle on the planner.
pub struct CnmpcKind;

impl PlannerKind for CnmpcKind {
    const NAME: &'static str = "cnmpc";
    const SUMMARY: &'static str =
        "centralized NMPC: all UAVs' 3M segments and one ω in one NLP, coupled pair terms, native projected Newton, Ipopt or OpEn PANOC";
    type Params = CnmpcParams;
    fn build(s: &Scenario, params: CnmpcParams, _ctx: &BuildContext) -> Result<Box<dyn Planner>, FieldError> {
        Ok(Box::new(Cnmpc::new(s, params)?))
    }
}

/// The planner.
pub struct Cnmpc {
    params: CnmpcParams,
    env: Envelope,
    jp: Joint,
    ws: JointWorkspace,
    backend: Box<dyn Backend>,
    /// Last joint solution, the source of the shifted warm start.
    last: Option<Vec<f64>>,
    n_obstacles: usize,
}

impl Cnmpc {
    pub fn new(s: &Scenario, params: CnmpcParams) -> Result<Self, FieldError> {
        let jp = Joint {
            params: NlpParams::from_scenario(s).with_safety_margin(params.safety_margin_m),
            states: s.uavs.iter().map(|u| UavState { p: u.position, v: u.velocity }).collect(),
            targets: s.uavs.iter().map(|u| UavState { p: u.target_position, v: u.target_velocity }).collect(),
            obstacles: Vec::new(),
            formation: FormationOffsets::from_scenario(s),
        };
        let ws = JointWorkspace::for_problem(&jp);
        let backend = params.backend.build(jp.dim(), params.solver, params.ipopt)?;
        Ok(Self { env: Envelope::from_scenario(s), jp, ws, backend, last: None, n_obstacles: s.obstacles.len(), params })
    }

    /// The APF backup plans for every UAV (Remark 4).
    fn backup(&self, obs: &Observation<'_>, solver_time: Elapsed, report: &Report) -> Vec<Plan> {
        (0..obs.states.len())
            .map(|i| {
                let (input, prediction) = apf::backup(obs, i, &self.jp.targets[i], &self.env, &self.jp.params.horizon, &self.params.backup);
                Plan {
                    input,
                    prediction,
                    iterations: report.iterations,
                    evaluations: report.evaluations,
                    status: SolveStatus::Failed,
                    objective: report.objective,
                    solver_time: Some(solver_time),
                    replanned: true,
                }
            })
            .collect()
    }

    /// The joint plan of one step (untimed: [`Planner::plan`] times it as a whole).
    fn joint_plan(&mut self, obs: &Observation<'_>) -> Vec<Plan> {
        self.jp.states.clear();
        self.jp.states.extend_from_slice(obs.states);
        self.jp.obstacles.clear();
        let margin = self.params.safety_margin_m;
        if margin > 0.0 {
            self.jp.obstacles.extend(obs.obstacles.iter().map(|o| o.inflated(margin)));
        } else {
            self.jp.obstacles.extend_from_slice(obs.obstacles as &[ObstacleSnapshot]);
        }
        let delta = self.jp.params.horizon.control_period_s;
        let mut x = match &self.last {
            Some(prev) => shifted(&self.jp, prev, delta),
            None => cold_start(&self.jp),
        };
        let (report, solver_time) = time_solver(|| self.backend.solve(&mut JointNlp { jp: &self.jp, ws: &mut self.ws }, &mut x));
        let finite = x.iter().all(|v| v.is_finite()) && report.objective.is_finite();
        if matches!(report.outcome, Outcome::NonFinite | Outcome::Failed) || !finite {
            self.last = None;
            return self.backup(obs, solver_time, &report);
        }
        let preds = predictions(&self.jp, &x);
        let status = match report.outcome {
            Outcome::Converged => SolveStatus::Converged,
            Outcome::MaxIterations => SolveStatus::MaxIterations,
            Outcome::Stalled => SolveStatus::Stalled,
            Outcome::Stagnated => SolveStatus::Stagnated,
            Outcome::NonFinite | Outcome::Failed => SolveStatus::Failed,
        };
        self.last = Some(x);
        preds
            .into_iter()
            .map(|prediction| Plan {
                input: prediction.a[0],
                prediction,
                iterations: report.iterations,
                evaluations: report.evaluations,
                status,
                objective: report.objective,
                solver_time: Some(solver_time),
                replanned: true,
            })
            .collect()
    }
}

impl Planner for Cnmpc {
    fn plan(&mut self, obs: &Observation<'_>) -> Vec<UavPlan> {
        time_joint(|| self.joint_plan(obs))
    }

    fn complexity(&self) -> Complexity {
        let n = self.jp.n_uavs();
        let m = self.jp.params.horizon.segments;
        let n_nbr = n.saturating_sub(1);
        // c: kinds of other state constraints — the velocity box.
        let c = 1;
        Complexity {
            decision_vars: 3 * m * n + 1,
            constraints: 0,
            complexity: ((n * 4 * m + n * (self.n_obstacles + n_nbr + c)) as f64).powi(3),
            expression: "(n·4M + n·(N_obs + N_nbr + c))^3, c = 1 (Table 2's (12M + 3(N_obs + 3))^3 for n = 3)".into(),
        }
    }
}

#[cfg(test)]
mod tests;
