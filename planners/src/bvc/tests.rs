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

/// Two UAVs 0.36 m apart, UAV 0 closing at `speed`: its cell face is 5 mm ahead, and it cannot
/// stop before it (an infeasible cell QP) once `speed` is well above zero.
fn closing(speed: f64, gap_m: f64) -> (Bvc, [UavState; 2], Vec<Vec<NeighbourInfo>>) {
    let mut s = crate::testing::scenario("paper_3uav.toml");
    s.uavs.truncate(2);
    s.obstacles.clear();
    s.uavs[0].target_position = Vec3::new(3.0, 0.0, 1.0);
    let p = Bvc::new(&s, BvcParams::default()).unwrap();
    let states = [
        UavState { p: Vec3::new(0.0, 0.0, 1.0), v: Vec3::new(speed, 0.0, 0.0) },
        UavState { p: Vec3::new(gap_m, 0.0, 1.0), v: Vec3::zeros() },
    ];
    let hover =
        |st: &UavState, id| NeighbourInfo { id, trajectory: crate::trajectory::Trajectory::hover(st.p, st.v, 20, 0.04).into(), age_s: 0.0 };
    let nb = vec![vec![hover(&states[1], 1)], vec![hover(&states[0], 0)]];
    (p, states, nb)
}

#[test]
fn an_infeasible_cell_without_a_plan_brakes() {
    let (mut p, states, nb) = closing(0.4, 0.36);
    let obs = Observation { step: 0, time_s: 0.0, states: &states, obstacles: &[], neighbours: &nb };
    let plan = p.plan(&obs).remove(0);
    assert_eq!(plan.status, SolveStatus::Stalled);
    assert!(plan.replanned && plan.solver_time.is_some() && plan.objective.is_nan(), "{plan:?}");
    // The hardest braking the box allows along x, nothing else.
    assert_eq!(plan.input, Vec3::new(-0.5, 0.0, 0.0));
    let v_next = states[0].v + plan.input * 0.04;
    assert!(v_next.norm() < states[0].v.norm());
    // The braking plan is kept and followed between solves, slowing the UAV down every step.
    let mut st = states[0];
    for step in 1..5 {
        st.v += p.agents[0].applied * 0.04;
        let moved = [st, states[1]];
        let obs = Observation { step, time_s: 0.04 * step as f64, states: &moved, obstacles: &[], neighbours: &nb };
        let plan = p.plan(&obs).remove(0);
        assert_eq!(plan.status, SolveStatus::Stalled);
        assert!(!plan.replanned);
        assert!((st.v + plan.input * 0.04).norm() < st.v.norm(), "step {step}");
    }
}

#[test]
fn an_infeasible_cell_keeps_flying_the_last_plan() {
    // A feasible solve at t = 0 with the neighbour far away.
    let (mut p, states, nb) = closing(0.2, 2.0);
    let obs = Observation { step: 0, time_s: 0.0, states: &states, obstacles: &[], neighbours: &nb };
    assert_eq!(p.plan(&obs)[0].status, SolveStatus::Converged);
    let (kept, made_s, ..) = p.agents[0].last.clone().unwrap();
    assert_eq!(made_s, 0.0);
    // At the next solve the neighbour is 0.36 m ahead and UAV 0 closes at 0.4 m/s.
    let (_, states, nb) = closing(0.4, 0.36);
    let obs = Observation { step: 5, time_s: 0.2, states: &states, obstacles: &[], neighbours: &nb };
    let plan = p.plan(&obs).remove(0);
    assert_eq!(plan.status, SolveStatus::Stalled);
    assert!(plan.replanned);
    assert_eq!(plan.input, kept.input_at(0.2));
    assert_eq!(p.agents[0].last.as_ref().unwrap().1, 0.0, "the kept plan keeps its time");
    // Between solves it is followed from its own start.
    let obs = Observation { step: 6, time_s: 0.24, states: &states, obstacles: &[], neighbours: &nb };
    let plan = p.plan(&obs).remove(0);
    assert_eq!((plan.status, plan.input, plan.replanned), (SolveStatus::Stalled, kept.input_at(0.24), false));
}
