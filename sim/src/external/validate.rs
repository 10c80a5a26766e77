//! From a parsed `plan` reply to the harness's plans, checking everything the harness relies
//! on: the step echoed, one plan per UAV, N inputs and N + 1 positions and velocities, finite
//! numbers, sensible solve times. The first problem found is reported with where it is
//! (`uavs[1].prediction.p[3][2]`).

use super::messages::{PlanReply, UavReply};
use planners::geometry::Vec3;
use planners::planner::{SolveStatus, UavState};
use planners::trajectory::Trajectory;

/// One UAV's plan as the planner reported it, checked.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckedPlan {
    pub input: Vec3,
    pub prediction: Trajectory,
    pub status: SolveStatus,
    pub iterations: u32,
    pub evaluations: u32,
    /// NaN when the planner reports none.
    pub objective: f64,
    /// The planner's own time for this UAV, or else for the whole step.
    pub own_time_s: Option<f64>,
    pub replanned: bool,
}

/// A step's plans and the planner's own time for the step (reported, or the UAVs' sum).
#[derive(Debug, Clone, PartialEq)]
pub struct CheckedStep {
    pub plans: Vec<CheckedPlan>,
    pub own_time_s: Option<f64>,
}

/// The grid every prediction must be on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    pub stages: usize,
    pub h: f64,
}

/// Checks `reply` against the request of `step` with measured `states`.
pub fn check(reply: PlanReply, step: usize, states: &[UavState], grid: Grid) -> Result<CheckedStep, String> {
    if reply.step != step {
        return Err(format!("`step` is {}, expected {step} (the reply must echo the request's step)", reply.step));
    }
    if reply.uavs.len() != states.len() {
        return Err(format!("`uavs` has {} plans, expected one per UAV: {}", reply.uavs.len(), states.len()));
    }
    let step_time = reply.solve_time_s.map(|t| seconds("solve_time_s", t)).transpose()?;
    let plans = reply
        .uavs
        .into_iter()
        .zip(states)
        .enumerate()
        .map(|(i, (u, s))| check_uav(u, s, grid, step_time, &format!("uavs[{i}]")))
        .collect::<Result<Vec<_>, _>>()?;
    let own_time_s = step_time.or_else(|| {
        let times: Option<Vec<f64>> = plans.iter().map(|p| p.own_time_s).collect();
        times.map(|t| t.iter().sum())
    });
    Ok(CheckedStep { plans, own_time_s })
}

fn check_uav(u: UavReply, state: &UavState, grid: Grid, step_time: Option<f64>, at: &str) -> Result<CheckedPlan, String> {
    let input = vec3(&format!("{at}.input"), &u.input)?;
    let n = grid.stages;
    let pr = u.prediction;
    let list = |name: &str, xs: &[[f64; 3]], len: usize| -> Result<Vec<Vec3>, String> {
        let field = format!("{at}.prediction.{name}");
        if xs.len() != len {
            return Err(format!("`{field}` has {} entries, expected {len} (N = {n} stages)", xs.len()));
        }
        xs.iter().enumerate().map(|(q, x)| vec3(&format!("{field}[{q}]"), x)).collect()
    };
    let a = list("a", &pr.a, n)?;
    let prediction = match (pr.p, pr.v) {
        (None, None) => Trajectory::rollout(state.p, state.v, a, grid.h),
        (Some(p), Some(v)) => Trajectory { h: grid.h, p: list("p", &p, n + 1)?, v: list("v", &v, n + 1)?, a },
        _ => {
            return Err(format!("`{at}.prediction` must give both `p` and `v`, or neither (then `a` is rolled out)"));
        }
    };
    let objective = match u.objective {
        Some(x) if !x.is_finite() => {
            return Err(format!("`{at}.objective` is {x}, expected a finite number"));
        }
        Some(x) => x,
        None => f64::NAN,
    };
    let own = u.solve_time_s.map(|t| seconds(&format!("{at}.solve_time_s"), t)).transpose()?;
    Ok(CheckedPlan {
        input,
        prediction,
        status: u.status,
        iterations: u.iterations,
        evaluations: u.evaluations,
        objective,
        own_time_s: own.or(step_time),
        replanned: u.replanned,
    })
}

fn vec3(field: &str, x: &[f64; 3]) -> Result<Vec3, String> {
    match x.iter().position(|c| !c.is_finite()) {
        Some(k) => Err(format!("`{field}[{k}]` is {}, expected a finite number", x[k])),
        None => Ok(Vec3::new(x[0], x[1], x[2])),
    }
}

/// The longest `timeout_s` or `startup_timeout_s` accepted (a day), and so the longest solve
/// time a planner may report.
pub const MAX_TIMEOUT_S: f64 = 86_400.0;

/// A reported solve time: at least 0 and at most the longest timeout (a reply that took
/// longer would have been refused as late).
fn seconds(field: &str, t: f64) -> Result<f64, String> {
    let max = MAX_TIMEOUT_S;
    if t.is_finite() && (0.0..=max).contains(&t) {
        Ok(t)
    } else {
        Err(format!("`{field}` is {t:e}, expected a number of seconds in [0, {max}]"))
    }
}
