//! `template` — the skeleton to copy when adding a planner. It compiles, is registered, and
//! flies (`sim/tests/closed_loop.rs` checks that it reaches its targets), so this page cannot
//! go stale.
//!
//! The law is deliberately simple: each UAV accelerates along a PD term toward its target,
//! a = k_p·(p_tgt − p) + k_v·(v_tgt − v), clipped into the scenario's acceleration box and so
//! that the next velocity stays in the velocity box. It ignores obstacles and neighbours;
//! that is where your method goes.
//!
//! Adding a planner `mine`, in four steps:
//! 1. Copy this folder to `planners/src/mine/` and rename `Template*` to `Mine*`, `NAME` to
//!    `"mine"`.
//! 2. `pub mod mine;` in `planners/src/lib.rs`.
//! 3. One line in `sim/src/registry.rs`: `PlannerEntry::of::<planners::mine::MineKind>(),`.
//! 4. Parameter tables it must reject in `sim/tests/params_validation.rs` (`bad_tables`;
//!    the test fails for a registered planner without any).
//!
//! Then `cargo test --release --locked --workspace mine` (the build `make test` made is
//! reused) and `[[planner]] kind = "mine"` in an experiment file.

mod params;

pub use params::TemplateParams;

use crate::apf::{clip, Envelope};
use crate::error::FieldError;
use crate::geometry::Vec3;
use crate::planner::{BuildContext, Complexity, Observation, Plan, Planner, PlannerKind, SolveStatus, UavPlan, UavState};
use crate::scenario::{Horizon, Scenario};
use crate::timing::time_uav;
use crate::trajectory::Trajectory;

/// The registry's handle on the planner: a type with no data, only the name, the one-line
/// summary, the parameter type and the constructor.
pub struct TemplateKind;

impl PlannerKind for TemplateKind {
    /// The `kind` of a `[[planner]]` entry, and the name `swarmbench list` prints.
    const NAME: &'static str = "template";
    /// The line `swarmbench list` prints beside the name.
    const SUMMARY: &'static str = "the skeleton to copy for a new planner: bounded-acceleration PD toward the goal (no avoidance)";
    type Params = TemplateParams;

    /// Called once per run, after the registry has parsed and validated `params`. Return a
    /// `FieldError` for a parameter that does not fit this scenario (the CLI names the
    /// experiment file and `planner[k].params.<field>`). `ctx.base_dir` is the experiment
    /// file's folder, for parameters that are paths.
    fn build(s: &Scenario, params: TemplateParams, _ctx: &BuildContext) -> Result<Box<dyn Planner>, FieldError> {
        Ok(Box::new(Template::new(s, params)))
    }
}

/// One UAV's command: the PD term toward `target`, then `clip`.
///
/// `clip(a, v, bounds, dt)` clamps `a` into the box [a_min, a_max] and, per axis, so that
/// v + a·dt stays in [v_min, v_max]; where both cannot hold (a disturbance pushed v out of the
/// velocity box) it brakes as hard as the box allows. Every command a planner returns must lie
/// in the acceleration box: the plant applies it as given.
pub fn command(state: &UavState, target: &UavState, env: &Envelope, dt_s: f64, prm: &TemplateParams) -> Vec3 {
    let a = (target.p - state.p) * prm.k_p + (target.v - state.v) * prm.k_v;
    // A planner must never answer NaN: with a non-finite state, hold zero (then clip).
    let a = if a.iter().all(|x| x.is_finite()) { a } else { Vec3::zeros() };
    clip(&a, &state.v, &env.bounds, dt_s)
}

/// The predicted trajectory over the horizon: the law rolled out on the stage grid.
///
/// `Horizon` holds T (`horizon_s`), N (`stages`), Δ (`control_period_s`) and M (`segments`).
/// A prediction has N stages of h = T/N starting at the current state; the runner broadcasts
/// it to the neighbours (what distributed planners avoid) and the metrics score it.
/// `euler_step(p, v, a, h)` is one forward-Euler stage (p + v·h, v + a·h), the discretisation
/// every planner's prediction uses; `Trajectory::rollout` integrates the inputs the same way.
pub fn predict(state: &UavState, target: &UavState, env: &Envelope, horizon: &Horizon, prm: &TemplateParams) -> Trajectory {
    let h = horizon.horizon_s / horizon.stages as f64;
    let mut s = *state;
    let mut inputs = Vec::with_capacity(horizon.stages);
    for _ in 0..horizon.stages {
        let a = command(&s, target, env, h, prm);
        (s.p, s.v) = crate::dynamics::euler_step(&s.p, &s.v, &a, h);
        inputs.push(a);
    }
    Trajectory::rollout(state.p, state.v, inputs, h)
}

/// The planner: what it keeps from the scenario between steps.
pub struct Template {
    params: TemplateParams,
    /// `Envelope`: the scenario's velocity and acceleration boxes (`bounds`) and ξ_pr, the
    /// minimum inter-UAV distance, in one value (`Envelope::from_scenario`).
    env: Envelope,
    horizon: Horizon,
    /// Each UAV's target position and velocity, in UAV order.
    targets: Vec<UavState>,
}

impl Template {
    pub fn new(s: &Scenario, params: TemplateParams) -> Self {
        Self {
            params,
            env: Envelope::from_scenario(s),
            horizon: s.horizon,
            targets: s.uavs.iter().map(|u| UavState { p: u.target_position, v: u.target_velocity }).collect(),
        }
    }
}

impl Planner for Template {
    /// Called at every control step with the swarm's states, the obstacles at this instant
    /// (`obs.obstacles`) and, for each UAV, the neighbour broadcasts it may see
    /// (`obs.neighbours[i]`). Return one plan per UAV, in UAV order.
    ///
    /// Wrap each UAV's work in `time_uav` (a centralized planner wraps its joint step in
    /// `timing::time_joint`): it measures the compute time, the only way to make a `UavPlan`,
    /// so every planner is timed over the same span.
    fn plan(&mut self, obs: &Observation<'_>) -> Vec<UavPlan> {
        (0..obs.states.len())
            .map(|i| {
                time_uav(|| {
                    let (state, target) = (obs.states[i], self.targets[i]);
                    Plan {
                        // Held for Δ by the plant.
                        input: command(&state, &target, &self.env, self.horizon.control_period_s, &self.params),
                        prediction: predict(&state, &target, &self.env, &self.horizon, &self.params),
                        // Solver iterations of this step (0: no solver).
                        iterations: 0,
                        // Objective and gradient evaluations of an NLP solve (0: none).
                        evaluations: 0,
                        // How the solve ended; `Failed` / `NoPath` count as solver failures.
                        status: SolveStatus::Converged,
                        // The solver's objective value, NaN without one.
                        objective: f64::NAN,
                        // The numerical solve alone, where there is one (`solver_time`).
                        solver_time: None,
                        replanned: true,
                    }
                })
            })
            .collect()
    }

    /// Problem size on this scenario, for the `decision_vars`, `constraints` and
    /// `complexity` columns: a law has no decision variables and no constraints.
    fn complexity(&self) -> Complexity {
        Complexity {
            decision_vars: 0,
            constraints: 0,
            complexity: 1.0,
            expression: "1 (one evaluation of the law per stage; no optimisation)".into(),
        }
    }

    // Three methods have defaults: `keep_instances` and `last_instances` (the per-UAV NLP
    // instances of the last step for `run --dump-instances`; none here) and `failure` (why the last `plan` produced no
    // plans; only planners that run other programs fail that way).
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Bounds;

    fn env() -> Envelope {
        Envelope {
            bounds: Bounds {
                v_min: Vec3::repeat(-0.4),
                v_max: Vec3::repeat(0.4),
                a_min: Vec3::new(-0.5, -0.5, -0.1),
                a_max: Vec3::new(0.5, 0.5, 0.1),
            },
            xi_pr: 0.35,
        }
    }

    #[test]
    fn the_command_points_at_the_target_inside_the_boxes() {
        let prm = TemplateParams::default();
        let s = UavState { p: Vec3::new(0.0, 0.0, 1.0), v: Vec3::zeros() };
        let near = UavState { p: Vec3::new(0.1, 0.2, 1.0), v: Vec3::zeros() };
        let a = command(&s, &near, &env(), 0.04, &prm);
        assert!((a - Vec3::new(0.1, 0.2, 0.0)).norm() < 1e-12, "{a:?}");
        // Far away the acceleration box clips it.
        let far = UavState { p: Vec3::new(0.0, 5.0, 3.0), v: Vec3::zeros() };
        assert_eq!(command(&s, &far, &env(), 0.04, &prm), Vec3::new(0.0, 0.5, 0.1));
        // At the velocity limit toward the target: no further acceleration.
        let fast = UavState { p: s.p, v: Vec3::new(0.0, 0.4, 0.0) };
        assert!(command(&fast, &far, &env(), 0.04, &prm).y <= 1e-12);
        // A non-finite state gives a finite command.
        let bad = UavState { p: Vec3::new(f64::NAN, 0.0, 0.0), v: Vec3::zeros() };
        assert!(command(&bad, &far, &env(), 0.04, &prm).iter().all(|x| x.is_finite()));
    }

    #[test]
    fn the_prediction_has_the_horizon_stages_and_stays_in_the_velocity_box() {
        let hz = Horizon { horizon_s: 0.8, stages: 20, control_period_s: 0.04, segments: 2 };
        let s = UavState { p: Vec3::zeros(), v: Vec3::zeros() };
        let t = UavState { p: Vec3::new(0.0, 10.0, 0.0), v: Vec3::zeros() };
        let tr = predict(&s, &t, &env(), &hz, &TemplateParams::default());
        assert_eq!(tr.stages(), 20);
        assert!(tr.v.iter().all(|v| v.amax() <= 0.4 + 1e-12));
        assert!(tr.p.last().unwrap().y > 0.0);
    }
}
