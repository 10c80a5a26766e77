//! `luis_nlp` in closed loop on the paper scenario: exact double-integrator plant with the
//! input held for Δ, Jacobi updates, broadcasts = each UAV's last prediction shifted by Δ
//! from its new state (hover at t = 0), obstacles from the scenario.
//!
//! The full flight (to the targets, ~18.5 s simulated, ~460 steps) takes 60–80 s of wall time
//! on the 2 shared cores of this project's machines: the slowest test of the suite, kept
//! because it is the only check that the stagewise baseline reaches its targets.
//!
//! It writes its figures (reached, time, min separation and obstacle clearance, mean
//! per-UAV solve time and Ipopt iterations, failures) to
//! `$CARGO_TARGET_TMPDIR/luis_nlp_closed_loop*.txt` instead of printing them.

use planners::dynamics::exact_step;
use planners::geometry::horizontal_distance;
use planners::luis_nlp::{LuisNlp, LuisNlpParams};
use planners::obstacle::{snapshots, Obstacle};
use planners::trajectory::Trajectory;
use planners::{NeighbourInfo, Observation, Planner, Scenario, SolveStatus, UavState};
use std::path::Path;

/// The Euler prediction vs the exact plant: separation may be short of ξ_pr by this much.
const SEPARATION_SLACK: f64 = 1e-3;

struct Flight {
    scenario: Scenario,
    reached: bool,
    t: f64,
    start_dist: Vec<f64>,
    end_dist: Vec<f64>,
    min_sep: f64,
    failures: usize,
    summary: String,
}

fn fly(cap_s: f64, file: &str) -> Flight {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let s = Scenario::load(&root.join("experiments/scenarios/paper_3uav.toml")).unwrap();
    let mut planner = LuisNlp::new(&s, LuisNlpParams::default()).unwrap();
    let (n, dt, h) = (s.n_uavs(), s.horizon.control_period_s, s.stage_step_s());
    let obstacles: Vec<Obstacle> = s.obstacles.iter().map(Obstacle::from_spec).collect();
    let mut states: Vec<UavState> = s.uavs.iter().map(|u| UavState { p: u.position, v: u.velocity }).collect();
    let mut broadcasts: Vec<Trajectory> =
        states.iter().map(|x| Trajectory::hover(x.p, x.v, s.horizon.stages, h)).collect();
    let dist = |states: &[UavState]| -> Vec<f64> { states.iter().zip(&s.uavs).map(|(x, u)| (x.p - u.target_position).norm()).collect() };
    let start_dist = dist(&states);
    let (mut min_sep, mut min_obs) = (f64::INFINITY, f64::INFINITY);
    let (mut solve_time, mut solves, mut failures, mut steps, mut iterations) = (0.0, 0usize, 0usize, 0usize, 0u64);
    let mut reached = false;
    let mut t = 0.0;
    while t < cap_s.min(s.termination.time_cap_s) {
        if dist(&states).iter().all(|&d| d < s.termination.tolerance_m) {
            reached = true;
            break;
        }
        let neighbours: Vec<Vec<NeighbourInfo>> = (0..n)
            .map(|i| (0..n).filter(|&j| j != i).map(|j| NeighbourInfo { id: j, trajectory: broadcasts[j].clone(), age_s: 0.0 }).collect())
            .collect();
        let obs_now = snapshots(&obstacles, t);
        let plans = planner.plan(&Observation { step: steps, time_s: t, states: &states, obstacles: &obs_now, neighbours: &neighbours });
        for (i, plan) in plans.iter().enumerate() {
            let (p, v) = exact_step(&states[i].p, &states[i].v, &plan.input, dt);
            states[i] = UavState { p, v };
            broadcasts[i] = plan.prediction.shifted(p, v, dt);
            solve_time += plan.solve_time_s;
            solves += 1;
            iterations += plan.iterations as u64;
            failures += (plan.status == SolveStatus::Failed) as usize;
        }
        steps += 1;
        t = steps as f64 * dt;
        for i in 0..n {
            for j in i + 1..n {
                min_sep = min_sep.min((states[i].p - states[j].p).norm());
            }
            for o in &snapshots(&obstacles, t) {
                min_obs = min_obs.min(horizontal_distance(&states[i].p, &o.center));
            }
        }
    }
    let end_dist = dist(&states);
    let summary = format!(
        "cap {cap_s} s: reached {reached} at t = {t:.2} s ({steps} steps)\nmin inter-UAV distance {min_sep:.4} m (xi_pr {})\n\
         min obstacle-axis distance {min_obs:.4} m\nmean per-UAV solve time {:.3e} s over {solves} solves, mean Ipopt iterations {:.1}\n\
         failed solves {failures}\ndistance to target: start {start_dist:.3?}, end {end_dist:.3?}\n",
        s.safety.xi_pr,
        solve_time / solves as f64,
        iterations as f64 / solves as f64
    );
    let _ = std::fs::write(Path::new(env!("CARGO_TARGET_TMPDIR")).join(file), &summary);
    Flight { scenario: s, reached, t, start_dist, end_dist, min_sep, failures, summary }
}

#[test]
fn luis_nlp_flies_the_paper_scenario_to_the_targets_without_losing_separation() {
    let f = fly(f64::INFINITY, "luis_nlp_closed_loop.txt");
    assert!(f.reached, "{}", f.summary);
    assert!(f.t < f.scenario.termination.time_cap_s, "{}", f.summary);
    for (a, b) in f.start_dist.iter().zip(&f.end_dist) {
        assert!(b < a && *b < f.scenario.termination.tolerance_m, "{}", f.summary);
    }
    assert!(f.min_sep >= f.scenario.safety.xi_pr - SEPARATION_SLACK, "{}", f.summary);
    assert_eq!(f.failures, 0, "{}", f.summary);
}
