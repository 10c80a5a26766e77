//! One UAV's step of [`LuisQp`]: follow the last plan between solves, or read the previous
//! horizons, check the abort conditions, build the on-demand constraints, solve (with the
//! relaxation retry) and check the next position.

use super::horizons::{self, broadcast_positions, linearization_points, straight_line};
use super::on_demand::{neighbour_separations, obstacle_separations};
use super::params::{InitialHorizon, Placement, Replan};
use super::qp::{self, solve_with_retries, QpData, Weights};
use super::workspace;
use super::zoh::ZohPlan;
use super::LuisQp;
use crate::apf;
use crate::geometry::Vec3;
use crate::planner::{Observation, Plan, SolveStatus};
use crate::timing::time_solver;

/// A QP plan and when it was made.
#[derive(Debug, Clone)]
pub(super) struct Made {
    pub plan: ZohPlan,
    pub t: f64,
    pub status: SolveStatus,
    pub objective: f64,
}

/// Q of the authors (`solveSoftDMPCbound.m:43-58`) on the final position error: `q_near` within
/// `near_goal_m` of the goal when no collision is predicted, `q_far` otherwise.
pub fn terminal_weight(distance_to_goal_m: f64, collision: bool, q_far: f64, q_near: f64, near_goal_m: f64) -> f64 {
    if !collision && distance_to_goal_m < near_goal_m {
        q_near
    } else {
        q_far
    }
}

/// Q and S of the authors (`solveSoftDMPCbound.m:43-58`): collision weights when a violation
/// is predicted, the larger Q within 1 m of the goal otherwise.
fn weights(lq: &LuisQp, p: &Vec3, target: &Vec3, collision: bool) -> Weights {
    let prm = &lq.params;
    Weights {
        q: terminal_weight((p - target).norm(), collision, prm.q_far, prm.q_near, prm.near_goal_m),
        r: prm.r,
        s: if collision { prm.s_collision } else { prm.s_free },
        relax_linear: prm.relax_linear,
        relax_quadratic: prm.relax_quadratic,
        relax_max: prm.relax_max_m.unwrap_or(lq.env.xi_pr),
    }
}

/// The APF command (no QP plan), with `status`.
fn backup(lq: &mut LuisQp, obs: &Observation<'_>, i: usize, status: SolveStatus) -> Plan {
    let target = lq.agents[i].target;
    let (input, prediction) = apf::backup(obs, i, &target, &lq.env, &lq.horizon, &lq.params.backup);
    lq.agents[i].last = None;
    lq.agents[i].applied = input;
    Plan { input, prediction, iterations: 0, evaluations: 0, status, objective: f64::NAN, solver_time: None, replanned: true }
}

pub(super) fn plan(lq: &mut LuisQp, obs: &Observation<'_>, i: usize) -> Plan {
    let prm = lq.params;
    let st = obs.states[i];
    let stages = lq.horizon.stages;
    let h_s = lq.horizon.horizon_s / stages as f64;
    let (h, k) = (prm.step_s, prm.steps);
    let elapsed = lq.agents[i].last.as_ref().map_or(0.0, |m| obs.time_s - m.t);
    // Between two solves, the plan's zero-order-hold profile is followed (no QP).
    // The step reports the status and objective of the plan it follows.
    if let (Replan::EveryH, Some(m)) = (prm.replan, &lq.agents[i].last)
        && elapsed < h - 1e-9
    {
        let input = m.plan.input_at(elapsed);
        let prediction = m.plan.resample(elapsed, st.p, st.v, stages, h_s);
        let plan = Plan {
            input,
            prediction,
            iterations: 0,
            evaluations: 0,
            status: m.status,
            objective: m.objective,
            solver_time: None,
            replanned: false,
        };
        lq.agents[i].applied = input;
        return plan;
    }
    // The previous horizons at now + j·h, j = 0…K: column 1 of the authors is j = 0.
    let straight = lq.first && prm.initial_horizon == InitialHorizon::StraightLine;
    let agent = &lq.agents[i];
    let own = horizons::own_positions(
        agent.last.as_ref().map(|m| &m.plan),
        elapsed,
        lq.first,
        prm.initial_horizon,
        st.p,
        st.v,
        agent.target.p,
        h,
        k,
        prm.initial_line_time_s,
    );
    let nbrs: Vec<Vec<Vec3>> = obs.neighbours[i]
        .iter()
        .map(|nb| match straight {
            true => straight_line(nb.trajectory.p[0], lq.agents[nb.id].target.p, h, k, prm.initial_line_time_s),
            false => broadcast_positions(&nb.trajectory, h, k),
        })
        .collect();
    let (c, r_min) = (prm.ellipsoid_c, lq.env.xi_pr);
    if prm.abort_checks {
        let current: Vec<Vec3> = nbrs.iter().map(|n| n[0]).collect();
        if workspace::collision(&st.p, &current, c, r_min, prm.abort_margin_m).is_some() {
            return backup(lq, obs, i, SolveStatus::Aborted);
        }
    }
    let placement = prm.constraint_placement;
    let own_lin = linearization_points(placement, &own);
    let nbr_lin: Vec<Vec<Vec3>> = nbrs.iter().map(|n| linearization_points(placement, n)).collect();
    let mut seps = neighbour_separations(&own_lin, &nbr_lin, c, r_min, prm.neighbour_radius_factor);
    // Obstacles (our extension) always sit time-consistently: their motion is known, and the
    // unshifted columns start at the current position, so a UAV grazing an obstacle would have
    // only step 1 constrained and the rest of its horizon free to cut through.
    let own_tc = linearization_points(Placement::TimeConsistent, &own);
    let times: Vec<f64> = (1..=k).map(|kk| kk as f64 * h).collect();
    let relax_max = prm.relax_max_m.unwrap_or(lq.env.xi_pr);
    seps.extend(obstacle_separations(&own_tc, obs.obstacles, &times, relax_max));
    let collision = !seps.is_empty();
    let agent = &lq.agents[i];
    let data = QpData {
        h,
        steps: k,
        p0: st.p,
        v0: st.v,
        u_prev: agent.applied,
        goal: agent.target.p,
        bounds: &lq.env.bounds,
        workspace: lq.workspace,
        velocity_box: prm.velocity_box,
        separations: &seps,
        weights: weights(lq, &st.p, &agent.target.p, collision),
    };
    let size = qp::size(k, seps.len(), prm.velocity_box, lq.workspace.is_some());
    lq.last_size = (lq.last_size.0.max(size.0), lq.last_size.1.max(size.1));
    let ((result, _solves), solver_time) = time_solver(|| solve_with_retries(&data, prm.max_solves));
    let Ok(sol) = result else {
        return backup(lq, obs, i, SolveStatus::Failed);
    };
    let zoh = ZohPlan { h, inputs: sol.inputs };
    let mut status = if sol.full_accuracy { SolveStatus::Converged } else { SolveStatus::Stalled };
    if prm.abort_checks {
        let next = zoh.positions(st.p, st.v)[1];
        if workspace::out_of_workspace(&next, lq.workspace, prm.abort_margin_m).is_some() {
            status = SolveStatus::Aborted;
        }
    }
    let prediction = zoh.resample(0.0, st.p, st.v, stages, h_s);
    let input = zoh.inputs[0];
    lq.agents[i].last = Some(Made { plan: zoh, t: obs.time_s, status, objective: sol.objective });
    lq.agents[i].applied = input;
    Plan {
        input,
        prediction,
        iterations: sol.iterations,
        evaluations: 0,
        status,
        objective: sol.objective,
        solver_time: Some(solver_time),
        replanned: true,
    }
}
