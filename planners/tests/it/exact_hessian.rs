//! The exact Hessian of the whole penalized objective ([`Need::ExactHessian`]) against central
//! differences of its exact gradient: the per-UAV objective of eq. (23) on hand-made instances
//! where every term is active and on the 36 dumped paper instances, and the CNMPC joint
//! objective, whose pair terms couple the UAVs. The cost terms are checked one by one in
//! their own modules (`cost::fd::check_hessian`); this checks their mapping to the decision
//! variables (the prediction is linear in σ, so the mapped stage Hessians are exact).
//!
//! Errors are measured block by block (σ–σ, σ–ω, ω–ω), each relative to its own largest entry,
//! so that the stiff ω entries (δ·β(β−1)·ω^(β−2), ω^(−α−2)) do not hide errors elsewhere. The
//! dumped instances are checked at points drawn around their warm start, not at it: a warm
//! start is a previous optimum, where penalty terms sit on the kink of max(0, ·)² (C¹, its
//! second derivative jumps) and a finite difference of the gradient straddles it.

use nalgebra::{DMatrix, DVector};
use planners::cnmpc::{self, Joint, JointWorkspace};
use planners::cost::Need;
use planners::nlp::objective::evaluate;
use planners::nlp::solve::cold_start;
use planners::nlp::{Instance, NeighbourPrediction, NlpParams, Workspace};
use planners::obstacle::ObstacleSnapshot;
use planners::planner::UavState;
use planners::{Scenario, Vec3};
use rand::{Rng, SeedableRng};
use std::path::Path;

const TOL: f64 = 1e-6;

/// The error of the curvature for `need` against central differences of the gradient: the
/// largest of the errors of the σ–σ block, the σ–ω column and the ω–ω entry, each relative to
/// that block's largest finite-difference entry (the blocks differ by orders of magnitude:
/// δ·ω^β and the penalty weights ω^(−α) dominate the ω entries). `eval` gives (∇f, curvature)
/// at x for a `Need`; ω is x[`iw`], the last variable.
fn hessian_error(x: &[f64], iw: usize, need: Need, mut eval: impl FnMut(&[f64], Need) -> (DVector<f64>, DMatrix<f64>)) -> f64 {
    let n = x.len();
    assert_eq!(iw, n - 1);
    let (_, h) = eval(x, need);
    let asym = (&h - h.transpose()).amax();
    assert!(asym <= 1e-12 * h.amax(), "curvature not symmetric (by {asym:.2e})");
    let mut fd = DMatrix::zeros(n, n);
    for k in 0..n {
        let e = if k == iw { 1e-6 * x[iw] } else { 1e-6 };
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[k] += e;
        xm[k] -= e;
        let (gp, _) = eval(&xp, Need::Gradient);
        let (gm, _) = eval(&xm, Need::Gradient);
        for r in 0..n {
            fd[(r, k)] = (gp[r] - gm[r]) / (2.0 * e);
        }
    }
    let block = |rows: std::ops::Range<usize>, cols: std::ops::Range<usize>| {
        let (mut err, mut scale) = (0.0f64, 0.0f64);
        for r in rows {
            for c in cols.clone() {
                err = err.max((h[(r, c)] - fd[(r, c)]).abs());
                scale = scale.max(fd[(r, c)].abs());
            }
        }
        err / scale.max(1e-12)
    };
    block(0..iw, 0..iw).max(block(0..iw, iw..n)).max(block(iw..n, iw..n))
}

fn uav_error(inst: &Instance, x: &[f64], need: Need) -> f64 {
    let mut ws = Workspace::for_instance(inst);
    hessian_error(x, inst.params.dim() - 1, need, |x, need| {
        evaluate(inst, x, need, &mut ws);
        (ws.grad.clone(), ws.hess.clone())
    })
}

fn paper_scenario() -> Scenario {
    Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments/scenarios/paper_3uav.toml")).unwrap()
}

/// A UAV flying fast towards an obstacle and two neighbours, one closer than ξ_pr: every term
/// (target, formation, control, velocity, obstacle with its velocity factor, collision) is
/// active somewhere on the horizon.
fn busy_instance(rng: &mut impl Rng, params: &NlpParams) -> Instance {
    let n = params.horizon.stages;
    let h = params.h();
    let p0 = Vec3::new(0.0, -0.9 + rng.random_range(-0.05..0.05), 1.0);
    let v0 = Vec3::new(rng.random_range(-0.1..0.1), 0.38, rng.random_range(-0.02..0.02));
    let neighbour = |off: Vec3| NeighbourPrediction {
        positions: (0..n).map(|q| p0 + off + Vec3::new(0.0, 0.3, 0.0) * (q as f64 * h)).collect(),
        theta: Some(-off),
    };
    Instance {
        params: *params,
        state: UavState { p: p0, v: v0 },
        target: UavState { p: Vec3::new(0.04, 2.42, 1.0), v: Vec3::zeros() },
        neighbours: vec![neighbour(Vec3::new(0.3, 0.1, 0.0)), neighbour(Vec3::new(-0.8, 0.0, 0.0))],
        obstacles: vec![ObstacleSnapshot { center: [0.1, -0.5], velocity: [0.0, 0.05], radius: 0.5 }],
        warm_start: None,
    }
}

fn random_x(rng: &mut impl Rng, params: &NlpParams, len: usize, omega: f64) -> Vec<f64> {
    let b = &params.bounds;
    let mut x: Vec<f64> = (0..len - 1).map(|i| rng.random_range(b.a_min[i % 3]..b.a_max[i % 3])).collect();
    x.push(omega);
    x
}

#[test]
fn per_uav_exact_hessian_matches_finite_differences_where_every_term_is_active() {
    let s = paper_scenario();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    for segments in [1, 2, 4, 5] {
        for omega in [0.8, 0.3, 0.05, 1e-3] {
            let mut params = NlpParams::from_scenario(&s);
            params.horizon.segments = segments;
            let inst = busy_instance(&mut rng, &params);
            let x = random_x(&mut rng, &params, params.dim(), omega);
            let err = uav_error(&inst, &x, Need::ExactHessian);
            assert!(err <= TOL, "M={segments} ω={omega}: exact Hessian vs finite differences, rel err {err:.2e}");
            // The instance exercises the second-order parts the Gauss-Newton model drops.
            let gn = uav_error(&inst, &x, Need::Hessian);
            assert!(gn > 1e-4, "M={segments} ω={omega}: the model is the Hessian here ({gn:.2e}), the check proves little");
        }
    }
}

#[test]
fn per_uav_exact_hessian_matches_finite_differences_on_the_paper_instances() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/paper_3uav_instances");
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    assert_eq!(files.len(), 36);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for f in files {
        let inst = Instance::load(&f).unwrap();
        let start = inst.warm_start.clone().unwrap_or_else(|| cold_start(&inst));
        let iw = inst.params.dim() - 1;
        let b = &inst.params.bounds;
        let x: Vec<f64> = (0..=iw)
            .map(|i| {
                if i == iw {
                    (start[i] * rng.random_range(1.5..3.0)).min(0.9)
                } else {
                    (start[i] + rng.random_range(-0.05..0.05)).clamp(b.a_min[i % 3], b.a_max[i % 3])
                }
            })
            .collect();
        let err = uav_error(&inst, &x, Need::ExactHessian);
        assert!(err <= TOL, "{}: exact Hessian vs finite differences, rel err {err:.2e}", f.display());
    }
}

/// Three UAVs closer than ξ_pr, fast, next to a moving obstacle.
fn busy_joint(rng: &mut impl Rng, s: &Scenario) -> Joint {
    let mut r = |a: f64| rng.random_range(-a..a);
    let states = vec![
        UavState { p: Vec3::new(0.0 + r(0.02), -0.9, 1.0), v: Vec3::new(r(0.1), 0.39, r(0.02)) },
        UavState { p: Vec3::new(0.25 + r(0.02), -0.85, 1.05), v: Vec3::new(-0.1, 0.38, 0.0) },
        UavState { p: Vec3::new(-0.2 + r(0.02), -0.95, 0.98), v: Vec3::new(0.3, 0.3, r(0.02)) },
    ];
    Joint {
        params: NlpParams::from_scenario(s),
        states,
        targets: s.uavs.iter().map(|u| UavState { p: u.target_position, v: u.target_velocity }).collect(),
        obstacles: vec![ObstacleSnapshot { center: [0.1, -0.5], velocity: [0.0, 0.1], radius: 0.5 }],
        formation: s.formation_offsets(),
    }
}

#[test]
fn cnmpc_joint_exact_hessian_matches_finite_differences() {
    let s = paper_scenario();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    for omega in [0.8, 0.3, 0.05, 1e-3] {
        let jp = busy_joint(&mut rng, &s);
        let x = random_x(&mut rng, &jp.params, jp.dim(), omega);
        let mut ws = JointWorkspace::for_problem(&jp);
        let mut eval = |x: &[f64], need| {
            cnmpc::evaluate(&jp, x, need, &mut ws);
            (ws.grad.clone(), ws.hess.clone())
        };
        let err = hessian_error(&x, jp.omega_index(), Need::ExactHessian, &mut eval);
        assert!(err <= TOL, "ω={omega}: joint exact Hessian vs finite differences, rel err {err:.2e}");
        let gn = hessian_error(&x, jp.omega_index(), Need::Hessian, &mut eval);
        assert!(gn > 1e-4, "ω={omega}: the model is the Hessian here ({gn:.2e}), the check proves little");
        // The UAVs are coupled: an off-diagonal UAV block is not zero.
        let (_, h) = eval(&x, Need::ExactHessian);
        let m3 = 3 * jp.params.horizon.segments;
        assert!((0..m3).any(|r| (m3..2 * m3).any(|c| h[(r, c)] != 0.0)));
    }
}
