//! The closed loop. The runner knows only the [`Planner`] trait: it observes, asks for plans,
//! saturates and applies the inputs, records, and stops when every UAV is within tolerance of
//! its target (`reached`) or the time cap is hit.

use crate::comm::{CommSpec, Communication};
use crate::error::{Error, Result};
use crate::obstacle_proximity::ObstacleProximity;
use crate::plant::{self, Plant};
use crate::records::{RunRecord, StepRecord};
use planners::attitude::reference_attitude;
use planners::cost::stage::{horizon_parts, CostParts};
use planners::dynamics::clamp_box;
use planners::geometry::horizontal_distance;
use planners::obstacle::{axis_points, snapshots, Obstacle};
use planners::trajectory::Trajectory;
use planners::{NeighbourInfo, Observation, Planner, Scenario, UavPlan};
use std::time::Instant;

/// Options of one run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    pub seed: u64,
    pub comm: CommSpec,
    /// Keep each step's predicted horizon and per-obstacle/per-neighbour distance lists in
    /// the records (their minima are always kept). Large swarms turn it off so that the
    /// records, and steps.parquet, stay O(n) per step with a small constant.
    pub record_predictions: bool,
    /// Stop the run, as not completed, once the planner's own CPU time over it passes this many
    /// seconds ([`crate::compute_limit`]); `None`: no limit.
    pub max_planner_cpu_s: Option<f64>,
    /// Which UAVs' records the [`RunRecord`] keeps; every record goes to the observer's
    /// [`Observer::recorded`] either way.
    pub keep: Keep,
}

/// Which records a run keeps in memory.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum Keep {
    /// Every UAV's at every step.
    #[default]
    All,
    /// These UAVs' (0-based, ascending): a large swarm's figures draw a few UAVs, and its
    /// other records are streamed to disk by the observer, so that the run's memory is
    /// bounded by the UAVs, not by the steps.
    Uavs(Vec<usize>),
}

impl Default for RunOptions {
    fn default() -> Self {
        Self { seed: 0, comm: CommSpec::default(), record_predictions: true, max_planner_cpu_s: None, keep: Keep::All }
    }
}

/// What a caller may do while a run goes on (progress display, dumping the planner's NLP
/// instances). Both default to nothing.
pub trait Observer {
    /// Called after every step with the simulated time reached.
    fn progress(&mut self, _t: f64) {}

    /// Called after the planner's plan of step `step`, before the inputs are applied.
    fn planned(&mut self, _step: usize, _planner: &dyn Planner) -> Result<()> {
        Ok(())
    }

    /// Called with every step's records (one per UAV, in UAV order) once they are made.
    fn recorded(&mut self, _step: &[StepRecord]) -> Result<()> {
        Ok(())
    }
}

/// An observer that does nothing.
pub struct Quiet;

impl Observer for Quiet {}

/// Flies `planner` on `scenario` in closed loop with the plant the scenario asks for.
pub fn run(
    scenario: &Scenario,
    planner: &mut dyn Planner,
    label: &str,
    opts: &RunOptions,
    observer: &mut dyn Observer,
) -> Result<RunRecord> {
    let mut plant = plant::build(scenario, opts.seed)?;
    run_with_plant(scenario, planner, plant.as_mut(), label, opts, observer)
}

/// [`run`] with a given plant.
pub fn run_with_plant(
    scenario: &Scenario,
    planner: &mut dyn Planner,
    plant: &mut dyn Plant,
    label: &str,
    opts: &RunOptions,
    observer: &mut dyn Observer,
) -> Result<RunRecord> {
    let n = scenario.n_uavs();
    let hz = scenario.horizon;
    let dt = hz.control_period_s;
    let h = scenario.stage_step_s();
    let formation = scenario.formation_offsets();
    let obstacles: Vec<Obstacle> = scenario.obstacles.iter().map(Obstacle::from_spec).collect();
    let mut comm =
        Communication::new(plant.true_states(), hz.stages, h, dt, opts.comm, opts.seed).with_radius(scenario.communication.radius_m);
    let b = &scenario.bounds;
    let veh = &scenario.vehicle;
    let mut records = Vec::new();
    let mut step_records = Vec::with_capacity(n);
    let mut closest_pair_m = Vec::new();
    let max_steps = (scenario.termination.time_cap_s / dt).round() as usize;
    let mut step = 0;
    let mut planar_scratch = PlanarScratch::default();
    // Set when the planner cannot go on (an external program failed): the run ends as failed.
    let mut failure = None;
    let mut compute_limit = opts.max_planner_cpu_s.map(crate::compute_limit::ComputeLimit::new);
    let reached = loop {
        let t = step as f64 * dt;
        let truth = plant.true_states().to_vec();
        let reached = truth.iter().zip(&scenario.uavs).all(|(s, u)| (s.p - u.target_position).norm() < scenario.termination.tolerance_m);
        if reached || step >= max_steps {
            break reached;
        }
        // Checked between steps, after the first: a stopped run has at least one step of rows.
        if let Some(why) = compute_limit.filter(|_| step > 0).and_then(|c| c.check(t, step, scenario.termination.time_cap_s)) {
            failure = Some(why);
            break false;
        }
        let measured = plant.measured();
        let snaps = snapshots(&obstacles, t);
        let neighbours = comm.deliver(t, &measured);
        let obs = Observation { step, time_s: t, states: &measured, obstacles: &snaps, neighbours: &neighbours };
        let started = Instant::now();
        let plans = planner.plan(&obs);
        let step_wall_time_s = started.elapsed().as_secs_f64();
        if let Some(why) = planner.failure() {
            failure = Some(why);
            break false;
        }
        check_plans(&plans, n, hz.stages, label)?;
        if let Some(c) = compute_limit.as_mut() {
            c.add(crate::compute_limit::step_cpu_s(&plans));
        }
        if let Some((i, why)) = plans
            .iter()
            .enumerate()
            .find_map(|(i, p)| crate::plan_check::check_prediction(&p.prediction, &measured[i], h).err().map(|e| (i, e)))
        {
            failure = Some(format!("planner `{label}` at step {step}: UAV {i}'s plan is not consistent: {why}"));
            break false;
        }
        observer.planned(step, planner)?;
        let mut inputs = Vec::with_capacity(n);
        let axes = axis_points(&snaps);
        let proximity = ObstacleProximity::new(&snaps, &axes);
        let predictions: Vec<&Trajectory> = plans.iter().map(|p| &p.prediction).collect();
        for (i, plan) in plans.iter().enumerate() {
            let finite = plan.input.iter().all(|x| x.is_finite());
            let input = if finite { clamp_box(&plan.input, &b.a_min, &b.a_max) } else { Vec3::zeros() };
            inputs.push(input);
            let (phi_c, theta_c) = reference_attitude(&input, veh.mass_kg, veh.yaw_rad, veh.gravity_m_s2);
            let parts = plan_cost_parts(&plan.prediction, i, scenario, &formation, &neighbours[i], false);
            let planar = planar_scratch.parts(&plan.prediction, i, scenario, &formation, &neighbours[i]);
            let joint = joint_plan_cost_parts(&predictions, i, scenario, &formation, &neighbours[i]);
            let (min_obstacle_distance, min_obstacle_clearance) = proximity.nearest(&truth[i].p);
            // The UAVs in range: every other one without a communication radius.
            let neighbour_distances: Vec<f64> = neighbours[i].iter().map(|nb| (truth[i].p - truth[nb.id].p).norm()).collect();
            let min_neighbour_distance = neighbour_distances.iter().copied().fold(f64::INFINITY, f64::min);
            let keep = opts.record_predictions;
            step_records.push(StepRecord {
                step,
                time_s: t,
                uav: i,
                state: truth[i],
                measured: measured[i],
                input,
                input_saturated: !finite || input != plan.input,
                phi_c,
                theta_c,
                compute_time_s: plan.compute_time_s(),
                compute_cpu_time_s: plan.compute_cpu_s(),
                joint_timing: plan.is_joint(),
                replanned: plan.replanned,
                solver_time_s: plan.solver_time.map_or(f64::NAN, |t| t.wall_s),
                solver_cpu_time_s: plan.solver_time.map_or(f64::NAN, |t| t.cpu_s),
                step_wall_time_s,
                iterations: plan.iterations,
                evaluations: plan.evaluations,
                status: plan.status,
                objective: plan.objective,
                trajectory_cost: parts.weighted(&scenario.weights),
                planar_trajectory_cost: planar.weighted(&scenario.weights),
                joint_plan_cost: joint.weighted(&scenario.weights),
                parts,
                min_obstacle_distance,
                min_obstacle_clearance,
                min_neighbour_distance,
                obstacle_distances: if keep {
                    snaps.iter().map(|o| horizontal_distance(&truth[i].p, &o.center)).collect()
                } else {
                    Vec::new()
                },
                neighbour_distances: if keep { neighbour_distances } else { Vec::new() },
                prediction: if keep { plan.prediction.p.clone() } else { Vec::new() },
            });
        }
        closest_pair_m.push(step_records.iter().map(|r| r.min_neighbour_distance).fold(f64::INFINITY, f64::min));
        observer.recorded(&step_records)?;
        match &opts.keep {
            Keep::All => records.append(&mut step_records),
            Keep::Uavs(kept) => {
                records.extend(kept.iter().filter_map(|&i| step_records.get(i).cloned()));
                step_records.clear();
            }
        }
        let accels = plant.apply(&inputs, t, dt);
        comm.record(t, &measured, &accels, plans.into_iter().map(|p| p.into_plan().prediction));
        step += 1;
        observer.progress(step as f64 * dt);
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
        closest_pair_m,
        final_states: plant.true_states().to_vec(),
        complexity: planner.complexity(),
        failure,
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
    if planar {
        PlanarScratch::default().parts(plan, i, scenario, formation, neighbours)
    } else {
        cost_parts_against(plan, i, scenario, formation, neighbours.iter().map(|nb| (nb.id, &nb.trajectory.p[..])))
    }
}

/// The unweighted parts of J_i(t) of UAV i's plan evaluated against the **committed joint
/// plan**: the same neighbours as [`plan_cost_parts`] (those whose broadcasts UAV i received
/// this step, every other UAV without a communication radius), but with the predictions those
/// UAVs' plans made at this same step in place of their broadcasts. Summed over the UAVs of a
/// centralized planner without a radius, it is the unpenalized part of the joint objective the
/// planner minimized (`planners::cnmpc::evaluate`); for a single UAV it equals J_i(t).
pub fn joint_plan_cost_parts(
    predictions: &[&Trajectory],
    i: usize,
    scenario: &Scenario,
    formation: &planners::scenario::FormationOffsets,
    neighbours: &[NeighbourInfo],
) -> CostParts {
    let others = neighbours.iter().map(|nb| (nb.id, &predictions[nb.id].p[..]));
    cost_parts_against(predictions[i], i, scenario, formation, others)
}

/// h·Σ_q L(τ_q) of UAV i's plan against `others` = (UAV index, its positions at the nodes);
/// the formation pairs among them enter the formation term. The positions are used in place:
/// no copy per neighbour.
fn cost_parts_against<'a>(
    plan: &Trajectory,
    i: usize,
    scenario: &Scenario,
    formation: &planners::scenario::FormationOffsets,
    others: impl Iterator<Item = (usize, &'a [Vec3])>,
) -> CostParts {
    let u = &scenario.uavs[i];
    let nb: Vec<(&[Vec3], Vec3)> = others.filter_map(|(id, p)| formation.get(i, id).map(|t| (p, t))).collect();
    horizon_parts(plan, &u.target_position, &u.target_velocity, &nb)
}

/// Buffers for the planar cost: the plan and the formation neighbours' positions with z
/// dropped, reused from one UAV to the next (the runner evaluates it for every UAV and step,
/// and a fresh copy per neighbour made it the runner's largest cost at n = 1000).
#[derive(Default)]
struct PlanarScratch {
    plan: Option<Trajectory>,
    /// The formation neighbours' flattened positions, one after the other.
    positions: Vec<Vec3>,
    /// (offset into `positions`, length, flattened θ_ij) per formation neighbour.
    spans: Vec<(usize, usize, Vec3)>,
}

impl PlanarScratch {
    fn parts(
        &mut self,
        plan: &Trajectory,
        i: usize,
        scenario: &Scenario,
        formation: &planners::scenario::FormationOffsets,
        neighbours: &[NeighbourInfo],
    ) -> CostParts {
        let flat = |v: &Vec3| Vec3::new(v.x, v.y, 0.0);
        let refill = |dst: &mut Vec<Vec3>, src: &[Vec3]| {
            dst.clear();
            dst.extend(src.iter().map(flat));
        };
        let fp = self.plan.get_or_insert_with(|| Trajectory { h: plan.h, p: Vec::new(), v: Vec::new(), a: Vec::new() });
        fp.h = plan.h;
        refill(&mut fp.p, &plan.p);
        refill(&mut fp.v, &plan.v);
        refill(&mut fp.a, &plan.a);
        self.positions.clear();
        self.spans.clear();
        for nb in neighbours {
            if let Some(t) = formation.get(i, nb.id) {
                let start = self.positions.len();
                self.positions.extend(nb.trajectory.p.iter().map(flat));
                self.spans.push((start, nb.trajectory.p.len(), flat(&t)));
            }
        }
        let nb: Vec<(&[Vec3], Vec3)> = self.spans.iter().map(|&(s, len, t)| (&self.positions[s..s + len], t)).collect();
        let u = &scenario.uavs[i];
        horizon_parts(fp, &flat(&u.target_position), &flat(&u.target_velocity), &nb)
    }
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
