//! Plain words for the summary columns the report names in sentences and headers, and the
//! wording rules a referee would hold the report to: "graze" only within the safety tolerance
//! (deeper is an intrusion, with its depth and duration), a claim over several planners
//! names the planner that fails it, "every instance" needs 16 instances, a signed-rank test
//! is quoted only where its p could fall below 0.05, and a paired verdict says what its
//! interval and its test each answer.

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

/// Fewest nonzero paired differences at which the exact two-sided Wilcoxon signed-rank test
/// can reach p < `alpha`: its smallest p at n pairs is 2 / 2ⁿ (every difference of one sign).
pub fn fewest_pairs_to_test(alpha: f64) -> usize {
    crate::results::stats::matched::fewest_to_reach(alpha)
}

/// The signed-rank test of the paired differences `d` in words: "Wilcoxon p = 0.01196", or
/// below [`fewest_pairs_to_test`] nonzero differences "too few pairs to test (2; p < 0.05
/// needs 6)": a p of 0.5 at 2 pairs is the smallest there is, not evidence of no difference.
pub fn signed_rank_words(d: &[f64], alpha: f64) -> String {
    let nonzero = d.iter().filter(|x| x.is_finite() && **x != 0.0).count();
    let need = fewest_pairs_to_test(alpha);
    if nonzero < need {
        return too_few_pairs(nonzero, alpha);
    }
    let p = crate::results::stats::wilcoxon::signed_rank(d).map_or(f64::NAN, |t| t.p_value);
    format!("Wilcoxon p = {}", super::data::fmt_num(p))
}

/// "too few pairs to test (2; p < 0.05 needs 6)".
pub fn too_few_pairs(n: usize, alpha: f64) -> String {
    // 1 − 0.95 is 0.050000000000000044 in floating point: the level as it is written.
    let level = (alpha * 1e4).round() / 1e4;
    format!("too few pairs to test ({n}; p < {level} needs {})", fewest_pairs_to_test(alpha))
}

/// What a paired verdict's two numbers answer, in one line: they can disagree without either
/// being wrong (an interval that includes 1 beside p < 0.05 is a consistent, small difference).
pub const PAIRED_READING: &str = "A paired verdict gives two answers: the median ratio's bootstrap interval says how large the typical \
     difference is, and the Wilcoxon signed-rank p says whether one planner is lower on most pairs, whatever the size; an interval \
     that includes 1 beside p < 0.05 is a consistent difference smaller than the interval's width, and the test is quoted only where \
     its p could fall below 0.05 (6 pairs or more).";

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
    fn a_signed_rank_test_is_quoted_only_where_it_can_reach_five_percent() {
        // 2 / 2^5 = 0.0625 cannot reach 0.05; 2 / 2^6 = 0.03125 can.
        assert_eq!(fewest_pairs_to_test(0.05), 6);
        assert_eq!(fewest_pairs_to_test(0.01), 8);
        assert_eq!(signed_rank_words(&[0.1, 0.2], 0.05), "too few pairs to test (2; p < 0.05 needs 6)");
        // Zero differences carry no sign: five nonzero of seven are still too few.
        assert_eq!(signed_rank_words(&[0.1, 0.2, 0.3, 0.4, 0.5, 0.0, 0.0], 0.05), "too few pairs to test (5; p < 0.05 needs 6)");
        // Six differences of one sign: the exact p is 2 / 64.
        assert_eq!(signed_rank_words(&[0.1, 0.2, 0.3, 0.4, 0.5, 0.6], 0.05), "Wilcoxon p = 0.03125");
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
