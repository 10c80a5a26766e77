//! Test support: the closed loop in miniature, so planner tests can fly a scenario without
//! the harness crate (which depends on this one).
//!
//! Same rules as the harness runner: exact double integrator with each plan's input (clipped
//! to the acceleration box, zero if non-finite) held for Δ; obstacles at their true position;
//! broadcasts are the previous predictions shifted by Δ from the current states (hover at
//! t = 0); the flight ends when every UAV is within tolerance of its target or at the cap.

use crate::cost::stage::horizon_parts;
use crate::dynamics::{clamp_box, exact_step};
use crate::geometry::{horizontal_distance, Vec3};
use crate::obstacle::{snapshots, Obstacle};
use crate::planner::{NeighbourInfo, Observation, Planner, UavState};
use crate::scenario::Scenario;
use crate::trajectory::Trajectory;
use std::path::Path;

/// What a flight measured.
#[derive(Debug, Clone, Default)]
pub struct Flight {
    pub reached: bool,
    pub t_final_s: f64,
    pub steps: usize,
    /// Min over time and pairs of the 3-D inter-UAV distance.
    pub min_separation: f64,
    /// Min over time, UAVs and obstacles of the horizontal distance to the axis.
    pub min_obstacle_distance: f64,
    /// Mean over steps and UAVs of the reported solve time and iterations.
    pub mean_solve_time_s: f64,
    pub mean_iterations: f64,
    /// Mean over steps and UAVs of J_i(t) = h·Σ_q L(τ_q) of the plan (ERRATA, metrics).
    pub mean_trajectory_cost: f64,
    /// UAV-steps whose status counts as a failure (`Failed`, `NoPath`).
    pub failed: usize,
}

/// The scenario file of the repository's `experiments/scenarios` folder.
pub fn scenario(name: &str) -> Scenario {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments/scenarios").join(name);
    Scenario::load(&file).expect("scenario loads")
}

/// Flies `planner` on `s` in closed loop.
pub fn fly(s: &Scenario, planner: &mut dyn Planner) -> Flight {
    let n = s.n_uavs();
    let hz = s.horizon;
    let dt = hz.control_period_s;
    let h = s.stage_step_s();
    let formation = s.formation_offsets();
    let obstacles: Vec<Obstacle> = s.obstacles.iter().map(Obstacle::from_spec).collect();
    let mut states: Vec<UavState> = s.uavs.iter().map(|u| UavState { p: u.position, v: u.velocity }).collect();
    let mut last: Vec<Option<Trajectory>> = vec![None; n];
    let max_steps = (s.termination.time_cap_s / dt).round() as usize;
    let mut f = Flight { min_separation: f64::INFINITY, min_obstacle_distance: f64::INFINITY, ..Default::default() };
    let (mut time_sum, mut iter_sum, mut cost_sum) = (0.0, 0.0, 0.0);
    let mut step = 0;
    loop {
        let t = step as f64 * dt;
        let snaps = snapshots(&obstacles, t);
        for i in 0..n {
            for j in i + 1..n {
                f.min_separation = f.min_separation.min((states[i].p - states[j].p).norm());
            }
            for o in &snaps {
                f.min_obstacle_distance = f.min_obstacle_distance.min(horizontal_distance(&states[i].p, &o.center));
            }
        }
        f.reached = states
            .iter()
            .zip(&s.uavs)
            .all(|(st, u)| (st.p - u.target_position).norm() < s.termination.tolerance_m);
        if f.reached || step >= max_steps {
            break;
        }
        let broadcasts: Vec<Trajectory> = states
            .iter()
            .zip(&last)
            .map(|(st, plan)| match plan {
                Some(plan) => plan.shifted(st.p, st.v, dt),
                None => Trajectory::hover(st.p, st.v, hz.stages, h),
            })
            .collect();
        let neighbours: Vec<Vec<NeighbourInfo>> = (0..n)
            .map(|i| {
                (0..n)
                    .filter(|&j| j != i)
                    .map(|j| NeighbourInfo { id: j, trajectory: broadcasts[j].clone(), age_s: 0.0 })
                    .collect()
            })
            .collect();
        let obs = Observation { step, time_s: t, states: &states, obstacles: &snaps, neighbours: &neighbours };
        let plans = planner.plan(&obs);
        assert_eq!(plans.len(), n, "one plan per UAV");
        for (i, plan) in plans.iter().enumerate() {
            assert_eq!(plan.prediction.stages(), hz.stages, "prediction on the stage grid");
            time_sum += plan.solve_time_s;
            iter_sum += plan.iterations as f64;
            f.failed += usize::from(matches!(plan.status, crate::SolveStatus::Failed | crate::SolveStatus::NoPath));
            let u = &s.uavs[i];
            let nb: Vec<(&[Vec3], Vec3)> = neighbours[i]
                .iter()
                .filter_map(|nb| formation.get(i, nb.id).map(|th| (&nb.trajectory.p[..], th)))
                .collect();
            cost_sum += horizon_parts(&plan.prediction, &u.target_position, &u.target_velocity, &nb).weighted(&s.weights);
            let a = if plan.input.iter().all(|x| x.is_finite()) { plan.input } else { Vec3::zeros() };
            let a = clamp_box(&a, &s.bounds.a_min, &s.bounds.a_max);
            (states[i].p, states[i].v) = exact_step(&states[i].p, &states[i].v, &a, dt);
        }
        for (slot, plan) in last.iter_mut().zip(plans) {
            *slot = Some(plan.prediction);
        }
        step += 1;
    }
    let samples = (step * n).max(1) as f64;
    f.steps = step;
    f.t_final_s = step as f64 * dt;
    f.mean_solve_time_s = time_sum / samples;
    f.mean_iterations = iter_sum / samples;
    f.mean_trajectory_cost = cost_sum / samples;
    f
}
