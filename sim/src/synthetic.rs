//! Hand-made runs for the metrics' and outcome's tests: positions given at every sample, the
//! other record fields neutral, so that a test states the geometry it grades and nothing else.

use crate::records::{RunRecord, StepRecord};
use planners::cost::stage::CostParts;
use planners::geometry::horizontal_distance;
use planners::obstacle::{snapshots, Obstacle};
use planners::scenario::{Formation, UavSpec};
use planners::{Complexity, Scenario, SolveStatus, UavState, Vec3};

/// The paper's scenario with the given UAVs (start = first, target = second), no formation
/// and no obstacles.
pub fn scenario(uavs: &[(Vec3, Vec3)]) -> Scenario {
    let mut s = crate::scenarios::load("paper_3uav.toml");
    s.uavs = uavs
        .iter()
        .map(|&(p, t)| UavSpec { position: p, velocity: Vec3::zeros(), target_position: t, target_velocity: Vec3::zeros() })
        .collect();
    s.formation = Formation::default();
    s.obstacles.clear();
    s
}

/// A run of `scenario` through `positions` (one entry per sample, one position per UAV),
/// Δ apart: the last entry is the final state, the others are steps. Velocities are the
/// forward differences (the last step's repeated at the end). Step k takes `compute(k).0`
/// seconds per UAV and is replanned when `compute(k).1`.
pub fn run(scenario: &Scenario, positions: &[Vec<Vec3>], reached: bool, compute: impl Fn(usize) -> (f64, bool)) -> RunRecord {
    let dt = scenario.horizon.control_period_s;
    let n = scenario.uavs.len();
    let k_last = positions.len() - 1;
    let state = |k: usize, i: usize| {
        let (a, b) = if k < k_last { (k, k + 1) } else { (k_last.saturating_sub(1), k_last) };
        let v = if a == b { Vec3::zeros() } else { (positions[b][i] - positions[a][i]) / dt };
        UavState { p: positions[k][i], v }
    };
    let obstacles: Vec<Obstacle> = scenario.obstacles.iter().map(Obstacle::from_spec).collect();
    let mut records = Vec::new();
    for k in 0..k_last {
        let t = k as f64 * dt;
        let snaps = snapshots(&obstacles, t);
        let (compute_s, replanned) = compute(k);
        for i in 0..n {
            let st = state(k, i);
            let d: Vec<f64> = snaps.iter().map(|o| horizontal_distance(&st.p, &o.center)).collect();
            records.push(StepRecord {
                step: k,
                time_s: t,
                uav: i,
                state: st,
                measured: st,
                input: Vec3::zeros(),
                input_saturated: false,
                phi_c: 0.0,
                theta_c: 0.0,
                compute_time_s: compute_s,
                compute_cpu_time_s: compute_s,
                joint_timing: false,
                replanned,
                solver_time_s: f64::NAN,
                solver_cpu_time_s: f64::NAN,
                step_wall_time_s: compute_s * n as f64,
                iterations: 0,
                evaluations: 0,
                status: SolveStatus::Converged,
                objective: f64::NAN,
                trajectory_cost: 0.0,
                planar_trajectory_cost: 0.0,
                joint_plan_cost: 0.0,
                parts: CostParts::default(),
                min_obstacle_distance: d.iter().copied().fold(f64::INFINITY, f64::min),
                min_obstacle_clearance: d.iter().zip(&snaps).map(|(d, o)| d - o.radius).fold(f64::INFINITY, f64::min),
                min_neighbour_distance: f64::INFINITY,
                obstacle_distances: Vec::new(),
                neighbour_distances: Vec::new(),
                prediction: Vec::new(),
            });
        }
    }
    RunRecord {
        planner: "synthetic".into(),
        scenario: scenario.name.clone(),
        seed: 0,
        n_uavs: n,
        control_period_s: dt,
        reached,
        t_final_s: k_last as f64 * dt,
        steps: k_last,
        closest_pair_m: vec![f64::INFINITY; k_last],
        records,
        final_states: (0..n).map(|i| state(k_last, i)).collect(),
        complexity: Complexity { decision_vars: 0, constraints: 0, complexity: 0.0, expression: String::new() },
        failure: None,
    }
}

/// Positions of UAVs flying straight from their starts to their targets at `speed` (m/s),
/// each stopping there, for `samples` samples Δ apart.
pub fn straight(scenario: &Scenario, speed: f64, samples: usize) -> Vec<Vec<Vec3>> {
    let dt = scenario.horizon.control_period_s;
    (0..samples)
        .map(|k| {
            let t = k as f64 * dt;
            scenario
                .uavs
                .iter()
                .map(|u| {
                    let d = u.target_position - u.position;
                    let len = d.norm();
                    if len == 0.0 {
                        u.position
                    } else {
                        u.position + d * ((speed * t).min(len) / len)
                    }
                })
                .collect()
        })
        .collect()
}
