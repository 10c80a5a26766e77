//! The callbacks of [`StageNlp`] against central finite differences at random points:
//! gradient of f from f, Jacobian of g from g, Hessian of the Lagrangian from its gradient.

use super::problem::{Neighbour, StageNlp, StageProblem};
use crate::geometry::Vec3;
use crate::ipopt::Nlp;
use crate::obstacle::ObstacleSnapshot;
use crate::scenario::{Bounds, Weights};
use rand::{Rng, SeedableRng};

fn random_problem(rng: &mut impl Rng) -> StageNlp {
    let n = 8;
    let p0 = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), 1.0);
    let neighbour = |rng: &mut dyn rand::RngCore, theta| Neighbour {
        positions: (0..=n).map(|q| p0 + Vec3::new(0.3 + 0.01 * q as f64, rng.random_range(-0.3..0.3), 0.1)).collect(),
        theta,
    };
    StageNlp::new(StageProblem {
        stages: n,
        h: 0.04,
        p0,
        v0: Vec3::new(rng.random_range(-0.4..0.4), rng.random_range(-0.4..0.4), rng.random_range(-0.1..0.1)),
        p_tgt: Vec3::new(0.04, 2.42, 1.0),
        v_tgt: Vec3::zeros(),
        weights: Weights { beta1: 0.3, beta2: 0.7, beta3: 0.01 },
        bounds: Bounds {
            v_min: Vec3::repeat(-0.4),
            v_max: Vec3::repeat(0.4),
            a_min: Vec3::new(-0.5, -0.5, -0.1),
            a_max: Vec3::new(0.5, 0.5, 0.1),
        },
        xi_pr: 0.35,
        neighbours: vec![neighbour(rng, Some(Vec3::new(-0.8, 0.42, 0.0))), neighbour(rng, None)],
        obstacles: vec![
            ObstacleSnapshot { center: [p0.x + 0.2, p0.y + 0.4], velocity: [0.0, 0.0], radius: 0.5 },
            ObstacleSnapshot { center: [p0.x - 0.5, p0.y], velocity: [0.5, -0.2], radius: 0.15 },
        ],
    })
}

fn random_x(rng: &mut impl Rng, n: usize) -> Vec<f64> {
    (0..3 * n).map(|k| if k % 3 == 2 { rng.random_range(-0.1..0.1) } else { rng.random_range(-0.5..0.5) }).collect()
}

/// Relative error of `a` against `b`, scaled by the largest magnitude of the set.
fn assert_close(what: &str, a: f64, b: f64, scale: f64) {
    let err = (a - b).abs() / scale.max(1e-12);
    assert!(err <= 1e-6, "{what}: analytic {a} vs finite difference {b} (rel err {err:.2e})");
}

const E: f64 = 1e-6;

#[test]
fn gradient_matches_finite_differences() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    for _ in 0..5 {
        let mut nlp = random_problem(&mut rng);
        let x = random_x(&mut rng, 8);
        let mut g = vec![0.0; x.len()];
        assert!(nlp.gradient(&x, &mut g));
        let scale = g.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for k in 0..x.len() {
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[k] += E;
            xm[k] -= E;
            let fd = (nlp.objective(&xp).unwrap() - nlp.objective(&xm).unwrap()) / (2.0 * E);
            assert_close(&format!("df/dx[{k}]"), g[k], fd, scale);
        }
    }
}

/// Dense Jacobian from the sparse callbacks.
fn dense_jacobian(nlp: &mut StageNlp, x: &[f64]) -> Vec<Vec<f64>> {
    let s = nlp.jacobian_structure();
    let mut vals = vec![0.0; s.len()];
    assert!(nlp.jacobian_values(x, &mut vals));
    let mut j = vec![vec![0.0; x.len()]; nlp.num_constraints()];
    for (&(r, c), v) in s.iter().zip(vals) {
        j[r][c] += v;
    }
    j
}

#[test]
fn jacobian_matches_finite_differences() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
    for _ in 0..5 {
        let mut nlp = random_problem(&mut rng);
        let x = random_x(&mut rng, 8);
        let m = nlp.num_constraints();
        let jac = dense_jacobian(&mut nlp, &x);
        let scale = jac.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
        let (mut gp, mut gm) = (vec![0.0; m], vec![0.0; m]);
        for k in 0..x.len() {
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[k] += E;
            xm[k] -= E;
            assert!(nlp.constraints(&xp, &mut gp) && nlp.constraints(&xm, &mut gm));
            for r in 0..m {
                assert_close(&format!("dg[{r}]/dx[{k}]"), jac[r][k], (gp[r] - gm[r]) / (2.0 * E), scale);
            }
        }
    }
}

#[test]
fn lagrangian_hessian_matches_finite_differences() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(13);
    for _ in 0..5 {
        let mut nlp = random_problem(&mut rng);
        let x = random_x(&mut rng, 8);
        let (n, m) = (x.len(), nlp.num_constraints());
        let sigma = rng.random_range(0.5..2.0);
        let lambda: Vec<f64> = (0..m).map(|_| rng.random_range(-3.0..3.0)).collect();
        let s = nlp.hessian_structure().unwrap();
        let mut vals = vec![0.0; s.len()];
        assert!(nlp.hessian_values(&x, sigma, &lambda, &mut vals));
        let mut hess = vec![vec![0.0; n]; n];
        for (&(r, c), v) in s.iter().zip(vals) {
            assert!(c <= r, "structure must be the lower triangle");
            hess[r][c] += v;
            if r != c {
                hess[c][r] += v;
            }
        }
        // ∇L = σ∇f + Jᵀλ, differentiated numerically.
        let grad_l = |nlp: &mut StageNlp, x: &[f64]| -> Vec<f64> {
            let mut g = vec![0.0; n];
            assert!(nlp.gradient(x, &mut g));
            let j = dense_jacobian(nlp, x);
            (0..n).map(|c| sigma * g[c] + (0..m).map(|r| j[r][c] * lambda[r]).sum::<f64>()).collect()
        };
        let scale = hess.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
        for k in 0..n {
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[k] += E;
            xm[k] -= E;
            let (gp, gm) = (grad_l(&mut nlp, &xp), grad_l(&mut nlp, &xm));
            for r in 0..n {
                assert_close(&format!("H[{r},{k}]"), hess[r][k], (gp[r] - gm[r]) / (2.0 * E), scale);
            }
        }
    }
}
