//! ORCA in 3-D on analytic cases.

use super::*;
use crate::planner::{NeighbourInfo, Observation};
use std::sync::Arc;

fn query(pref: [f64; 2]) -> Query {
    Query {
        pref_velocity: pref,
        max_speed: 0.4,
        time_step_s: 0.04,
        time_horizon_s: 10.0,
        time_horizon_obst_s: 10.0,
        obstacle_margin_m: 0.175,
    }
}

fn sphere(p: [f64; 3], v: [f64; 3]) -> Sphere {
    Sphere { p, v, radius: 0.175, responsibility: 1.0 }
}

/// Two UAVs head-on 2 m apart, each at 0.2 m/s and preferring it, the second `dz` higher.
fn head_on(dz: f64) -> ([f64; 3], [f64; 3]) {
    let (a, b) = (sphere([0.0, 0.0, 1.0], [0.2, 0.0, 0.0]), sphere([2.0, 0.0, 1.0 + dz], [-0.2, 0.0, 0.0]));
    let va = orca_velocity_3d(&a, a.v, &[b], &[], &[], &query([0.2, 0.0]));
    let vb = orca_velocity_3d(&b, b.v, &[a], &[], &[], &query([-0.2, 0.0]));
    (va, vb)
}

#[test]
fn head_on_above_the_combined_radius_there_is_nothing_to_avoid() {
    // The relative velocity (0.4, 0, 0) is 14° off the line of centres (2, 0, 0.5); the cone
    // toward the other sphere (R = 0.35) has a half-angle of 9.8°.
    let (va, vb) = head_on(0.5);
    assert_eq!(va, [0.2, 0.0, 0.0]);
    assert_eq!(vb, [-0.2, 0.0, 0.0]);
}

#[test]
fn head_on_within_the_combined_radius_each_takes_half_the_way_out_of_the_cone() {
    let dz = 0.2;
    let (va, vb) = head_on(dz);
    // The cone's lower mantle line in the x–z plane, at the axis angle less the half-angle.
    let p = Vec3::new(2.0, 0.0, dz);
    let (axis, half) = (dz.atan2(2.0), (0.35 / p.norm()).asin());
    let g = Vec3::new((axis - half).cos(), 0.0, (axis - half).sin());
    let rel_v = Vec3::new(0.4, 0.0, 0.0);
    let u = g * rel_v.dot(&g) - rel_v;
    let want = Vec3::new(0.2, 0.0, 0.0) + u / 2.0;
    assert!(u.norm() > 0.02 && u.z < 0.0, "{u:?}");
    for k in 0..3 {
        assert!((va[k] - want[k]).abs() < 1e-12, "{va:?} vs {want:?}");
        // Reciprocal: the other takes the mirror half.
        assert!((vb[k] + va[k]).abs() < 1e-12, "{va:?} {vb:?}");
    }
    // Planar ORCA, blind to altitude, turns them sideways instead.
    let disc = |p: [f64; 2], v: [f64; 2]| Disc { p, v, radius: 0.175, responsibility: 1.0 };
    let flat = orca_velocity(&disc([0.0, 0.0], [0.2, 0.0]), &[disc([2.0, 0.0], [-0.2, 0.0])], &[], &query([0.2, 0.0]));
    assert!(flat[1].abs() > 0.01);
}

#[test]
fn a_cylinder_bounds_only_the_horizontal_velocity_in_3d() {
    // Flying straight at a cylinder, climbing: the vertical velocity is the preferred one, the
    // horizontal one is the planar ORCA velocity.
    let poly = circumscribed_polygon([1.0, 0.0], 0.3, 16);
    let a = sphere([0.0, 0.0, 1.0], [0.3, 0.0, 0.1]);
    let q = query([0.3, 0.0]);
    let v3 = orca_velocity_3d(&a, [0.3, 0.0, 0.1], &[], std::slice::from_ref(&poly), &[], &q);
    let v2 = orca_velocity(&Disc { p: [0.0, 0.0], v: [0.3, 0.0], radius: 0.175, responsibility: 1.0 }, &[], &[poly], &q);
    assert!(v2[0] < 0.29, "the cylinder slows the approach: {v2:?}");
    assert!((v3[0] - v2[0]).abs() < 1e-12 && (v3[1] - v2[1]).abs() < 1e-12 && (v3[2] - 0.1).abs() < 1e-12, "{v3:?} vs {v2:?}");
}

/// The planner's velocity for UAV 0 at (0, 0, 1) flying +x at 0.3 m/s toward its goal, with
/// one UAV 2 m ahead flying back at it, `dz` higher, and the given dimension.
fn planner_velocity(dz: f64, dimension: Dimension) -> Vec3 {
    let mut s = crate::testing::scenario("paper_3uav.toml");
    s.uavs.truncate(2);
    s.obstacles.clear();
    s.uavs[0].position = Vec3::new(0.0, 0.0, 1.0);
    s.uavs[0].target_position = Vec3::new(4.0, 0.0, 1.0);
    s.uavs[1].position = Vec3::new(2.0, 0.0, 1.0 + dz);
    s.uavs[1].target_position = Vec3::new(-2.0, 0.0, 1.0 + dz);
    let p = Orca::new(&s, OrcaParams { dimension, ..OrcaParams::default() }).unwrap();
    let states =
        [UavState { p: s.uavs[0].position, v: Vec3::new(0.3, 0.0, 0.0) }, UavState { p: s.uavs[1].position, v: Vec3::new(-0.3, 0.0, 0.0) }];
    let traj = crate::trajectory::Trajectory::rollout(states[1].p, states[1].v, vec![Vec3::zeros(); 20], 0.04);
    let nb = vec![vec![NeighbourInfo { id: 1, trajectory: Arc::new(traj), age_s: 0.0 }], Vec::new()];
    let obs = Observation { step: 0, time_s: 0.0, states: &states, obstacles: &[], neighbours: &nb };
    p.velocity(&obs, 0).0
}

#[test]
fn in_3d_a_uav_well_below_is_not_in_the_way_and_auto_chooses_3d_when_altitudes_differ() {
    // 1.3 m below: the default (auto) flies 3-D, and the preferred velocity stands.
    let v = planner_velocity(1.3, Dimension::Auto);
    assert!((v - Vec3::new(0.4, 0.0, 0.0)).norm() < 1e-12, "{v:?}");
    // Planar ORCA sees its projection head-on and turns.
    let v = planner_velocity(1.3, Dimension::Planar);
    assert!(v.y.abs() > 1e-3, "{v:?}");
    // At one altitude auto is planar: the same turn.
    let (auto, planar) = (planner_velocity(0.0, Dimension::Auto), planner_velocity(0.0, Dimension::Planar));
    assert_eq!(auto, planar);
    assert!(auto.y.abs() > 1e-3 && auto.z == 0.0);
}
