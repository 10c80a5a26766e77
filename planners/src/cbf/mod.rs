//! CBF — a nominal controller filtered by the double-integrator safety barrier certificates
//! of Wang, Ames & Egerstedt ("Safety barrier certificates for collisions-free multirobot
//! systems", T-RO 2017).
//!
//! Each UAV, at every control step: the nominal input is the PD attraction toward its goal
//! ([`crate::apf::attraction`], no repulsions); the filter ([`qp::filter`], Clarabel) returns the
//! input closest to it that meets, for every neighbour it hears, its share (one half) of the
//! pairwise certificate, for every cylinder the obstacle certificate (horizontal, the UAV
//! taking all of it), and the acceleration box tightened so that the velocity stays in its
//! box over Δ ([`barrier`]). The certificates are evaluated at the current states: neighbours
//! at their broadcast's first node, obstacles at their current axis and velocity.
//!
//! The certificate keeps h ≥ 0 in continuous time; the plant holds the input for Δ, so h can
//! dip below zero by O(Δ²) between two filters (`sim/tests/baselines.rs` measures it on a
//! dense swap). When the certificates are infeasible together with the box, each gets a slack
//! and the least-violating input flies: such a step is reported `failed`, as is a filter that
//! Clarabel cannot solve at all (the APF backup flies then).
//!
//! The prediction holds the filtered input for the first stage and rolls the boxed nominal law
//! out after it (no certificate on the later stages).

pub mod barrier;
mod params;
pub mod qp;

pub use barrier::Pair;
pub use params::CbfParams;
pub use qp::{filter, Filtered};

use crate::apf::{self, ApfParams, Envelope};
use crate::error::FieldError;
use crate::geometry::Vec3;
use crate::planner::{BuildContext, Complexity, Observation, Plan, Planner, PlannerKind, PlannerParams, SolveStatus, UavPlan, UavState};
use crate::scenario::{Bounds, Horizon, Scenario};
use crate::timing::{time_solver, time_uav};
use crate::trajectory::Trajectory;

/// The registry's handle on the planner.
pub struct CbfKind;

impl PlannerKind for CbfKind {
    const NAME: &'static str = "cbf";
    const SUMMARY: &'static str = "safety barrier certificates (Wang, Ames & Egerstedt 2017): PD nominal filtered per UAV by a QP with pairwise and obstacle double-integrator barriers, Clarabel";
    type Params = CbfParams;
    fn build(s: &Scenario, params: CbfParams, _ctx: &BuildContext) -> Result<Box<dyn Planner>, FieldError> {
        Ok(Box::new(Cbf::new(s, params)?))
    }
}

/// The largest braking acceleration available in every direction in the box `b`, m/s².
pub fn ball_radius(b: &Bounds) -> f64 {
    (0..3).map(|k| b.a_max[k].min(-b.a_min[k])).fold(f64::INFINITY, f64::min)
}

/// The acceleration box tightened so that v + a·dt stays in the velocity box; where both cannot
/// hold, the bound that brings v back fastest (as [`apf::clip`]).
pub fn input_box(v: &Vec3, b: &Bounds, dt: f64) -> (Vec3, Vec3) {
    let (mut lo, mut hi) = (b.a_min, b.a_max);
    for k in 0..3 {
        let (l, h) = (b.a_min[k].max((b.v_min[k] - v[k]) / dt), b.a_max[k].min((b.v_max[k] - v[k]) / dt));
        (lo[k], hi[k]) = if l <= h {
            (l, h)
        } else if v[k] > b.v_max[k] {
            (b.a_min[k], b.a_min[k])
        } else {
            (b.a_max[k], b.a_max[k])
        };
    }
    (lo, hi)
}

/// The planner.
pub struct Cbf {
    params: CbfParams,
    nominal: ApfParams,
    env: Envelope,
    horizon: Horizon,
    alpha: f64,
    targets: Vec<UavState>,
    /// Certificates of the largest filter of the last step.
    last_rows: usize,
}

impl Cbf {
    pub fn new(s: &Scenario, params: CbfParams) -> Result<Self, FieldError> {
        params.validate()?;
        let alpha = params.alpha_m_s2.unwrap_or_else(|| ball_radius(&s.bounds));
        if alpha.is_nan() || alpha <= 0.0 {
            return Err(FieldError::new(
                "bounds.a_max",
                "cbf needs an acceleration box that contains a ball about 0 (braking in every direction)",
            ));
        }
        let nominal = ApfParams { k_p: params.k_p, k_v: params.k_v, max_attraction: params.max_nominal, ..ApfParams::default() };
        Ok(Self {
            env: Envelope::from_scenario(s),
            horizon: s.horizon,
            alpha,
            targets: s.uavs.iter().map(|u| UavState { p: u.target_position, v: u.target_velocity }).collect(),
            last_rows: 0,
            nominal,
            params,
        })
    }

    /// UAV i's certificates (n, b) at this step.
    pub fn certificates(&self, obs: &Observation<'_>, i: usize) -> Vec<(Vec3, f64)> {
        let st = obs.states[i];
        let gamma = self.params.gamma;
        let mut rows: Vec<(Vec3, f64)> = obs.neighbours[i]
            .iter()
            .map(|nb| {
                let pair = Pair {
                    dp: st.p - nb.trajectory.position_at(0.0),
                    dv: st.v - nb.trajectory.v[0],
                    ds: self.env.xi_pr,
                    a: 2.0 * self.alpha,
                };
                let (n, b) = pair.constraint(gamma);
                (n, 0.5 * b)
            })
            .collect();
        rows.extend(obs.obstacles.iter().map(|o| {
            let dp = Vec3::new(st.p.x - o.center[0], st.p.y - o.center[1], 0.0);
            let dv = Vec3::new(st.v.x - o.velocity[0], st.v.y - o.velocity[1], 0.0);
            Pair { dp, dv, ds: o.radius, a: self.alpha }.constraint(gamma)
        }));
        rows
    }

    fn nominal_input(&self, s: &UavState, i: usize, dt: f64) -> Vec3 {
        let raw = apf::attraction(s, &self.targets[i], &self.nominal);
        let raw = if raw.iter().all(|x| x.is_finite()) { raw } else { Vec3::zeros() };
        apf::clip(&raw, &s.v, &self.env.bounds, dt)
    }

    fn plan_one(&self, obs: &Observation<'_>, i: usize) -> (Plan, usize) {
        let st = obs.states[i];
        let dt = self.horizon.control_period_s;
        let u_nom = apf::attraction(&st, &self.targets[i], &self.nominal);
        let rows = self.certificates(obs, i);
        let (lo, hi) = input_box(&st.v, &self.env.bounds, dt);
        let (filtered, solver_time) = time_solver(|| filter(&u_nom, &rows, &lo, &hi, self.params.slack_weight));
        let (input, iterations, status) = match filtered {
            Filtered::Safe { u, iterations, full_accuracy } => {
                (u, iterations, if full_accuracy { SolveStatus::Converged } else { SolveStatus::Stalled })
            }
            Filtered::Relaxed { u, iterations, .. } => (u, iterations, SolveStatus::Failed),
            Filtered::Failed => {
                let (u, _) = apf::backup(obs, i, &self.targets[i], &self.env, &self.horizon, &ApfParams::default());
                (u, 0, SolveStatus::Failed)
            }
        };
        // The box once more: an interior-point solution may sit a rounding error outside it.
        let input = crate::dynamics::clamp_box(&input, &lo, &hi);
        let n = self.horizon.stages;
        let h = self.horizon.horizon_s / n as f64;
        let mut s = st;
        let mut a = Vec::with_capacity(n);
        for q in 0..n {
            let aq = if q == 0 { input } else { self.nominal_input(&s, i, h) };
            (s.p, s.v) = crate::dynamics::euler_step(&s.p, &s.v, &aq, h);
            a.push(aq);
        }
        let prediction = Trajectory::rollout(st.p, st.v, a, h);
        (
            Plan {
                input,
                prediction,
                iterations,
                evaluations: 0,
                status,
                objective: (input - u_nom).norm_squared(),
                solver_time: Some(solver_time),
                replanned: true,
            },
            rows.len(),
        )
    }
}

impl Planner for Cbf {
    fn plan(&mut self, obs: &Observation<'_>) -> Vec<UavPlan> {
        let mut largest = 0;
        let plans = (0..obs.states.len())
            .map(|i| {
                time_uav(|| {
                    let (plan, rows) = self.plan_one(obs, i);
                    largest = largest.max(rows);
                    plan
                })
            })
            .collect();
        self.last_rows = largest;
        plans
    }

    fn complexity(&self) -> Complexity {
        let m = self.last_rows + 6;
        Complexity {
            decision_vars: 3,
            constraints: m,
            complexity: ((3 + m) as f64).powi(3),
            expression:
                "(3 + N_nbr + N_obs + 6)^3: the KKT system of one filter (3 inputs, one certificate per neighbour and obstacle, 6 box rows)"
                    .into(),
        }
    }
}

#[cfg(test)]
mod tests;
