//! CBF — a nominal controller filtered by the double-integrator safety barrier certificates
//! of Wang, Ames & Egerstedt ("Safety barrier certificates for collisions-free multirobot
//! systems", T-RO 2017).
//!
//! Each UAV, at every control step: the nominal input is the PD attraction toward its goal
//! ([`crate::apf::attraction`], no repulsions); the filter ([`qp::filter`]: Clarabel, with a
//! dual active-set fallback) returns the input closest to it that meets, for every neighbour it
//! hears, its share of the pairwise certificate, for every cylinder the obstacle certificate
//! (horizontal, the UAV taking all of it), and the acceleration box tightened so that the
//! velocity stays in its box over Δ ([`barrier`]). The certificates are evaluated at the
//! current states: neighbours at their broadcast's first node, obstacles at their current axis
//! and velocity. The braking accelerations of a pair are each UAV's capability along the
//! pair's line within the acceleration box ([`capability`]), UAV i's share of b being its own
//! capability over the pair's sum; `alpha_m_s2` overrides them with one constant.
//!
//! The certificate keeps h ≥ 0 in continuous time; the plant holds the input for Δ, so h can
//! dip below zero by O(Δ²) between two filters (`sim/tests/baselines.rs` measures it on a
//! dense swap). When the certificates are infeasible together with the box, each gets a slack
//! and the least-violating input flies: such a step is reported `failed` when a certificate is
//! violated by more than [`NEGLIGIBLE_SLACK`], `stalled` otherwise; a filter that no method
//! solves at all flies the APF backup (`failed`).
//!
//! Symmetric configurations (two UAVs swapping exactly head-on, a ring swapping through its
//! centre) can stop in a deadlock: the filtered input is the nominal's projection, and when the
//! nominals of a symmetric group cancel along the certificates' normals every UAV comes to rest
//! on its barrier. Wang, Ames & Egerstedt (T-RO 2017) discuss this deadlock of symmetric
//! configurations as a property of the method; the filter here adds nothing to break it.
//!
//! The prediction holds the filtered input for the first stage and rolls the boxed nominal law
//! out after it (no certificate on the later stages).

pub mod active_set;
pub mod barrier;
pub mod capability;
mod params;
pub mod qp;

pub use barrier::{Certificate, Pair};
pub use capability::Capability;
pub use params::CbfParams;
pub use qp::{filter, Filtered};

/// A relaxed filter whose largest certificate violation is at most this, m/s², is reported
/// `stalled`, not `failed`: the certificates then hold to within 10⁻⁶ m/s² of relative
/// acceleration, so h loses at most 10⁻⁶·Δ (4·10⁻⁸ m/s at the field's Δ = 0.04 s) over a held
/// input, orders below the O(Δ²) dip that holding the input already allows. Such a filter is
/// empty by less than the barrier's own discretisation error, not by a conflict of the
/// certificates, and the input flown is the planner's own.
pub const NEGLIGIBLE_SLACK: f64 = 1e-6;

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

/// The largest braking acceleration available in every direction in the box `b`, m/s²: positive
/// iff the box brakes in every direction.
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
    braking: Capability,
    targets: Vec<UavState>,
    /// Certificates of the largest filter of the last step.
    last_rows: usize,
}

impl Cbf {
    pub fn new(s: &Scenario, params: CbfParams) -> Result<Self, FieldError> {
        params.validate()?;
        let braking = params.alpha_m_s2.map_or_else(|| Capability::of_box(&s.bounds), Capability::Constant);
        let brakes = ball_radius(&s.bounds);
        if params.alpha_m_s2.is_none() && (brakes.is_nan() || brakes <= 0.0) {
            return Err(FieldError::new(
                "bounds.a_max",
                "cbf needs an acceleration box that contains a ball about 0 (braking in every direction)",
            ));
        }
        let nominal = ApfParams { k_p: params.k_p, k_v: params.k_v, max_attraction: params.max_nominal, ..ApfParams::default() };
        Ok(Self {
            env: Envelope::from_scenario(s),
            horizon: s.horizon,
            braking,
            targets: s.uavs.iter().map(|u| UavState { p: u.target_position, v: u.target_velocity }).collect(),
            last_rows: 0,
            nominal,
            params,
        })
    }

    /// UAV i's certificates (n, b) at this step.
    pub fn certificates(&self, obs: &Observation<'_>, i: usize) -> Vec<(Vec3, f64)> {
        let st = obs.states[i];
        let (gamma, c) = (self.params.gamma, &self.braking);
        let mut rows: Vec<(Vec3, f64)> = obs.neighbours[i]
            .iter()
            .map(|nb| {
                let (dp, dv) = (st.p - nb.trajectory.position_at(0.0), st.v - nb.trajectory.v[0]);
                Certificate::new(dp, dv, self.env.xi_pr, c, Some(c)).row(gamma)
            })
            .collect();
        rows.extend(obs.obstacles.iter().map(|o| {
            let dp = Vec3::new(st.p.x - o.center[0], st.p.y - o.center[1], 0.0);
            let dv = Vec3::new(st.v.x - o.velocity[0], st.v.y - o.velocity[1], 0.0);
            Certificate::new(dp, dv, o.radius, c, None).row(gamma)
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
            Filtered::Safe { u, iterations, .. } => (u, iterations, SolveStatus::Converged),
            Filtered::Relaxed { u, iterations, max_slack, .. } => {
                (u, iterations, if max_slack <= NEGLIGIBLE_SLACK { SolveStatus::Stalled } else { SolveStatus::Failed })
            }
            Filtered::Failed => {
                let (u, _) = apf::backup(obs, i, &self.targets[i], &self.env, &self.horizon, &ApfParams::default());
                (u, 0, SolveStatus::Failed)
            }
        };
        // The box once more: a solution may sit a rounding error outside it.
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
mod solver_tests;
#[cfg(test)]
mod tests;
