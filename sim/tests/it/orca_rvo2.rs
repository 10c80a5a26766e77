//! `orca` against the authors' RVO2 library through PyPI's `pyrvo` (`pip install --no-deps
//! pyrvo`; skipped with a message when it is not importable). The Python interpreter is
//! `$SWARMBENCH_PYRVO_PYTHON` if set, else `python3` on the PATH.
//!
//! Both compute one ORCA step for the same agents: the states of closed-loop `orca` flights of
//! an 8-UAV circle swap (around one central cylinder, and among three), every 10th step, with
//! RVO2's parameters as the planner's defaults. Agents and obstacles are given to both
//! identically (positions, velocities, preferred velocities, polygon vertices, including the
//! vertices RVO2's obstacle tree adds where it splits an edge); only the ORCA computation
//! differs. RVO2 works in single precision, `orca` in double: every velocity must agree to
//! 1e-4 m/s, except where rounding decides. Among three cylinders two queries (of 384) are
//! degenerate: a UAV between two cylinders has three obstacle half-planes whose legs all pass
//! through zero velocity and whose intersection is that one point, so whether the linear
//! program finds it feasible is a matter of the last bit (RVO2 and `orca` each keep the other
//! answer once). That scene allows 1% of its velocities to differ.

use crate::common;

use planners::orca::{circumscribed_polygon, orca_velocity, Disc, OrcaParams, Query};
use planners::scenario::ObstacleSpec;
use planners::Vec3;
use sim::runner::{run, Quiet, RunOptions};
use std::io::Write;
use std::process::{Command, Stdio};

/// One agent of a query: position, velocity, preferred velocity.
type Agent = ([f64; 2], [f64; 2], [f64; 2]);

/// Per query, one 2-D vector per agent (velocities); or per polygon, its vertices.
type Nested = Vec<Vec<[f64; 2]>>;

/// Agreement required of every velocity, m/s (single precision in RVO2).
const AGREE: f64 = 1e-4;

fn python() -> String {
    std::env::var("SWARMBENCH_PYRVO_PYTHON").unwrap_or_else(|_| "python3".into())
}

fn pyrvo() -> bool {
    Command::new(python()).args(["-c", "import pyrvo"]).status().is_ok_and(|s| s.success())
}

/// RVO2's velocities for `queries` (agents as (p, v, pref)), and the obstacles as RVO2 holds
/// them after processing.
fn rvo2(params: &serde_json::Value, obstacles: &[Vec<[f64; 2]>], queries: &[Vec<Agent>]) -> (Nested, Nested) {
    let q: Vec<Vec<serde_json::Value>> = queries
        .iter()
        .map(|agents| agents.iter().map(|(p, v, pref)| serde_json::json!({"p": p, "v": v, "pref": pref})).collect())
        .collect();
    let msg = serde_json::json!({"params": params, "obstacles": obstacles, "queries": q});
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/rvo2_velocities.py");
    let mut child = Command::new(python()).arg(script).stdin(Stdio::piped()).stdout(Stdio::piped()).spawn().unwrap();
    child.stdin.take().unwrap().write_all(msg.to_string().as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    (serde_json::from_value(v["velocities"].clone()).unwrap(), serde_json::from_value(v["obstacles"].clone()).unwrap())
}

fn rvo2_params(radius: f64, max_speed: f64, dt: f64) -> serde_json::Value {
    let prm = OrcaParams::default();
    serde_json::json!({
        "neighbor_dist": prm.neighbour_dist_m, "max_neighbors": prm.max_neighbours, "time_horizon": prm.time_horizon_s,
        "time_horizon_obst": prm.time_horizon_obst_s, "radius": radius, "max_speed": max_speed, "time_step": dt,
    })
}

/// Every 10th step of a closed-loop `orca` circle swap among `cylinders` (centre, radius), as
/// queries, and the cylinders as the planner's polygons.
fn flight(cylinders: &[([f64; 2], f64)]) -> (Vec<Vec<Agent>>, Vec<Vec<[f64; 2]>>) {
    let mut s = common::circle_swap(8, 2.0, 30.0);
    for &(center, radius) in cylinders {
        s.obstacles.push(ObstacleSpec { center, radius, motion: None });
    }
    let prm = OrcaParams::default();
    let mut planner = sim::registry::planner("orca", &s, &toml::Table::new()).unwrap();
    let rec = run(&s, planner.as_mut(), "orca", &RunOptions::default(), &mut Quiet).unwrap();
    let n = s.uavs.len();
    let max_speed = 0.4;
    let agent_radius = s.safety.xi_pr / 2.0;
    let queries = rec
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
    // The polygon the planner flies around: its edges keep the centre the cylinder's radius
    // from the axis at one agent radius from the edge.
    let polygons = cylinders.iter().map(|&(c, r)| circumscribed_polygon(c, r - agent_radius, prm.polygon_sides)).collect();
    (queries, polygons)
}

/// |Δv| between `orca_velocity` and RVO2 for every agent of every query.
fn compare(obstacles: &[Vec<[f64; 2]>], queries: &[Vec<Agent>], radius: f64, max_speed: f64, dt: f64) -> Vec<f64> {
    let prm = OrcaParams::default();
    let (theirs, processed) = rvo2(&rvo2_params(radius, max_speed, dt), obstacles, queries);
    assert!(processed.len() == obstacles.len() && processed.iter().zip(obstacles).all(|(a, b)| a.len() >= b.len()));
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
            let ours = orca_velocity(&own, &nbrs, &processed, &q);
            diffs.push((ours[0] - vs[i][0]).hypot(ours[1] - vs[i][1]));
        }
    }
    diffs
}

#[test]
fn orca_velocities_agree_with_rvo2_on_flights() {
    if !pyrvo() {
        eprintln!("skipped: pyrvo is not importable (pip install --no-deps pyrvo, or set SWARMBENCH_PYRVO_PYTHON)");
        return;
    }
    let (radius, max_speed, dt) = (0.175, 0.4, 0.04);
    let one = [([0.0, 0.0], 0.3)];
    let three = [([0.0, 0.0], 0.3), ([0.9, 0.5], 0.25), ([-0.7, -0.8], 0.35)];
    let (q1, polys1) = flight(&one);
    let (q3, polys3) = flight(&three);
    for (label, queries, polygons, degenerate) in
        [("one cylinder", &q1, polys1.clone(), 0.0), ("no obstacle", &q1, Vec::new(), 0.0), ("three cylinders", &q3, polys3, 0.01)]
    {
        let diffs = compare(&polygons, queries, radius, max_speed, dt);
        let worst = diffs.iter().copied().fold(0.0, f64::max);
        let within = diffs.iter().filter(|&&d| d <= AGREE).count();
        let agreeing = diffs.iter().copied().filter(|&d| d <= AGREE).fold(0.0, f64::max);
        eprintln!("orca vs RVO2 ({label}): {} velocities, largest |Δv| {worst:.3e} m/s, within {AGREE:e}: {within} (largest of them {agreeing:.3e})", diffs.len());
        assert!(diffs.len() > 100);
        let allowed = (degenerate * diffs.len() as f64).floor() as usize;
        assert!(within + allowed >= diffs.len(), "{label}: only {within} of {} agree to {AGREE} m/s (largest {worst:.3e})", diffs.len());
    }
}

/// Three two-agent cases where a whole-share ORCA or another tie-break would differ: at rest
/// preferring to close (the constraint active outside the velocity obstacle: each agent takes
/// half the margin, u/2), nearly head-on at speed (inside it), and exactly head-on (the side
/// to pass on is a tie-break: both pass on the right).
#[test]
fn orca_takes_half_the_margin_and_breaks_ties_as_rvo2() {
    if !pyrvo() {
        eprintln!("skipped: pyrvo is not importable (pip install --no-deps pyrvo, or set SWARMBENCH_PYRVO_PYTHON)");
        return;
    }
    let (radius, max_speed, dt) = (0.175, 0.4, 0.04);
    let inside = vec![([0.0, 0.0], [0.4, 0.0], [0.4, 0.0]), ([2.0, 0.1], [-0.4, 0.0], [-0.4, 0.0])];
    let collinear = vec![([0.0, 0.0], [0.4, 0.0], [0.4, 0.0]), ([2.0, 0.0], [-0.4, 0.0], [-0.4, 0.0])];
    let outside = vec![([0.0, 0.0], [0.0, 0.0], [0.4, 0.0]), ([2.0, 0.0], [0.0, 0.0], [-0.4, 0.0])];
    let queries = [inside, outside, collinear];
    let diffs = compare(&[], &queries, radius, max_speed, dt);
    assert!(diffs.iter().all(|&d| d < 1e-5), "{diffs:?}");
    let prm = OrcaParams::default();
    let disc = |a: &Agent| Disc { p: a.0, v: a.1, radius, responsibility: 1.0 };
    let q = |pref| Query {
        pref_velocity: pref,
        max_speed,
        time_step_s: dt,
        time_horizon_s: prm.time_horizon_s,
        time_horizon_obst_s: prm.time_horizon_obst_s,
        obstacle_margin_m: radius,
    };
    // Outside: the margin to the cut-off circle is u = 2/τ − 0.35/τ = 0.165 m/s, half each.
    let a = orca_velocity(&disc(&queries[1][0]), &[disc(&queries[1][1])], &[], &q(queries[1][0].2));
    assert!((a[0] - 0.0825).abs() < 1e-9 && a[1].abs() < 1e-9, "outside: {a:?}");
    // Head-on: the first agent (flying +x) passes on the right, to −y.
    let a = orca_velocity(&disc(&queries[2][0]), &[disc(&queries[2][1])], &[], &q(queries[2][0].2));
    assert!(a[1] < -1e-3, "collinear: {a:?}");
}
