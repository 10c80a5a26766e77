//! One ORCA query in the horizontal plane: the half-planes of the obstacles and neighbours
//! ([`super::obstacle_lines`], [`super::lines`]) and the linear programs ([`super::lp`]), as
//! RVO2 computes a new velocity (`Agent::computeNewVelocity`), in double precision.

use super::lines::{pair_line, Pair, V2};
use super::lp::{least_violation, solve, Goal};
use super::obstacle_lines::{obstacle_lines, Polygon};

/// A disc in the plane with its velocity: the UAV itself, a neighbour or a moving obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disc {
    pub p: [f64; 2],
    pub v: [f64; 2],
    /// Only the sum of two discs' radii counts (the distance their centres keep), so a
    /// non-reactive obstacle narrower than the UAV may have a negative radius.
    pub radius: f64,
    /// Weight of this disc's share of the avoidance: of two discs a and b, a takes
    /// w_a/(w_a + w_b) of the change u (half each between UAVs, as RVO2 and the paper; all of
    /// it against an obstacle of weight 0, which does not react).
    pub responsibility: f64,
}

/// Everything one ORCA query needs besides the UAV and its neighbours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Query {
    pub pref_velocity: [f64; 2],
    /// Radius of the speed disc, m/s.
    pub max_speed: f64,
    /// The time step of the agents' update, s (RVO2's `timeStep`: the collision case resolves
    /// an overlap within it).
    pub time_step_s: f64,
    pub time_horizon_s: f64,
    pub time_horizon_obst_s: f64,
    /// Distance the centre keeps from polygon edges, m (RVO2: the agent radius). Edges are
    /// considered within τ_obst·max_speed + this (RVO2's obstacle range).
    pub obstacle_margin_m: f64,
}

/// The vertices, counter-clockwise (RVO2's orientation of a solid obstacle), of the regular
/// `sides`-gon circumscribing the circle of `radius` about `center`: its edges touch the
/// circle, so keeping outside the polygon keeps outside the circle.
pub fn circumscribed_polygon(center: [f64; 2], radius: f64, sides: usize) -> Vec<[f64; 2]> {
    let r = radius / (std::f64::consts::PI / sides as f64).cos();
    (0..sides)
        .map(|j| {
            let a = 2.0 * std::f64::consts::PI * j as f64 / sides as f64;
            [center[0] + r * a.cos(), center[1] + r * a.sin()]
        })
        .collect()
}

pub(super) fn v2(x: [f64; 2]) -> V2 {
    V2::new(x[0], x[1])
}

/// `own`'s share of the avoidance against `other`.
pub(super) fn share(own: &Disc, other: &Disc) -> f64 {
    let w = own.responsibility + other.responsibility;
    if w > 0.0 {
        own.responsibility / w
    } else {
        0.5
    }
}

/// The inputs are finite (a non-finite one would poison every half-plane).
pub(super) fn finite(own: &Disc, neighbours: &[Disc], obstacles: &[Vec<[f64; 2]>], pref: &[f64]) -> bool {
    let ok = |d: &Disc| d.p.iter().chain(&d.v).chain([&d.radius]).all(|x| x.is_finite());
    ok(own)
        && neighbours.iter().all(ok)
        && obstacles.iter().flatten().flatten().all(|x| x.is_finite())
        && pref.iter().all(|x| x.is_finite())
}

/// The half-planes of the polygon `obstacles` (first, kept hard) and of the `neighbours` for
/// `own`, and how many of them are the obstacles'.
pub(super) fn half_planes(own: &Disc, neighbours: &[Disc], obstacles: &[Vec<[f64; 2]>], q: &Query) -> (Vec<super::lines::Line>, usize) {
    let (p, v) = (v2(own.p), v2(own.v));
    let polygons: Vec<Polygon> = obstacles.iter().filter(|vs| vs.len() >= 3).map(|vs| Polygon::new(vs)).collect();
    let r = q.obstacle_margin_m;
    let range = q.time_horizon_obst_s * q.max_speed + r;
    let mut lines = obstacle_lines(&polygons, &p, &v, r, q.time_horizon_obst_s, range);
    let hard = lines.len();
    for nb in neighbours {
        let pair = Pair { rel_p: v2(nb.p) - p, rel_v: v - v2(nb.v), combined_radius: own.radius + nb.radius };
        lines.extend(pair_line(&pair, &v, q.time_horizon_s, q.time_step_s, share(own, nb)));
    }
    (lines, hard)
}

/// The ORCA velocity of `own` among `neighbours` (nearest first, already selected) and the
/// polygon `obstacles` (counter-clockwise): the velocity closest to the preferred one that
/// keeps clear of every neighbour for τ and of every obstacle edge for τ_obst, at most
/// `max_speed`; when no velocity does, the one that least violates the neighbours' half-planes
/// while keeping the obstacles' (RVO2's `computeNewVelocity`). Returns `own.v` when an input
/// is not finite.
pub fn orca_velocity(own: &Disc, neighbours: &[Disc], obstacles: &[Vec<[f64; 2]>], q: &Query) -> [f64; 2] {
    if !finite(own, neighbours, obstacles, &q.pref_velocity) {
        return own.v;
    }
    let (lines, hard) = half_planes(own, neighbours, obstacles, q);
    let mut v = V2::zeros();
    let failed = solve(&lines, q.max_speed, Goal::Nearest(v2(q.pref_velocity)), &mut v);
    if failed < lines.len() {
        least_violation(&lines, hard, failed, q.max_speed, &mut v);
    }
    if v.iter().all(|x| x.is_finite()) {
        [v.x, v.y]
    } else {
        own.v
    }
}
