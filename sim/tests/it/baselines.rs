//! The field's baselines (`orca`, `bvc`, `cbf`) flown through the benchmark's closed loop:
//! two UAVs head-on, a UAV that starts at its goal, and `cbf`'s barrier on a dense swap.

use crate::common;

use planners::cbf::{Capability, Certificate};
use planners::Scenario;
use sim::metrics::{summarize, Summary};
use sim::records::RunRecord;
use sim::runner::{run, Quiet, RunOptions};

fn fly(kind: &str, s: &Scenario) -> (RunRecord, Summary) {
    let mut p = sim::registry::planner(kind, s, &toml::Table::new()).unwrap_or_else(|e| panic!("{kind}: {e}"));
    let rec = run(s, p.as_mut(), kind, &RunOptions::default(), &mut Quiet).unwrap();
    let sum = summarize(&rec, s);
    (rec, sum)
}

/// Two UAVs 4 m apart flying through each other's start.
#[test]
fn two_uavs_head_on_pass_keeping_xi_pr() {
    let s = common::circle_swap(2, 2.0, 40.0);
    for kind in ["orca", "bvc", "cbf"] {
        let (_, f) = fly(kind, &s);
        eprintln!(
            "{kind}: head-on reached = {} at {:.2} s, min separation {:.4} m (ξ_pr {}), failed steps {}",
            f.reached, f.t_final_s, f.min_inter_uav_distance, s.safety.xi_pr, f.solver_failures
        );
        assert!(f.reached, "{kind}: {f:?}");
        assert!(f.min_inter_uav_distance >= s.safety.xi_pr, "{kind}: {}", f.min_inter_uav_distance);
    }
}

/// A UAV that starts at rest at its goal does not move (the run ends at once, reached).
#[test]
fn a_uav_at_its_goal_stays_there() {
    let mut s = common::circle_swap(1, 1.0, 5.0);
    s.uavs[0].target_position = s.uavs[0].position;
    s.termination.tolerance_m = 1e-9;
    for kind in ["orca", "bvc", "cbf"] {
        let mut p = sim::registry::planner(kind, &s, &toml::Table::new()).unwrap();
        let rec = run(&s, p.as_mut(), kind, &RunOptions::default(), &mut Quiet).unwrap();
        let moved = rec.records.iter().map(|r| (r.state.p - s.uavs[0].position).norm()).fold(0.0, f64::max);
        assert!(moved < 1e-6, "{kind} moved {moved} m");
    }
}

/// `cbf` on 8 UAVs swapping across a 1.5 m circle: the smallest pairwise barrier h over all
/// steps and pairs, evaluated at the true states with the braking the planner certifies (the
/// box's capability along each pair's line).
#[test]
fn cbf_keeps_every_pairwise_barrier_on_a_dense_swap() {
    let s = common::circle_swap(8, 1.5, 60.0);
    let (rec, f) = fly("cbf", &s);
    let c = Capability::of_box(&s.bounds);
    let n = s.uavs.len();
    let mut worst = f64::INFINITY;
    for step in rec.records.chunks(n) {
        for i in 0..n {
            for j in i + 1..n {
                let (a, b) = (&step[i].state, &step[j].state);
                let h = Certificate::new(a.p - b.p, a.v - b.v, s.safety.xi_pr, &c, Some(&c)).pair.h();
                worst = worst.min(h);
            }
        }
    }
    eprintln!(
        "cbf dense swap: reached = {} at {:.2} s, min h = {worst:.3e} m/s, min separation {:.4} m, barrier-infeasible steps {}",
        f.reached, f.t_final_s, f.min_inter_uav_distance, f.solver_failures
    );
    assert!(worst >= -1e-3, "{worst}");
    assert!(f.min_inter_uav_distance >= s.safety.xi_pr - 1e-3, "{}", f.min_inter_uav_distance);
}

/// Not a check: prints each baseline's median per-UAV compute time per step (and per QP solve)
/// on a 32-UAV circle
/// swap (8 m across, first 10 s). Run with `--ignored --nocapture`.
#[test]
#[ignore]
fn compute_per_step_at_n32() {
    let s = common::circle_swap(32, 4.0, 10.0);
    for kind in ["orca", "bvc", "cbf", "apf", "luis_qp"] {
        let (rec, f) = fly(kind, &s);
        let mut t: Vec<f64> = rec.records.iter().map(|r| r.compute_time_s).collect();
        t.sort_by(f64::total_cmp);
        // Steps that solved a QP (bvc and luis_qp follow their plan in between).
        let mut solved: Vec<f64> = rec.records.iter().filter(|r| r.solver_time_s.is_finite()).map(|r| r.compute_time_s).collect();
        solved.sort_by(f64::total_cmp);
        let med_solved = if solved.is_empty() { f64::NAN } else { solved[solved.len() / 2] };
        eprintln!(
            "{kind}: n = 32, median compute per UAV and step {:.1} µs (per QP solve {:.1} µs), p99 {:.1} µs, min separation {:.3} m, failed steps {}",
            t[t.len() / 2] * 1e6,
            med_solved * 1e6,
            t[t.len() * 99 / 100] * 1e6,
            f.min_inter_uav_distance,
            f.solver_failures
        );
    }
}
