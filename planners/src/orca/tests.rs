use super::*;
use crate::obstacle::ObstacleSnapshot;

/// Horizontal distance from `p` to the obstacle's safety circle (negative inside).
fn clearance(p: &Vec3, o: &ObstacleSnapshot) -> f64 {
    crate::geometry::horizontal_distance(p, &o.center) - o.radius
}

#[test]
fn the_polygon_circumscribes_the_safety_circle() {
    let vs = circumscribed_polygon([1.0, -2.0], 0.5, 16);
    assert_eq!(vs.len(), 16);
    for j in 0..16 {
        let (a, b) = (vs[j], vs[(j + 1) % 16]);
        // Edge midpoints touch the circle; the winding is counter-clockwise.
        let m = [(a[0] + b[0]) / 2.0 - 1.0, (a[1] + b[1]) / 2.0 + 2.0];
        assert!((m[0].hypot(m[1]) - 0.5).abs() < 1e-12);
        assert!((a[0] - 1.0) * (b[1] + 2.0) - (a[1] + 2.0) * (b[0] - 1.0) > 0.0);
    }
}

#[test]
fn without_conflict_the_velocity_is_the_preferred_one() {
    let own = Disc { p: [0.0, 0.0], v: [0.0, 0.0], radius: 0.175, responsibility: 1.0 };
    let q = Query {
        pref_velocity: [0.3, 0.1],
        max_speed: 0.4,
        time_step_s: 0.04,
        time_horizon_s: 10.0,
        time_horizon_obst_s: 10.0,
        obstacle_margin_m: 0.175,
    };
    let v = orca_velocity(&own, &[], &[], &q);
    assert!((v[0] - 0.3).abs() < 1e-6 && (v[1] - 0.1).abs() < 1e-6, "{v:?}");
    // Head-on, both at speed: the velocity turns away from the line of centres, reciprocally.
    let a = Disc { v: [0.4, 0.0], ..own };
    let b = Disc { p: [2.0, 0.0], v: [-0.4, 0.0], ..own };
    let va = orca_velocity(&a, &[b], &[], &Query { pref_velocity: [0.4, 0.0], ..q });
    let vb = orca_velocity(&b, &[a], &[], &Query { pref_velocity: [-0.4, 0.0], ..q });
    assert!(va[1].abs() > 1e-3, "{va:?}");
    assert!((va[0] + vb[0]).abs() < 1e-6 && (va[1] + vb[1]).abs() < 1e-6, "{va:?} {vb:?}");
    // A non-finite neighbour leaves the velocity as it was.
    let bad = Disc { p: [f64::NAN, 0.0], ..own };
    assert_eq!(orca_velocity(&a, &[bad], &[], &q), a.v);
}

#[test]
fn a_uav_at_its_goal_stays_there() {
    let (plan, state) = crate::testing::plan_at_goal(|s| Orca::new(s, OrcaParams::default()).unwrap());
    assert_eq!(plan.input, Vec3::zeros());
    assert!(plan.prediction.p.iter().all(|x| (x - state.p).norm() < 1e-12));
}

/// One UAV of the paper scenario flying closed loop (the planner's input held for Δ, Euler)
/// past one cylinder whose axis is 0.4 radius off its path: the smallest horizontal distance of its centre
/// from the axis.
fn closest_approach_to_one_cylinder(params: OrcaParams, radius: f64) -> f64 {
    use crate::planner::{NeighbourInfo, Observation};
    let mut s = crate::testing::scenario("paper_3uav.toml");
    s.uavs.truncate(1);
    s.uavs[0].position = Vec3::new(0.0, -2.0, 1.0);
    s.uavs[0].target_position = Vec3::new(0.0, 2.0, 1.0);
    let cylinder = ObstacleSnapshot { center: [0.4 * radius, 0.0], velocity: [0.0, 0.0], radius };
    let mut p = Orca::new(&s, params).unwrap();
    let mut st = UavState { p: s.uavs[0].position, v: Vec3::zeros() };
    let nb: Vec<Vec<NeighbourInfo>> = vec![Vec::new()];
    let dt = s.horizon.control_period_s;
    let mut closest = f64::INFINITY;
    for step in 0..2000 {
        let states = [st];
        let obs = Observation { step, time_s: step as f64 * dt, states: &states, obstacles: &[cylinder], neighbours: &nb };
        let a = p.plan(&obs).remove(0).input;
        (st.p, st.v) = crate::dynamics::euler_step(&st.p, &st.v, &a, dt);
        closest = closest.min(clearance(&st.p, &cylinder) + cylinder.radius);
    }
    assert!(st.p.y > 1.9, "the UAV got past the cylinder: {:?}", st.p);
    closest
}

#[test]
fn the_centre_keeps_the_obstacle_radius_and_no_more() {
    // The paper's cylinders (0.5 m, wider than the agent radius 0.175 m: a polygon), and one
    // narrower than the agent (a disc).
    for radius in [0.5, 0.1] {
        let closest = closest_approach_to_one_cylinder(OrcaParams::default(), radius);
        eprintln!("closest approach to the axis: {closest:.4} m (radius {radius} m)");
        assert!(closest >= radius - 1e-3 && closest < radius + 0.05, "{closest} for radius {radius}");
    }
}
