//! Plain words for the summary columns the report names in sentences and headers, and the
//! wording rules a referee would hold the report to: "graze" only within the safety tolerance
//! (deeper is an intrusion, with its depth and duration), and a claim over several planners
//! names the planner that fails it.

use crate::columns::summary as S;

/// Plain words for the summary columns a family section names in sentences.
const WORDS: &[(&str, &str)] = &[
    (S::AVG_TRAJECTORY_COST.name, "average trajectory cost"),
    (S::AVG_JOINT_PLAN_COST.name, "average trajectory cost on the joint plan"),
    (S::AVG_PLANAR_TRAJECTORY_COST.name, "planar trajectory cost"),
    (S::ACCUMULATED_TRAJECTORY_COST.name, "accumulated trajectory cost"),
    (S::CONTROL_EFFORT.name, "control effort (m²/s³)"),
    (S::T_FINAL_S.name, "time to goal (s)"),
    (S::RMS_FORMATION_ERROR.name, "RMS formation error (m)"),
    (S::COMPUTE_PER_REPLAN_MEAN_S.name, "compute per replan, mean (s)"),
    (S::COMPUTE_PER_REPLAN_P99_S.name, "compute per replan, p99 (s)"),
    (S::COMPUTE_DUTY.name, "compute duty (compute ÷ flight time)"),
    (S::MIN_INTER_UAV_DISTANCE.name, "min inter-UAV distance (m)"),
    (S::MIN_OBSTACLE_DISTANCE.name, "min distance to an obstacle axis (m)"),
    (S::J_FORM.name, "formation cost J_form"),
    (S::J_TGT.name, "target cost J_tgt"),
    (S::N_UAVS.name, "swarm size"),
    ("uavs", "swarm size"),
    ("delay_s", "communication delay d_c (s)"),
    ("segments", "control segments M"),
    ("beta2", "formation weight β2"),
    ("disturbance", "disturbance"),
    ("safety_margin_m", "safety margin (m)"),
];

/// Plain words for a summary column (the column itself if it has none).
pub fn words(column: &str) -> &str {
    WORDS.iter().find(|w| w.0 == column).map_or(column, |w| w.1)
}

/// A safety limit's violation in words: "clear", "a graze of 0.4 mm" (within the tolerance
/// `tol_m`) or "an intrusion of 23.0 mm for 7.6 s" (deeper).
pub fn violation(depth_m: f64, duration_s: f64, tol_m: f64) -> String {
    if depth_m.is_nan() || depth_m <= 0.0 {
        "clear".into()
    } else if depth_m <= tol_m {
        format!("a graze of {:.1} mm", 1e3 * depth_m)
    } else {
        format!("an intrusion of {:.1} mm for {:.1} s", 1e3 * depth_m, duration_s)
    }
}

/// The planners of `rows` (label, violation depth, its duration) whose violation is deeper
/// than the tolerance, each with its words, e.g. "dnmpc (an intrusion of 23.0 mm for 7.6 s)";
/// empty when none is.
pub fn failing(rows: &[(String, f64, f64)], tol_m: f64) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for (label, depth, duration) in rows {
        let said = format!("{label} ({})", violation(*depth, *duration, tol_m));
        if *depth > tol_m && !out.iter().any(|o| o.starts_with(&format!("{label} ("))) {
            out.push(said);
        }
    }
    out
}

/// Fewest instances behind "every instance": below it, k of N says it instead (a 1 of 1 is no
/// evidence that a planner solves the family).
pub const EVERY_INSTANCE_MIN_N: usize = 16;

/// Which planners succeed on all `n` instances of a cell, in words: "every instance (N = 32):
/// orca", or below [`EVERY_INSTANCE_MIN_N`] "all 1 of 1: orca (too few instances to say every
/// instance)", or "no planner succeeds on all N (best: k)".
pub fn all_instances(all: &[&str], best: usize, n: usize) -> String {
    if all.is_empty() {
        format!("no planner succeeds on all {n} (best: {best})")
    } else if n >= EVERY_INSTANCE_MIN_N {
        format!("every instance (N = {n}): {}", all.join(", "))
    } else {
        format!("all {n} of {n}: {} (too few instances to say every instance)", all.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_instance_is_said_only_at_sixteen_instances_or_more() {
        assert_eq!(all_instances(&["orca"], 32, 32), "every instance (N = 32): orca");
        assert_eq!(all_instances(&["orca"], 1, 1), "all 1 of 1: orca (too few instances to say every instance)");
        assert_eq!(all_instances(&[], 3, 4), "no planner succeeds on all 4 (best: 3)");
    }

    #[test]
    fn a_graze_is_within_the_tolerance_and_deeper_is_an_intrusion_with_depth_and_time() {
        assert_eq!(violation(0.0, 0.0, 1e-3), "clear");
        assert_eq!(violation(f64::NAN, 0.0, 1e-3), "clear");
        assert_eq!(violation(4e-4, 0.1, 1e-3), "a graze of 0.4 mm");
        assert_eq!(violation(0.023, 7.6, 1e-3), "an intrusion of 23.0 mm for 7.6 s");
    }

    #[test]
    fn a_joint_claim_names_only_the_planners_that_fail_it_once_each() {
        let rows = vec![
            ("dnmpc".to_string(), 0.0231, 7.6),
            ("hybrid_astar".to_string(), 0.0, 0.0),
            ("orca".to_string(), 4e-4, 0.04),
            ("dnmpc".to_string(), 0.01, 1.0),
        ];
        assert_eq!(failing(&rows, 1e-3), vec!["dnmpc (an intrusion of 23.1 mm for 7.6 s)".to_string()]);
        assert!(failing(&rows[1..3], 1e-3).is_empty());
    }
}
