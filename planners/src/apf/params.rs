//! Gains of the artificial potential field law, as an experiment file's `params` table.

use crate::error::FieldError;
use crate::scenario::validate::{non_negative, positive};
use serde::{Deserialize, Serialize};

/// The gains of [`super::command`]. Every field has a default; unknown fields are rejected.
///
/// Defaults: the attraction is a critically damped PD law (k_v = 2·√k_p) with a 1 s time
/// constant, slow enough that the acceleration box rarely clips it near the target; the
/// repulsions start 0.3 m beyond the safety distances and saturate the acceleration box at about
/// 0.1 m of clearance, so a UAV at the velocity limit (0.4 m/s) can still brake (0.4²/(2·0.5)
/// = 0.16 m) before the safety distance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ApfParams {
    /// k_p, 1/s²: attraction on the position error p_tgt − p.
    pub k_p: f64,
    /// k_v, 1/s: attraction on the velocity error v_tgt − v.
    pub k_v: f64,
    /// k_obs, m²/s²: obstacle repulsion k_obs·(1/ρ − 1/ρ₀), ρ the horizontal clearance beyond the
    /// safety radius.
    pub obstacle_gain: f64,
    /// ρ₀ for obstacles, m: the influence distance beyond the safety radius.
    pub obstacle_influence_m: f64,
    /// k_nbr, m²/s²: neighbour repulsion k_nbr·(1/ρ − 1/ρ₀), ρ the 3-D clearance beyond ξ_pr.
    pub neighbour_gain: f64,
    /// ρ₀ for neighbours, m: the influence distance beyond ξ_pr.
    pub neighbour_influence_m: f64,
    /// Smallest clearance used in 1/ρ, m: at or inside a safety distance the repulsion is
    /// large but finite (the acceleration box then clips it).
    pub min_clearance_m: f64,
}

impl Default for ApfParams {
    fn default() -> Self {
        Self {
            k_p: 1.0,
            k_v: 2.0,
            obstacle_gain: 0.2,
            obstacle_influence_m: 0.3,
            neighbour_gain: 0.2,
            neighbour_influence_m: 0.3,
            min_clearance_m: 1e-3,
        }
    }
}

impl ApfParams {
    /// Gains must be finite and not negative, distances positive.
    pub fn validate(&self, prefix: &str) -> Result<(), FieldError> {
        let f = |name: &str| format!("{prefix}{name}");
        non_negative(&f("k_p"), self.k_p)?;
        non_negative(&f("k_v"), self.k_v)?;
        non_negative(&f("obstacle_gain"), self.obstacle_gain)?;
        positive(&f("obstacle_influence_m"), self.obstacle_influence_m)?;
        non_negative(&f("neighbour_gain"), self.neighbour_gain)?;
        positive(&f("neighbour_influence_m"), self.neighbour_influence_m)?;
        positive(&f("min_clearance_m"), self.min_clearance_m)
    }
}
