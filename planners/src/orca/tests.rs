use super::*;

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
