//! The one timing boundary (`planners::timing`), checked over every registered planner: on a
//! short paper flight every reported compute time is positive, a distributed planner's
//! per-UAV times of a step sum to no more than the step's wall time × threads, and a
//! centralized planner's joint time is at most the step's wall time. The solver-only time,
//! where a planner has one, is within its UAV's compute time.

use crate::common;

use sim::runner::{run, Quiet, RunOptions};
use sim::scenarios;

#[test]
fn every_planner_reports_times_inside_the_step_wall_time() {
    let mut s = scenarios::load("paper_3uav.toml");
    s.termination.time_cap_s = 0.4; // 10 steps
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()) as f64;
    for entry in sim::registry::PLANNERS {
        let mut p = sim::registry::build(entry.name, &s, &common::minimal_params(entry.name), &common::context()).unwrap().planner;
        let rec = run(&s, p.as_mut(), entry.name, &RunOptions::default(), &mut Quiet).unwrap();
        assert_eq!(rec.steps, 10, "{}", entry.name);
        for step in rec.records.chunks(rec.n_uavs) {
            let wall = step[0].step_wall_time_s;
            for r in step {
                assert!(r.compute_time_s > 0.0, "{} step {} UAV {}: {}", entry.name, r.step, r.uav, r.compute_time_s);
                assert!(
                    r.solver_time_s.is_nan() || r.solver_time_s <= r.compute_time_s,
                    "{}: solver {} > compute {}",
                    entry.name,
                    r.solver_time_s,
                    r.compute_time_s
                );
            }
            if step[0].joint_timing {
                assert!(step.iter().all(|r| r.joint_timing && r.compute_time_s == step[0].compute_time_s), "{}", entry.name);
                assert!(
                    step[0].compute_time_s <= wall,
                    "{} step {}: joint {} > wall {wall}",
                    entry.name,
                    step[0].step,
                    step[0].compute_time_s
                );
            } else {
                let sum: f64 = step.iter().map(|r| r.compute_time_s).sum();
                assert!(sum <= wall * threads, "{} step {}: Σ {sum} > wall {wall} × {threads}", entry.name, step[0].step);
            }
        }
    }
}
