//! End to end: large swarms — neighbourhoods, obstacle culling, parallel solves, `gen`.

use harness::experiment::scenario_gen::{check_guarantees, generate, FormationKind, GenSpec};
use planners::Scenario;
use sim::metrics::{summarize, Summary};
use sim::runner::{run, Quiet, RunOptions};
use std::path::Path;

const PAPER: &str = include_str!("../../experiments/scenarios/paper_3uav.toml");

fn flight(s: &Scenario, params: toml::Table) -> Summary {
    let mut p = sim::registry::planner("dnmpc", s, &params).unwrap();
    let rec = run(s, p.as_mut(), "dnmpc", &RunOptions::default(), &mut Quiet).unwrap();
    summarize(&rec, s)
}

/// The summary without its timing columns (wall times differ from run to run).
fn untimed(s: &Summary) -> Summary {
    s.without_times()
}

/// A radius larger than the arena, obstacle culling off, and 2 threads all leave the paper
/// run's summary exactly as it is (every metric bit for bit, timings aside).
#[test]
fn paper_results_are_identical_with_all_to_all_a_huge_radius_no_culling_and_threads() {
    let all = Scenario::from_toml_str(Path::new("paper_3uav.toml"), PAPER).unwrap();
    let wide = Scenario::from_toml_str(Path::new("paper_3uav.toml"), &format!("{PAPER}\n[communication]\nradius_m = 1000.0\n")).unwrap();
    assert_eq!(wide.communication.radius_m, Some(1000.0));
    let base = untimed(&flight(&all, toml::Table::new()));
    assert!(base.reached);
    assert_eq!(untimed(&flight(&wide, toml::Table::new())), base, "radius larger than the arena");
    assert_eq!(untimed(&flight(&all, toml::toml! { all_obstacles = true })), base, "obstacle culling is exact");
    assert_eq!(untimed(&flight(&all, toml::toml! { threads = 2 })), base, "threads");
}

/// A 50-UAV generated grid (5 rows × 10, 6 cylinders, radius 2 m) reaches its goals with
/// every pair at least ξ_pr apart at every step.
#[test]
fn fifty_generated_uavs_reach_their_goals_without_a_separation_violation() {
    let spec = GenSpec {
        uavs: 50,
        formation: FormationKind::Grid,
        obstacles: 6,
        seed: 3,
        spacing_m: 0.8,
        rows: Some(5),
        radius_m: Some(2.0),
        all_to_all: false,
        time_cap_s: None,
    };
    let s = Scenario::from_toml_str(Path::new("gen50.toml"), &generate(&spec).unwrap()).unwrap();
    check_guarantees(&s).unwrap();
    let sum = flight(&s, toml::Table::new());
    assert!(sum.reached, "not reached by t = {} s", sum.t_final_s);
    assert!(sum.min_inter_uav_distance >= s.safety.xi_pr, "min separation {}", sum.min_inter_uav_distance);
    assert_eq!(sum.solver_failures, 0);
}

/// A communication radius delivers to each UAV exactly the UAVs in range.
#[test]
fn a_radius_delivers_only_the_uavs_in_range() {
    let spec = GenSpec {
        uavs: 40,
        formation: FormationKind::Grid,
        obstacles: 0,
        seed: 0,
        spacing_m: 0.8,
        rows: Some(4),
        radius_m: Some(1.7),
        all_to_all: false,
        time_cap_s: Some(0.08),
    };
    let s = Scenario::from_toml_str(Path::new("gen40.toml"), &generate(&spec).unwrap()).unwrap();
    let mut p = sim::registry::planner("dnmpc", &s, &toml::Table::new()).unwrap();
    let rec = run(&s, p.as_mut(), "dnmpc", &RunOptions::default(), &mut Quiet).unwrap();
    for r in rec.records.iter().filter(|r| r.step == 0) {
        let want = (0..40).filter(|&j| j != r.uav && (s.uavs[j].position - r.state.p).norm() <= 1.7).count();
        assert_eq!(r.neighbour_distances.len(), want, "uav {}", r.uav);
        assert!(r.neighbour_distances.iter().all(|d| *d <= 1.7));
    }
}

/// 40 generated UAVs (4 rows, spacing 0.8 m, 4 cylinders) with a communication radius, flown
/// for `cap` seconds.
fn radius_swarm(radius_m: f64, cap: f64) -> Scenario {
    let spec = GenSpec {
        uavs: 40,
        formation: FormationKind::Grid,
        obstacles: 4,
        seed: 5,
        spacing_m: 0.8,
        rows: Some(4),
        radius_m: Some(radius_m),
        all_to_all: false,
        time_cap_s: Some(cap),
    };
    Scenario::from_toml_str(Path::new("gen40r.toml"), &generate(&spec).unwrap()).unwrap()
}

/// The records of a run without their timing fields.
fn untimed_records(s: &Scenario, params: toml::Table) -> (Vec<sim::records::StepRecord>, planners::Complexity) {
    let mut p = sim::registry::planner("dnmpc", s, &params).unwrap();
    let rec = run(s, p.as_mut(), "dnmpc", &RunOptions::default(), &mut Quiet).unwrap();
    let recs = rec.records.iter().map(sim::records::StepRecord::without_times).collect();
    (recs, rec.complexity)
}

/// A swarm with a communication radius flies the same records, bit for bit (timings aside),
/// on one thread, on two (solves drawn in blocks from a shared queue) and without obstacle
/// culling: every state, input, cost, distance list and prediction.
#[test]
fn a_radius_swarm_flies_identical_records_on_one_and_two_threads_and_without_culling() {
    let s = radius_swarm(2.0, 1.0);
    let (base, _) = untimed_records(&s, toml::toml! { threads = 1 });
    assert_eq!(base.len(), 40 * 25);
    assert!(base.iter().any(|r| !r.neighbour_distances.is_empty() && r.neighbour_distances.len() < 39), "the radius must cut");
    let (two, _) = untimed_records(&s, toml::toml! { threads = 2 });
    assert!(two == base, "threads = 2 changed the records");
    let (all, _) = untimed_records(
        &s,
        toml::toml! { threads = 2
        all_obstacles = true },
    );
    assert!(all == base, "no culling changed the records");
}

/// The `complexity` column counts the neighbours a UAV's NLP carries: with a radius, the mean
/// over UAVs and steps of the UAVs in range (what the records list), not n − 1.
#[test]
fn complexity_counts_only_the_neighbours_in_range() {
    let s = radius_swarm(1.7, 0.4);
    let (recs, c) = untimed_records(&s, toml::Table::new());
    let in_range = recs.iter().map(|r| r.neighbour_distances.len()).sum::<usize>() as f64 / recs.len() as f64;
    assert!(in_range > 1.0 && in_range < 20.0, "mean neighbours in range {in_range}");
    let fixed = (4 * s.horizon.segments + s.obstacles.len() + 1) as f64;
    assert_eq!(c.complexity, (fixed + in_range).powi(3));
    assert!(c.complexity < (fixed + 39.0).powi(3));
    // All-to-all it is n − 1 = 39 exactly.
    let mut wide = s.clone();
    wide.communication.radius_m = None;
    let (_, c) = untimed_records(&wide, toml::Table::new());
    assert_eq!(c.complexity, (fixed + 39.0).powi(3));
}
