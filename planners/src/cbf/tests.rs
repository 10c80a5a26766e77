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
