//! Parameters of the `cbf` planner, as an experiment file's `params` table.

use crate::error::FieldError;
use crate::planner::PlannerParams;
use crate::scenario::validate::{non_negative, positive};
use serde::{Deserialize, Serialize};

/// Every field has a default; unknown fields are rejected.
///
/// Wang, Ames & Egerstedt (T-RO 2017) leave γ, D_s and α to the vehicle; here D_s is the
/// scenario's ξ_pr (UAVs) or safety radius (cylinders), α each UAV's braking capability along
/// the pair's line within the acceleration box (the smooth lower bound r(n) of
/// [`super::capability`]: 0.5 m/s² for every horizontal direction in the field's box, 0.1
/// vertically; a pair's A = r(n) + r(−n), a cylinder's A = r(n)), and γ = 1 (ours). The nominal controller is the benchmark's
/// PD attraction (the `apf` law without repulsions: k_p = 1, k_v = 2, capped at 0.5 m/s²).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CbfParams {
    /// γ of the certificate ḣ ≥ −γh³ (1).
    pub gamma: f64,
    /// An explicit constant α, m/s², overriding the box's braking capability: every UAV then
    /// brakes at α in every direction (a pair's A = 2α, each UAV taking half of b; a cylinder's
    /// A = α). `None` (the default, the key left out) = the box's capability along each pair's
    /// line. The ball inside the field's box is α = 0.1.
    pub alpha_m_s2: Option<f64>,
    /// k_p of the nominal PD law, 1/s² (1).
    pub k_p: f64,
    /// k_v of the nominal PD law, 1/s (2).
    pub k_v: f64,
    /// Cap on the nominal acceleration's norm, m/s² (0.5).
    pub max_nominal: f64,
    /// Weight of a barrier's slack when the certificates are infeasible together with the
    /// acceleration box, the step then flying the least-violating input (1e6).
    pub slack_weight: f64,
}

impl Default for CbfParams {
    fn default() -> Self {
        Self { gamma: 1.0, alpha_m_s2: None, k_p: 1.0, k_v: 2.0, max_nominal: 0.5, slack_weight: 1e6 }
    }
}

impl PlannerParams for CbfParams {
    fn validate(&self) -> Result<(), FieldError> {
        positive("gamma", self.gamma)?;
        if let Some(a) = self.alpha_m_s2 {
            positive("alpha_m_s2", a)?;
        }
        non_negative("k_p", self.k_p)?;
        non_negative("k_v", self.k_v)?;
        non_negative("max_nominal", self.max_nominal)?;
        positive("slack_weight", self.slack_weight)
    }
}
