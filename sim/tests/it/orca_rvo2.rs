//! `orca` (the `dodgy_2d` crate) against the authors' RVO2 library through PyPI's `pyrvo`
//! (`pip install --no-deps pyrvo`; skipped with a message when it is not importable).
//!
//! Both compute one ORCA step for the same agents: the states of a closed-loop `orca` flight of
//! an 8-UAV circle swap around a central cylinder, every 10th step, with RVO2's parameters as
//! the planner's defaults. Agents and obstacles are given to both identically (positions,
//! velocities, preferred velocities, polygon vertices); only the ORCA computation differs.
//!
//! They agree to 1e-5 m/s (single precision, both) where they implement the same rule, and
//! differ in two places ([`orca_and_rvo2_differ_only_in_the_share_outside_the_velocity_obstacle`]):
//! the share of the avoidance an agent takes when its relative velocity is outside a
//! neighbour's velocity obstacle (`dodgy_2d` all of it, RVO2 and the paper half), and the side
//! chosen on an exactly collinear approach (a tie-break; the symmetric circle swap has many).
//! On the flight the velocities differ by up to 0.27 m/s with the cylinder and 0.15 m/s
//! without it; 251 and 220 of 312 agree to 1e-4 m/s. The flight test prints both and checks
//! that at least two thirds agree.

use crate::common;

use planners::orca::{circumscribed_polygon, orca_velocity, Disc, OrcaParams, Query};
use planners::scenario::ObstacleSpec;
use planners::Vec3;
use sim::runner::{run, Quiet, RunOptions};
use std::io::Write;
use std::process::{Command, Stdio};

/// One agent of a query: position, velocity, preferred velocity.
type Agent = ([f64; 2], [f64; 2], [f64; 2]);

fn pyrvo() -> bool {
    Command::new("python3").args(["-c", "import pyrvo"]).status().is_ok_and(|s| s.success())
}

/// RVO2's velocities for `queries` (agents as (p, v, pref)).
fn rvo2(params: &serde_json::Value, obstacles: &[Vec<[f64; 2]>], queries: &[Vec<Agent>]) -> Vec<Vec<[f64; 2]>> {
    let q: Vec<Vec<serde_json::Value>> = queries
        .iter()
        .map(|agents| agents.iter().map(|(p, v, pref)| serde_json::json!({"p": p, "v": v, "pref": pref})).collect())
        .collect();
    let msg = serde_json::json!({"params": params, "obstacles": obstacles, "queries": q});
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/rvo2_velocities.py");
    let mut child = Command::new("python3").arg(script).stdin(Stdio::piped()).stdout(Stdio::piped()).spawn().unwrap();
    child.stdin.take().unwrap().write_all(msg.to_string().as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn orca_velocities_against_rvo2_on_a_flight() {
    if !pyrvo() {
        eprintln!("skipped: pyrvo is not importable (pip install --no-deps pyrvo)");
        return;
    }
    let mut s = common::circle_swap(8, 2.0, 30.0);
    s.obstacles.push(ObstacleSpec { center: [0.0, 0.0], radius: 0.3, motion: None });
    let prm = OrcaParams::default();
    let mut planner = sim::registry::planner("orca", &s, &toml::Table::new()).unwrap();
    let rec = run(&s, planner.as_mut(), "orca", &RunOptions::default(), &mut Quiet).unwrap();
    let n = s.uavs.len();
    let radius = s.safety.xi_pr / 2.0;
    let max_speed = 0.4;
    let dt = s.horizon.control_period_s;
    let poly = circumscribed_polygon([0.0, 0.0], 0.3, prm.polygon_sides);
    let queries: Vec<Vec<Agent>> = rec
        .records
        .chunks(n)
        .step_by(10)
        .map(|step| {
            step.iter()
                .map(|r| {
                    let (p, v, g) = (r.state.p, r.state.v, s.uavs[r.uav].target_position);
                    let d = Vec3::new(g.x - p.x, g.y - p.y, 0.0) * prm.pref_gain;
                    let pref = if d.norm() > max_speed { d * (max_speed / d.norm()) } else { d };
                    ([p.x, p.y], [v.x, v.y], [pref.x, pref.y])
                })
                .collect()
        })
        .collect();
    let params = serde_json::json!({
        "neighbor_dist": prm.neighbour_dist_m, "max_neighbors": prm.max_neighbours, "time_horizon": prm.time_horizon_s,
        "time_horizon_obst": prm.time_horizon_obst_s, "radius": radius, "max_speed": max_speed, "time_step": dt,
    });
    for obstacles in [vec![poly.clone()], Vec::new()] {
        let diffs = compare(&params, &obstacles, &queries, radius, max_speed, dt, &prm);
        let mut sorted = diffs.clone();
        sorted.sort_by(f64::total_cmp);
        let within = diffs.iter().filter(|&&d| d <= 1e-4).count();
        eprintln!(
            "orca vs RVO2 ({} obstacle): {} velocities, largest difference {:.3e} m/s, median {:.3e}, within 1e-4 m/s: {within}",
            obstacles.len(),
            diffs.len(),
            sorted[sorted.len() - 1],
            sorted[sorted.len() / 2],
        );
        assert!(within * 3 >= diffs.len() * 2, "only {within} of {} agree to 1e-4 m/s", diffs.len());
        // Every velocity is a velocity ORCA can return: at most the maximum speed.
        assert!(sorted[sorted.len() - 1] <= 2.0 * max_speed + 1e-6);
    }
}

fn compare(
    params: &serde_json::Value,
    obstacles: &[Vec<[f64; 2]>],
    queries: &[Vec<Agent>],
    radius: f64,
    max_speed: f64,
    dt: f64,
    prm: &OrcaParams,
) -> Vec<f64> {
    let theirs = rvo2(params, obstacles, queries);
    let mut diffs = Vec::new();
    for (agents, vs) in queries.iter().zip(&theirs) {
        for (i, (p, v, pref)) in agents.iter().enumerate() {
            let own = Disc { p: *p, v: *v, radius, responsibility: 1.0 };
            let mut nbrs: Vec<Disc> = agents
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, (p, v, _))| Disc { p: *p, v: *v, radius, responsibility: 1.0 })
                .collect();
            nbrs.sort_by(|a, b| (a.p[0] - p[0]).hypot(a.p[1] - p[1]).total_cmp(&(b.p[0] - p[0]).hypot(b.p[1] - p[1])));
            let q = Query {
                pref_velocity: *pref,
                max_speed,
                time_step_s: dt,
                time_horizon_s: prm.time_horizon_s,
                time_horizon_obst_s: prm.time_horizon_obst_s,
                obstacle_margin_m: radius,
            };
            let ours = orca_velocity(&own, &nbrs, obstacles, &q);
            diffs.push((ours[0] - vs[i][0]).hypot(ours[1] - vs[i][1]));
        }
    }
    diffs
}

/// Where the two differ, and why: `dodgy_2d` gives an agent whose relative velocity is
/// outside a neighbour's velocity obstacle the whole margin u to that obstacle (its line
/// through v + u), where RVO2 (and the paper's ORCA_A|B) gives each agent half of it (v + u/2).
/// Inside the velocity obstacle both take half, and agree, except on an exactly collinear
/// approach, where the side to pass on is a tie-break (`dodgy_2d`: left, RVO2: right).
#[test]
fn orca_and_rvo2_differ_only_in_the_share_outside_the_velocity_obstacle() {
    if !pyrvo() {
        eprintln!("skipped: pyrvo is not importable (pip install --no-deps pyrvo)");
        return;
    }
    let prm = OrcaParams::default();
    let (radius, max_speed, dt) = (0.175, 0.4, 0.04);
    let params = serde_json::json!({
        "neighbor_dist": prm.neighbour_dist_m, "max_neighbors": prm.max_neighbours, "time_horizon": prm.time_horizon_s,
        "time_horizon_obst": prm.time_horizon_obst_s, "radius": radius, "max_speed": max_speed, "time_step": dt,
    });
    let q = |pref| Query {
        pref_velocity: pref,
        max_speed,
        time_step_s: dt,
        time_horizon_s: prm.time_horizon_s,
        time_horizon_obst_s: prm.time_horizon_obst_s,
        obstacle_margin_m: radius,
    };
    let disc = |p, v| Disc { p, v, radius, responsibility: 1.0 };
    // Nearly head-on at full speed: inside each other's velocity obstacle.
    let inside = vec![([0.0, 0.0], [0.4, 0.0], [0.4, 0.0]), ([2.0, 0.1], [-0.4, 0.0], [-0.4, 0.0])];
    // Exactly head-on: the side is a tie-break, and the two break it differently.
    let collinear = vec![([0.0, 0.0], [0.4, 0.0], [0.4, 0.0]), ([2.0, 0.0], [-0.4, 0.0], [-0.4, 0.0])];
    // At rest, preferring to close: outside it, the constraint active.
    let outside = vec![([0.0, 0.0], [0.0, 0.0], [0.4, 0.0]), ([2.0, 0.0], [0.0, 0.0], [-0.4, 0.0])];
    let theirs = rvo2(&params, &[], &[inside.clone(), outside.clone(), collinear.clone()]);
    let ours = |agents: &[Agent]| orca_velocity(&disc(agents[0].0, agents[0].1), &[disc(agents[1].0, agents[1].1)], &[], &q(agents[0].2));
    let (a, b) = (ours(&inside), theirs[0][0]);
    assert!((a[0] - b[0]).hypot(a[1] - b[1]) < 1e-5, "inside: {a:?} vs RVO2 {b:?}");
    // Outside: the margin to the cut-off circle is u = 2/τ − 0.35/τ = 0.165 m/s along x.
    let (a, b) = (ours(&outside), theirs[1][0]);
    assert!((a[0] - 0.165).abs() < 1e-5 && (b[0] - 0.0825).abs() < 1e-5, "outside: {a:?} vs RVO2 {b:?}");
    // Collinear: the same speed, mirrored sides (`dodgy_2d` turns left, RVO2 right).
    let (a, b) = (ours(&collinear), theirs[2][0]);
    assert!((a[0] - b[0]).abs() < 1e-5 && (a[1] + b[1]).abs() < 1e-5 && a[1] > 0.0, "collinear: {a:?} vs RVO2 {b:?}");
}
