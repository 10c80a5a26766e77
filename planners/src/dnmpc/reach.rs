//! Obstacle culling: the obstacles a UAV's horizon can reach.
//!
//! The obstacle term is identically zero outside an obstacle's safety radius (cost/obstacle.rs),
//! and a prediction cannot leave the disc of radius |v₀|·T + ½·|a|max·T² around the current
//! position: the inputs σ are hard-boxed by a_min/a_max, and the Euler rollout's displacement
//! is bounded by the same expression. An obstacle whose axis (moving at most |c_v|·T over the
//! horizon) stays farther than radius + that reach contributes exactly zero to the objective,
//! its gradient and its curvature, so dropping it changes nothing in the solve — only the
//! per-UAV cost stops growing with the number of obstacles in the arena.

use crate::geometry::horizontal_distance;
use crate::nlp::NlpParams;
use crate::obstacle::ObstacleSnapshot;
use crate::planner::UavState;

/// Slack added to the reach bound, m, against rounding at the boundary.
const MARGIN_M: f64 = 1e-3;

/// The horizontal distance UAV `state`'s prediction can travel within the horizon (m).
pub fn horizon_reach(state: &UavState, nlp: &NlpParams) -> f64 {
    let t = nlp.horizon.horizon_s;
    let b = &nlp.bounds;
    let a_x = b.a_min.x.abs().max(b.a_max.x.abs());
    let a_y = b.a_min.y.abs().max(b.a_max.y.abs());
    state.v.x.hypot(state.v.y) * t + 0.5 * a_x.hypot(a_y) * t * t
}

/// The obstacles whose safety radius the prediction can enter, in their original order.
pub fn reachable_obstacles(obstacles: &[ObstacleSnapshot], state: &UavState, nlp: &NlpParams) -> Vec<ObstacleSnapshot> {
    let t = nlp.horizon.horizon_s;
    let reach = horizon_reach(state, nlp);
    obstacles
        .iter()
        .filter(|o| {
            let axis_travel = o.velocity[0].hypot(o.velocity[1]) * t;
            horizontal_distance(&state.p, &o.center) <= o.radius + reach + axis_travel + MARGIN_M
        })
        .copied()
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nlp::{solve_instance, Instance, Workspace};
    use crate::solver::{Native, Settings};
    use crate::Vec3;

    /// A culled instance solves to the same point, objective and iteration count as the full
    /// one, bit for bit: the dropped terms were exactly zero.
    #[test]
    fn culling_does_not_change_the_solution() {
        let s = crate::testing::scenario("paper_3uav.toml");
        let nlp = NlpParams::from_scenario(&s);
        let obstacles: Vec<ObstacleSnapshot> = s
            .obstacles
            .iter()
            .map(|o| ObstacleSnapshot { center: o.center, velocity: [0.0, 0.0], radius: o.radius })
            .chain([ObstacleSnapshot { center: [3.0, 0.0], velocity: [-0.3, 0.0], radius: 0.5 }])
            .collect();
        for (p, v) in [
            (Vec3::new(0.04, -3.02, 1.0), Vec3::zeros()),
            (Vec3::new(0.4, -0.3, 1.0), Vec3::new(0.0, 0.4, 0.0)),
            (Vec3::new(1.3, 0.9, 1.0), Vec3::new(0.3, 0.2, 0.0)),
            (Vec3::new(1.6, 0.2, 1.0), Vec3::new(0.4, 0.0, 0.0)),
        ] {
            let state = UavState { p, v };
            let culled = reachable_obstacles(&obstacles, &state, &nlp);
            assert!(culled.len() < obstacles.len(), "some obstacle is out of reach at {p:?}");
            let inst = |obstacles: Vec<ObstacleSnapshot>| Instance {
                params: nlp,
                state,
                target: UavState { p: Vec3::new(0.04, 2.42, 1.0), v: Vec3::zeros() },
                neighbours: Vec::new(),
                obstacles,
                warm_start: None,
            };
            let solve = |i: &Instance| {
                let mut ws = Workspace::for_instance(i);
                let mut b = Native::new(nlp.dim(), Settings::default());
                solve_instance(i, &mut ws, &mut b)
            };
            let (full, cut) = (solve(&inst(obstacles.clone())), solve(&inst(culled)));
            assert_eq!(full.x, cut.x);
            assert_eq!(full.objective.to_bits(), cut.objective.to_bits());
            assert_eq!(full.report.iterations, cut.report.iterations);
        }
    }
}
