//! Parameters of the `bvc` planner, as an experiment file's `params` table.

use crate::apf::ApfParams;
use crate::error::FieldError;
use crate::planner::PlannerParams;
use crate::scenario::validate::{non_negative, positive};
use serde::{Deserialize, Serialize};

/// Every field has a default; unknown fields are rejected.
///
/// The MPC is `luis_qp`'s (its horizon, model, cost and bounds: K = 15 zero-order-hold steps of
/// h = 0.2 s, terminal weight Q = 1000, 10000 within 1 m of the goal
/// ([`crate::luis_qp::terminal_weight`]), R = 1, S = 10, the acceleration and velocity boxes), so
/// the two planners differ only in how they keep apart: `luis_qp` by on-demand linearized
/// constraints, `bvc` by the buffered Voronoi cell at every step of the horizon. The deadlock
/// defaults are ours (Zhou et al. give the rule, not numbers): a UAV slower than 0.05 m/s
/// (1/8 of the paper scenario's speed bound), more than the termination tolerance from its
/// goal and within 5 cm of a cell face is in deadlock.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BvcParams {
    /// h, s: the zero-order-hold step of the MPC (0.2, `luis_qp`'s).
    pub step_s: f64,
    /// K: steps of the MPC horizon (15).
    pub steps: usize,
    /// Q on the final position error farther than `near_goal_m` from the goal (1000, `luis_qp`'s).
    pub q_far: f64,
    /// Q on the final position error within `near_goal_m` of the goal (10000, `luis_qp`'s).
    pub q_near: f64,
    /// Distance to the goal the QP steers to below which `q_near` applies, m (1).
    pub near_goal_m: f64,
    /// R on the inputs (1).
    pub r: f64,
    /// S on the input changes (10).
    pub s: f64,
    /// Numerical room of each cell constraint, m (1e-3): a constraint may be violated by at
    /// most this much, at a linear cost of `relax_linear` per metre. Not a softening: a hard
    /// zero leaves the interior-point solver no interior.
    pub cell_relaxation_m: f64,
    /// Linear cost of using that room (5e4, `luis_qp`'s ρ_lin).
    pub relax_linear: f64,
    /// Below this speed, m/s, a UAV far from its goal and on a face of its cell is in deadlock
    /// (0.05).
    pub deadlock_speed_m_s: f64,
    /// "On a face": within this distance of it, m (0.05).
    pub face_tolerance_m: f64,
    /// The right-hand rule's temporary goal lies this far to the right of the UAV along the
    /// face, m (1).
    pub right_hand_offset_m: f64,
    /// How long the temporary goal is kept once chosen, s (1).
    pub right_hand_hold_s: f64,
    /// Gains of the APF law flown when Clarabel cannot solve the MPC at all (bad data or a
    /// non-finite solution; Remark 4 of the Cui et al. paper, the benchmark's common backup).
    /// An MPC infeasible in its cell is not such a failure: the UAV keeps its last plan or
    /// brakes.
    pub backup: ApfParams,
}

impl Default for BvcParams {
    fn default() -> Self {
        Self {
            step_s: 0.2,
            steps: 15,
            q_far: 1000.0,
            q_near: 10000.0,
            near_goal_m: 1.0,
            r: 1.0,
            s: 10.0,
            cell_relaxation_m: 1e-3,
            relax_linear: 5e4,
            deadlock_speed_m_s: 0.05,
            face_tolerance_m: 0.05,
            right_hand_offset_m: 1.0,
            right_hand_hold_s: 1.0,
            backup: ApfParams::default(),
        }
    }
}

impl PlannerParams for BvcParams {
    fn validate(&self) -> Result<(), FieldError> {
        positive("step_s", self.step_s)?;
        if self.steps == 0 {
            return Err(FieldError::new("steps", "expected at least 1 step"));
        }
        for (name, v) in [
            ("q_far", self.q_far),
            ("q_near", self.q_near),
            ("near_goal_m", self.near_goal_m),
            ("r", self.r),
            ("s", self.s),
            ("relax_linear", self.relax_linear),
            ("deadlock_speed_m_s", self.deadlock_speed_m_s),
            ("face_tolerance_m", self.face_tolerance_m),
            ("right_hand_hold_s", self.right_hand_hold_s),
        ] {
            non_negative(name, v)?;
        }
        positive("cell_relaxation_m", self.cell_relaxation_m)?;
        positive("right_hand_offset_m", self.right_hand_offset_m)?;
        self.backup.validate_at("backup.")
    }
}
