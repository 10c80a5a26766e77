//! The category of one NLP instance, derived from the instance itself (and its step index):
//! what makes it hard or easy for a solver is which terms of the objective are active along
//! the start point's prediction, so that is what the tag reads.
//!
//! The start point is the one every backend starts from ([`start_point`]: the dumped warm
//! start, else the cold start). Categories, first match wins:
//!
//! | tag | rule |
//! |---|---|
//! | `start` | step 0: cold start, hover broadcasts |
//! | `collision` | the start prediction comes within ξ_pr of a neighbour's prediction (the inter-UAV penalty is active) |
//! | `near_neighbour` | … within ξ_pr + [`NEIGHBOUR_MARGIN_M`] (the penalty is within reach of a small change) |
//! | `obstacles` | … within [`OBSTACLE_MARGIN_M`] of an obstacle's safety radius, or inside it |
//! | `near_target` | the UAV is within [`NEAR_TARGET_M`] of its target |
//! | `transit` | none of these |
//!
//! The number of segments M is a separate column (`segments`), not a category.

use planners::geometry::horizontal_distance;
use planners::nlp::objective::predict;
use planners::nlp::solve::cold_start;
use planners::nlp::Instance;
use serde::{Deserialize, Serialize};

/// How close (m, beyond ξ_pr) a neighbour must come to count as `near_neighbour`.
pub const NEIGHBOUR_MARGIN_M: f64 = 0.25;
/// How close (m, beyond the safety radius) an obstacle axis must come to count as `obstacles`.
pub const OBSTACLE_MARGIN_M: f64 = 0.1;
/// Distance to the target (m) below which an instance is `near_target`.
pub const NEAR_TARGET_M: f64 = 0.5;

/// The category of an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Category {
    Start,
    Collision,
    NearNeighbour,
    Obstacles,
    NearTarget,
    Transit,
}

impl Category {
    pub const ALL: [Category; 6] =
        [Category::Start, Category::Collision, Category::NearNeighbour, Category::Obstacles, Category::NearTarget, Category::Transit];

    /// The tag written in tables.
    pub fn tag(self) -> &'static str {
        match self {
            Category::Start => "start",
            Category::Collision => "collision",
            Category::NearNeighbour => "near_neighbour",
            Category::Obstacles => "obstacles",
            Category::NearTarget => "near_target",
            Category::Transit => "transit",
        }
    }

    /// The category of a tag, if it is one.
    pub fn from_tag(tag: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.tag() == tag)
    }
}

/// The point every backend starts from: the instance's warm start, else the cold start.
pub fn start_point(inst: &Instance) -> Vec<f64> {
    inst.warm_start.clone().unwrap_or_else(|| cold_start(inst))
}

/// What the tag is computed from, kept as columns so the rule can be checked on the data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// Smallest 3-D distance between the start prediction and a neighbour's, over the stages
    /// (∞ without neighbours).
    pub min_neighbour_m: f64,
    /// Smallest horizontal distance to an obstacle axis minus its safety radius (∞ without).
    pub min_obstacle_clearance_m: f64,
    /// ‖p − p_tgt‖ now.
    pub target_distance_m: f64,
}

/// The distances of the start point's prediction to neighbours, obstacles and the target.
pub fn geometry(inst: &Instance) -> Geometry {
    let traj = predict(inst, &start_point(inst));
    let h = inst.params.h();
    let mut min_neighbour_m = f64::INFINITY;
    let mut min_obstacle_clearance_m = f64::INFINITY;
    for q in 0..inst.params.horizon.stages {
        let p = traj.p[q];
        for nb in &inst.neighbours {
            min_neighbour_m = min_neighbour_m.min((p - nb.positions[q]).norm());
        }
        for o in &inst.obstacles {
            min_obstacle_clearance_m = min_obstacle_clearance_m.min(horizontal_distance(&p, &o.center_after(q as f64 * h)) - o.radius);
        }
    }
    Geometry { min_neighbour_m, min_obstacle_clearance_m, target_distance_m: (inst.state.p - inst.target.p).norm() }
}

/// The category of `inst`, dumped at `step`.
pub fn categorize(inst: &Instance, step: usize, g: &Geometry) -> Category {
    let xi = inst.params.xi_pr;
    if step == 0 {
        Category::Start
    } else if g.min_neighbour_m < xi {
        Category::Collision
    } else if g.min_neighbour_m < xi + NEIGHBOUR_MARGIN_M {
        Category::NearNeighbour
    } else if g.min_obstacle_clearance_m < OBSTACLE_MARGIN_M {
        Category::Obstacles
    } else if g.target_distance_m < NEAR_TARGET_M {
        Category::NearTarget
    } else {
        Category::Transit
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn paper(step: usize, uav: usize) -> Instance {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../planners/tests/data/paper_3uav_instances");
        Instance::load(&dir.join(format!("step{step:05}_uav{uav}.json"))).unwrap()
    }

    #[test]
    fn paper_instances_get_the_category_their_geometry_says() {
        let inst = paper(0, 1);
        assert_eq!(categorize(&inst, 0, &geometry(&inst)), Category::Start);
        // Near the end of the flight UAVs hover at their targets.
        let inst = paper(550, 1);
        let g = geometry(&inst);
        assert!(g.target_distance_m < NEAR_TARGET_M, "{g:?}");
        assert_eq!(categorize(&inst, 550, &g), Category::NearTarget);
        // Moving a neighbour onto the UAV's prediction makes the collision penalty active.
        let mut inst = paper(100, 1);
        let traj = predict(&inst, &start_point(&inst));
        inst.neighbours[0].positions =
            traj.p[..inst.params.horizon.stages].iter().map(|p| p + planners::Vec3::new(0.2, 0.0, 0.0)).collect();
        let g = geometry(&inst);
        assert!((g.min_neighbour_m - 0.2).abs() < 1e-12);
        assert_eq!(categorize(&inst, 100, &g), Category::Collision);
        for c in Category::ALL {
            assert_eq!(Category::from_tag(c.tag()), Some(c));
        }
    }
}
