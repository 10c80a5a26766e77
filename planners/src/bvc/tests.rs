use super::*;
use crate::planner::NeighbourInfo;

#[test]
fn a_uav_at_its_goal_stays_there() {
    let (plan, state) = crate::testing::plan_at_goal(|s| Bvc::new(s, BvcParams::default()).unwrap());
    assert_eq!(plan.status, SolveStatus::Converged);
    assert!(plan.input.norm() < 1e-6, "{:?}", plan.input);
    assert!(plan.prediction.p.iter().all(|x| (x - state.p).norm() < 1e-6));
}

#[test]
fn the_plan_stays_in_the_cell() {
    let mut s = crate::testing::scenario("paper_3uav.toml");
    s.uavs.truncate(2);
    s.obstacles.clear();
    let (a, b) = (Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.6, 0.0, 1.0));
    s.uavs[0].target_position = Vec3::new(3.0, 0.0, 1.0);
    let mut p = Bvc::new(&s, BvcParams::default()).unwrap();
    let states = [UavState { p: a, v: Vec3::new(0.3, 0.0, 0.0) }, UavState { p: b, v: Vec3::zeros() }];
    let hover =
        |st: &UavState, id| NeighbourInfo { id, trajectory: crate::trajectory::Trajectory::hover(st.p, st.v, 20, 0.04).into(), age_s: 0.0 };
    let nb = vec![vec![hover(&states[1], 1)], vec![hover(&states[0], 0)]];
    let obs = Observation { step: 0, time_s: 0.0, states: &states, obstacles: &[], neighbours: &nb };
    let plan = p.plan(&obs).remove(0);
    assert_eq!(plan.status, SolveStatus::Converged);
    // The face is at x = 0.3 − 0.175 = 0.125; every ZOH step of the plan stays behind it.
    let (zoh, ..) = p.agents[0].last.clone().unwrap();
    for q in zoh.positions(a, states[0].v) {
        assert!(q.x <= 0.125 + 1e-3 + 1e-6, "{q:?}");
    }
}
