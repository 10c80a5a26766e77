//! Evaluation of one UAV's NLP objective (eq. 23) with its exact gradient and a Gauss-Newton
//! curvature model, over the variables x = (σ_1, …, σ_M, ω), σ_k ∈ R³ (index 3k + axis).
//!
//! The prediction is linear in σ: p(τ_q) = p_0 + q·h·v_0 + Σ_k S_p[q][k]·σ_k and
//! v(τ_q) = v_0 + Σ_k S_v[q][k]·σ_k, the same scalar sensitivities for each axis. The stage
//! terms of [`crate::cost`] give derivatives in (p, v, a, ω) at each stage; the sensitivities
//! map them to x. All buffers live in a [`Workspace`] built once per (N, M) and reused, so an
//! evaluation allocates nothing.

use super::instance::Instance;
use super::params::NlpParams;
use super::sensitivity::Sensitivities;
use crate::cost::{self, Need, StageModel, StageVars, A, P, V, W};
use crate::dynamics::{euler_step, segment_of_stage};
use crate::geometry::Vec3;
use crate::obstacle::ObstacleSnapshot;
use crate::planner::UavState;
use crate::scenario::Horizon;
use crate::trajectory::Trajectory;
use nalgebra::{DMatrix, DVector};

/// Preallocated buffers for one (N, M).
#[derive(Debug, Clone)]
pub struct Workspace {
    stages: usize,
    segments: usize,
    h: f64,
    sens: Sensitivities,
    /// Gradient of the last evaluation with `Need::Gradient` or more.
    pub grad: DVector<f64>,
    /// Curvature model of the last evaluation with `Need::Hessian`.
    pub hess: DMatrix<f64>,
    /// Number of evaluations since construction (for profiling).
    pub evaluations: u64,
}

impl Workspace {
    pub fn new(stages: usize, segments: usize, h: f64) -> Self {
        let n = 3 * segments + 1;
        Self {
            stages,
            segments,
            h,
            sens: Sensitivities::new(stages, segments, h),
            grad: DVector::zeros(n),
            hess: DMatrix::zeros(n, n),
            evaluations: 0,
        }
    }

    /// A workspace sized for `inst`.
    pub fn for_instance(inst: &Instance) -> Self {
        Self::new(inst.params.horizon.stages, inst.params.horizon.segments, inst.params.h())
    }

    /// Whether this workspace fits `inst`'s sizes.
    pub fn fits(&self, inst: &Instance) -> bool {
        self.stages == inst.params.horizon.stages && self.segments == inst.params.horizon.segments && self.h == inst.params.h()
    }

    pub fn dim(&self) -> usize {
        3 * self.segments + 1
    }
}

/// The penalized stage cost L̂ (eq. 22) at one stage: target, formation, control, velocity,
/// obstacle and collision terms.
pub fn add_stage_terms(inst: &Instance, q: usize, z: &StageVars, need: Need, m: &mut StageModel) {
    let pr = &inst.params;
    add_own_terms(pr, &inst.target, &[], q, z, need, m);
    for nb in &inst.neighbours {
        add_pair_terms(pr, &nb.positions[q], nb.theta.as_ref(), z, need, m);
    }
    add_obstacle_terms(pr, &inst.obstacles, q, z, need, m);
}

/// The terms of L̂ that involve one UAV alone: target, control, velocity and obstacles.
pub fn add_own_terms(
    pr: &NlpParams,
    target: &UavState,
    obstacles: &[ObstacleSnapshot],
    q: usize,
    z: &StageVars,
    need: Need,
    m: &mut StageModel,
) {
    cost::target::add(pr.weights.beta1, &target.p, &target.v, z, need, m);
    cost::control::add(pr.weights.beta3, z, need, m);
    cost::velocity::add(&pr.bounds.v_min, &pr.bounds.v_max, &pr.penalty, z, need, m);
    add_obstacle_terms(pr, obstacles, q, z, need, m);
}

/// The obstacle terms at stage q (obstacles predicted at constant velocity).
fn add_obstacle_terms(pr: &NlpParams, obstacles: &[ObstacleSnapshot], q: usize, z: &StageVars, need: Need, m: &mut StageModel) {
    let tau = q as f64 * pr.h();
    for o in obstacles {
        cost::obstacle::add(&o.center_after(tau), &o.velocity, o.radius, &pr.obstacle_penalty, z, need, m);
    }
}

/// The terms of L̂ that couple UAV i (at z) with a neighbour at `p_j`: formation (if the pair
/// has an offset θ_ij) and collision. Both depend on p_i − p_j only, so their derivatives in
/// p_j are minus those in p_i (what a joint planner uses).
pub fn add_pair_terms(pr: &NlpParams, p_j: &Vec3, theta: Option<&Vec3>, z: &StageVars, need: Need, m: &mut StageModel) {
    if let Some(theta) = theta {
        cost::formation::add(pr.weights.beta2, p_j, theta, z, need, m);
    }
    cost::collision::add(pr.xi_pr, p_j, &pr.penalty, z, need, m);
}

/// σ_k of the variable vector.
#[inline]
pub fn sigma(x: &[f64], k: usize) -> Vec3 {
    Vec3::new(x[3 * k], x[3 * k + 1], x[3 * k + 2])
}

/// Objective value at x; with `need` ≥ Gradient also `ws.grad`, with Hessian also `ws.hess`.
pub fn evaluate(inst: &Instance, x: &[f64], need: Need, ws: &mut Workspace) -> f64 {
    debug_assert!(ws.fits(inst));
    ws.evaluations += 1;
    let (n, m, h) = (ws.stages, ws.segments, ws.h);
    let iw = 3 * m;
    let omega = x[iw];
    if need >= Need::Gradient {
        ws.grad.fill(0.0);
    }
    if need >= Need::Hessian {
        ws.hess.fill(0.0);
    }
    let mut p = inst.state.p;
    let mut v = inst.state.v;
    let mut total = 0.0;
    let mut stage = StageModel::default();
    for q in 0..n {
        let k = ws.sens.segment(q);
        let a = sigma(x, k);
        let z = StageVars { p, v, a, omega };
        stage.clear(need);
        add_stage_terms(inst, q, &z, need, &mut stage);
        total += h * stage.value;
        if need >= Need::Gradient {
            map_stage(ws, &stage, q, k, need);
        }
        (p, v) = euler_step(&p, &v, &a, h);
    }
    total + cost::omega::add_omega_cost(&inst.params.penalty, omega, iw, need, &mut ws.grad, &mut ws.hess)
}

/// Maps one stage's derivatives in (p, v, a, ω) to x through the sensitivities, scaled by h.
///
/// σ_l enters the stage as c_l = (S_p, S_v, [l = k]) times the identity on each axis, so the
/// curvature block of (σ_l1, σ_l2) is Σ_{u,w} c_l1[u]·c_l2[w]·H_uw over the 3 × 3 stage blocks
/// H_uw (u, w ∈ {p, v, a}). Most stage blocks are diagonal (the quadratic terms, the velocity
/// penalty: one scalar per axis), only some are full (the outer products n·nᵀ of the
/// obstacle and collision terms, and whatever an exact Hessian adds). So each block's
/// diagonal is mapped per axis, and its off-diagonal part only where the block has one:
/// valid for any symmetric 10 × 10 stage matrix, and ~3 instead of 9 products per block pair
/// in the common case.
#[inline]
fn map_stage(ws: &mut Workspace, st: &StageModel, q: usize, k: usize, need: Need) {
    let (m, h) = (ws.segments, ws.h);
    let iw = 3 * m;
    let sens = &ws.sens;
    let offs = [P, V, A];
    let coef = |l: usize| -> [f64; 3] { sens.coef(q, l) };
    for l in 0..=k {
        let cl = coef(l);
        for ax in 0..3 {
            let g = cl[0] * st.grad[P + ax] + cl[1] * st.grad[V + ax] + cl[2] * st.grad[A + ax];
            ws.grad[3 * l + ax] += h * g;
        }
    }
    ws.grad[iw] += h * st.grad[W];
    if need < Need::Hessian {
        return;
    }
    let hz = &st.hess;
    // Which 3 × 3 stage blocks have off-diagonal entries.
    let mut full = [[false; 3]; 3];
    for (u, fu) in full.iter_mut().enumerate() {
        for (w, fuw) in fu.iter_mut().enumerate() {
            let (r0, c0) = (offs[u], offs[w]);
            *fuw = (0..3).any(|a| (0..3).any(|b| a != b && hz[(r0 + a, c0 + b)] != 0.0));
        }
    }
    for l1 in 0..=k {
        let c1 = coef(l1);
        for l2 in 0..=l1 {
            let c2 = coef(l2);
            let mut blk = [[0.0; 3]; 3];
            for u in 0..3 {
                if c1[u] == 0.0 {
                    continue;
                }
                for w in 0..3 {
                    let cw = c1[u] * c2[w];
                    if cw == 0.0 {
                        continue;
                    }
                    let (r0, c0) = (offs[u], offs[w]);
                    if full[u][w] {
                        for (a, row) in blk.iter_mut().enumerate() {
                            for (b, e) in row.iter_mut().enumerate() {
                                *e += cw * hz[(r0 + a, c0 + b)];
                            }
                        }
                    } else {
                        for (a, row) in blk.iter_mut().enumerate() {
                            row[a] += cw * hz[(r0 + a, c0 + a)];
                        }
                    }
                }
            }
            for (a, row) in blk.iter().enumerate() {
                for (b, e) in row.iter().enumerate() {
                    if *e == 0.0 {
                        continue;
                    }
                    let (r, cc) = (3 * l1 + a, 3 * l2 + b);
                    ws.hess[(r, cc)] += h * e;
                    if l1 != l2 {
                        ws.hess[(cc, r)] += h * e;
                    }
                }
            }
        }
        for ax in 0..3 {
            let s = c1[0] * hz[(P + ax, W)] + c1[1] * hz[(V + ax, W)] + c1[2] * hz[(A + ax, W)];
            ws.hess[(3 * l1 + ax, iw)] += h * s;
            ws.hess[(iw, 3 * l1 + ax)] += h * s;
        }
    }
    ws.hess[(iw, iw)] += h * hz[(W, W)];
}

/// The prediction (positions, velocities at N + 1 nodes, inputs of N stages) for σ.
pub fn predict(inst: &Instance, x: &[f64]) -> Trajectory {
    predict_segments(&inst.state, x, &inst.params.horizon)
}

/// The forward-Euler prediction from `state` of the segments σ_1…σ_M held in `sig[..3M]`.
pub fn predict_segments(state: &UavState, sig: &[f64], hz: &Horizon) -> Trajectory {
    let a = (0..hz.stages).map(|q| sigma(sig, segment_of_stage(q, hz.stages, hz.segments))).collect();
    Trajectory::rollout(state.p, state.v, a, hz.horizon_s / hz.stages as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nlp::{Instance, NeighbourPrediction, NlpParams};
    use crate::obstacle::ObstacleSnapshot;
    use crate::planner::UavState;
    use crate::scenario::*;
    use rand::{Rng, SeedableRng};

    pub(crate) fn params(segments: usize) -> NlpParams {
        NlpParams {
            horizon: Horizon { horizon_s: 0.8, stages: 20, control_period_s: 0.04, segments },
            bounds: Bounds {
                v_min: Vec3::repeat(-0.4),
                v_max: Vec3::repeat(0.4),
                a_min: Vec3::new(-0.5, -0.5, -0.1),
                a_max: Vec3::new(0.5, 0.5, 0.1),
            },
            weights: Weights { beta1: 0.3, beta2: 0.7, beta3: 0.01 },
            penalty: Penalty { alpha: 1.5, gamma: 3.0, w: 0.3, beta: 3.0, delta: 1e8, omega_min: 1e-6, omega_max: 1.0 },
            obstacle_penalty: ObstaclePenalty { epsilon: 0.01, d: 100.0, lambda: 0.5 },
            xi_pr: 0.35,
        }
    }

    /// A UAV flying fast towards an obstacle and a neighbour: every term is active somewhere.
    fn busy_instance(rng: &mut impl Rng, segments: usize) -> Instance {
        let p0 = Vec3::new(0.0, -0.9 + rng.random_range(-0.05..0.05), 1.0);
        let v0 = Vec3::new(rng.random_range(-0.1..0.1), 0.38, rng.random_range(-0.02..0.02));
        let neighbour = |off: Vec3| NeighbourPrediction {
            positions: (0..20).map(|q| p0 + off + Vec3::new(0.0, 0.3, 0.0) * (q as f64 * 0.04)).collect(),
            theta: Some(-off),
        };
        Instance {
            params: params(segments),
            state: UavState { p: p0, v: v0 },
            target: UavState { p: Vec3::new(0.04, 2.42, 1.0), v: Vec3::zeros() },
            neighbours: vec![neighbour(Vec3::new(0.3, 0.1, 0.0)), neighbour(Vec3::new(-0.8, 0.0, 0.0))],
            obstacles: vec![ObstacleSnapshot { center: [0.1, -0.5], velocity: [0.0, 0.0], radius: 0.5 }],
            warm_start: None,
        }
    }

    fn random_x(rng: &mut impl Rng, inst: &Instance, omega: f64) -> Vec<f64> {
        let b = &inst.params.bounds;
        let m = inst.params.horizon.segments;
        let mut x: Vec<f64> = (0..3 * m).map(|i| rng.random_range(b.a_min[i % 3]..b.a_max[i % 3])).collect();
        x.push(omega);
        x
    }

    #[test]
    fn objective_gradient_matches_finite_differences() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for segments in [1, 2, 4, 5] {
            for omega in [0.8, 0.3, 0.05] {
                let inst = busy_instance(&mut rng, segments);
                let mut ws = Workspace::for_instance(&inst);
                let x = random_x(&mut rng, &inst, omega);
                evaluate(&inst, &x, Need::Gradient, &mut ws);
                let g = ws.grad.clone();
                let scale = g.amax();
                for k in 0..x.len() {
                    let e = if k == x.len() - 1 { 1e-7 * omega } else { 1e-7 };
                    let mut xp = x.clone();
                    let mut xm = x.clone();
                    xp[k] += e;
                    xm[k] -= e;
                    let fd = (evaluate(&inst, &xp, Need::Value, &mut ws) - evaluate(&inst, &xm, Need::Value, &mut ws)) / (2.0 * e);
                    let s = if k == x.len() - 1 { g[k].abs().max(fd.abs()) } else { scale };
                    let err = (fd - g[k]).abs() / s;
                    assert!(err < 1e-6, "M={segments} ω={omega} x[{k}]: analytic {} fd {fd} err {err:.2e}", g[k]);
                }
            }
        }
    }

    #[test]
    fn curvature_is_the_exact_hessian_where_the_objective_is_quadratic() {
        // Far from obstacles and neighbours, slow: only the quadratic L terms and δω^β are active.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut inst = busy_instance(&mut rng, 2);
        inst.obstacles.clear();
        inst.state.v = Vec3::new(0.0, 0.05, 0.0);
        for nb in &mut inst.neighbours {
            for p in &mut nb.positions {
                *p += Vec3::new(0.0, 0.0, 5.0);
            }
        }
        let mut ws = Workspace::for_instance(&inst);
        let mut x = vec![0.1, 0.05, 0.0, -0.1, 0.02, 0.01, 0.5];
        evaluate(&inst, &x, Need::Hessian, &mut ws);
        let h = ws.hess.clone();
        for k in 0..x.len() {
            let e = 1e-6;
            let x0 = x[k];
            x[k] = x0 + e;
            evaluate(&inst, &x, Need::Gradient, &mut ws);
            let gp = ws.grad.clone();
            x[k] = x0 - e;
            evaluate(&inst, &x, Need::Gradient, &mut ws);
            let gm = ws.grad.clone();
            x[k] = x0;
            for r in 0..x.len() {
                let fd = (gp[r] - gm[r]) / (2.0 * e);
                assert!((fd - h[(r, k)]).abs() <= 1e-6 * h.amax(), "H[{r},{k}] = {} vs fd {fd}", h[(r, k)]);
            }
        }
    }
    /// `map_stage` against the dense product h·JᵀHJ (J the stage variables' Jacobian in x)
    /// for random symmetric stage matrices, full and with per-axis diagonal blocks.
    #[test]
    fn map_stage_is_the_chain_rule_for_any_symmetric_stage_hessian() {
        use crate::cost::NZ;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for segments in [1, 2, 3] {
            for diagonal_blocks in [false, true] {
                let (stages, h) = (7, 0.1);
                let mut ws = Workspace::new(stages, segments, h);
                let n = ws.dim();
                for q in 0..stages {
                    let k = ws.sens.segment(q);
                    let mut st = StageModel::default();
                    for r in 0..NZ {
                        st.grad[r] = rng.random_range(-1.0..1.0);
                        for c in 0..=r {
                            let same_axis = r == W || c == W || r % 3 == c % 3;
                            let v = if diagonal_blocks && !same_axis { 0.0 } else { rng.random_range(-1.0..1.0) };
                            st.hess[(r, c)] = v;
                            st.hess[(c, r)] = v;
                        }
                    }
                    ws.grad.fill(0.0);
                    ws.hess.fill(0.0);
                    map_stage(&mut ws, &st, q, k, Need::Hessian);
                    let mut j = DMatrix::<f64>::zeros(NZ, n);
                    for l in 0..=k {
                        let c = ws.sens.coef(q, l);
                        for ax in 0..3 {
                            for (u, off) in [P, V, A].into_iter().enumerate() {
                                j[(off + ax, 3 * l + ax)] = c[u];
                            }
                        }
                    }
                    j[(W, n - 1)] = 1.0;
                    let hz = DMatrix::from_fn(NZ, NZ, |r, c| st.hess[(r, c)]);
                    let gz = DVector::from_fn(NZ, |r, _| st.grad[r]);
                    let want_h = (j.transpose() * hz * &j) * h;
                    let want_g = (j.transpose() * gz) * h;
                    assert!((&ws.hess - &want_h).amax() <= 1e-12, "M={segments} q={q}: {} vs {want_h}", ws.hess);
                    assert!((&ws.grad - &want_g).amax() <= 1e-12, "M={segments} q={q}");
                }
            }
        }
    }
}
