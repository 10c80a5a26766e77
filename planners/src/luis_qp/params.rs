//! Parameters of the `luis_qp` planner (Luis & Schoellig, RA-L 2019), with their defaults.
//!
//! The defaults are the authors' comparison code: `test/comp_3approaches.m` driving
//! `dmpc/matlab/solveSoftDMPCbound.m` of github.com/carlosluis/multiagent_planning, commit
//! 6b305c1 (file:line references below are to that commit). Every option that departs from it
//! names the line it departs from; `sim/tests/it/luis_octave.rs` checks the defaults against
//! trajectories of that code run under Octave.

use crate::apf::ApfParams;
use crate::error::FieldError;
use crate::planner::PlannerParams;
use crate::scenario::validate::{non_negative, positive};
use serde::{Deserialize, Serialize};

/// Which previous-horizon column the collision constraint of new step k is linearized at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Placement {
    /// The authors': the previous horizons are not shifted (column 1 = the current
    /// positions, column k = the prediction (k − 1)·h ahead), the first violation is searched
    /// over columns 1…K and the constraint linearized at column k is imposed at new step k,
    /// i.e. at a point one step later than the one it was linearized at
    /// (`solveSoftDMPCbound.m:21-33`, `CollConstrSoftDMPC.m:8,16,21,24`, `k_ctr = k`; kept
    /// deliberately, commit c5c1c10 "why k_ctr = k works better than k_ctr = k-1").
    Unshifted,
    /// Time-consistent: the previous horizons shifted by the time since they were made, so the
    /// constraint of step k is linearized at the predictions for the same instant (the
    /// authors' alternative `solveSoftDMPCbound2.m` / `CollConstrSoftDMPC2.m`, `k_ctr = k-1`,
    /// and their C++ `k_factor = -1`; departs from `CollConstrSoftDMPC.m:8`).
    TimeConsistent,
}

/// How often a QP is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Replan {
    /// The authors': one QP per h (`comp_3approaches.m:99-128`, one `solveSoftDMPCbound` per
    /// agent and step of h); between two solves the plan's zero-order-hold input profile is
    /// followed (its u_0, held for the whole of h).
    EveryH,
    /// A QP at every harness step Δ, the input-change cost against the input of Δ ago
    /// (departs from `comp_3approaches.m:99-128` whenever Δ < h).
    EveryStep,
}

/// The "previous horizon" before any QP has been solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InitialHorizon {
    /// The authors': every agent's straight line from its start toward its goal, covered in
    /// `initial_line_time_s` (`initDMPC.m:7`, `p = po + t·(pf − po)/10`; used for all agents,
    /// neighbours included, at the first solve, `comp_3approaches.m:103-104`).
    StraightLine,
    /// Hover at the current state (departs from `initDMPC.m:7`).
    Hover,
}

/// Every field has a default (the authors' comparison code, see the module doc); unknown
/// fields are rejected.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LuisQpParams {
    /// h, s: the zero-order-hold step of the QP's model (0.2 s, `comp_3approaches.m:9`).
    pub step_s: f64,
    /// K: the number of steps of the QP's horizon (15, i.e. 3 s, `comp_3approaches.m:11`).
    pub steps: usize,
    /// Q on the final position error far from the goal or with a predicted collision (1000).
    pub q_far: f64,
    /// Q on the final position error within `near_goal_m` of the goal, no collision (10000).
    pub q_near: f64,
    /// Distance to the goal below which `q_near` applies, m (1).
    pub near_goal_m: f64,
    /// R on the inputs ‖u_k‖² (1).
    pub r: f64,
    /// S on the input changes ‖u_k − u_{k−1}‖² without a predicted collision (10).
    pub s_free: f64,
    /// S with a predicted collision (100).
    pub s_collision: f64,
    /// c of the collision ellipsoid E = diag(1, 1, c) (2: twice the distance vertically,
    /// for downwash).
    pub ellipsoid_c: f64,
    /// Where the collision constraints sit in the horizon (`unshifted`, the authors';
    /// `time_consistent`).
    pub constraint_placement: Placement,
    /// Once a violation (< r_min) is predicted at a step, every neighbour closer than this
    /// multiple of r_min at that step is constrained: 3 as the authors
    /// (`CheckCollSoftDMPC.m:12`; their C++ uses 1 + k/K); 1 = only the violating ones.
    pub neighbour_radius_factor: f64,
    /// Linear penalty on a relaxation ε ≤ 0: the cost adds −ρ_lin·ε (5e4, `term` of
    /// `comp_3approaches.m:82`, `solveSoftDMPCbound.m:82`; their C++ uses 1e6).
    pub relax_linear: f64,
    /// Quadratic penalty ρ_quad·ε² (1, `solveSoftDMPCbound.m:85`).
    pub relax_quadratic: f64,
    /// Lower bound −ε_max of each relaxation, m: 0.05 (`solveSoftDMPCbound.m:78`; their C++
    /// uses 0.01). `None` = r_min, relaxed down to contact (swarmbench's earlier choice,
    /// departs from line 78; in a TOML file give r_min's value, TOML has no null).
    pub relax_max_m: Option<f64>,
    /// QP solves per step at most: after an infeasible QP with separation constraints, ε_max
    /// and ρ_lin are both doubled and the QP solved again (30, `solveSoftDMPCbound.m:102,
    /// 147-153`; their C++ 20); 1 = no retry.
    pub max_solves: u32,
    /// When QPs are solved (`every_h`, the authors'; `every_step`).
    pub replan: Replan,
    /// The previous horizon before the first QP (`straight_line`, the authors'; `hover`).
    pub initial_horizon: InitialHorizon,
    /// Time the initial straight line takes to the goal, s (10, `initDMPC.m:7`).
    pub initial_line_time_s: f64,
    /// The workspace position box at every step k = 1…K (true, `solveSoftDMPCbound.m:72,97`);
    /// false departs from those lines.
    pub workspace_box: bool,
    /// Lower corner of the workspace, m; `None` (with `workspace_max_m`) = the bounding box of
    /// the scenario's starts, targets and obstacle safety circles, grown by
    /// `workspace_margin_m` (the authors' arena, `comp_3approaches.m:23-24`, is where
    /// `randomTest` draws starts and goals).
    pub workspace_min_m: Option<[f64; 3]>,
    /// Upper corner of the workspace, m (given together with `workspace_min_m`).
    pub workspace_max_m: Option<[f64; 3]>,
    /// Margin of the derived workspace box around the starts, targets and obstacles, m (0.5).
    pub workspace_margin_m: f64,
    /// The scenario's velocity box at every step k = 1…K (true). A departure from
    /// `solveSoftDMPCbound.m:97`, which has none: the authors meet their vehicle limits by
    /// rescaling the finished trajectory in time (`comp_3approaches.m:133-157`, vmax = 2,
    /// amax = 1), which a closed loop cannot do, and the benchmark holds every planner to the
    /// scenario's limits. Without it, on the paper scenario (|v| ≤ 0.4) the QP flies into
    /// obstacle radii it can no longer brake for (142 failed steps, 0.34 m from an axis of
    /// safety radius 0.5). With the fixtures' unbounded velocities it is inactive.
    pub velocity_box: bool,
    /// The authors' abort conditions, reported as a step status (`aborted`) instead of ending
    /// the run: current ellipsoidal separation below r_min − `abort_margin_m`
    /// (`solveSoftDMPCbound.m:25-31`: no QP, the APF backup flies) or the next position more
    /// than `abort_margin_m` outside the workspace (`solveSoftDMPCbound.m:125-128`,
    /// `is_inbounds.m:2`: the QP's plan flies). False: no such checks.
    pub abort_checks: bool,
    /// The tolerance of both abort conditions, m (0.05).
    pub abort_margin_m: f64,
    /// Gains of the APF law applied when the QP fails or no QP is solved (Remark 4 of the
    /// paper; the authors end the run instead, `comp_3approaches.m:113-124`).
    pub backup: ApfParams,
}

impl Default for LuisQpParams {
    fn default() -> Self {
        Self {
            step_s: 0.2,
            steps: 15,
            q_far: 1000.0,
            q_near: 10000.0,
            near_goal_m: 1.0,
            r: 1.0,
            s_free: 10.0,
            s_collision: 100.0,
            ellipsoid_c: 2.0,
            constraint_placement: Placement::Unshifted,
            neighbour_radius_factor: 3.0,
            relax_linear: 5e4,
            relax_quadratic: 1.0,
            relax_max_m: Some(0.05),
            max_solves: 30,
            replan: Replan::EveryH,
            initial_horizon: InitialHorizon::StraightLine,
            initial_line_time_s: 10.0,
            workspace_box: true,
            workspace_min_m: None,
            workspace_max_m: None,
            workspace_margin_m: 0.5,
            velocity_box: true,
            abort_checks: true,
            abort_margin_m: 0.05,
            backup: ApfParams::default(),
        }
    }
}

impl LuisQpParams {
    /// A simplified variant that departs from the authors' code on purpose: time-consistent
    /// placement, only the violating neighbours, ε ≥ −r_min with ρ_lin = 1e5 and one solve, a QP
    /// every Δ, hover start, no workspace box, no abort checks; velocity box as the default. The
    /// fidelity test (`sim/tests/luis_octave.rs`) checks that it flies measurably away from
    /// the authors' flights.
    pub fn time_consistent() -> Self {
        Self {
            constraint_placement: Placement::TimeConsistent,
            neighbour_radius_factor: 1.0,
            relax_linear: 1e5,
            relax_max_m: None,
            max_solves: 1,
            replan: Replan::EveryStep,
            initial_horizon: InitialHorizon::Hover,
            workspace_box: false,
            abort_checks: false,
            ..Self::default()
        }
    }
}

impl PlannerParams for LuisQpParams {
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
            ("s_free", self.s_free),
            ("s_collision", self.s_collision),
            ("relax_linear", self.relax_linear),
            ("relax_quadratic", self.relax_quadratic),
            ("workspace_margin_m", self.workspace_margin_m),
            ("abort_margin_m", self.abort_margin_m),
        ] {
            non_negative(name, v)?;
        }
        positive("ellipsoid_c", self.ellipsoid_c)?;
        positive("initial_line_time_s", self.initial_line_time_s)?;
        if !(self.neighbour_radius_factor >= 1.0 && self.neighbour_radius_factor.is_finite()) {
            let f = self.neighbour_radius_factor;
            return Err(FieldError::new(
                "neighbour_radius_factor",
                format!("expected a finite number >= 1 (a multiple of r_min), got {f}"),
            ));
        }
        if self.max_solves == 0 {
            return Err(FieldError::new("max_solves", "expected at least 1 solve"));
        }
        if let Some(e) = self.relax_max_m {
            non_negative("relax_max_m", e)?;
        }
        match (self.workspace_min_m, self.workspace_max_m) {
            (None, None) => {}
            (Some(lo), Some(hi)) => {
                for ax in 0..3 {
                    let (name_lo, name_hi) = (format!("workspace_min_m[{ax}]"), format!("workspace_max_m[{ax}]"));
                    crate::scenario::validate::finite(&name_lo, lo[ax])?;
                    crate::scenario::validate::finite(&name_hi, hi[ax])?;
                    if lo[ax] >= hi[ax] {
                        return Err(FieldError::new(
                            name_hi,
                            format!("expected a number > workspace_min_m[{ax}] = {}, got {}", lo[ax], hi[ax]),
                        ));
                    }
                }
            }
            _ => {
                return Err(FieldError::new("workspace_max_m", "expected workspace_min_m and workspace_max_m together (or neither)"));
            }
        }
        self.backup.validate_at("backup.")
    }
}
