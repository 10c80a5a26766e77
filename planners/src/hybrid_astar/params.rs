//! The `[planner.params]` of a `hybrid_astar` entry: every ingredient of the search, the swarm
//! coordination and the tracker, with defaults chosen for the paper's scenario.

use crate::error::FieldError;
use crate::planner::PlannerParams;
use serde::{Deserialize, Serialize};

/// Parameters of the `hybrid_astar` planner.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HybridAstarParams {
    // --- search space ---
    /// Heading bins K of the node key (72: 5°).
    pub heading_bins: usize,
    /// Side of a grid cell (m), for the node key and the heuristic grid (0.1).
    pub cell_m: f64,
    /// Arc length of one primitive (m). Longer than the cell diagonal (0.1·√2) so that every
    /// successor leaves its parent's cell (0.2).
    pub step_m: f64,
    /// Curvature levels L per side: 2L + 1 primitives with κ evenly spaced in [−κ_max, κ_max]
    /// (2: κ ∈ {−κ_max, −κ_max/2, 0, κ_max/2, κ_max}).
    pub steering_levels: usize,
    /// Margin around the scenario's UAVs, targets and obstacles that the grid covers (m) (1.0).
    pub grid_margin_m: f64,

    // --- kinematics, from the scenario's horizontal bounds ---
    /// Cruise speed v_c as a fraction of the smallest horizontal |v| bound; ≤ 1 keeps every
    /// velocity component inside the box (0.9: 0.36 m/s on the paper's scenario).
    pub speed_fraction: f64,
    /// Lateral acceleration of a full-curvature turn at v_c, as a fraction of the smallest
    /// horizontal |a| bound: κ_max = fraction·a_max / v_c². The rest is left to the tracker's
    /// feedback (0.8).
    pub lateral_accel_fraction: f64,
    /// Longitudinal acceleration of the speed profile, as a fraction of the same bound (0.6).
    pub longitudinal_accel_fraction: f64,

    // --- cost ---
    /// Extra cost per metre of a full-curvature primitive, scaled by |κ|/κ_max (0.1).
    pub turn_penalty: f64,
    /// Cost per κ_max of curvature change between consecutive primitives (0.05).
    pub steer_change_penalty: f64,
    /// Cost of switching between forward and reverse. Only forward primitives exist, so it never
    /// applies; it is kept so that reverse motion could be added (2.0).
    pub direction_change_penalty: f64,
    /// Weight on the heuristic: 1 is A*, larger trades optimality for fewer expansions (1.0).
    pub heuristic_weight: f64,

    // --- collision checking ---
    /// Spacing of the collision samples along every arc (m) (0.02).
    pub collision_step_m: f64,
    /// Margin added to each obstacle's safety radius while planning, to absorb tracking error
    /// (m) (0.03).
    pub clearance_margin_m: f64,
    /// Moving obstacles are extrapolated at constant velocity for this long, then held (s) (0.8).
    pub obstacle_prediction_s: f64,

    // --- goal ---
    /// Try the analytic Dubins shot every this many expansions; 0 disables it (2).
    pub shot_interval: usize,
    /// Goal headings the shot tries (evenly spaced), besides the bearing to the goal: the
    /// target's heading is free (8).
    pub shot_headings: usize,
    /// The shot is tried only from cells whose holonomic distance to the goal is at most this
    /// multiple of the Euclidean one (plus a cell): where the grid must detour, an obstacle
    /// stands between the cell and the goal and the shot would be wasted (1.1).
    pub shot_max_detour: f64,
    /// How many of the shortest shot candidates are collision-checked per try (4).
    pub shot_candidates: usize,
    /// A primitive ending within this distance of the goal may finish with a straight segment
    /// (m) (0.1).
    pub goal_radius_m: f64,
    /// Within this distance of its target a UAV flies the straight segment to it, when clear,
    /// without searching: a multirotor needs no turning circle to stop on a point (m) (0.2).
    pub final_approach_m: f64,
    /// Below this speed the UAV is at rest and its start heading is the bearing to the goal
    /// rather than its velocity's direction (m/s) (0.02).
    pub rest_speed_m_s: f64,

    // --- limits ---
    /// Expansion limit of one search (20000): the search's only budget, a work count, so that
    /// its plans are the same on any machine under any load.
    pub max_expansions: usize,

    // --- swarm ---
    /// UAV k avoids the timed paths of UAVs < k as discs of radius ξ_pr + `priority_margin_m`.
    /// On by default: without it each UAV ignores the others and nothing keeps them apart, and
    /// the paper's claim that both methods are collision-free would not hold by construction
    /// (measured on the paper's scenario: with it off, two UAVs come within 0.08 m of each
    /// other; with it on, the closest pair stays 0.60 m apart).
    pub prioritized: bool,
    /// Margin on ξ_pr for the prioritized discs, covering tracking error and the search's
    /// open (no final braking) timing (m) (0.1).
    pub priority_margin_m: f64,

    // --- closed loop ---
    /// Search again every this many control steps; in between, track the last path (1: every
    /// step, as the paper's "single-step computation time" implies).
    pub replan_every: usize,
    /// Horizontal position and velocity gains of the tracker (4.0, 4.0: critically damped,
    /// ω = 2 rad/s).
    pub kp: f64,
    pub kd: f64,
    /// Altitude-hold gains (2.0, 3.0).
    pub kp_z: f64,
    pub kd_z: f64,
}

impl Default for HybridAstarParams {
    fn default() -> Self {
        Self {
            heading_bins: 72,
            cell_m: 0.1,
            step_m: 0.2,
            steering_levels: 2,
            grid_margin_m: 1.0,
            speed_fraction: 0.9,
            lateral_accel_fraction: 0.8,
            longitudinal_accel_fraction: 0.6,
            turn_penalty: 0.1,
            steer_change_penalty: 0.05,
            direction_change_penalty: 2.0,
            heuristic_weight: 1.0,
            collision_step_m: 0.02,
            clearance_margin_m: 0.03,
            obstacle_prediction_s: 0.8,
            shot_interval: 2,
            shot_headings: 8,
            shot_max_detour: 1.1,
            shot_candidates: 4,
            goal_radius_m: 0.1,
            final_approach_m: 0.2,
            rest_speed_m_s: 0.02,
            max_expansions: 20_000,
            prioritized: true,
            priority_margin_m: 0.1,
            replan_every: 1,
            kp: 4.0,
            kd: 4.0,
            kp_z: 2.0,
            kd_z: 3.0,
        }
    }
}

impl PlannerParams for HybridAstarParams {
    /// Rejects values the planner cannot work with, naming the field.
    fn validate(&self) -> Result<(), FieldError> {
        let positive = [
            ("cell_m", self.cell_m),
            ("step_m", self.step_m),
            ("speed_fraction", self.speed_fraction),
            ("lateral_accel_fraction", self.lateral_accel_fraction),
            ("longitudinal_accel_fraction", self.longitudinal_accel_fraction),
            ("heuristic_weight", self.heuristic_weight),
            ("shot_max_detour", self.shot_max_detour),
            ("collision_step_m", self.collision_step_m),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(FieldError::new(name, format!("expected a finite number > 0, got {v}")));
            }
        }
        let non_negative = [
            ("grid_margin_m", self.grid_margin_m),
            ("turn_penalty", self.turn_penalty),
            ("steer_change_penalty", self.steer_change_penalty),
            ("direction_change_penalty", self.direction_change_penalty),
            ("clearance_margin_m", self.clearance_margin_m),
            ("obstacle_prediction_s", self.obstacle_prediction_s),
            ("goal_radius_m", self.goal_radius_m),
            ("final_approach_m", self.final_approach_m),
            ("rest_speed_m_s", self.rest_speed_m_s),
            ("priority_margin_m", self.priority_margin_m),
            ("kp", self.kp),
            ("kd", self.kd),
            ("kp_z", self.kp_z),
            ("kd_z", self.kd_z),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(FieldError::new(name, format!("expected a finite number ≥ 0, got {v}")));
            }
        }
        for (name, v) in [
            ("speed_fraction", self.speed_fraction),
            ("lateral_accel_fraction", self.lateral_accel_fraction),
            ("longitudinal_accel_fraction", self.longitudinal_accel_fraction),
        ] {
            if v > 1.0 {
                return Err(FieldError::new(name, format!("expected a fraction ≤ 1 of the scenario bound, got {v}")));
            }
        }
        if !(4..=3600).contains(&self.heading_bins) {
            return Err(FieldError::new("heading_bins", format!("expected 4 … 3600, got {}", self.heading_bins)));
        }
        if self.steering_levels > 20 {
            return Err(FieldError::new("steering_levels", format!("expected 0 … 20, got {}", self.steering_levels)));
        }
        if self.replan_every == 0 {
            return Err(FieldError::new("replan_every", "expected at least 1"));
        }
        if self.max_expansions == 0 {
            return Err(FieldError::new("max_expansions", "expected at least 1"));
        }
        if self.shot_interval > 0 && (self.shot_candidates == 0) {
            return Err(FieldError::new("shot_candidates", "expected at least 1 when the shot is enabled"));
        }
        Ok(())
    }
}
