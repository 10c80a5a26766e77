//! `luis_qp` against the authors' own MATLAB code: the transitions of
//! `sim/tests/fixtures/luis_octave/` (their closed-loop positions, computed under Octave; see
//! PROVENANCE.md there) flown again by `luis_qp` through the benchmark's closed loop
//! (`sim::runner::run`: exact double-integrator plant, ideal communication) with its default,
//! authors'-code configuration and the arena of `problems.toml`, and compared position by
//! position on the 0.2 s grid. `[params]` there switches off `luis_qp`'s one default departure
//! from their code, the velocity box (the authors' arena has no velocity limit). The run stops
//! when every UAV is within 1 cm of its goal, as theirs does, so the flights must also end at
//! the same grid point.
//!
//! The gaps are written to `$CARGO_TARGET_TMPDIR/luis_octave*.txt`.

use planners::luis_qp::{InitialHorizon, LuisQp, LuisQpParams, Placement, Replan};
use planners::scenario::UavSpec;
use planners::{Scenario, Vec3};
use serde::Deserialize;
use sim::runner::{run, Quiet, RunOptions};
use std::path::{Path, PathBuf};

/// The acceptance bound against the authors' code: max position gap on the 0.2 s grid.
const MAX_GAP_M: f64 = 0.01;

#[derive(Deserialize)]
struct Problems {
    arena: Arena,
    params: toml::Table,
    problem: Vec<Problem>,
}

#[derive(Deserialize)]
#[allow(dead_code)]
struct Arena {
    workspace_min_m: [f64; 3],
    workspace_max_m: [f64; 3],
    a_max: f64,
    h_s: f64,
    steps: usize,
    r_min: f64,
    goal_tolerance_m: f64,
    time_cap_s: f64,
}

#[derive(Deserialize)]
#[allow(dead_code)]
struct Problem {
    name: String,
    description: String,
    trajectory: String,
    outcome: String,
    starts: Vec<[f64; 3]>,
    goals: Vec<[f64; 3]>,
}

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/luis_octave")
}

fn load() -> Problems {
    toml::from_str(&std::fs::read_to_string(fixtures().join("problems.toml")).unwrap()).unwrap()
}

/// positions[agent][step] from a fixture CSV (agent, step, t_s, x, y, z).
fn read_csv(file: &Path, agents: usize) -> Vec<Vec<Vec3>> {
    let text = std::fs::read_to_string(file).unwrap();
    let mut out = vec![Vec::new(); agents];
    for line in text.lines().skip(1) {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let (a, s) = (f[0] as usize, f[1] as usize);
        assert_eq!(out[a].len(), s, "{}: steps in order", file.display());
        out[a].push(Vec3::new(f[3], f[4], f[5]));
    }
    out
}

/// The paper scenario with the arena's limits and termination and the problem's UAVs, on a
/// harness grid of Δ = h / `substeps`: T = K·h so that broadcasts cover the QP horizon, no
/// obstacles, no velocity limit (the authors have none).
fn scenario(arena: &Arena, p: &Problem, substeps: usize) -> Scenario {
    let mut s = sim::scenarios::load("paper_3uav.toml");
    s.name = p.name.clone();
    s.horizon.horizon_s = arena.steps as f64 * arena.h_s;
    s.horizon.stages = arena.steps * substeps;
    s.horizon.segments = 1;
    s.horizon.control_period_s = arena.h_s / substeps as f64;
    s.termination.tolerance_m = arena.goal_tolerance_m;
    s.termination.time_cap_s = arena.time_cap_s;
    s.bounds.a_min = Vec3::repeat(-arena.a_max);
    s.bounds.a_max = Vec3::repeat(arena.a_max);
    s.bounds.v_min = Vec3::repeat(-1e3);
    s.bounds.v_max = Vec3::repeat(1e3);
    s.safety.xi_pr = arena.r_min;
    s.obstacles.clear();
    s.formation = Default::default();
    let v = |x: &[f64; 3]| Vec3::new(x[0], x[1], x[2]);
    s.uavs = p
        .starts
        .iter()
        .zip(&p.goals)
        .map(|(a, b)| UavSpec { position: v(a), velocity: Vec3::zeros(), target_position: v(b), target_velocity: Vec3::zeros() })
        .collect();
    s
}

/// One problem against the fixture: the max gap on the common 0.2 s grid points, where, and
/// whether the flight ended (goals reached) at the fixture's last grid point.
struct Outcome {
    name: String,
    gap: f64,
    at: (usize, usize),
    same_end: bool,
}

/// How the planner of a comparison is made: through the registry from the fixture's
/// `[params]`, or directly with given parameters.
enum Make {
    Registry,
    Params(Box<LuisQpParams>),
}

fn compare(problems: &Problems, make: &Make, substeps: usize) -> Vec<Outcome> {
    let mut out = Vec::new();
    for p in &problems.problem {
        let n = p.starts.len();
        let theirs = read_csv(&fixtures().join(&p.trajectory), n);
        let s = scenario(&problems.arena, p, substeps);
        let mut planner: Box<dyn planners::Planner> = match make {
            Make::Registry => sim::registry::planner("luis_qp", &s, &problems.params).unwrap(),
            Make::Params(prm) => Box::new(LuisQp::new(&s, **prm).unwrap()),
        };
        let rec = run(&s, planner.as_mut(), "luis_qp", &RunOptions::default(), &mut Quiet).unwrap();
        // ours[agent][step]: the state at the start of every step, then the final state.
        let mut ours: Vec<Vec<Vec3>> = vec![Vec::new(); n];
        for r in &rec.records {
            ours[r.uav].push(r.state.p);
        }
        for (o, f) in ours.iter_mut().zip(&rec.final_states) {
            o.push(f.p);
        }
        let ours: Vec<Vec<Vec3>> = ours.iter().map(|o| o.iter().step_by(substeps).copied().collect()).collect();
        let (mut gap, mut at) = (0.0, (0, 0));
        for (a, (o, t)) in ours.iter().zip(&theirs).enumerate() {
            for (k, (po, pt)) in o.iter().zip(t).enumerate() {
                let g = (po - pt).norm();
                if g > gap {
                    (gap, at) = (g, (a, k));
                }
            }
        }
        // Their check runs every h; ours every Δ, so on a finer grid the goals may be found
        // reached within the last h (the grid points before are compared).
        let last = (theirs[0].len() - 1) * substeps;
        let same_end = rec.reached && rec.steps <= last && rec.steps + substeps > last;
        out.push(Outcome { name: p.name.clone(), gap, at, same_end });
    }
    out
}

fn line(label: &str, outcomes: &[Outcome]) -> String {
    let cells: Vec<String> = outcomes
        .iter()
        .map(|o| format!("{} {:.3e} m (agent {}, step {}){}", o.name, o.gap, o.at.0, o.at.1, if o.same_end { "" } else { ", other end" }))
        .collect();
    format!("{label}: {}\n", cells.join("; "))
}

fn write_report(name: &str, text: &str) {
    std::fs::write(Path::new(env!("CARGO_TARGET_TMPDIR")).join(name), text).unwrap();
}

fn assert_close(outcomes: &[Outcome], report: &str) {
    for o in outcomes {
        assert!(o.gap <= MAX_GAP_M, "{}: max gap {:.4} m > {MAX_GAP_M} m\n{report}", o.name, o.gap);
        assert!(o.same_end, "{}: goals not first reached at the authors' last grid point\n{report}", o.name);
    }
}

#[test]
fn luis_qp_flies_the_authors_trajectories_within_a_centimetre() {
    let problems = load();
    let outcomes = compare(&problems, &Make::Registry, 1);
    let report = line("defaults, Δ = h", &outcomes);
    write_report("luis_octave.txt", &report);
    assert_close(&outcomes, &report);
}

#[test]
fn on_a_finer_harness_grid_one_qp_per_h_flies_the_same_trajectories() {
    // Δ = 0.04 s: the QP is solved every fifth step and its input held in between.
    let problems = load();
    let outcomes = compare(&problems, &Make::Registry, 5);
    let report = line("defaults, Δ = h/5", &outcomes);
    write_report("luis_octave_fine.txt", &report);
    assert_close(&outcomes, &report);
}

#[test]
fn each_departure_from_the_authors_shows_in_the_fixtures() {
    // The fixtures must tell the options apart, or the 1 cm test above proves nothing. Each
    // departure alone, then swarmbench's earlier configuration (every departure at once).
    let problems = load();
    let base: LuisQpParams = problems.params.clone().try_into().unwrap();
    let before = LuisQpParams::time_consistent();
    let variants: Vec<(&str, LuisQpParams, usize)> = vec![
        ("constraint_placement = time_consistent", LuisQpParams { constraint_placement: Placement::TimeConsistent, ..base }, 1),
        ("neighbour_radius_factor = 1", LuisQpParams { neighbour_radius_factor: 1.0, ..base }, 1),
        (
            "relax_max_m = r_min, relax_linear = 1e5, max_solves = 1",
            LuisQpParams { relax_max_m: None, relax_linear: 1e5, max_solves: 1, ..base },
            1,
        ),
        ("initial_horizon = hover", LuisQpParams { initial_horizon: InitialHorizon::Hover, ..base }, 1),
        ("workspace_box = false", LuisQpParams { workspace_box: false, ..base }, 1),
        ("velocity_box = true (±1e3 m/s, never binding)", LuisQpParams { velocity_box: true, ..base }, 1),
        ("replan = every_step, Δ = h/5", LuisQpParams { replan: Replan::EveryStep, ..base }, 5),
        ("time_consistent()", before, 1),
        ("time_consistent(), Δ = h/5", before, 5),
    ];
    let mut report = String::new();
    let mut worst_before: f64 = 0.0;
    for (label, params, substeps) in variants {
        let outcomes = compare(&problems, &Make::Params(Box::new(params)), substeps);
        report += &line(label, &outcomes);
        if label.starts_with("time_consistent()") {
            worst_before = outcomes.iter().map(|o| o.gap).fold(worst_before, f64::max);
        }
    }
    write_report("luis_octave_departures.txt", &report);
    assert!(worst_before > 10.0 * MAX_GAP_M, "the time-consistent configuration flies within {worst_before:.4} m of the authors\n{report}");
}
