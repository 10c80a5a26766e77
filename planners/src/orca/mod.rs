//! ORCA — optimal reciprocal collision avoidance (van den Berg, Guy, Lin, Manocha, "Reciprocal
//! n-body collision avoidance", ISRR 2011), computed as the authors' RVO2 library computes it:
//! the half-planes of [`lines`] (between UAVs each takes half of the change u, the paper's
//! ORCA_A|B) and [`obstacle_lines`] (RVO2's polygon edges), and the linear programs of [`lp`].
//! `sim/tests/it/orca_rvo2.rs` checks the velocities against RVO2 itself (PyPI's `pyrvo`).
//!
//! **Altitude.** `dimension` chooses the velocity space. Planar (RVO2; the default when every
//! UAV starts and ends at one altitude): each UAV runs ORCA in the horizontal plane against the
//! horizontal projections of its neighbours whatever their altitude, and tracks its goal
//! altitude with a PD law, a_z = k_z (z_goal − z) + 2√k_z (v_z,goal − v_z). 3-D (RVO2-3D; the
//! default otherwise): neighbours are spheres, selected and avoided by their 3-D distance
//! ([`planes`], [`lp3d`]), and ORCA's velocity includes the vertical component.
//!
//! **Cylinders.** A scenario obstacle's radius is the distance the UAV's centre must keep from
//! its axis. RVO2 keeps the agent's centre one agent radius r from an obstacle's edges, so a
//! static cylinder is the regular polygon (`polygon_sides`, counter-clockwise) circumscribing
//! the circle of radius `radius` + `obstacle_margin_m` − r: its edges, r away, keep the centre
//! at least the radius from the axis. A cylinder not wider than r, and a moving cylinder, is a
//! non-reactive disc (the UAV takes the whole avoidance) whose radius added to r is that same
//! distance, at its current position and velocity. Cylinders are vertical and unbounded: in
//! 3-D their half-planes bound the horizontal velocity only. Polygon edges count within
//! τ_obst·v_max + r (RVO2's obstacle range), neighbours within `neighbour_dist_m`, nearest
//! `max_neighbours` only (RVO2's k-d tree query).
//!
//! **From velocity to acceleration.** ORCA returns a velocity for a single integrator. The
//! double integrator tracks it: a = (v_orca − v)/τ_v (τ_v = Δ by default: ORCA's velocity in
//! one control period), then the acceleration box and the velocity box over Δ
//! ([`crate::apf::clip`]). The prediction rolls the same law out over the horizon with v_orca
//! held. ORCA's guarantee is for agents that take their new velocity at once; with bounded
//! acceleration it holds only approximately (`radius_margin_m` buys room).

mod lines;
mod lp;
mod lp3d;
mod obstacle_lines;
mod params;
mod planes;
mod velocity;
mod velocity3d;

pub use params::{Dimension, OrcaParams};
pub use velocity::{circumscribed_polygon, orca_velocity, Disc, Query};
pub use velocity3d::{orca_velocity_3d, Sphere};

use crate::apf::{clip, Envelope};
use crate::error::FieldError;
use crate::geometry::Vec3;
use crate::planner::{BuildContext, Complexity, Observation, Plan, Planner, PlannerKind, PlannerParams, UavPlan, UavState};
use crate::scenario::{Horizon, Scenario};
use crate::timing::time_uav;
use crate::trajectory::Trajectory;

/// The registry's handle on the planner.
pub struct OrcaKind;

impl PlannerKind for OrcaKind {
    const NAME: &'static str = "orca";
    const SUMMARY: &'static str = "ORCA (van den Berg et al. 2011) as RVO2 computes it: planar with PD altitude, or RVO2-3D's when altitudes differ; cylinders as polygons; velocity tracked by bounded acceleration";
    type Params = OrcaParams;
    fn build(s: &Scenario, params: OrcaParams, _ctx: &BuildContext) -> Result<Box<dyn Planner>, FieldError> {
        Ok(Box::new(Orca::new(s, params)?))
    }
}

/// The planner.
pub struct Orca {
    params: OrcaParams,
    env: Envelope,
    horizon: Horizon,
    targets: Vec<UavState>,
    /// ξ_pr / 2 + margin, m.
    radius: f64,
    /// Radius of the speed disc (ball in 3-D), m/s.
    max_speed: f64,
    three_d: bool,
    /// (neighbours, obstacle edges) of the largest query of the last step.
    last_size: (usize, usize),
}

impl Orca {
    pub fn new(s: &Scenario, params: OrcaParams) -> Result<Self, FieldError> {
        params.validate()?;
        let b = &s.bounds;
        let three_d = match params.dimension {
            Dimension::Planar => false,
            Dimension::ThreeD => true,
            Dimension::Auto => {
                let z0 = s.uavs.first().map_or(0.0, |u| u.position.z);
                s.uavs.iter().any(|u| (u.position.z - z0).abs() > 1e-9 || (u.target_position.z - z0).abs() > 1e-9)
            }
        };
        let horizontal = b.v_max.x.min(b.v_max.y).min(-b.v_min.x).min(-b.v_min.y);
        let max_speed = if three_d { horizontal.min(b.v_max.z).min(-b.v_min.z) } else { horizontal };
        if max_speed <= 0.0 {
            return Err(FieldError::new("bounds.v_max", "orca needs a velocity box that contains 0 with room to move"));
        }
        Ok(Self {
            env: Envelope::from_scenario(s),
            horizon: s.horizon,
            targets: s.uavs.iter().map(|u| UavState { p: u.target_position, v: u.target_velocity }).collect(),
            radius: s.safety.xi_pr / 2.0 + params.radius_margin_m,
            max_speed,
            three_d,
            last_size: (0, 0),
            params,
        })
    }

    /// The preferred velocity: (p_goal − p)·k (horizontally when planar), capped at the
    /// maximum speed.
    fn preferred(&self, p: &Vec3, goal: &Vec3) -> Vec3 {
        let mut d = (goal - p) * self.params.pref_gain;
        if !self.three_d {
            d.z = 0.0;
        }
        let n = d.norm();
        if n > self.max_speed {
            d * (self.max_speed / n)
        } else {
            d
        }
    }

    /// The cylinders UAV i may meet, as RVO2 sees them: polygons, and non-reactive discs.
    fn cylinders(&self, obs: &Observation<'_>, p: &Vec3) -> (Vec<Vec<[f64; 2]>>, Vec<Disc>) {
        let prm = &self.params;
        let range = prm.time_horizon_obst_s * self.max_speed + self.radius;
        let circumradius = 1.0 / (std::f64::consts::PI / prm.polygon_sides as f64).cos();
        let (mut polygons, mut discs) = (Vec::new(), Vec::new());
        for o in obs.obstacles {
            // The distance the centre keeps from the axis, and what is left of it for the
            // obstacle once the UAV's own radius is counted.
            let keep = o.radius + prm.obstacle_margin_m;
            let inner = keep - self.radius;
            let d = crate::geometry::horizontal_distance(p, &o.center);
            if o.velocity == [0.0, 0.0] && inner > MIN_POLYGON_M {
                if d - inner * circumradius < range {
                    polygons.push(circumscribed_polygon(o.center, inner, prm.polygon_sides));
                }
            } else if d - keep < range {
                discs.push(Disc { p: o.center, v: o.velocity, radius: inner, responsibility: 0.0 });
            }
        }
        (polygons, discs)
    }

    /// UAV i's ORCA velocity at this step (z = 0 when planar), with (neighbours, obstacle
    /// edges) considered.
    fn velocity(&self, obs: &Observation<'_>, i: usize) -> (Vec3, (usize, usize)) {
        let st = obs.states[i];
        let prm = &self.params;
        let mut nbrs: Vec<(f64, Vec3, Vec3)> = obs.neighbours[i]
            .iter()
            .map(|nb| {
                let (p, v) = (nb.trajectory.position_at(0.0), nb.trajectory.v[0]);
                let dist = if self.three_d { (p - st.p).norm() } else { (p.x - st.p.x).hypot(p.y - st.p.y) };
                (dist, p, v)
            })
            .filter(|(dist, _, _)| *dist < prm.neighbour_dist_m)
            .collect();
        nbrs.sort_by(|a, b| a.0.total_cmp(&b.0));
        nbrs.truncate(prm.max_neighbours);
        let (polygons, movers) = self.cylinders(obs, &st.p);
        let pref = self.preferred(&st.p, &self.targets[i].p);
        let q = Query {
            pref_velocity: [pref.x, pref.y],
            max_speed: self.max_speed,
            time_step_s: self.horizon.control_period_s,
            time_horizon_s: prm.time_horizon_s,
            time_horizon_obst_s: prm.time_horizon_obst_s,
            obstacle_margin_m: self.radius,
        };
        let size = (nbrs.len() + movers.len(), polygons.len() * prm.polygon_sides);
        let v = if self.three_d {
            let sphere = |p: Vec3, v: Vec3| Sphere { p: [p.x, p.y, p.z], v: [v.x, v.y, v.z], radius: self.radius, responsibility: 1.0 };
            let others: Vec<Sphere> = nbrs.iter().map(|&(_, p, v)| sphere(p, v)).collect();
            let v = orca_velocity_3d(&sphere(st.p, st.v), [pref.x, pref.y, pref.z], &others, &polygons, &movers, &q);
            Vec3::new(v[0], v[1], v[2])
        } else {
            let disc = |p: Vec3, v: Vec3| Disc { p: [p.x, p.y], v: [v.x, v.y], radius: self.radius, responsibility: 1.0 };
            let mut discs: Vec<Disc> = nbrs.iter().map(|&(_, p, v)| disc(p, v)).collect();
            discs.extend(movers);
            let v = orca_velocity(&disc(st.p, st.v), &discs, &polygons, &q);
            Vec3::new(v[0], v[1], 0.0)
        };
        (v, size)
    }

    /// The tracking law: velocity toward `v_orca` in τ_v (horizontally, with PD on altitude,
    /// when planar), boxed for a hold of `dt`.
    fn accel(&self, s: &UavState, target: &UavState, v_orca: Vec3, dt: f64) -> Vec3 {
        let tau = self.params.velocity_time_constant_s.unwrap_or(self.horizon.control_period_s);
        let kz = self.params.k_z;
        let az = if self.three_d { (v_orca.z - s.v.z) / tau } else { kz * (target.p.z - s.p.z) + 2.0 * kz.sqrt() * (target.v.z - s.v.z) };
        let raw = Vec3::new((v_orca.x - s.v.x) / tau, (v_orca.y - s.v.y) / tau, az);
        let raw = if raw.iter().all(|x| x.is_finite()) { raw } else { Vec3::zeros() };
        let v = if s.v.iter().all(|x| x.is_finite()) { s.v } else { Vec3::zeros() };
        clip(&raw, &v, &self.env.bounds, dt)
    }

    fn plan_one(&self, obs: &Observation<'_>, i: usize) -> (Plan, (usize, usize)) {
        let (v_orca, size) = self.velocity(obs, i);
        let st = obs.states[i];
        let target = &self.targets[i];
        let input = self.accel(&st, target, v_orca, self.horizon.control_period_s);
        let n = self.horizon.stages;
        let h = self.horizon.horizon_s / n as f64;
        let mut s = st;
        let mut a = Vec::with_capacity(n);
        for q in 0..n {
            let aq = if q == 0 { input } else { self.accel(&s, target, v_orca, h) };
            (s.p, s.v) = crate::dynamics::euler_step(&s.p, &s.v, &aq, h);
            a.push(aq);
        }
        let prediction = Trajectory::rollout(st.p, st.v, a, h);
        (Plan::closed_form(input, prediction), size)
    }
}

/// Below this inscribed radius, m, a static cylinder is a disc rather than a polygon (a
/// polygon that small has edges too short to orient reliably).
const MIN_POLYGON_M: f64 = 1e-3;

impl Planner for Orca {
    fn plan(&mut self, obs: &Observation<'_>) -> Vec<UavPlan> {
        let mut largest = (0, 0);
        let plans = (0..obs.states.len())
            .map(|i| {
                time_uav(|| {
                    let (plan, size) = self.plan_one(obs, i);
                    largest = (largest.0.max(size.0), largest.1.max(size.1));
                    plan
                })
            })
            .collect();
        self.last_size = largest;
        plans
    }

    fn complexity(&self) -> Complexity {
        let (nbrs, edges) = self.last_size;
        Complexity {
            decision_vars: if self.three_d { 3 } else { 2 },
            constraints: nbrs + edges,
            complexity: (nbrs + edges) as f64,
            expression:
                "N_nbr + N_edges: ORCA's linear program (2-D, or 3-D), one half-plane per neighbour and per obstacle edge (expected linear time)"
                    .into(),
        }
    }
}

#[cfg(test)]
mod lp_tests;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests3d;
