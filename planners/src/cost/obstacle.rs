//! Obstacle-avoidance term J_obs = J_rep · J_vel (eq. 17–19, ERRATA formulas 3–5) for one
//! vertical cylinder with axis c (x, y), axis velocity c_v and safety radius r.
//!
//! With d the horizontal distance to the axis, n the horizontal unit vector from the axis to
//! the UAV and u = r − d the penetration:
//!   J_rep = D − D·ε / (u³ + ε)  for u > 0, 0 otherwise (zero and C² at the boundary,
//!           bounded by D);
//!   J_vel = 1 + λ·max(0, −(v − c_v)·n)  (approaching raises the penalty; the paper calls it
//!           the relative velocity, which for static obstacles is v).

use super::{Need, StageModel, StageVars, P, V};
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
    if need >= Need::Hessian {
        m.add_outer3(P, &n, jvel * jrep2.max(0.0));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cost::fd;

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
