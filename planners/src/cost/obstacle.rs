//! Obstacle-avoidance term J_obs = J_rep · J_vel (eq. 17–19, ERRATA formulas 3–5) for one
//! vertical cylinder with axis c (x, y), axis velocity c_v and safety radius r.
//!
//! With d the horizontal distance to the axis, n the horizontal unit vector from the axis to
//! the UAV and u = r − d the penetration:
//!   J_rep = D − D·ε / (u³ + ε)  for u > 0, 0 otherwise (zero and C² at the boundary,
//!           bounded by D);
//!   J_vel = 1 + λ·max(0, −(v − c_v)·n)  (approaching raises the penalty; the paper calls it
//!           the relative velocity, which for static obstacles is v).

use super::{Mat3, Need, StageModel, StageVars, P, V};
use crate::geometry::Vec3;
use crate::scenario::ObstaclePenalty;

/// J_rep(u) and its first two derivatives in u.
#[inline]
pub fn repulsion(u: f64, op: &ObstaclePenalty) -> (f64, f64, f64) {
    if u <= 0.0 {
        return (0.0, 0.0, 0.0);
    }
    let (d, eps) = (op.d, op.epsilon);
    let s = u * u * u + eps;
    let value = d - d * eps / s;
    let d1 = 3.0 * d * eps * u * u / (s * s);
    let d2 = 6.0 * d * eps * u * (eps - 2.0 * u * u * u) / (s * s * s);
    (value, d1, d2)
}

/// Adds J_obs for an obstacle whose axis is at `c` moving at `cv`, safety radius `r`.
///
/// Curvature model: J_vel·max(J_rep'', 0)·n nᵀ on p — the part of the Hessian that is PSD;
/// the curvature of d (concave) and of the velocity factor (bilinear) are left out.
/// [`Need::ExactHessian`] gives the whole Hessian instead ([`add_exact_hessian`]).
#[inline]
pub fn add(c: &[f64; 2], cv: &[f64; 2], r: f64, op: &ObstaclePenalty, z: &StageVars, need: Need, m: &mut StageModel) {
    let dx = z.p.x - c[0];
    let dy = z.p.y - c[1];
    let d2 = dx * dx + dy * dy;
    // Outside the safety radius (the common case) the term is identically zero.
    if d2 >= r * r {
        return;
    }
    let d = d2.sqrt();
    let u = r - d;
    let n = if d > 1e-12 { Vec3::new(dx / d, dy / d, 0.0) } else { Vec3::new(1.0, 0.0, 0.0) };
    let vrel = Vec3::new(z.v.x - cv[0], z.v.y - cv[1], 0.0);
    let approach = -vrel.dot(&n);
    let active = approach > 0.0;
    let jvel = 1.0 + if active { op.lambda * approach } else { 0.0 };
    let (jrep, jrep1, jrep2) = repulsion(u, op);
    m.value += jrep * jvel;
    if need >= Need::Gradient {
        // ∂u/∂p = −n.
        m.add_grad3(P, &n, -jvel * jrep1);
        if active && d > 1e-12 {
            // ∂approach/∂v = −n; ∂approach/∂p = −(I − n nᵀ)·vrel / d (horizontal).
            let tang = (vrel - n * n.dot(&vrel)) / d;
            m.add_grad3(P, &tang, -jrep * op.lambda);
            m.add_grad3(V, &n, -jrep * op.lambda);
        }
    }
    if need >= Need::ExactHessian {
        if d > 1e-12 {
            let lambda = if active { op.lambda } else { 0.0 };
            add_exact_hessian(&n, d, &vrel, jvel, lambda, (jrep, jrep1, jrep2), m);
        }
    } else if need >= Need::Hessian {
        m.add_outer3(P, &n, jvel * jrep2.max(0.0));
    }
}

/// Adds the exact Hessian of J_rep(u)·J_vel, with `lambda` = λ where the velocity factor is
/// active and 0 where it is not, `w` = v − c_v (horizontal) and `rep` = (J_rep, J_rep',
/// J_rep'') at u.
///
/// With P_h = diag(1, 1, 0), T = (P_h − n nᵀ)/d (= ∇_p n), φ = n·w (approach = −φ):
///   ∇u = (−n, 0),  ∇²u = (−T, 0),
///   ∇approach = (−T·w, −n),  ∇²_pp approach = −∇²φ = (w nᵀ + n wᵀ + φ·P_h − 3φ·n nᵀ)/d²,
///   ∇²_pv approach = −T,  ∇²_vv approach = 0,
/// and ∇²(J_rep·J_vel) = J_vel·(J_rep''·∇u∇uᵀ + J_rep'·∇²u)
///                      + λ·J_rep'·(∇u∇approachᵀ + ∇approach∇uᵀ) + λ·J_rep·∇²approach.
/// The velocity factor's kink at approach = 0 and J_rep's (C²) start at u = 0 take the
/// one-sided value.
fn add_exact_hessian(n: &Vec3, d: f64, w: &Vec3, jvel: f64, lambda: f64, rep: (f64, f64, f64), m: &mut StageModel) {
    let (jrep, jrep1, jrep2) = rep;
    let ph = Mat3::from_diagonal(&Vec3::new(1.0, 1.0, 0.0));
    let nn = n * n.transpose();
    let t = (ph - nn) / d;
    // p-p: J_vel·(J_rep''·n nᵀ − J_rep'·T).
    let mut pp = nn * (jvel * jrep2) - t * (jvel * jrep1);
    if lambda != 0.0 {
        let phi = n.dot(w);
        let tw = t * w;
        let nw = n * w.transpose();
        let hess_approach = (nw + nw.transpose() + ph * phi - nn * (3.0 * phi)) / (d * d);
        let ntw = n * tw.transpose();
        pp += (ntw + ntw.transpose()) * (lambda * jrep1) + hess_approach * (lambda * jrep);
        // p-v: λ·J_rep'·n nᵀ − λ·J_rep·T (both symmetric).
        let pv = nn * (lambda * jrep1) - t * (lambda * jrep);
        m.add_block3(P, V, &pv, 1.0);
    }
    m.add_block3(P, P, &pp, 1.0);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cost::{fd, StageModel};

    fn op() -> ObstaclePenalty {
        ObstaclePenalty { epsilon: 0.01, d: 100.0, lambda: 0.5 }
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let c = [0.27, 1.53];
        for (p, v, cv) in [
            (Vec3::new(0.6, 1.7, 1.0), Vec3::new(-0.3, 0.1, 0.0), [0.0, 0.0]),
            (Vec3::new(0.5, 1.2, 1.0), Vec3::new(0.2, 0.3, 0.0), [0.0, 0.0]),
            (Vec3::new(0.1, 1.9, 0.9), Vec3::new(0.1, -0.2, 0.05), [0.5, 0.0]),
        ] {
            let z = StageVars { p, v, a: Vec3::zeros(), omega: 0.1 };
            fd::check(|z, n, m| add(&c, &cv, 0.5, &op(), z, n, m), &z, 1e-6);
        }
    }

    #[test]
    fn exact_hessian_matches_finite_differences_of_the_gradient() {
        let c = [0.27, 1.53];
        // Approaching (velocity factor active) and receding, static and moving obstacles,
        // shallow and deep penetration.
        for (p, v, cv) in [
            (Vec3::new(0.6, 1.7, 1.0), Vec3::new(-0.3, 0.1, 0.0), [0.0, 0.0]),
            (Vec3::new(0.5, 1.2, 1.0), Vec3::new(0.2, 0.3, 0.0), [0.0, 0.0]),
            (Vec3::new(0.1, 1.9, 0.9), Vec3::new(0.1, -0.2, 0.05), [0.5, 0.0]),
            (Vec3::new(0.35, 1.45, 1.0), Vec3::new(0.3, 0.3, 0.1), [-0.1, 0.2]),
            (Vec3::new(0.0, 1.2, 1.0), Vec3::new(-0.2, -0.3, 0.0), [0.0, 0.0]),
        ] {
            let z = StageVars { p, v, a: Vec3::zeros(), omega: 0.1 };
            let term = |z: &StageVars, n, m: &mut StageModel| add(&c, &cv, 0.5, &op(), z, n, m);
            fd::check_hessian(term, &z, 1e-6);
            assert!(fd::hessian_error(term, &z, Need::Hessian) > 1e-3, "the model is not the Hessian at {p:?}");
        }
    }

    #[test]
    fn repulsion_is_zero_and_flat_at_the_boundary_and_bounded() {
        let (v, d1, d2) = repulsion(0.0, &op());
        assert_eq!((v, d1, d2), (0.0, 0.0, 0.0));
        let (v, d1, _) = repulsion(1e-4, &op());
        assert!(v < 1e-6 && d1 < 1e-3);
        let (v, _, _) = repulsion(10.0, &op());
        assert!(v < 100.0 && v > 99.99);
        let h = 1e-6;
        for u in [0.05, 0.15, 0.3] {
            let (_, d1, d2) = repulsion(u, &op());
            let fd1 = (repulsion(u + h, &op()).0 - repulsion(u - h, &op()).0) / (2.0 * h);
            let fd2 = (repulsion(u + h, &op()).1 - repulsion(u - h, &op()).1) / (2.0 * h);
            assert!((d1 - fd1).abs() / d1.abs() < 1e-6);
            assert!((d2 - fd2).abs() / d2.abs().max(1e-9) < 1e-5);
        }
    }
}
