//! `luis_nlp` in closed loop on the paper scenario: exact double-integrator plant with the
//! input held for Δ, Jacobi updates, broadcasts = each UAV's last prediction shifted by Δ
//! from its new state (hover at t = 0), obstacles from the scenario. All UAVs must reach
//! their targets before the scenario's time cap, with no inter-UAV distance below ξ_pr
//! (1e-3 allowed for the Euler prediction vs exact plant mismatch).
//!
//! The figures (reached, time, min separation and obstacle clearance, mean per-UAV solve
//! time, failures) are written to `$CARGO_TARGET_TMPDIR/luis_nlp_closed_loop.txt`.

use planners::dynamics::exact_step;
use planners::geometry::horizontal_distance;
use planners::luis_nlp::{LuisNlp, LuisNlpParams};
use planners::obstacle::{snapshots, Obstacle};
use planners::trajectory::Trajectory;
use planners::{NeighbourInfo, Observation, Planner, Scenario, SolveStatus, UavState};
use std::path::Path;

#[test]
fn luis_nlp_flies_the_paper_scenario_to_the_targets_without_losing_separation() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let s = Scenario::load(&root.join("experiments/scenarios/paper_3uav.toml")).unwrap();
    let mut planner = LuisNlp::new(&s, LuisNlpParams::default()).unwrap();
    let (n, dt, h) = (s.n_uavs(), s.horizon.control_period_s, s.stage_step_s());
    let obstacles: Vec<Obstacle> = s.obstacles.iter().map(Obstacle::from_spec).collect();
    let mut states: Vec<UavState> = s.uavs.iter().map(|u| UavState { p: u.position, v: u.velocity }).collect();
    let mut broadcasts: Vec<Trajectory> =
        states.iter().map(|x| Trajectory::hover(x.p, x.v, s.horizon.stages, h)).collect();
    let (mut min_sep, mut min_obs) = (f64::INFINITY, f64::INFINITY);
    let (mut solve_time, mut solves, mut failures, mut steps) = (0.0, 0usize, 0usize, 0usize);
    let mut reached = false;
    let mut t = 0.0;
    while t < s.termination.time_cap_s {
        if states.iter().zip(&s.uavs).all(|(x, u)| (x.p - u.target_position).norm() < s.termination.tolerance_m) {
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
    let summary = format!(
        "reached {reached} at t = {t:.2} s ({steps} steps)\nmin inter-UAV distance {min_sep:.4} m (xi_pr {})\n\
         min obstacle-axis distance {min_obs:.4} m\nmean per-UAV solve time {:.3e} s over {solves} solves\nfailed solves {failures}\n",
        s.safety.xi_pr,
        solve_time / solves as f64
    );
    let _ = std::fs::write(Path::new(env!("CARGO_TARGET_TMPDIR")).join("luis_nlp_closed_loop.txt"), &summary);
    assert!(reached, "{summary}");
    assert!(min_sep >= s.safety.xi_pr - 1e-3, "{summary}");
}
