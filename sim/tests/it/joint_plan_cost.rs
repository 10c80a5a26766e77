//! The two readings of Table 2's cost: `trajectory_cost` (each plan against the broadcasts its
//! UAV saw) and `joint_plan_cost` (each plan against the plans the others made at the same
//! step). For CNMPC the joint reading summed over UAVs is the unpenalized part of the joint
//! objective it minimizes (`planners::cnmpc::evaluate`); for one UAV the readings agree.

use planners::cnmpc::{evaluate, predictions, Joint, JointWorkspace};
use planners::cost::omega::omega_cost;
use planners::cost::Need;
use planners::nlp::NlpParams;
use planners::obstacle::{snapshots, Obstacle};
use planners::scenario::FormationOffsets;
use planners::trajectory::Trajectory;
use planners::{Observation, Scenario, UavState, Vec3};
use sim::comm::{CommSpec, Communication};
use sim::runner::{joint_plan_cost_parts, run, Quiet, RunOptions};
use sim::scenarios;

/// The joint problem of `s` at its start with every penalty switched off (no obstacles, no
/// velocity bound, ξ_pr = 0), so that `evaluate` − δ·ω^β is Σ_u h·Σ_q L_u: the quantity the
/// joint reading must reproduce.
fn unpenalized_joint(s: &Scenario) -> Joint {
    let mut params = NlpParams::from_scenario(s);
    params.bounds.v_min = Vec3::repeat(-1e9);
    params.bounds.v_max = Vec3::repeat(1e9);
    params.xi_pr = 0.0;
    Joint {
        params,
        states: s.uavs.iter().map(|u| UavState { p: u.position, v: u.velocity }).collect(),
        targets: s.uavs.iter().map(|u| UavState { p: u.target_position, v: u.target_velocity }).collect(),
        obstacles: Vec::new(),
        formation: FormationOffsets::from_scenario(s),
    }
}

/// The runner's first observation of `s`: true states, obstacles at t = 0, hover broadcasts.
fn first_plans(s: &Scenario, kind: &str) -> Vec<Trajectory> {
    let states: Vec<UavState> = s.uavs.iter().map(|u| UavState { p: u.position, v: u.velocity }).collect();
    let obstacles: Vec<Obstacle> = s.obstacles.iter().map(Obstacle::from_spec).collect();
    let snaps = snapshots(&obstacles, 0.0);
    let hz = s.horizon;
    let mut comm = Communication::new(&states, hz.stages, s.stage_step_s(), hz.control_period_s, CommSpec::default(), 0);
    let neighbours = comm.deliver(0.0, &states);
    let obs = Observation { step: 0, time_s: 0.0, states: &states, obstacles: &snaps, neighbours: &neighbours };
    let mut planner = sim::registry::planner(kind, s, &toml::Table::new()).unwrap();
    planner.plan(&obs).into_iter().map(|p| p.into_plan().prediction).collect()
}

/// Σ_i of the joint reading of `plans`, every other UAV a neighbour (no communication radius).
fn joint_reading(s: &Scenario, plans: &[Trajectory]) -> f64 {
    let formation = s.formation_offsets();
    let refs: Vec<&Trajectory> = plans.iter().collect();
    let hz = s.horizon;
    let states: Vec<UavState> = s.uavs.iter().map(|u| UavState { p: u.position, v: u.velocity }).collect();
    let mut comm = Communication::new(&states, hz.stages, s.stage_step_s(), hz.control_period_s, CommSpec::default(), 0);
    let neighbours = comm.deliver(0.0, &states);
    (0..plans.len()).map(|i| joint_plan_cost_parts(&refs, i, s, &formation, &neighbours[i]).weighted(&s.weights)).sum()
}

/// The decision vector of a joint plan: σ^u_k is the acceleration at segment k's first stage.
fn decision_vector(s: &Scenario, plans: &[Trajectory], omega: f64) -> Vec<f64> {
    let (n, m) = (s.horizon.stages, s.horizon.segments);
    let mut x: Vec<f64> = plans.iter().flat_map(|t| (0..m).flat_map(move |k| t.a[k * n / m].iter().copied().collect::<Vec<_>>())).collect();
    x.push(omega);
    x
}

#[test]
fn cnmpc_joint_reading_is_its_unpenalized_joint_objective() {
    let mut s = scenarios::load("paper_3uav.toml");
    // One control step, so the runner's records are of the same plan as `first_plans`.
    s.termination.time_cap_s = s.horizon.control_period_s;
    let plans = first_plans(&s, "cnmpc");
    let jp = unpenalized_joint(&s);
    let omega = 1e-3;
    let x = decision_vector(&s, &plans, omega);
    // The reconstruction is CNMPC's plan: its predictions are the plans' positions.
    for (pred, plan) in predictions(&jp, &x).iter().zip(&plans) {
        for (a, b) in pred.p.iter().zip(&plan.p) {
            assert!((a - b).norm() < 1e-12, "{a} vs {b}");
        }
    }
    let mut ws = JointWorkspace::for_problem(&jp);
    let objective = evaluate(&jp, &x, Need::Value, &mut ws) - omega_cost(&jp.params.penalty, omega).0;
    let joint = joint_reading(&s, &plans);
    assert!((joint - objective).abs() <= 1e-10 * objective.abs(), "joint reading {joint} vs joint objective {objective}");

    // The runner records the same reading; the broadcast reading (hover broadcasts at t = 0)
    // is a different number, so the equality above is not a property of any reading.
    let mut planner = sim::registry::planner("cnmpc", &s, &toml::Table::new()).unwrap();
    let rec = run(&s, planner.as_mut(), "cnmpc", &RunOptions::default(), &mut Quiet).unwrap();
    assert_eq!(rec.steps, 1);
    let recorded: f64 = rec.records.iter().map(|r| r.joint_plan_cost).sum();
    assert!((recorded - joint).abs() <= 1e-10 * joint, "recorded {recorded} vs {joint}");
    let broadcast: f64 = rec.records.iter().map(|r| r.trajectory_cost).sum();
    assert!((broadcast - joint).abs() > 1e-6 * joint, "broadcast reading {broadcast} equals the joint reading {joint}");
}

#[test]
fn one_uav_readings_agree_and_several_differ() {
    let full = scenarios::load("paper_3uav.toml");
    let mut one = full.clone();
    one.uavs.truncate(1);
    one.termination.time_cap_s = 20.0 * one.horizon.control_period_s;
    let mut planner = sim::registry::planner("dnmpc", &one, &toml::Table::new()).unwrap();
    let rec = run(&one, planner.as_mut(), "dnmpc", &RunOptions::default(), &mut Quiet).unwrap();
    assert_eq!(rec.records.len(), 20);
    for r in &rec.records {
        assert_eq!(r.joint_plan_cost, r.trajectory_cost, "step {}", r.step);
    }
    let summary = sim::metrics::summarize(&rec, &one);
    assert_eq!(summary.avg_joint_plan_cost, summary.avg_trajectory_cost);

    // Three DNMPC UAVs plan against shifted broadcasts: the readings differ.
    let mut three = full;
    three.termination.time_cap_s = 20.0 * three.horizon.control_period_s;
    let mut planner = sim::registry::planner("dnmpc", &three, &toml::Table::new()).unwrap();
    let rec = run(&three, planner.as_mut(), "dnmpc", &RunOptions::default(), &mut Quiet).unwrap();
    let summary = sim::metrics::summarize(&rec, &three);
    assert!((summary.avg_joint_plan_cost - summary.avg_trajectory_cost).abs() > 1e-9, "{summary:?}");
}
