//! The filter's two methods checked against each other (Clarabel and the dual active-set
//! method on the same random QPs) and the whole filter on filters harvested where Clarabel
//! alone did not solve them.

use super::active_set::Projection;
use super::qp::{filter, Filtered, Qp, Solver};
use crate::geometry::Vec3;
use clarabel::solver::{DefaultSettingsBuilder, SolverStatus};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

type Rows = Vec<(Vec3, f64)>;

fn unit(rng: &mut ChaCha8Rng, planar: bool) -> Vec3 {
    loop {
        let z = if planar { 0.0 } else { rng.random_range(-1.0..1.0) };
        let v = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), z);
        if v.norm() > 0.1 && v.norm() <= 1.0 {
            return v.normalize();
        }
    }
}

/// A random filter shaped like the planner's: the field's box, sometimes tightened on an axis
/// (a velocity at its bound), up to 24 certificates through or around a point of the box.
fn random_filter(rng: &mut ChaCha8Rng) -> (Vec3, Rows, Vec3, Vec3) {
    let (lo, mut hi) = (Vec3::new(-0.5, -0.5, -0.1), Vec3::new(0.5, 0.5, 0.1));
    if rng.random_bool(0.3) {
        let k = rng.random_range(0..3);
        hi[k] = rng.random_range(lo[k]..hi[k]);
    }
    let inside = Vec3::from_fn(|k, _| rng.random_range(lo[k]..=hi[k]));
    let planar = rng.random_bool(0.3);
    let m = rng.random_range(1..25);
    let rows = (0..m)
        .map(|_| {
            let n = unit(rng, planar);
            // Margins from slivers (10⁻⁷) to slack rows.
            let margin = 10f64.powf(rng.random_range(-7.0..-0.5));
            (n, -n.dot(&inside) + margin)
        })
        .collect();
    let u_nom = Vec3::from_fn(|_, _| rng.random_range(-1.0..1.0));
    (u_nom, rows, lo, hi)
}

/// The same with a conflict: a row no input of the box meets, or two opposite rows whose
/// bounds overlap by a negative amount.
fn random_infeasible(rng: &mut ChaCha8Rng) -> (Vec3, Rows, Vec3, Vec3) {
    let (u_nom, mut rows, lo, hi) = random_filter(rng);
    let (n, b) = rows[0];
    let gap = 10f64.powf(rng.random_range(-6.0..-1.0));
    if rng.random_bool(0.5) {
        rows.push((-n, -b - gap));
    } else {
        let reach: f64 = (0..3).map(|k| (n[k] * hi[k]).max(n[k] * lo[k])).sum();
        rows[0] = (n, -reach - gap);
    }
    (u_nom, rows, lo, hi)
}

fn head(x: &nalgebra::DVector<f64>) -> Vec3 {
    Vec3::new(x[0], x[1], x[2])
}

/// Clarabel at tolerances 10⁻¹² (the planner's settings stop at a duality gap of 10⁻⁸, which
/// leaves u uncertain by up to ~10⁻⁴ in the directions the objective barely curves along).
fn tight_clarabel(qp: &Qp) -> Option<nalgebra::DVector<f64>> {
    let tight = DefaultSettingsBuilder::default().verbose(false).tol_gap_abs(1e-12).tol_gap_rel(1e-12).tol_feas(1e-12).build().unwrap();
    match qp.clarabel_with(tight) {
        Some((x, _, SolverStatus::Solved)) => Some(x),
        _ => None,
    }
}

/// ½‖x − x₀‖² at x, and the largest row violation.
fn objective_and_violation(qp: &Qp, x: &nalgebra::DVector<f64>) -> (f64, f64) {
    let violation = (&qp.g * x - &qp.h).iter().copied().fold(0.0, f64::max);
    (0.5 * (x - &qp.x0).norm_squared(), violation)
}

/// The active-set projection against tight Clarabel (the same QP); and the planner's Clarabel
/// settings: their `Solved` points are never better than the projection (lower objective) by
/// more than their feasibility tolerance allows.
fn compare(qp: &Qp, x: &nalgebra::DVector<f64>, worst_tight: &mut f64, worst_gap: &mut f64) -> bool {
    let Some(xt) = tight_clarabel(qp) else { return false };
    *worst_tight = worst_tight.max((head(&xt) - head(x)).norm());
    let (f_as, v_as) = objective_and_violation(qp, x);
    assert!(v_as <= 1e-9, "the projection violates a row by {v_as}");
    if let Some((xc, _, SolverStatus::Solved)) = qp.clarabel() {
        let (f_c, v_c) = objective_and_violation(qp, &xc);
        *worst_gap = worst_gap.max(f_c - f_as);
        assert!(f_c >= f_as - 1e-8 * (1.0 + f_as) || v_c > 1e-10, "Clarabel {f_c} below the projection {f_as}");
    }
    true
}

#[test]
fn the_active_set_method_agrees_with_clarabel_on_random_filters() {
    let mut rng = ChaCha8Rng::seed_from_u64(33);
    let (mut compared, mut worst, mut gap, mut most_steps) = (0, 0.0f64, 0.0f64, 0);
    for trial in 0..2000 {
        let (u_nom, rows, lo, hi) = random_filter(&mut rng);
        let qp = Qp::new(&u_nom, &rows, &lo, &hi, None).unwrap();
        let Projection::Solved { x, iterations } = qp.active_set() else { panic!("trial {trial}: {:?}", qp.active_set()) };
        most_steps = most_steps.max(iterations);
        compared += usize::from(compare(&qp, &x, &mut worst, &mut gap));
    }
    eprintln!(
        "random feasible filters: {compared} of 2000 compared, max |u_as − u_clarabel(1e-12)| {worst:.1e}, planner's Clarabel objective above the projection by ≤ {gap:.1e}, active set ≤ {most_steps} steps"
    );
    assert!(worst < 1e-7, "{worst}");
    assert!(compared >= 1990, "{compared}");
}

#[test]
fn both_methods_detect_infeasibility_and_agree_on_the_relaxed_filter() {
    let mut rng = ChaCha8Rng::seed_from_u64(34);
    let (mut compared, mut worst, mut gap, mut clarabel_solved_empty) = (0, 0.0f64, 0.0f64, 0);
    for trial in 0..1000 {
        let (u_nom, rows, lo, hi) = random_infeasible(&mut rng);
        let qp = Qp::new(&u_nom, &rows, &lo, &hi, None).unwrap();
        assert_eq!(qp.active_set(), Projection::Infeasible, "trial {trial}");
        if matches!(qp.clarabel(), Some((_, _, SolverStatus::Solved))) {
            clarabel_solved_empty += 1;
        }
        let relaxed = Qp::new(&u_nom, &rows, &lo, &hi, Some(1e6)).unwrap();
        let Projection::Solved { x, .. } = relaxed.active_set() else { panic!("trial {trial}: relaxed {:?}", relaxed.active_set()) };
        compared += usize::from(compare(&relaxed, &x, &mut worst, &mut gap));
    }
    eprintln!(
        "random infeasible filters: all 1000 proved infeasible by the active set, Clarabel Solved on {clarabel_solved_empty}; relaxed: {compared} compared, max |u_as − u_clarabel(1e-12)| {worst:.1e}, planner's Clarabel objective above by ≤ {gap:.1e}"
    );
    assert_eq!(clarabel_solved_empty, 0);
    // The relaxed objective reaches w·s² ~ 10⁵, to which Clarabel's tolerances are relative.
    assert!(worst < 1e-6, "{worst}");
    assert!(compared >= 990, "{compared}");
}

fn vec3(v: &serde_json::Value) -> Vec3 {
    Vec3::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap(), v[2].as_f64().unwrap())
}

/// Filters harvested from closed-loop runs of a replica of this planner where Clarabel (at its
/// default settings) did not report `Solved`: all but the slivers are empty by 5·10⁻⁷ to
/// 3·10⁻⁵ (LP margin); the slivers are the same filters with b raised to make them nonempty by
/// about as much; the floored ones have a UAV inside D_s (b ≈ −10⁴).
#[test]
fn harvested_filters_are_solved_or_relaxed() {
    let data: serde_json::Value = serde_json::from_str(include_str!("../../tests/data/cbf_filters.json")).unwrap();
    let (mut feasible, mut by_active_set, mut infeasible, mut relaxed_by_clarabel) = (0, 0, 0, 0);
    let (mut worst, mut worst_active_set) = (0.0f64, 0.0f64);
    for f in data["filters"].as_array().unwrap() {
        let (u_nom, lo, hi) = (vec3(&f["u_nom"]), vec3(&f["lo"]), vec3(&f["hi"]));
        let rows: Rows = f["rows"].as_array().unwrap().iter().map(|r| (vec3(r), r[3].as_f64().unwrap())).collect();
        let src = f["source"].as_str().unwrap();
        let result = filter(&u_nom, &rows, &lo, &hi, 1e6);
        if f["feasible"].as_bool().unwrap() {
            feasible += 1;
            let Filtered::Safe { u, solver, .. } = result else { panic!("{src}: {result:?}") };
            by_active_set += usize::from(solver == Solver::ActiveSet);
            let reference = vec3(&f["u_quadprog"]);
            worst = worst.max((u - reference).norm());
            // The fallback alone on the same filter.
            let qp = Qp::new(&u_nom, &rows, &lo, &hi, None).unwrap();
            let Projection::Solved { x, .. } = qp.active_set() else { panic!("{src}: active set {:?}", qp.active_set()) };
            worst_active_set = worst_active_set.max((head(&x) - reference).norm());
        } else {
            infeasible += 1;
            let qp = Qp::new(&u_nom, &rows, &lo, &hi, None).unwrap();
            assert_eq!(qp.active_set(), Projection::Infeasible, "{src}");
            let Filtered::Relaxed { u, solver, max_slack, .. } = result else { panic!("{src}: {result:?}") };
            assert!(max_slack > 0.0, "{src}");
            relaxed_by_clarabel += usize::from(solver == Solver::Clarabel);
            worst = worst.max((u - vec3(&f["u_relaxed_quadprog"])).norm());
        }
    }
    eprintln!(
        "harvested: {feasible} nonempty solved ({by_active_set} by the active set), {infeasible} empty detected and relaxed ({relaxed_by_clarabel} relaxed by Clarabel), max |u − u_quadprog| {worst:.1e} (active set alone on the nonempty: {worst_active_set:.1e})"
    );
    assert!(feasible >= 17 && infeasible >= 29, "{feasible} {infeasible}");
    assert!(worst < 1e-6 && worst_active_set < 1e-7, "{worst} {worst_active_set}");
}
