//! Test support: the repository's scenario files. Closed-loop flights live in the `sim` crate
//! (`sim/tests/`), which flies every planner through the one runner the benchmark uses.

use crate::scenario::Scenario;
use std::path::Path;

/// The scenario file of the repository's `experiments/scenarios` folder.
pub fn scenario(name: &str) -> Scenario {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments/scenarios").join(name);
    Scenario::load(&file).expect("scenario loads")
}

/// One UAV of the paper scenario, alone and without obstacles, placed at rest on its target:
/// the plan `build`'s planner makes for it on the first step, and the state it planned from.
pub fn plan_at_goal<P: crate::planner::Planner>(build: impl FnOnce(&Scenario) -> P) -> (crate::planner::UavPlan, crate::planner::UavState) {
    use crate::planner::{NeighbourInfo, Observation, UavState};
    let mut s = scenario("paper_3uav.toml");
    s.uavs.truncate(1);
    s.obstacles.clear();
    s.uavs[0].position = s.uavs[0].target_position;
    let mut p = build(&s);
    let states = [UavState { p: s.uavs[0].position, v: nalgebra::Vector3::zeros() }];
    let nb: Vec<Vec<NeighbourInfo>> = vec![Vec::new()];
    let obs = Observation { step: 0, time_s: 0.0, states: &states, obstacles: &[], neighbours: &nb };
    (p.plan(&obs).remove(0), states[0])
}
