//! The closed loop. The runner knows only the [`Planner`] trait: it observes, asks for plans,
//! saturates and applies the inputs, records, and stops when every UAV is within tolerance of
//! its target (`reached`) or the time cap is hit.

use crate::comm::{CommSpec, Communication};
use crate::error::{Error, Result};
use crate::plant::Plant;
use crate::records::{RunRecord, StepRecord};
use planners::attitude::reference_attitude;
use planners::cost::stage::{horizon_parts, CostParts};
use planners::dynamics::clamp_box;
use planners::geometry::horizontal_distance;
use planners::obstacle::{snapshots, Obstacle};
use planners::trajectory::Trajectory;
use planners::{NeighbourInfo, Observation, Planner, Scenario, UavPlan, UavState};
use std::path::PathBuf;
use std::time::Instant;

/// Options of one run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    pub seed: u64,
    pub comm: CommSpec,
    /// Write every K-th step's per-UAV NLP instances as JSON into the folder.
    pub dump_instances: Option<(usize, PathBuf)>,
    /// Keep each step's predicted horizon and per-obstacle/per-neighbour distance lists in
    /// the records (their minima are always kept). Large swarms turn it off so that the
    /// records, and steps.parquet, stay O(n) per step with a small constant.
    pub record_predictions: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self { seed: 0, comm: CommSpec::default(), dump_instances: None, record_predictions: true }
    }
}

/// Flies `planner` on `scenario` in closed loop. `progress` receives the simulated time.
pub fn run(
    scenario: &Scenario,
    planner: &mut dyn Planner,
    label: &str,
    opts: &RunOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<RunRecord> {
    let n = scenario.n_uavs();
    let hz = scenario.horizon;
    let dt = hz.control_period_s;
    let h = scenario.stage_step_s();
    let formation = scenario.formation_offsets();
    let obstacles: Vec<Obstacle> = scenario.obstacles.iter().map(Obstacle::from_spec).collect();
    let mut states: Vec<UavState> = scenario.uavs.iter().map(|u| UavState { p: u.position, v: u.velocity }).collect();
    let mut comm = Communication::new(&states, hz.stages, h, dt, opts.comm, opts.seed).with_radius(scenario.communication.radius_m);
    let mut plant = Plant::new(&scenario.disturbance, opts.seed);
    let b = &scenario.bounds;
    let veh = &scenario.vehicle;
    let mut records = Vec::new();
    let max_steps = (scenario.termination.time_cap_s / dt).round() as usize;
    let mut step = 0;
    let reached = loop {
        let t = step as f64 * dt;
        let reached = states
            .iter()
            .zip(&scenario.uavs)
            .all(|(s, u)| (s.p - u.target_position).norm() < scenario.termination.tolerance_m);
        if reached || step >= max_steps {
            break reached;
        }
        let snaps = snapshots(&obstacles, t);
        let neighbours = comm.deliver(t, &states);
        let obs = Observation { step, time_s: t, states: &states, obstacles: &snaps, neighbours: &neighbours };
        let started = Instant::now();
        let plans = planner.plan(&obs);
        let step_wall_time_s = started.elapsed().as_secs_f64();
        check_plans(&plans, n, hz.stages, label)?;
        if let Some((k, dir)) = &opts.dump_instances {
            if step % k == 0 {
                dump(dir, step, &planner.last_instances())?;
            }
        }
        for (i, plan) in plans.iter().enumerate() {
            let finite = plan.input.iter().all(|x| x.is_finite());
            let input = if finite { clamp_box(&plan.input, &b.a_min, &b.a_max) } else { Vec3::zeros() };
            let (phi_c, theta_c) = reference_attitude(&input, veh.mass_kg, veh.yaw_rad, veh.gravity_m_s2);
            let parts = plan_cost_parts(&plan.prediction, i, scenario, &formation, &neighbours[i], false);
            let planar = plan_cost_parts(&plan.prediction, i, scenario, &formation, &neighbours[i], true);
            let obstacle_distances: Vec<f64> = snaps.iter().map(|o| horizontal_distance(&states[i].p, &o.center)).collect();
            let min_obstacle_distance = obstacle_distances.iter().copied().fold(f64::INFINITY, f64::min);
            let min_obstacle_clearance = obstacle_distances.iter().zip(&snaps).map(|(d, o)| d - o.radius).fold(f64::INFINITY, f64::min);
            // The UAVs in range: every other one without a communication radius.
            let neighbour_distances: Vec<f64> = neighbours[i].iter().map(|nb| (states[i].p - states[nb.id].p).norm()).collect();
            let min_neighbour_distance = neighbour_distances.iter().copied().fold(f64::INFINITY, f64::min);
            let keep = opts.record_predictions;
            records.push(StepRecord {
                step,
                time_s: t,
                uav: i,
                state: states[i],
                input,
                input_saturated: !finite || input != plan.input,
                phi_c,
                theta_c,
                solve_time_s: plan.solve_time_s,
                step_wall_time_s,
                iterations: plan.iterations,
                status: plan.status,
                objective: plan.objective,
                trajectory_cost: parts.weighted(&scenario.weights),
                planar_trajectory_cost: planar.weighted(&scenario.weights),
                parts,
                min_obstacle_distance,
                min_obstacle_clearance,
                min_neighbour_distance,
                obstacle_distances: if keep { obstacle_distances } else { Vec::new() },
                neighbour_distances: if keep { neighbour_distances } else { Vec::new() },
                prediction: if keep { plan.prediction.p.clone() } else { Vec::new() },
            });
        }
        let accels: Vec<Vec3> = records[records.len() - n..].iter().map(|r| r.input + plant.disturbance(t)).collect();
        comm.record(t, &states, &accels, plans.into_iter().map(|p| p.prediction));
        for (s, a) in states.iter_mut().zip(&accels) {
            *s = Plant::step(s, a, dt);
        }
        step += 1;
        progress(step as f64 * dt);
    };
    Ok(RunRecord {
        planner: label.to_string(),
        scenario: scenario.name.clone(),
        seed: opts.seed,
        n_uavs: n,
        control_period_s: dt,
        reached,
        t_final_s: step as f64 * dt,
        steps: step,
        records,
        final_states: states,
        complexity: planner.complexity(),
        sweep: None,
        run_index: 0,
        peak_rss_bytes: None,
    })
}

use planners::Vec3;

/// The unweighted parts of J_i(t) = h·Σ_q L(τ_q) of UAV i's plan, with the neighbours'
/// positions taken from the broadcasts it saw at this step (ERRATA, metrics). With `planar`,
/// the z components of positions, velocities, inputs and offsets are dropped (the paper's
/// "planar trajectory cost" of the Hybrid A* comparison).
pub fn plan_cost_parts(
    plan: &Trajectory,
    i: usize,
    scenario: &Scenario,
    formation: &planners::scenario::FormationOffsets,
    neighbours: &[NeighbourInfo],
    planar: bool,
) -> CostParts {
    let u = &scenario.uavs[i];
    let flat = |v: &Vec3| if planar { Vec3::new(v.x, v.y, 0.0) } else { *v };
    let flatten = |t: &Trajectory| Trajectory {
        h: t.h,
        p: t.p.iter().map(flat).collect(),
        v: t.v.iter().map(flat).collect(),
        a: t.a.iter().map(flat).collect(),
    };
    let plan = flatten(plan);
    let nb_traj: Vec<(Vec<Vec3>, Vec3)> = neighbours
        .iter()
        .filter_map(|nb| formation.get(i, nb.id).map(|t| (nb.trajectory.p.iter().map(flat).collect(), flat(&t))))
        .collect();
    let nb: Vec<(&[Vec3], Vec3)> = nb_traj.iter().map(|(p, t)| (&p[..], *t)).collect();
    horizon_parts(&plan, &flat(&u.target_position), &flat(&u.target_velocity), &nb)
}

fn check_plans(plans: &[UavPlan], n: usize, stages: usize, label: &str) -> Result<()> {
    if plans.len() != n {
        return Err(Error::Run(format!("planner `{label}` returned {} plans for {n} UAVs", plans.len())));
    }
    for (i, p) in plans.iter().enumerate() {
        let t = &p.prediction;
        if t.a.len() != stages || t.p.len() != stages + 1 || t.v.len() != stages + 1 {
            return Err(Error::Run(format!(
                "planner `{label}` returned a prediction of {} stages for UAV {i}, expected N = {stages}",
                t.a.len()
            )));
        }
    }
    Ok(())
}

fn dump(dir: &std::path::Path, step: usize, instances: &[serde_json::Value]) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(Error::io(format!("creating {}", dir.display())))?;
    for (i, inst) in instances.iter().enumerate() {
        let path = dir.join(format!("step{step:05}_uav{i}.json"));
        let text = serde_json::to_string_pretty(inst).map_err(|e| Error::Run(e.to_string()))?;
        crate::output::write_atomic(&path, text.as_bytes())?;
    }
    Ok(())
}
