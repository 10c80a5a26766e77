//! The Hybrid A* search (Dolgov, Thrun, Montemerlo, Diebel, IJRR 2010) on `pathfinding::astar`.
//!
//! Nodes are keyed by cell (ix, iy, heading bin); the continuous pose that reached a cell
//! cheapest lives in a [`SideTable`] and is what the successor function expands (see
//! `side_table.rs` for why). Each expansion applies the forward arc primitives, checks every
//! one against the obstacles and the higher-priority UAVs, and, every `shot_interval`
//! expansions, tries an analytic Dubins shot to the goal; a collision-free shot, or a primitive
//! that ends within `goal_radius` of the goal followed by a clear straight segment, leads to
//! the single [`Key::Goal`] node, and popping it ends the search. The heuristic is the
//! holonomic-with-obstacles grid distance of `heuristic.rs`.
//!
//! The path is rebuilt from an arena of arrival records, each pointing to the record it was
//! expanded from, so the returned arcs are exactly the ones that were checked, whatever
//! `astar`'s own parent links say.

use super::clearance::Clearance;
use super::dubins::shortest;
use super::heuristic::Grid;
use super::primitives::{arcs_cost, primitive_cost, wrap_angle, Arc, Direction, Penalties, Pose, Primitive};
use super::side_table::SideTable;
use super::timing::SpeedProfile;
use ordered_float::OrderedFloat;
use pathfinding::prelude::astar;
use std::f64::consts::TAU;

/// The search's settings, derived from the planner parameters and the scenario.
#[derive(Debug, Clone)]
pub struct SearchConfig {
    pub heading_bins: usize,
    pub primitives: Vec<Primitive>,
    /// Curvature bound κ_max = a_lat / v_c² (1/m); ρ = 1/κ_max for the Dubins shot.
    pub kappa_max: f64,
    pub penalties: Penalties,
    /// Cruise speed (m/s) and longitudinal acceleration (m/s²) that time the poses.
    pub cruise_speed: f64,
    pub accel: f64,
    /// Try the Dubins shot every this many expansions (0: never).
    pub shot_interval: usize,
    /// Goal headings tried by the shot, evenly spaced, besides the direct bearing.
    pub shot_headings: usize,
    /// The shot is tried only where the holonomic heuristic is at most this multiple of the
    /// Euclidean distance to the goal (plus a cell): elsewhere an obstacle is in the way.
    pub shot_max_detour: f64,
    /// How many of the shortest shot candidates are collision-checked.
    pub shot_candidates: usize,
    /// A primitive ending this close to the goal may finish with a straight segment (m).
    pub goal_radius: f64,
    /// Weight of the heuristic (1 = A*, > 1 = faster, weighted A*).
    pub heuristic_weight: f64,
    /// The search's budget: node expansions, a work count, so that a plan never depends on the
    /// machine's speed or load.
    pub max_expansions: usize,
}

/// One search.
pub struct Problem<'a> {
    pub start: Pose,
    /// Speed along the start heading (m/s), where the time profile starts.
    pub v0: f64,
    pub goal: [f64; 2],
    pub grid: &'a Grid,
    /// Holonomic heuristic per grid cell, [`Grid::index`] order.
    pub heuristic: &'a [f64],
    pub clearance: &'a Clearance<'a>,
}

/// A found path.
#[derive(Debug, Clone)]
pub struct Found {
    pub arcs: Vec<Arc>,
    pub cost: f64,
    pub expansions: usize,
}

/// Why no path was returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Failure {
    /// The start or goal lies outside the grid or cannot reach the goal on it.
    Unreachable,
    /// Every reachable state was expanded without reaching the goal.
    Exhausted { expansions: usize },
    /// The expansion limit was hit.
    Limit { expansions: usize },
}

/// A search node: a cell with heading bin, or the goal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Key {
    Cell(i32, i32, u32),
    Goal,
}

/// How a cell (or the goal) was reached.
#[derive(Debug, Clone)]
struct Record {
    pose: Pose,
    /// Arc length from the start (m): times the pose with the search profile.
    s: f64,
    kappa: f64,
    direction: Direction,
    parent: Option<usize>,
    /// The pieces from the parent's pose to this pose.
    arcs: Vec<Arc>,
}

fn key_of(grid: &Grid, bins: usize, p: &Pose) -> Option<Key> {
    let (ix, iy) = grid.cell_of(p.x, p.y)?;
    let b = ((p.theta.rem_euclid(TAU) / TAU) * bins as f64).round() as usize % bins.max(1);
    Some(Key::Cell(ix, iy, b as u32))
}

/// Searches a path from `pb.start` to `pb.goal`.
pub fn search(pb: &Problem<'_>, cfg: &SearchConfig) -> Result<Found, Failure> {
    let h_of = |k: &Key| -> f64 {
        match *k {
            Key::Goal => 0.0,
            Key::Cell(ix, iy, _) => pb.heuristic[pb.grid.index((ix, iy))],
        }
    };
    let start_key = key_of(pb.grid, cfg.heading_bins, &pb.start).ok_or(Failure::Unreachable)?;
    if !h_of(&start_key).is_finite() {
        return Err(Failure::Unreachable);
    }
    let profile = SpeedProfile::open(pb.v0, cfg.cruise_speed, cfg.accel);
    let rho = 1.0 / cfg.kappa_max;
    // Extra time to brake from cruise to rest, added to the arrival time of the rest check.
    let braking_s = if cfg.accel > 0.0 { cfg.cruise_speed / (2.0 * cfg.accel) } else { 0.0 };

    let mut arena = vec![Record { pose: pb.start, s: 0.0, kappa: 0.0, direction: Direction::Forward, parent: None, arcs: Vec::new() }];
    let mut table: SideTable<Key, usize> = SideTable::default();
    table.offer(start_key, 0.0, 0);
    let mut expansions = 0usize;
    let mut stopped = false;

    // The piece that ends the path at arc length `s0`: clear arcs to the goal and their cost.
    let finish_from = |s0: f64, arcs: Vec<Arc>| -> Option<(Vec<Arc>, f64)> {
        let mut s = s0;
        for a in &arcs {
            if !pb.clearance.arc_free(a, s, &profile) {
                return None;
            }
            s += a.length;
        }
        if !pb.clearance.rest_free(pb.goal, profile.time_at(s) + braking_s) {
            return None;
        }
        let c = arcs_cost(&arcs, cfg.kappa_max, &cfg.penalties);
        Some((arcs, c))
    };
    let shot = |rec: &Record| -> Option<(Vec<Arc>, f64)> {
        let bearing = (pb.goal[1] - rec.pose.y).atan2(pb.goal[0] - rec.pose.x);
        let k = cfg.shot_headings;
        let mut cands: Vec<_> = std::iter::once(bearing)
            .chain((0..k).map(|i| TAU * i as f64 / k as f64))
            .filter_map(|th| shortest(rec.pose, Pose::new(pb.goal[0], pb.goal[1], th), rho))
            .collect();
        cands.sort_by(|a, b| a.length().total_cmp(&b.length()));
        cands.into_iter().take(cfg.shot_candidates).find_map(|d| finish_from(rec.s, d.arcs.to_vec()))
    };
    let mut goal_rec: Option<(f64, Record)> = None;

    let result = astar(
        &start_key,
        |key| {
            let mut out: Vec<(Key, OrderedFloat<f64>)> = Vec::new();
            if stopped || *key == Key::Goal {
                return out;
            }
            if expansions >= cfg.max_expansions {
                stopped = true;
                return out;
            }
            let Some(&(g, idx)) = table.get(key) else { return out };
            let rec = arena[idx].clone();
            expansions += 1;
            let mut offer_goal = |c: f64, arcs: Vec<Arc>, parent: usize, pose: Pose, s: f64, out: &mut Vec<_>, g_parent: f64| {
                let total = g_parent + c;
                if goal_rec.as_ref().is_none_or(|(best, _)| total < *best) {
                    let kappa = arcs.last().map_or(0.0, |a| a.kappa);
                    let r = Record { pose, s, kappa, direction: Direction::Forward, parent: Some(parent), arcs };
                    goal_rec = Some((total, r));
                    out.push((Key::Goal, OrderedFloat(c)));
                }
            };
            // The shot is worth its cost only where the grid sees the goal nearly straight
            // ahead: behind an obstacle the holonomic distance exceeds the Euclidean one.
            let open_view = h_of(key) <= cfg.shot_max_detour * rec.pose.distance_to(pb.goal) + pb.grid.cell;
            if cfg.shot_interval > 0
                && (expansions - 1).is_multiple_of(cfg.shot_interval)
                && open_view
                && let Some((arcs, c)) = shot(&rec)
            {
                let s = rec.s + arcs.iter().map(|a| a.length).sum::<f64>();
                let end = arcs.last().map_or(rec.pose, Arc::end);
                offer_goal(c, arcs, idx, end, s, &mut out, g);
            }
            for prim in &cfg.primitives {
                let arc = Arc { start: rec.pose, kappa: prim.kappa, length: prim.length };
                let end = arc.end();
                let Some(k) = key_of(pb.grid, cfg.heading_bins, &end) else { continue };
                if k == *key || !h_of(&k).is_finite() {
                    continue;
                }
                let c = primitive_cost(prim, rec.parent.map(|_| (rec.kappa, rec.direction)), cfg.kappa_max, &cfg.penalties);
                let gk = g + c;
                if !table.improves(&k, gk) || !pb.clearance.arc_free(&arc, rec.s, &profile) {
                    continue;
                }
                let end = Pose::new(end.x, end.y, wrap_angle(end.theta));
                let s = rec.s + prim.length;
                arena.push(Record { pose: end, s, kappa: prim.kappa, direction: prim.direction, parent: Some(idx), arcs: vec![arc] });
                let new_idx = arena.len() - 1;
                table.offer(k, gk, new_idx);
                out.push((k, OrderedFloat(c)));
                if end.distance_to(pb.goal) <= cfg.goal_radius {
                    let d = end.distance_to(pb.goal);
                    let th = (pb.goal[1] - end.y).atan2(pb.goal[0] - end.x);
                    let seg = Arc { start: Pose::new(end.x, end.y, th), kappa: 0.0, length: d };
                    if let Some((arcs, cs)) = finish_from(s, vec![seg]) {
                        let pose = seg.end();
                        offer_goal(c + cs, arcs, new_idx, pose, s + d, &mut out, g);
                    }
                }
            }
            out
        },
        |k| OrderedFloat(cfg.heuristic_weight * h_of(k)),
        |k| *k == Key::Goal,
    );
    match (result, goal_rec) {
        (Some((_, cost)), Some((_, goal))) => {
            let mut arcs = goal.arcs.clone();
            let mut at = goal.parent;
            while let Some(i) = at {
                arcs.splice(0..0, arena[i].arcs.iter().copied());
                at = arena[i].parent;
            }
            arcs.retain(|a| a.length > 0.0);
            Ok(Found { arcs, cost: cost.0, expansions })
        }
        _ if stopped => Err(Failure::Limit { expansions }),
        _ => Err(Failure::Exhausted { expansions }),
    }
}
