//! Hybrid A* — the search-based baseline of the paper's Table 2 (Dolgov, Thrun, Montemerlo,
//! Diebel, IJRR 2010), planar (x, y, heading) as the paper runs it.
//!
//! At every replan each UAV searches a path from its current state to its target
//! (`search.rs`): forward arc primitives at the cruise speed with curvature bounded by the
//! lateral acceleration limit, a holonomic-with-obstacles heuristic, and an analytic Dubins
//! shot to the goal. With `prioritized` (the default) UAV k also avoids the timed paths UAVs
//! < k planned this step, as moving discs of radius ξ_pr, so the swarm is collision-free by
//! construction: the planner sees the whole swarm, as a prioritized planner must, and uses its
//! own full paths rather than the horizon-long broadcasts. The path gets a trapezoidal speed
//! profile (`timing.rs`) and a saturated feed-forward + PD tracker (`tracker.rs`) turns it into
//! the acceleration applied for Δ, with altitude held by a PD on z. The reported prediction is
//! the tracker's closed-loop roll-out over the horizon, on the scenario's stage grid.
//!
//! When a search fails (start or goal in collision, no path within the limits) the UAV keeps
//! tracking its last path — or holds its position if it has none — and the step reports
//! [`SolveStatus::NoPath`]. Steps without a replan (`replan_every` > 1) report `Converged` and
//! zero iterations. Every step's compute time covers the search (if any), the speed profile and
//! the tracker's command and roll-out ([`crate::timing`]); `solver_time_s` is the search alone,
//! 0 on steps without one.

mod clearance;
mod dubins;
mod heuristic;
mod params;
mod primitives;
mod search;
mod side_table;
mod timing;
mod tracker;

#[cfg(test)]
mod tests;

pub use params::HybridAstarParams;

use crate::error::FieldError;
use crate::geometry::Vec3;
use crate::obstacle::ObstacleSnapshot;
use crate::planner::{BuildContext, Complexity, Observation, Plan, Planner, PlannerKind, SolveStatus, UavPlan, UavState};
use crate::scenario::Scenario;
use crate::timing::{time_solver, time_uav, Elapsed};
use clearance::{Clearance, Mover};
use heuristic::{holonomic, Circle, Grid};
use primitives::{primitive_set, Arc, Penalties, Pose};
use search::{search, Problem, SearchConfig};
use timing::{SpeedProfile, TimedPath};
use tracker::Tracker;

/// The registry's handle on the planner.
pub struct HybridAstarKind;

impl PlannerKind for HybridAstarKind {
    const NAME: &'static str = "hybrid_astar";
    const SUMMARY: &'static str = "Hybrid A* (Dolgov et al. 2010), planar, prioritized, tracked by feed-forward + PD; replans every step";
    type Params = HybridAstarParams;
    fn build(s: &Scenario, params: HybridAstarParams, _ctx: &BuildContext) -> Result<Box<dyn Planner>, FieldError> {
        Ok(Box::new(HybridAstar::new(s, params)?))
    }
}

/// The largest search grid accepted (cells), so that a tiny `cell_m` is an error, not an
/// allocation the machine cannot make.
const MAX_CELLS: usize = 4_000_000;

/// A path being tracked, planned at simulated time `t0`.
#[derive(Debug, Clone)]
struct Reference {
    path: TimedPath,
    t0: f64,
}

/// The holonomic heuristic of the last search, reused while grid, goal and obstacles are
/// unchanged (always, with static obstacles).
#[derive(Debug, Clone)]
struct HeuristicCache {
    grid: Grid,
    goal: [f64; 2],
    circles: Vec<Circle>,
    values: Vec<f64>,
}

/// One UAV's planner state.
#[derive(Debug, Clone)]
struct Agent {
    target: Vec3,
    reference: Option<Reference>,
    /// Control steps since the last search.
    since_replan: usize,
    cache: Option<HeuristicCache>,
}

/// A successful replan: the new path, its search cost and the expansions it took.
struct Replanned {
    path: TimedPath,
    cost: f64,
    expansions: usize,
}

/// The planner.
pub struct HybridAstar {
    params: HybridAstarParams,
    config: SearchConfig,
    tracker: Tracker,
    /// Covers the scenario's UAVs, targets and obstacles plus the margin.
    grid: Grid,
    stages: usize,
    h: f64,
    xi_pr: f64,
    agents: Vec<Agent>,
    n_obstacles: usize,
}

impl HybridAstar {
    pub fn new(s: &Scenario, params: HybridAstarParams) -> Result<Self, FieldError> {
        crate::planner::PlannerParams::validate(&params)?;
        let b = &s.bounds;
        let v_h = [b.v_max.x, b.v_max.y, -b.v_min.x, -b.v_min.y].into_iter().fold(f64::INFINITY, f64::min);
        let a_h = [b.a_max.x, b.a_max.y, -b.a_min.x, -b.a_min.y].into_iter().fold(f64::INFINITY, f64::min);
        if !(v_h.is_finite() && v_h > 0.0) {
            return Err(FieldError::new("bounds.v_max", "Hybrid A* needs a positive horizontal speed bound"));
        }
        if !(a_h.is_finite() && a_h > 0.0) {
            return Err(FieldError::new("bounds.a_max", "Hybrid A* needs a positive horizontal acceleration bound"));
        }
        let cruise_speed = params.speed_fraction * v_h;
        let kappa_max = params.lateral_accel_fraction * a_h / (cruise_speed * cruise_speed);
        let config = SearchConfig {
            heading_bins: params.heading_bins,
            primitives: primitive_set(kappa_max, params.steering_levels, params.step_m),
            kappa_max,
            penalties: Penalties {
                turn: params.turn_penalty,
                steer_change: params.steer_change_penalty,
                direction_change: params.direction_change_penalty,
            },
            cruise_speed,
            accel: params.longitudinal_accel_fraction * a_h,
            shot_interval: params.shot_interval,
            shot_headings: params.shot_headings,
            shot_max_detour: params.shot_max_detour,
            shot_candidates: params.shot_candidates,
            goal_radius: params.goal_radius_m,
            heuristic_weight: params.heuristic_weight,
            max_expansions: params.max_expansions,
        };
        let points = s.uavs.iter().flat_map(|u| [[u.position.x, u.position.y], [u.target_position.x, u.target_position.y]]);
        let grid = covering_grid(points, &s.obstacles.iter().map(|o| (o.center, o.radius)).collect::<Vec<_>>(), &params)?;
        let tracker = Tracker { kp: params.kp, kd: params.kd, kp_z: params.kp_z, kd_z: params.kd_z, a_min: b.a_min, a_max: b.a_max };
        let agents = s.uavs.iter().map(|u| Agent { target: u.target_position, reference: None, since_replan: 0, cache: None }).collect();
        Ok(Self {
            params,
            config,
            tracker,
            grid,
            stages: s.horizon.stages,
            h: s.stage_step_s(),
            xi_pr: s.safety.xi_pr,
            agents,
            n_obstacles: s.obstacles.len(),
        })
    }

    /// Searches a new path for UAV `i`; `higher` are the references of the UAVs it yields to.
    /// On failure, returns the expansions spent.
    fn replan(
        &self,
        agent: &mut Agent,
        state: &UavState,
        obstacles: &[ObstacleSnapshot],
        higher: &[Mover<'_>],
    ) -> Result<Replanned, usize> {
        let pr = &self.params;
        let cfg = &self.config;
        let goal = [agent.target.x, agent.target.y];
        let (dx, dy) = (goal[0] - state.p.x, goal[1] - state.p.y);
        let dist = dx.hypot(dy);
        let speed = state.v.x.hypot(state.v.y);
        let bearing = dy.atan2(dx);
        let heading = if speed >= pr.rest_speed_m_s { state.v.y.atan2(state.v.x) } else { bearing };
        let start = Pose::new(state.p.x, state.p.y, heading);
        let clearance = Clearance::new(
            obstacles,
            pr.clearance_margin_m,
            higher,
            pr.priority_margin_m,
            start,
            goal,
            pr.obstacle_prediction_s,
            pr.collision_step_m,
        )
        .map_err(|_| 0usize)?;

        // The final approach: a straight stop on the target, without a turning circle.
        if dist <= pr.final_approach_m {
            let along = (state.v.x * bearing.cos() + state.v.y * bearing.sin()).max(0.0);
            let from = Pose::new(state.p.x, state.p.y, bearing);
            let arc = Arc { start: from, kappa: 0.0, length: dist };
            let profile = SpeedProfile::open(along, cfg.cruise_speed, cfg.accel);
            if clearance.arc_free(&arc, 0.0, &profile) && clearance.rest_free(goal, profile.time_at(dist)) {
                let path = TimedPath::new(from, vec![arc], along, cfg.cruise_speed, cfg.accel);
                return Ok(Replanned { path, cost: dist, expansions: 0 });
            }
        }

        let v0 = (state.v.x * heading.cos() + state.v.y * heading.sin()).max(0.0);
        let circles: Vec<Circle> = obstacles.iter().map(|o| (o.center, o.radius)).collect();
        let inside = |g: &Grid, p: [f64; 2]| g.cell_of(p[0], p[1]).is_some();
        let grid = if inside(&self.grid, [start.x, start.y]) && inside(&self.grid, goal) {
            self.grid
        } else {
            covering_grid([[start.x, start.y], goal].into_iter(), &circles, pr).map_err(|_| 0usize)?
        };
        let fresh = match &agent.cache {
            Some(c) => c.grid != grid || c.goal != goal || c.circles != circles,
            None => true,
        };
        if fresh {
            let values = holonomic(&grid, &circles, goal);
            agent.cache = Some(HeuristicCache { grid, goal, circles, values });
        }
        let Some(cache) = agent.cache.as_ref() else { return Err(0) };
        let problem = Problem { start, v0, goal, grid: &grid, heuristic: &cache.values, clearance: &clearance };
        match search(&problem, cfg) {
            Ok(found) => Ok(Replanned {
                path: TimedPath::new(start, found.arcs, v0, cfg.cruise_speed, cfg.accel),
                cost: found.cost,
                expansions: found.expansions,
            }),
            Err(search::Failure::Unreachable) => Err(0),
            Err(search::Failure::Exhausted { expansions } | search::Failure::Limit { expansions }) => Err(expansions),
        }
    }

    /// The plan of a UAV the scenario does not know (more states than UAVs): brake and hold.
    fn hold_plan(&self, state: &UavState) -> Plan {
        let path = TimedPath::hold(Pose::new(state.p.x, state.p.y, 0.0));
        let prediction = self.tracker.predict(state.p, state.v, &path, 0.0, state.p.z, self.stages, self.h);
        let input = prediction.a.first().copied().unwrap_or_else(Vec3::zeros);
        Plan { replanned: false, ..Plan::backup(input, prediction, None) }
    }
}

/// The grid over `points` and `circles`, grown by the margin; an error when it would be
/// unreasonably large.
fn covering_grid(points: impl Iterator<Item = [f64; 2]>, circles: &[Circle], p: &HybridAstarParams) -> Result<Grid, FieldError> {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    let boxes = points.map(|q| (q, 0.0)).chain(circles.iter().copied());
    for (c, r) in boxes {
        for k in 0..2 {
            lo[k] = lo[k].min(c[k] - r);
            hi[k] = hi[k].max(c[k] + r);
        }
    }
    if !(lo.iter().chain(&hi).all(|v| v.is_finite())) {
        return Err(FieldError::new("uav", "Hybrid A* needs finite positions and at least one UAV"));
    }
    let m = p.grid_margin_m;
    let cells = ((hi[0] - lo[0] + 2.0 * m) / p.cell_m + 2.0) * ((hi[1] - lo[1] + 2.0 * m) / p.cell_m + 2.0);
    if cells > MAX_CELLS as f64 {
        return Err(FieldError::new("cell_m", format!("the search grid would have {cells:.0} cells (at most {MAX_CELLS})")));
    }
    Ok(Grid::covering([lo[0] - m, lo[1] - m], [hi[0] + m, hi[1] + m], p.cell_m))
}

impl HybridAstar {
    /// UAV `agent`'s plan at this step (untimed: [`Planner::plan`] times each UAV): a new search
    /// when one is due, then the tracker on the current path.
    fn plan_uav(&self, obs: &Observation<'_>, state: UavState, agent: &mut Agent, higher: &[Agent]) -> Plan {
        let mut status = SolveStatus::Converged;
        let (mut iterations, mut objective, mut search_time) = (0u32, f64::NAN, Elapsed::ZERO);
        let replanned = agent.reference.is_none() || agent.since_replan >= self.params.replan_every;
        if replanned {
            agent.since_replan = 0;
            let movers: Vec<Mover<'_>> = if self.params.prioritized {
                higher
                    .iter()
                    .filter_map(|a| a.reference.as_ref())
                    .map(|r| Mover { path: &r.path, t_offset: obs.time_s - r.t0, radius: self.xi_pr })
                    .collect()
            } else {
                Vec::new()
            };
            let (result, t) = time_solver(|| self.replan(agent, &state, obs.obstacles, &movers));
            search_time = t;
            match result {
                Ok(r) => {
                    iterations = u32::try_from(r.expansions).unwrap_or(u32::MAX);
                    objective = r.cost;
                    agent.reference = Some(Reference { path: r.path, t0: obs.time_s });
                }
                Err(expansions) => {
                    status = SolveStatus::NoPath;
                    iterations = u32::try_from(expansions).unwrap_or(u32::MAX);
                }
            }
        }
        agent.since_replan += 1;
        // Nothing planned yet and the search failed: hold the current position.
        let r = agent
            .reference
            .get_or_insert_with(|| Reference { path: TimedPath::hold(Pose::new(state.p.x, state.p.y, 0.0)), t0: obs.time_s });
        let t = obs.time_s - r.t0;
        let prediction = self.tracker.predict(state.p, state.v, &r.path, t, agent.target.z, self.stages, self.h);
        let input = self.tracker.command(&state.p, &state.v, &r.path, t, agent.target.z);
        Plan { input, prediction, iterations, evaluations: 0, status, objective, solver_time: Some(search_time), replanned }
    }
}

impl Planner for HybridAstar {
    fn plan(&mut self, obs: &Observation<'_>) -> Vec<UavPlan> {
        let n = obs.states.len();
        let mut plans = Vec::with_capacity(n);
        let mut agents = std::mem::take(&mut self.agents);
        for i in 0..n {
            let state = obs.states[i];
            let split = i.min(agents.len());
            let (higher, rest) = agents.split_at_mut(split);
            plans.push(time_uav(|| match rest.first_mut() {
                Some(agent) => self.plan_uav(obs, state, agent, higher),
                None => self.hold_plan(&state),
            }));
        }
        self.agents = agents;
        plans
    }

    fn complexity(&self) -> Complexity {
        let states = self.grid.cells() * self.params.heading_bins;
        Complexity {
            decision_vars: 0,
            constraints: self.n_obstacles,
            complexity: states as f64,
            expression: format!(
                "search states = grid cells × heading bins = {} × {} × {} (nx·ny·K); the expansions actually made are reported per step as iterations",
                self.grid.nx, self.grid.ny, self.params.heading_bins
            ),
        }
    }
}
