use super::*;
use crate::scenario::Bounds;
use crate::testing;

fn bounds() -> Bounds {
    Bounds { v_min: Vec3::repeat(-0.4), v_max: Vec3::repeat(0.4), a_min: Vec3::new(-0.5, -0.5, -0.1), a_max: Vec3::new(0.5, 0.5, 0.1) }
}

fn weights(q: f64) -> Weights {
    Weights { q, r: 1.0, s: 10.0, relax_linear: 1e5, relax_quadratic: 1.0, relax_max: 0.35 }
}

/// The QP cost evaluated directly from the ZOH roll-out, independently of the matrices.
fn direct_cost(d: &QpData<'_>, u: &[Vec3]) -> f64 {
    let plan = ZohPlan { h: d.h, inputs: u.to_vec() };
    let pk = *plan.positions(d.p0, d.v0).last().unwrap();
    let w = d.weights;
    let mut j = w.q * (pk - d.goal).norm_squared();
    let mut prev = d.u_prev;
    for uk in u {
        j += w.r * uk.norm_squared() + w.s * (uk - prev).norm_squared();
        prev = *uk;
    }
    j
}

fn data<'a>(b: &'a Bounds, goal: Vec3, seps: &'a [Separation]) -> QpData<'a> {
    QpData {
        h: 0.2,
        steps: 15,
        p0: Vec3::new(0.0, 0.0, 1.0),
        v0: Vec3::new(0.0, 0.05, 0.0),
        u_prev: Vec3::new(0.0, 0.01, 0.0),
        goal,
        bounds: b,
        workspace: None,
        velocity_box: true,
        separations: seps,
        weights: weights(1000.0),
    }
}

#[test]
fn qp_without_active_bounds_is_the_unconstrained_minimiser() {
    // A goal 2 cm away: no bound is active, so the solution must be stationary for the cost
    // written directly from the roll-out.
    let b = bounds();
    let d = data(&b, Vec3::new(0.02, 0.01, 1.005), &[]);
    let sol = solve_qp(&d).unwrap();
    assert!(sol.full_accuracy);
    let f0 = direct_cost(&d, &sol.inputs);
    let e = 1e-6;
    let mut gmax: f64 = 0.0;
    for l in 0..15 {
        for ax in 0..3 {
            let (mut up, mut um) = (sol.inputs.clone(), sol.inputs.clone());
            up[l][ax] += e;
            um[l][ax] -= e;
            gmax = gmax.max(((direct_cost(&d, &up) - direct_cost(&d, &um)) / (2.0 * e)).abs());
        }
    }
    // Gradient ≈ 0 relative to its size at hover (Clarabel's tolerances are ~1e-8).
    let hover = vec![Vec3::zeros(); 15];
    let mut g_hover: f64 = 0.0;
    for ax in 0..3 {
        let mut up = hover.clone();
        up[14][ax] += e;
        g_hover = g_hover.max(((direct_cost(&d, &up) - direct_cost(&d, &hover)) / e).abs());
    }
    assert!(gmax <= 1e-5 * g_hover.max(1.0), "stationarity {gmax:.2e} vs {g_hover:.2e}");
    assert!(f0 < direct_cost(&d, &hover));
}

#[test]
fn qp_drives_to_a_far_goal_inside_the_boxes() {
    let b = bounds();
    let d = data(&b, Vec3::new(3.0, 0.0, 1.0), &[]);
    let sol = solve_qp(&d).unwrap();
    let tol = 1e-6;
    assert!(sol.inputs.iter().all(|u| (0..3).all(|k| u[k] <= b.a_max[k] + tol && u[k] >= b.a_min[k] - tol)));
    let mut v = d.v0;
    for u in &sol.inputs {
        v += u * d.h;
        assert!(v.amax() <= 0.4 + tol, "{v:?}");
    }
    // Full acceleration towards the goal first, and closer at the end than hovering.
    assert!((sol.inputs[0].x - 0.5).abs() < 1e-4, "{:?}", sol.inputs[0]);
    let end = *ZohPlan { h: 0.2, inputs: sol.inputs.clone() }.positions(d.p0, d.v0).last().unwrap();
    assert!((end - d.goal).norm() < (d.p0 + d.v0 * 3.0 - d.goal).norm() - 0.5);
}

#[test]
fn qp_keeps_an_on_demand_separation() {
    // A neighbour parked 0.3 m ahead on the way to the goal.
    let b = bounds();
    let own: Vec<Vec3> = (0..=15).map(|k| Vec3::new(0.0, 0.05 * 0.2 * k as f64, 1.0)).collect();
    let nb: Vec<Vec3> = vec![Vec3::new(0.0, 0.3, 1.0); 16];
    let seps = neighbour_separations(&own[1..], &[nb[1..].to_vec()], 2.0, 0.35, 1.0);
    assert!(!seps.is_empty());
    let d = data(&b, Vec3::new(0.0, 2.0, 1.0), &seps);
    let sol = solve_qp(&d).unwrap();
    let pos = ZohPlan { h: 0.2, inputs: sol.inputs.clone() }.positions(d.p0, d.v0);
    let s = seps[0];
    let eps = sol.relaxations[0];
    assert!((-0.35 - 1e-7..=1e-7).contains(&eps), "{eps}");
    assert!(s.normal.dot(&pos[s.k]) - eps >= s.bound - 1e-6);
}

#[test]
fn an_infeasible_relaxation_is_doubled_until_the_qp_is_feasible() {
    // Step 1 must be 0.2 m further along +x than the UAV can get in one step (at most
    // a_max·h²/2 = 0.01 m): feasible only with ε ≤ −0.19, i.e. ε_max 0.05 → 0.1 → 0.2.
    let b = bounds();
    let p0 = Vec3::new(0.0, 0.0, 1.0);
    let seps = [Separation { k: 1, normal: Vec3::x(), bound: p0.x + 0.2, relax_max: None }];
    let mut d = data(&b, Vec3::new(0.0, 2.0, 1.0), &seps);
    d.v0 = Vec3::zeros();
    d.weights.relax_max = 0.05;
    assert!(solve_qp(&d).is_err());
    assert!(solve_with_retries(&d, 2).0.is_err(), "two solves reach ε_max = 0.1 only");
    let (sol, solves) = solve_with_retries(&d, 30);
    let sol = sol.unwrap();
    assert_eq!(solves, 3);
    assert!((sol.relaxations[0] + 0.19).abs() < 1e-6, "{:?}", sol.relaxations);
    // A fixed bound (an obstacle's) is not doubled: still infeasible after 30 solves.
    let fixed = [Separation { relax_max: Some(0.05), ..seps[0] }];
    let d_fixed = QpData { separations: &fixed, ..d.clone() };
    assert!(solve_with_retries(&d_fixed, 30).0.is_err());
    // Without separations there is nothing to relax: one solve.
    let mut free = data(&b, Vec3::new(0.0, 2.0, 1.0), &[]);
    free.workspace = Some((Vec3::new(5.0, 5.0, 5.0), Vec3::new(6.0, 6.0, 6.0)));
    assert_eq!(solve_with_retries(&free, 30).1, 1);
}

#[test]
fn the_workspace_box_holds_at_every_step() {
    let b = bounds();
    let mut d = data(&b, Vec3::new(3.0, 0.0, 1.0), &[]);
    let hi = Vec3::new(0.5, 10.0, 10.0);
    d.workspace = Some((Vec3::repeat(-10.0), hi));
    let sol = solve_qp(&d).unwrap();
    let pos = ZohPlan { h: 0.2, inputs: sol.inputs }.positions(d.p0, d.v0);
    let xmax = pos.iter().map(|p| p.x).fold(f64::MIN, f64::max);
    assert!(xmax <= 0.5 + 1e-6 && xmax > 0.45, "x up to {xmax}");
}

#[test]
fn one_qp_per_h_on_a_finer_grid_holds_the_input() {
    // Paper scenario, Δ = 0.04 s: a QP at steps 0, 5, 10, …; the steps in between hold u_0.
    let mut s = testing::scenario("paper_3uav.toml");
    s.obstacles.clear();
    let mut p = LuisQp::new(&s, LuisQpParams::default()).unwrap();
    let states: Vec<UavState> = s.uavs.iter().map(|u| UavState { p: u.position, v: u.velocity }).collect();
    let h = s.stage_step_s();
    let nb: Vec<Vec<crate::planner::NeighbourInfo>> = (0..3)
        .map(|i| {
            (0..3)
                .filter(|&j| j != i)
                .map(|j| crate::planner::NeighbourInfo {
                    id: j,
                    trajectory: crate::trajectory::Trajectory::hover(states[j].p, states[j].v, s.horizon.stages, h).into(),
                    age_s: 0.0,
                })
                .collect()
        })
        .collect();
    let mut first = Vec::new();
    for step in 0..6 {
        let obs = Observation { step, time_s: step as f64 * 0.04, states: &states, obstacles: &[], neighbours: &nb };
        let plans = p.plan(&obs);
        if step == 0 {
            first = plans.iter().map(|pl| pl.input).collect();
        }
        for (pl, u0) in plans.iter().zip(&first) {
            assert_eq!(pl.iterations > 0, step % 5 == 0, "step {step}");
            if step % 5 != 0 {
                assert_eq!(pl.input, *u0, "step {step}: u_0 held");
            }
        }
    }
}

#[test]
fn bad_parameters_name_the_field() {
    let check = |text: &str, field: &str| {
        let p: LuisQpParams = toml::from_str(text).unwrap();
        let e = p.validate().unwrap_err();
        assert!(e.to_string().contains(field), "{text}: {e}");
    };
    check("workspace_min_m = [0.0, 0.0, 0.0]", "workspace_max_m");
    check("workspace_min_m = [0.0, 0.0, 0.0]\nworkspace_max_m = [1.0, 0.0, 1.0]", "workspace_max_m[1]");
    check("neighbour_radius_factor = 0.5", "neighbour_radius_factor");
    check("max_solves = 0", "max_solves");
    check("initial_line_time_s = 0.0", "initial_line_time_s");
    assert!(toml::from_str::<LuisQpParams>("constraint_placement = \"shifted\"").is_err());
    let p: LuisQpParams =
        toml::from_str("constraint_placement = \"time_consistent\"\nreplan = \"every_step\"\ninitial_horizon = \"hover\"").unwrap();
    assert_eq!(
        (p.constraint_placement, p.replan, p.initial_horizon),
        (Placement::TimeConsistent, Replan::EveryStep, InitialHorizon::Hover)
    );
    assert!(LuisQpParams::time_consistent().validate().is_ok());
}
