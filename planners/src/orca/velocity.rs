//! One ORCA query in the horizontal plane, through `dodgy_2d` (a port of RVO2's `Agent.cc`).
//!
//! The query is stated in f64 and converted at this one boundary: `dodgy_2d`, like RVO2, works
//! in single precision.

use dodgy_2d::{Agent, AvoidanceOptions, Obstacle, Vec2};
use std::borrow::Cow;

/// A disc in the plane with its velocity: the UAV itself, a neighbour or a moving obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disc {
    pub p: [f64; 2],
    pub v: [f64; 2],
    pub radius: f64,
    /// Share of the avoidance this disc takes on when two discs already overlap their velocity
    /// obstacles: 1 for UAVs (each takes half, as RVO2), 0 for an obstacle that does not react.
    pub responsibility: f64,
}

/// Everything one ORCA query needs besides the UAV and its neighbours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Query {
    pub pref_velocity: [f64; 2],
    pub max_speed: f64,
    /// The time step of the agents' update, s (RVO2's `timeStep`: the collision case resolves
    /// an overlap within it).
    pub time_step_s: f64,
    pub time_horizon_s: f64,
    pub time_horizon_obst_s: f64,
    /// Distance kept from polygon edges, m (RVO2: the agent radius).
    pub obstacle_margin_m: f64,
}

fn v2(x: [f64; 2]) -> Vec2 {
    Vec2::new(x[0] as f32, x[1] as f32)
}

fn agent(d: &Disc) -> Agent {
    Agent { position: v2(d.p), velocity: v2(d.v), radius: d.radius as f32, avoidance_responsibility: d.responsibility as f32 }
}

/// The vertices, counter-clockwise (RVO2's and `dodgy_2d`'s orientation of a solid obstacle),
/// of the regular `sides`-gon circumscribing the circle of `radius` about `center`: its edges
/// touch the circle, so keeping outside the polygon keeps outside the circle.
pub fn circumscribed_polygon(center: [f64; 2], radius: f64, sides: usize) -> Vec<[f64; 2]> {
    let r = radius / (std::f64::consts::PI / sides as f64).cos();
    (0..sides)
        .map(|j| {
            let a = 2.0 * std::f64::consts::PI * j as f64 / sides as f64;
            [center[0] + r * a.cos(), center[1] + r * a.sin()]
        })
        .collect()
}

/// The ORCA velocity of `own` among `neighbours` (nearest first, already selected) and the
/// polygon `obstacles`: the velocity closest to the preferred one that keeps clear of every
/// neighbour for τ and of every obstacle for τ_obst, at most `max_speed` (RVO2's
/// `computeNewVelocity`). Returns `own.v` when an input is not finite.
pub fn orca_velocity(own: &Disc, neighbours: &[Disc], obstacles: &[Vec<[f64; 2]>], q: &Query) -> [f64; 2] {
    let finite = |d: &Disc| d.p.iter().chain(&d.v).all(|x| x.is_finite());
    let ok = finite(own)
        && neighbours.iter().all(finite)
        && obstacles.iter().flatten().flatten().all(|x| x.is_finite())
        && q.pref_velocity.iter().all(|x| x.is_finite());
    if !ok {
        return own.v;
    }
    let me = agent(own);
    let others: Vec<Cow<'_, Agent>> = neighbours.iter().map(|d| Cow::Owned(agent(d))).collect();
    let polys: Vec<Cow<'_, Obstacle>> =
        obstacles.iter().map(|vs| Cow::Owned(Obstacle::Closed { vertices: vs.iter().map(|&x| v2(x)).collect() })).collect();
    let options = AvoidanceOptions {
        obstacle_margin: q.obstacle_margin_m as f32,
        time_horizon: q.time_horizon_s as f32,
        obstacle_time_horizon: q.time_horizon_obst_s as f32,
    };
    let v = me.compute_avoiding_velocity(&others, &polys, v2(q.pref_velocity), q.max_speed as f32, q.time_step_s as f32, &options);
    if v.is_finite() {
        [v.x as f64, v.y as f64]
    } else {
        own.v
    }
}
