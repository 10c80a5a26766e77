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
