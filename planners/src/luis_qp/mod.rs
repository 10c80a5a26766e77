//! LUIS_QP — the distributed MPC of Luis & Schoellig (RA-L 2019, ref. [22] of the paper), as
//! their comparison code runs it (github.com/carlosluis/multiagent_planning,
//! `test/comp_3approaches.m` → `dmpc/matlab/solveSoftDMPCbound.m`), with a QP solved by Clarabel.
//!
//! Each UAV plans K zero-order-hold accelerations of h = 0.2 s ([`zoh`]) minimising the
//! final-position error, the inputs and their changes ([`qp`]), under the acceleration box, the
//! workspace position box and the scenario's velocity box at every step ([`workspace`]), and
//! on-demand separation constraints
//! ([`on_demand`]): at the first step where its own previous horizon comes within r_min = ξ_pr
//! of a neighbour's (ellipsoid E = diag(1, 1, c)), linearized and relaxed constraints at that
//! step for every neighbour within 3·r_min there, placed as the authors place them
//! ([`horizons`], [`Placement`]); a predicted violation switches to the collision weights
//! (S = 100, Q = 1000). An infeasible QP is retried with the relaxation doubled
//! ([`qp::solve_with_retries`]). One QP is solved per h; in between the plan's input is held.
//! Before the first QP the previous horizons are the authors' slow straight lines to the goals.
//! Every default is theirs; [`LuisQpParams`] documents each option that departs from them,
//! with the line it departs from, and [`LuisQpParams::time_consistent`] is swarmbench's
//! earlier configuration.
//!
//! Our extensions: obstacles (static or moving at constant velocity), as tangent half-spaces
//! checked in the same on-demand way (the authors handle agents only); the APF command
//! (Remark 4 of the paper) when a QP fails or an abort condition holds where the authors end
//! the run; an abort is reported as the step's status ([`workspace::Abort`]).
//!
//! The harness grid differs from the QP's: neighbours' broadcasts are read with their stage
//! inputs held exactly ([`horizons::exact_position_at`]), and the plan is reported resampled
//! to N stages of h_s = T/N ([`zoh::ZohPlan::resample`]).

pub mod horizons;
mod on_demand;
mod params;
mod qp;
mod step;
pub mod workspace;
mod zoh;

pub use on_demand::{ellipsoidal_distance, neighbour_separations, obstacle_separations, Separation};
pub use params::{InitialHorizon, LuisQpParams, Placement, Replan};
pub use qp::{size as qp_size, solve as solve_qp, solve_with_retries, QpData, QpError, QpSolution, Weights};
pub use step::terminal_weight;
pub use zoh::ZohPlan;

use crate::apf::Envelope;
use crate::error::FieldError;
use crate::geometry::Vec3;
use crate::planner::{BuildContext, Complexity, Observation, Plan, Planner, PlannerKind, PlannerParams, UavPlan, UavState};
use crate::scenario::{Horizon, Scenario};
use crate::timing::time_uav;

/// The registry's handle on the planner.
pub struct LuisQpKind;

impl PlannerKind for LuisQpKind {
    const NAME: &'static str = "luis_qp";
    const SUMMARY: &'static str =
        "Luis & Schoellig (2019) DMPC as their MATLAB comparison code: ZOH double integrator, h = 0.2 s, K = 15, on-demand relaxed separation constraints, workspace box, Clarabel QP";
    type Params = LuisQpParams;
    fn build(s: &Scenario, params: LuisQpParams, _ctx: &BuildContext) -> Result<Box<dyn Planner>, FieldError> {
        Ok(Box::new(LuisQp::new(s, params)?))
    }
}

/// One UAV's memory between steps.
#[derive(Debug, Clone)]
struct Agent {
    target: UavState,
    /// The last QP plan, if the last solve succeeded: the source of the own previous horizon.
    last: Option<step::Made>,
    /// The input applied at the last step, u_{−1} of the input-change cost.
    applied: Vec3,
}

/// The planner.
pub struct LuisQp {
    params: LuisQpParams,
    env: Envelope,
    horizon: Horizon,
    workspace: Option<(Vec3, Vec3)>,
    agents: Vec<Agent>,
    /// Whether no plan has been made yet (the initial horizons apply).
    first: bool,
    /// (variables, rows) of the largest QP built at the last step.
    last_size: (usize, usize),
}

impl LuisQp {
    pub fn new(s: &Scenario, params: LuisQpParams) -> Result<Self, FieldError> {
        PlannerParams::validate(&params)?;
        let agents = s
            .uavs
            .iter()
            .map(|u| Agent { target: UavState { p: u.target_position, v: u.target_velocity }, last: None, applied: Vec3::zeros() })
            .collect();
        let workspace = workspace::workspace(s, &params);
        Ok(Self {
            env: Envelope::from_scenario(s),
            horizon: s.horizon,
            workspace,
            agents,
            first: true,
            last_size: qp::size(params.steps, 0, params.velocity_box, workspace.is_some()),
            params,
        })
    }

    /// UAV i's plan (untimed: [`Planner::plan`] times each UAV).
    fn plan_one(&mut self, obs: &Observation<'_>, i: usize) -> Plan {
        step::plan(self, obs, i)
    }
}

impl Planner for LuisQp {
    fn plan(&mut self, obs: &Observation<'_>) -> Vec<UavPlan> {
        let prm = &self.params;
        self.last_size = qp::size(prm.steps, 0, prm.velocity_box, self.workspace.is_some());
        let plans = (0..obs.states.len()).map(|i| time_uav(|| self.plan_one(obs, i))).collect();
        self.first = false;
        plans
    }

    fn complexity(&self) -> Complexity {
        let (n, m) = self.last_size;
        Complexity {
            decision_vars: n,
            constraints: m,
            complexity: ((n + m) as f64).powi(3),
            expression: "(3K + n_ε + m)^3: the KKT system of the largest QP of the last step (3K inputs, n_ε relaxations, m = 6K per box on acceleration, position, velocity + 3n_ε inequality rows)".into(),
        }
    }
}

#[cfg(test)]
mod tests;
