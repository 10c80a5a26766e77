use super::*;

#[test]
fn a_uav_at_its_goal_stays_there() {
    let (plan, _) = crate::testing::plan_at_goal(|s| Cbf::new(s, CbfParams::default()).unwrap());
    assert_eq!(plan.status, SolveStatus::Converged);
    assert!(plan.input.norm() < 1e-6, "{:?}", plan.input);
}

#[test]
fn the_ball_inside_the_paper_box_is_its_vertical_bound() {
    let s = crate::testing::scenario("paper_3uav.toml");
    assert_eq!(ball_radius(&s.bounds), 0.1);
    // At the velocity bound the box keeps the next velocity inside.
    let (lo, hi) = input_box(&Vec3::new(0.4, 0.0, -0.4), &s.bounds, 0.04);
    assert_eq!((hi.x, lo.z), (0.0, 0.0));
    assert_eq!((lo.x, hi.z), (-0.5, 0.1));
}

/// The default braking in the field's box: a horizontal pair has A = 0.5 + 0.5 and halves b, and
/// A does not vary as the pair turns in the plane (∇A is along n).
#[test]
fn a_horizontal_pair_in_the_paper_box_brakes_at_its_horizontal_bound() {
    let s = crate::testing::scenario("paper_3uav.toml");
    let c = Capability::of_box(&s.bounds);
    let n = Vec3::new(0.6, 0.8, 0.0);
    let cert = Certificate::new(n * 0.9, Vec3::new(-0.3, 0.1, 0.0), 0.35, &c, Some(&c));
    assert!((cert.pair.a - 1.0).abs() < 1e-15 && (cert.share - 0.5).abs() < 1e-15, "{cert:?}");
    assert!((cert.grad_a - n * n.dot(&cert.grad_a)).norm() < 1e-15, "{:?}", cert.grad_a);
    // Against a cylinder the UAV alone brakes, at 0.5.
    let obstacle = Certificate::new(n * 0.9, Vec3::zeros(), 0.35, &c, None);
    assert!((obstacle.pair.a - 0.5).abs() < 1e-15 && obstacle.share == 1.0);
}

/// 8 UAVs swapping across a 1.5 m circle (as `sim/tests/it/baselines.rs`, flown here with exact
/// zero-order-hold steps and every neighbour's current state heard): the smallest pairwise barrier h with the
/// planner's own A over all steps and pairs, and how the filters ended.
#[test]
fn a_dense_swap_keeps_every_pairwise_barrier_with_the_box_braking() {
    use crate::planner::NeighbourInfo;
    let mut s = crate::testing::scenario("paper_3uav.toml");
    s.obstacles.clear();
    let u0 = s.uavs[0].clone();
    let n = 8;
    s.uavs = (0..n)
        .map(|k| {
            let a = 0.1 + 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            let mut u = u0.clone();
            u.position = Vec3::new(1.5 * a.cos(), 1.5 * a.sin(), 1.0);
            u.velocity = Vec3::zeros();
            u.target_position = Vec3::new(-u.position.x, -u.position.y, 1.0);
            u.target_velocity = Vec3::zeros();
            u
        })
        .collect();
    let mut p = Cbf::new(&s, CbfParams::default()).unwrap();
    let c = Capability::of_box(&s.bounds);
    let dt = s.horizon.control_period_s;
    let mut states: Vec<UavState> = s.uavs.iter().map(|u| UavState { p: u.position, v: u.velocity }).collect();
    let mut predictions: Vec<std::sync::Arc<Trajectory>> =
        states.iter().map(|st| Trajectory::hover(st.p, st.v, s.horizon.stages, dt).into()).collect();
    let (mut worst_h, mut worst_d) = (f64::INFINITY, f64::INFINITY);
    let mut statuses = std::collections::BTreeMap::new();
    for step in 0..1500 {
        let neighbours: Vec<Vec<NeighbourInfo>> = (0..n)
            .map(|i| (0..n).filter(|&j| j != i).map(|j| NeighbourInfo { id: j, trajectory: predictions[j].clone(), age_s: 0.0 }).collect())
            .collect();
        let obs = Observation { step, time_s: step as f64 * dt, states: &states, obstacles: &[], neighbours: &neighbours };
        let plans = p.plan(&obs);
        for (i, plan) in plans.iter().enumerate() {
            *statuses.entry(plan.status.as_str()).or_insert(0) += 1;
            (states[i].p, states[i].v) = crate::dynamics::exact_step(&states[i].p, &states[i].v, &plan.input, dt);
        }
        // The filter reads a broadcast's first node only: the sender's state now.
        for (pred, st) in predictions.iter_mut().zip(&states) {
            *pred = Trajectory::hover(st.p, st.v, s.horizon.stages, dt).into();
        }
        for i in 0..n {
            for j in i + 1..n {
                let (a, b) = (&states[i], &states[j]);
                worst_h = worst_h.min(Certificate::new(a.p - b.p, a.v - b.v, s.safety.xi_pr, &c, Some(&c)).pair.h());
                worst_d = worst_d.min((a.p - b.p).norm());
            }
        }
    }
    let reached = states.iter().zip(&s.uavs).all(|(st, u)| (st.p - u.target_position).norm() < 0.1);
    eprintln!("cbf dense swap: reached {reached}, min h {worst_h:.3e} m/s, min separation {worst_d:.4} m, statuses {statuses:?}");
    assert!(worst_h >= -1e-3, "{worst_h}");
    assert!(worst_d >= s.safety.xi_pr - 1e-3, "{worst_d}");
}
