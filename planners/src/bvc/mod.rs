//! BVC — buffered Voronoi cells (Zhou, Wang, Bandyopadhyay, Schwager, "Fast, on-line collision
//! avoidance for dynamic vehicles using buffered Voronoi cells", RA-L 2017), with each UAV's
//! MPC constrained to its cell.
//!
//! Every h (0.2 s), all UAVs at once: each computes its cell from the current positions of the
//! neighbours it hears ([`cell`]), and solves `luis_qp`'s QP (same zero-order-hold double
//! integrator, horizon, cost and boxes; Clarabel) with every position p_1…p_K of its horizon
//! constrained to the cell and outside the obstacles' tangent half-spaces — the paper's
//! receding-horizon extension to higher-order dynamics. Between two solves the plan's inputs
//! are followed. Since every UAV stays in its own cell over the horizon, separations ≥ ξ_pr
//! hold at the QP's steps; between them the parabolic arcs may leave a convex cell by the
//! arc's sagitta (≤ a_max h²/8 = 2.5 mm at 0.5 m/s²).
//!
//! Deadlock (the paper's right-hand rule, [`cell::right_hand_goal`]): a UAV slower than
//! `deadlock_speed_m_s`, farther than the termination tolerance from its goal and within
//! `face_tolerance_m` of a neighbour's face takes, for `right_hand_hold_s`, a temporary goal to
//! the right along that face.
//!
//! The terminal weight is `luis_qp`'s rule ([`crate::luis_qp::terminal_weight`]): Q = 1000, and
//! 10000 within 1 m of the goal the QP steers to.
//!
//! A QP infeasible in its cell (the double integrator may not brake in time when a cell
//! shrinks) does what the method does without a new plan: the UAV keeps following its last
//! feasible plan while that plan still covers the present (made less than K·h ago), else it
//! brakes ([`brake::braking_plan`]) and follows that. Either step is reported `stalled`: the
//! planner flies its own plan, not a backup law. Only a QP Clarabel cannot take at all
//! (non-finite data or solution) flies the APF backup, reported `failed`.

mod brake;
pub mod cell;
mod params;

pub use params::BvcParams;

use crate::apf::{self, Envelope};
use crate::error::FieldError;
use crate::geometry::Vec3;
use crate::luis_qp::{solve_qp, terminal_weight, QpData, QpError, Weights, ZohPlan};
use crate::planner::{BuildContext, Complexity, Observation, Plan, Planner, PlannerKind, PlannerParams, SolveStatus, UavPlan, UavState};
use crate::scenario::{Horizon, Scenario};
use crate::timing::{time_solver, time_uav, Elapsed};

/// The registry's handle on the planner.
pub struct BvcKind;

impl PlannerKind for BvcKind {
    const NAME: &'static str = "bvc";
    const SUMMARY: &'static str = "buffered Voronoi cells (Zhou et al. 2017): luis_qp's MPC with every horizon position in the UAV's cell, right-hand deadlock rule, Clarabel QP";
    type Params = BvcParams;
    fn build(s: &Scenario, params: BvcParams, _ctx: &BuildContext) -> Result<Box<dyn Planner>, FieldError> {
        Ok(Box::new(Bvc::new(s, params)?))
    }
}

/// One UAV's memory between solves.
#[derive(Debug, Clone)]
struct Agent {
    target: UavState,
    /// The plan being followed, when it was made, and how its solve ended.
    last: Option<(ZohPlan, f64, SolveStatus, f64)>,
    /// The right-hand rule's temporary goal and until when it holds.
    detour: Option<(Vec3, f64)>,
    applied: Vec3,
}

/// The planner.
pub struct Bvc {
    params: BvcParams,
    env: Envelope,
    horizon: Horizon,
    tolerance_m: f64,
    agents: Vec<Agent>,
    /// Time of the last synchronous solve.
    last_solve_s: Option<f64>,
    /// (variables, rows) of the largest QP of the last solve.
    last_size: (usize, usize),
}

impl Bvc {
    pub fn new(s: &Scenario, params: BvcParams) -> Result<Self, FieldError> {
        params.validate()?;
        let agents = s
            .uavs
            .iter()
            .map(|u| Agent {
                target: UavState { p: u.target_position, v: u.target_velocity },
                last: None,
                detour: None,
                applied: Vec3::zeros(),
            })
            .collect();
        Ok(Self {
            env: Envelope::from_scenario(s),
            horizon: s.horizon,
            tolerance_m: s.termination.tolerance_m,
            agents,
            last_solve_s: None,
            last_size: (0, 0),
            params,
        })
    }

    /// The farthest a UAV can get from its position over the horizon with the velocity box, m.
    fn reach(&self, v0: &Vec3) -> f64 {
        let b = &self.env.bounds;
        let vmax = Vec3::new(b.v_max.x.max(-b.v_min.x), b.v_max.y.max(-b.v_min.y), b.v_max.z.max(-b.v_min.z)).norm();
        vmax.max(v0.norm()) * self.params.step_s * self.params.steps as f64
    }

    /// The plan being followed, at time `now_s`.
    fn follow(&self, i: usize, st: &UavState, now_s: f64) -> Option<Plan> {
        let (plan, made_s, status, objective) = self.agents[i].last.as_ref()?;
        let elapsed = now_s - made_s;
        let n = self.horizon.stages;
        let prediction = plan.resample(elapsed, st.p, st.v, n, self.horizon.horizon_s / n as f64);
        Some(Plan {
            input: plan.input_at(elapsed),
            prediction,
            iterations: 0,
            evaluations: 0,
            status: *status,
            objective: *objective,
            solver_time: None,
            replanned: false,
        })
    }

    fn solve_one(&mut self, obs: &Observation<'_>, i: usize) -> Plan {
        let prm = self.params;
        let st = obs.states[i];
        let nbrs: Vec<Vec3> = obs.neighbours[i].iter().map(|nb| nb.trajectory.position_at(0.0)).collect();
        let reach = self.reach(&st.v);
        let faces = cell::neighbour_faces(&st.p, &nbrs, self.env.xi_pr, reach);
        let agent = &mut self.agents[i];
        if agent.detour.is_some_and(|(_, until)| obs.time_s >= until) {
            agent.detour = None;
        }
        let far = (st.p - agent.target.p).norm() > self.tolerance_m;
        if agent.detour.is_none() && far && st.v.norm() < prm.deadlock_speed_m_s {
            let goal = cell::right_hand_goal(&st.p, &faces, prm.face_tolerance_m, prm.right_hand_offset_m);
            agent.detour = goal.map(|g| (g, obs.time_s + prm.right_hand_hold_s));
        }
        let goal = agent.detour.map_or(agent.target.p, |(g, _)| g);
        let seps = cell::constraints(&st.p, &faces, obs.obstacles, prm.step_s, prm.steps, reach, prm.cell_relaxation_m);
        let data = QpData {
            h: prm.step_s,
            steps: prm.steps,
            p0: st.p,
            v0: st.v,
            u_prev: agent.applied,
            goal,
            bounds: &self.env.bounds,
            workspace: None,
            velocity_box: true,
            separations: &seps,
            weights: Weights {
                // No collision is predicted: the cell keeps the plan apart.
                q: terminal_weight((st.p - goal).norm(), false, prm.q_far, prm.q_near, prm.near_goal_m),
                r: prm.r,
                s: prm.s,
                relax_linear: prm.relax_linear,
                relax_quadratic: 0.0,
                relax_max: prm.cell_relaxation_m,
            },
        };
        let size = crate::luis_qp::qp_size(prm.steps, seps.len(), true, false);
        self.last_size = (self.last_size.0.max(size.0), self.last_size.1.max(size.1));
        let (result, solver_time) = time_solver(|| solve_qp(&data));
        let agent = &mut self.agents[i];
        match result {
            Ok(sol) => {
                let status = if sol.full_accuracy { SolveStatus::Converged } else { SolveStatus::Stalled };
                let zoh = ZohPlan { h: prm.step_s, inputs: sol.inputs };
                let n = self.horizon.stages;
                let prediction = zoh.resample(0.0, st.p, st.v, n, self.horizon.horizon_s / n as f64);
                let input = zoh.inputs[0];
                agent.last = Some((zoh, obs.time_s, status, sol.objective));
                agent.applied = input;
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
            Err(QpError::Status(_)) => self.keep_or_brake(obs.time_s, i, &st, solver_time),
            Err(_) => {
                let (input, prediction) = apf::backup(obs, i, &agent.target, &self.env, &self.horizon, &prm.backup);
                agent.last = None;
                agent.applied = input;
                Plan::backup(input, prediction, Some(solver_time))
            }
        }
    }

    /// After an infeasible cell QP: the last plan while it covers `now_s` (made less than K·h
    /// ago), else a braking plan made now; either reported `stalled`.
    fn keep_or_brake(&mut self, now_s: f64, i: usize, st: &UavState, solver_time: Elapsed) -> Plan {
        let prm = self.params;
        let plan_s = prm.step_s * prm.steps as f64;
        let agent = &mut self.agents[i];
        match agent.last.as_mut() {
            Some((_, made_s, status, _)) if now_s - *made_s < plan_s - 1e-9 => *status = SolveStatus::Stalled,
            _ => {
                let brake = brake::braking_plan(&st.v, &self.env.bounds, prm.step_s, prm.steps);
                agent.last = Some((brake, now_s, SolveStatus::Stalled, f64::NAN));
            }
        }
        let plan = self.follow(i, st, now_s).expect("a plan was just kept or made");
        self.agents[i].applied = plan.input;
        Plan { solver_time: Some(solver_time), replanned: true, ..plan }
    }
}

impl Planner for Bvc {
    fn plan(&mut self, obs: &Observation<'_>) -> Vec<UavPlan> {
        let solve = self.last_solve_s.is_none_or(|t| obs.time_s - t >= self.params.step_s - 1e-9);
        if solve {
            self.last_solve_s = Some(obs.time_s);
            self.last_size = (0, 0);
        }
        (0..obs.states.len())
            .map(|i| {
                time_uav(|| {
                    let st = obs.states[i];
                    let followed = if solve { None } else { self.follow(i, &st, obs.time_s) };
                    match followed {
                        Some(plan) => {
                            self.agents[i].applied = plan.input;
                            plan
                        }
                        None if solve => self.solve_one(obs, i),
                        // Clarabel could not take the last QP: the backup law flies until the
                        // next solve.
                        None => {
                            let (input, prediction) =
                                apf::backup(obs, i, &self.agents[i].target, &self.env, &self.horizon, &self.params.backup);
                            self.agents[i].applied = input;
                            Plan::backup(input, prediction, None)
                        }
                    }
                })
            })
            .collect()
    }

    fn complexity(&self) -> Complexity {
        let (n, m) = self.last_size;
        Complexity {
            decision_vars: n,
            constraints: m,
            complexity: ((n + m) as f64).powi(3),
            expression: "(3K + K·(N_face + N_obs) + m)^3: the KKT system of the largest QP of the last solve (3K inputs, one relaxation per cell constraint; 6K box rows on acceleration and velocity, 3 rows per cell constraint)".into(),
        }
    }
}

#[cfg(test)]
mod tests;
