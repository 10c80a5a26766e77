//! Tests of the search on constructed cases (the planner's closed loop on the paper's scenario
//! is flown by the runner in `sim/tests/it/closed_loop.rs`).

use super::*;
use crate::planner::parse_params;
use search::{Failure, Found};
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

fn paper() -> Scenario {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments/scenarios/paper_3uav.toml");
    Scenario::load(&file).expect("the paper scenario loads")
}

fn planner(params: HybridAstarParams) -> HybridAstar {
    HybridAstar::new(&paper(), params).expect("the planner builds")
}

fn disc(x: f64, y: f64, r: f64) -> ObstacleSnapshot {
    ObstacleSnapshot { center: [x, y], velocity: [0.0, 0.0], radius: r }
}

/// One search on the square [−4, 4]² with the planner's configuration.
fn run(cfg: &SearchConfig, obstacles: &[ObstacleSnapshot], margin: f64, start: Pose, goal: [f64; 2]) -> Result<Found, Failure> {
    let clearance = Clearance::new(obstacles, margin, &[], 0.0, start, goal, 0.8, 0.02).map_err(|_| Failure::Unreachable)?;
    let grid = Grid::covering([-4.0, -4.0], [4.0, 4.0], 0.1);
    let circles: Vec<Circle> = obstacles.iter().map(|o| (o.center, o.radius)).collect();
    let h = holonomic(&grid, &circles, goal);
    search(&Problem { start, v0: 0.3, goal, grid: &grid, heuristic: &h, clearance: &clearance }, cfg)
}

fn length(arcs: &[Arc]) -> f64 {
    arcs.iter().map(|a| a.length).sum()
}

/// Points along the path every `ds` metres or less.
fn dense(arcs: &[Arc], ds: f64) -> Vec<Pose> {
    let mut out = Vec::new();
    for a in arcs {
        let n = ((a.length / ds).ceil() as usize).max(1);
        out.extend((0..=n).map(|k| a.pose_at(a.length * k as f64 / n as f64)));
    }
    out
}

/// The path is continuous, starts at the start and ends at the goal.
fn assert_connected(arcs: &[Arc], start: Pose, goal: [f64; 2]) {
    let first = arcs.first().expect("a non-empty path");
    assert!(first.start.distance_to([start.x, start.y]) < 1e-9);
    for w in arcs.windows(2) {
        assert!(w[0].end().distance_to([w[1].start.x, w[1].start.y]) < 1e-9, "gap between pieces");
    }
    assert!(arcs.last().map_or(f64::INFINITY, |a| a.end().distance_to(goal)) < 1e-6, "does not end at the goal");
}

#[test]
fn straight_line_path_has_the_euclidean_length() {
    let p = planner(HybridAstarParams::default());
    let start = Pose::new(-2.0, -1.5, (3.0f64).atan2(4.0));
    let goal = [2.0, 1.5];
    for shot_interval in [0, 1] {
        let cfg = SearchConfig { shot_interval, ..p.config.clone() };
        let found = run(&cfg, &[], 0.0, start, goal).expect("a free plane has a path");
        assert_connected(&found.arcs, start, goal);
        let len = length(&found.arcs);
        assert!((len - 5.0).abs() <= 0.1, "shot every {shot_interval}: length {len}");
    }
}

#[test]
fn a_wall_is_crossed_through_its_gap() {
    let p = planner(HybridAstarParams::default());
    // Discs of radius 0.3 every 0.4 m along y = 0 across the whole grid, two left out: the gap
    // is x ∈ (1.1, 1.7).
    let wall: Vec<ObstacleSnapshot> = (-10..=10)
        .map(|k| 0.4 * k as f64)
        .filter(|x| (x - 1.2).abs() > 1e-9 && (x - 1.6).abs() > 1e-9)
        .map(|x| disc(x, 0.0, 0.3))
        .collect();
    let start = Pose::new(0.0, -2.0, FRAC_PI_2);
    let goal = [0.0, 2.0];
    let found = run(&p.config, &wall, 0.01, start, goal).expect("the gap lets a path through");
    assert_connected(&found.arcs, start, goal);
    let pts = dense(&found.arcs, 0.005);
    let crossings: Vec<f64> = pts.windows(2).filter(|w| w[0].y < 0.0 && w[1].y >= 0.0).map(|w| w[1].x).collect();
    assert!(!crossings.is_empty(), "the path never crosses the wall line");
    assert!(crossings.iter().all(|&x| x > 1.1 && x < 1.7), "crossings at {crossings:?}");
}

#[test]
fn every_piece_of_a_found_path_clears_the_obstacles() {
    let p = planner(HybridAstarParams::default());
    let s = paper();
    let obstacles: Vec<ObstacleSnapshot> = s.obstacles.iter().map(|o| disc(o.center[0], o.center[1], o.radius)).collect();
    for u in &s.uavs {
        let start = Pose::new(u.position.x, u.position.y, FRAC_PI_2);
        let goal = [u.target_position.x, u.target_position.y];
        let found = run(&p.config, &obstacles, 0.01, start, goal).expect("the paper scenario has paths");
        assert_connected(&found.arcs, start, goal);
        for a in &found.arcs {
            assert!(a.kappa.abs() <= p.config.kappa_max * (1.0 + 1e-12), "curvature {} over the bound", a.kappa);
            for q in dense(&[*a], 0.002) {
                for o in &obstacles {
                    let d = q.distance_to(o.center);
                    assert!(d >= o.radius, "{d} from the axis at {o:?}");
                }
            }
        }
    }
}

#[test]
fn an_enclosed_goal_has_no_path() {
    let p = planner(HybridAstarParams::default());
    // Twelve discs of radius 0.5 on a circle of radius 1 around the goal: no way in.
    let ring: Vec<ObstacleSnapshot> = (0..12)
        .map(|k| {
            let a = PI * k as f64 / 6.0;
            disc(a.cos(), a.sin(), 0.5)
        })
        .collect();
    let r = run(&p.config, &ring, 0.0, Pose::new(-2.5, -2.5, 0.0), [0.0, 0.0]);
    assert!(r.is_err(), "{r:?}");

    // Through the planner: NoPath status, a finite input, no panic, and the same at the next step.
    let mut s = paper();
    s.uavs[0].target_position = Vec3::new(0.0, 0.0, 1.0);
    s.obstacles = ring.iter().map(|o| crate::scenario::ObstacleSpec { center: o.center, radius: o.radius, motion: None }).collect();
    let mut hp = HybridAstar::new(&s, HybridAstarParams::default()).expect("builds");
    let states: Vec<UavState> = s.uavs.iter().map(|u| UavState { p: u.position, v: u.velocity }).collect();
    let snaps: Vec<ObstacleSnapshot> = ring.clone();
    let neighbours = vec![Vec::new(); states.len()];
    for step in 0..2 {
        let obs = Observation { step, time_s: 0.04 * step as f64, states: &states, obstacles: &snaps, neighbours: &neighbours };
        let plans = hp.plan(&obs);
        assert_eq!(plans[0].status, SolveStatus::NoPath);
        assert!(plans[0].input.iter().all(|c| c.is_finite()));
        assert_eq!(plans[0].prediction.stages(), s.horizon.stages);
        assert_eq!(plans[1].status, SolveStatus::Converged);
    }
}

#[test]
fn a_start_inside_an_obstacle_is_no_path() {
    let p = planner(HybridAstarParams::default());
    let r = run(&p.config, &[disc(0.0, 0.0, 0.5)], 0.0, Pose::new(0.2, 0.0, 0.0), [2.0, 2.0]);
    assert!(matches!(r, Err(Failure::Unreachable)));
}

#[test]
fn the_expansion_limit_stops_the_search() {
    let p = planner(HybridAstarParams::default());
    let cfg = SearchConfig { max_expansions: 3, shot_interval: 0, ..p.config.clone() };
    let r = run(&cfg, &[], 0.0, Pose::new(-2.0, 0.0, 0.0), [2.0, 0.0]);
    assert_eq!(r.err(), Some(Failure::Limit { expansions: 3 }));
}

#[test]
fn params_parse_with_defaults_and_reject_unknown_or_bad_fields() {
    let t: toml::Table = toml::from_str("prioritized = false").expect("toml");
    let p: HybridAstarParams = parse_params(&t).expect("parses");
    assert!(!p.prioritized);
    assert_eq!(p.heading_bins, HybridAstarParams::default().heading_bins);
    let t: toml::Table = toml::from_str("heading_binz = 3").expect("toml");
    assert!(parse_params::<HybridAstarParams>(&t).is_err());
    let bad = HybridAstarParams { cell_m: -1.0, ..Default::default() };
    assert_eq!(HybridAstar::new(&paper(), bad).err().map(|e| e.field), Some("cell_m".to_string()));
    let tiny = HybridAstarParams { cell_m: 1e-4, ..Default::default() };
    assert_eq!(HybridAstar::new(&paper(), tiny).err().map(|e| e.field), Some("cell_m".to_string()));
}
