//! Tests of the search on constructed cases, and of the planner in closed loop on the paper's
//! scenario.

use super::*;
use crate::dynamics::{clamp_box, exact_step};
use crate::obstacle::{snapshots, Obstacle};
use crate::planner::NeighbourInfo;
use crate::trajectory::Trajectory;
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
    let ring: Vec<ObstacleSnapshot> = (0..12).map(|k| {
        let a = PI * k as f64 / 6.0;
        disc(a.cos(), a.sin(), 0.5)
    }).collect();
    let clock = Instant::now();
    let r = run(&p.config, &ring, 0.0, Pose::new(-2.5, -2.5, 0.0), [0.0, 0.0]);
    assert!(r.is_err(), "{r:?}");
    assert!(clock.elapsed().as_secs_f64() < 1.0);

    // Through the planner: NoPath status, a finite input, no panic, and the same at the next step.
    let mut s = paper();
    s.uavs[0].target_position = Vec3::new(0.0, 0.0, 1.0);
    s.obstacles = ring
        .iter()
        .map(|o| crate::scenario::ObstacleSpec { center: o.center, radius: o.radius, motion: None })
        .collect();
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

#[test]
fn the_experiment_file_builds_both_planners() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments/hybrid_astar_planar.toml");
    let text = std::fs::read_to_string(file).expect("the experiment file exists");
    let exp: toml::Table = toml::from_str(&text).expect("valid TOML");
    let planners = exp.get("planner").and_then(|p| p.as_array()).expect("[[planner]] entries");
    let kinds: Vec<&str> = planners.iter().filter_map(|p| p.get("kind")?.as_str()).collect();
    assert_eq!(kinds, vec!["dnmpc", "hybrid_astar"]);
    let s = paper();
    for p in planners {
        let kind = p.get("kind").and_then(|k| k.as_str()).unwrap_or_default();
        let params = p.get("params").and_then(|t| t.as_table()).cloned().unwrap_or_default();
        let entry = crate::registry::find(kind).expect("registered");
        assert!((entry.build)(&s, &params).is_ok(), "{kind} does not build");
    }
}

/// What the closed-loop test measures.
#[derive(Debug)]
struct Flight {
    reached: bool,
    t_final: f64,
    mean_solve_s: f64,
    max_solve_s: f64,
    min_obstacle: f64,
    min_inter_uav: f64,
    no_path_steps: usize,
}

/// The paper's closed loop, as the runner flies it: exact double integrator with the input held
/// for Δ, broadcasts = each UAV's previous prediction shifted by Δ (hover at t = 0).
fn fly(s: &Scenario, params: HybridAstarParams) -> Flight {
    let mut hp = HybridAstar::new(s, params).expect("builds");
    let n = s.n_uavs();
    let dt = s.horizon.control_period_s;
    let h = s.stage_step_s();
    let obstacles: Vec<Obstacle> = s.obstacles.iter().map(Obstacle::from_spec).collect();
    let mut states: Vec<UavState> = s.uavs.iter().map(|u| UavState { p: u.position, v: u.velocity }).collect();
    let mut last: Vec<Option<Trajectory>> = vec![None; n];
    let max_steps = (s.termination.time_cap_s / dt).round() as usize;
    let (mut solve_sum, mut solves, mut max_solve) = (0.0, 0usize, 0.0f64);
    let (mut min_obs, mut min_uav) = (f64::INFINITY, f64::INFINITY);
    let mut no_path = 0;
    let mut step = 0;
    let measure = |states: &[UavState], t: f64, min_obs: &mut f64, min_uav: &mut f64| {
        for (i, si) in states.iter().enumerate() {
            for o in snapshots(&obstacles, t) {
                *min_obs = min_obs.min(crate::geometry::horizontal_distance(&si.p, &o.center));
            }
            for sj in &states[i + 1..] {
                *min_uav = min_uav.min((si.p - sj.p).norm());
            }
        }
    };
    let reached = loop {
        let t = step as f64 * dt;
        measure(&states, t, &mut min_obs, &mut min_uav);
        let reached = states.iter().zip(&s.uavs).all(|(st, u)| (st.p - u.target_position).norm() < s.termination.tolerance_m);
        if reached || step >= max_steps {
            break reached;
        }
        let snaps = snapshots(&obstacles, t);
        let broadcasts: Vec<Trajectory> = states
            .iter()
            .zip(&last)
            .map(|(st, l)| match l {
                Some(p) => p.shifted(st.p, st.v, dt),
                None => Trajectory::hover(st.p, st.v, s.horizon.stages, h),
            })
            .collect();
        let neighbours: Vec<Vec<NeighbourInfo>> = (0..n)
            .map(|i| (0..n).filter(|&j| j != i).map(|j| NeighbourInfo { id: j, trajectory: broadcasts[j].clone(), age_s: 0.0 }).collect())
            .collect();
        let obs = Observation { step, time_s: t, states: &states, obstacles: &snaps, neighbours: &neighbours };
        let plans = hp.plan(&obs);
        assert_eq!(plans.len(), n);
        for (i, plan) in plans.into_iter().enumerate() {
            assert_eq!(plan.prediction.stages(), s.horizon.stages);
            assert_eq!(plan.prediction.p[0], states[i].p, "the prediction starts at the current state");
            assert_eq!(plan.prediction.a[0], plan.input, "the input is the prediction's first");
            solve_sum += plan.solve_time_s;
            solves += 1;
            max_solve = max_solve.max(plan.solve_time_s);
            no_path += usize::from(plan.status == SolveStatus::NoPath);
            let a = clamp_box(&plan.input, &s.bounds.a_min, &s.bounds.a_max);
            let (p, v) = exact_step(&states[i].p, &states[i].v, &a, dt);
            states[i] = UavState { p, v };
            last[i] = Some(plan.prediction);
        }
        step += 1;
    };
    Flight {
        reached,
        t_final: step as f64 * dt,
        mean_solve_s: solve_sum / solves.max(1) as f64,
        max_solve_s: max_solve,
        min_obstacle: min_obs,
        min_inter_uav: min_uav,
        no_path_steps: no_path,
    }
}

#[test]
fn closed_loop_on_the_paper_scenario_reaches_the_targets_safely() {
    let s = paper();
    let f = fly(&s, HybridAstarParams::default());
    assert!(f.reached, "{f:?}");
    assert!(f.t_final < s.termination.time_cap_s, "{f:?}");
    assert!(f.min_obstacle >= 0.5, "{f:?}");
    assert!(f.min_inter_uav >= s.safety.xi_pr, "{f:?}");
    assert_eq!(f.no_path_steps, 0, "{f:?}");
    assert!(f.mean_solve_s < 0.05 && f.max_solve_s.is_finite(), "{f:?}");
}


