//! Parameters of the `orca` planner, as an experiment file's `params` table.

use crate::error::FieldError;
use crate::planner::PlannerParams;
use crate::scenario::validate::{non_negative, positive};
use serde::{Deserialize, Serialize};

/// The velocity space ORCA works in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Dimension {
    /// `planar` when every UAV starts and ends at one altitude, else `3d`.
    Auto,
    /// RVO2: horizontal ORCA against the neighbours' horizontal projections, altitude by PD.
    Planar,
    /// RVO2-3D: ORCA in 3-D velocity space against neighbours as spheres.
    #[serde(rename = "3d")]
    ThreeD,
}

/// ORCA's parameters. Every field has a default; unknown fields are rejected.
///
/// The defaults of the four ORCA parameters are the authors': the `Circle` example of the
/// RVO2 library (van den Berg, Guy, Lin, Manocha, "Reciprocal n-body collision avoidance",
/// ISRR 2011; RVO2 2.0, `examples/Circle.cc`: `setAgentDefaults(neighborDist = 15,
/// maxNeighbors = 10, timeHorizon = 10, timeHorizonObst = 10, radius = 1.5, maxSpeed = 2)`).
/// Their radius and maximum speed are the example's vehicle; here they are the scenario's: the
/// agent radius is ξ_pr / 2 (two agents whose discs touch are ξ_pr apart) and the maximum speed
/// is the radius of the speed limit, RVO2's disc (RVO2-3D's ball in 3-D): the largest disc
/// about zero velocity inside the horizontal velocity box, of radius the smallest of the four
/// horizontal bounds (in 3-D the largest ball inside the whole box, the smallest of all six),
/// so every velocity ORCA returns is inside the box; the box's corners are not used. The preferred velocity is the
/// example's: straight at the goal, (p_goal − p)·`pref_gain`, its norm capped (the example caps
/// it at 1 m/s, here at the maximum speed).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OrcaParams {
    /// neighborDist, m: other UAVs farther than this (horizontally) are ignored (15).
    pub neighbour_dist_m: f64,
    /// maxNeighbors: at most this many nearest UAVs are considered (10).
    pub max_neighbours: usize,
    /// timeHorizon τ, s: velocities are collision-free against other UAVs for τ (10).
    pub time_horizon_s: f64,
    /// timeHorizonObst, s: and against obstacles for this long (10).
    pub time_horizon_obst_s: f64,
    /// Added to the agent radius ξ_pr / 2, m (0: the authors' radius is the vehicle's). A
    /// margin absorbs the lag of the acceleration-bounded velocity tracking.
    pub radius_margin_m: f64,
    /// Distance the centre keeps beyond an obstacle's radius, m (0: the scenario's radius is
    /// already the distance the centre must keep from the axis).
    pub obstacle_margin_m: f64,
    /// Sides of the regular polygon circumscribing each static cylinder's safety circle (16).
    pub polygon_sides: usize,
    /// Gain of the preferred velocity (p_goal − p)·k, 1/s (1: the `Circle` example).
    pub pref_gain: f64,
    /// τ_v of the velocity tracking a = (v_orca − v)/τ_v, s; `None` = the control period Δ
    /// (reach ORCA's velocity in one step if the acceleration box allows).
    pub velocity_time_constant_s: Option<f64>,
    /// k_z of the altitude PD law a_z = k_z (z_goal − z) + 2√k_z (v_z,goal − v_z), 1/s² (1);
    /// planar only (in 3-D ORCA sets the vertical velocity).
    pub k_z: f64,
    /// `"planar"`, `"3d"` or `"auto"` (the default: planar when all UAVs start and end at one
    /// altitude, else 3-D).
    pub dimension: Dimension,
}

impl Default for OrcaParams {
    fn default() -> Self {
        Self {
            neighbour_dist_m: 15.0,
            max_neighbours: 10,
            time_horizon_s: 10.0,
            time_horizon_obst_s: 10.0,
            radius_margin_m: 0.0,
            obstacle_margin_m: 0.0,
            polygon_sides: 16,
            pref_gain: 1.0,
            velocity_time_constant_s: None,
            k_z: 1.0,
            dimension: Dimension::Auto,
        }
    }
}

impl PlannerParams for OrcaParams {
    fn validate(&self) -> Result<(), FieldError> {
        positive("neighbour_dist_m", self.neighbour_dist_m)?;
        positive("time_horizon_s", self.time_horizon_s)?;
        positive("time_horizon_obst_s", self.time_horizon_obst_s)?;
        non_negative("radius_margin_m", self.radius_margin_m)?;
        non_negative("obstacle_margin_m", self.obstacle_margin_m)?;
        if self.polygon_sides < 3 {
            return Err(FieldError::new("polygon_sides", format!("expected at least 3 sides, got {}", self.polygon_sides)));
        }
        positive("pref_gain", self.pref_gain)?;
        if let Some(t) = self.velocity_time_constant_s {
            positive("velocity_time_constant_s", t)?;
        }
        non_negative("k_z", self.k_z)
    }
}
