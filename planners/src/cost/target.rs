//! Target-reaching part of the stage cost (eq. 12): β1·‖η_e‖² with η_e = (p − p_tgt, v − v_tgt).

use super::{Need, StageModel, StageVars, P, V};
use crate::geometry::Vec3;

/// The unweighted ‖η_e‖² = ‖p − p_tgt‖² + ‖v − v_tgt‖².
#[inline]
pub fn target_error_sq(p: &Vec3, v: &Vec3, p_tgt: &Vec3, v_tgt: &Vec3) -> f64 {
    (p - p_tgt).norm_squared() + (v - v_tgt).norm_squared()
}

/// Adds β1·‖η_e‖² (exactly quadratic: the curvature model is the exact Hessian, for
/// [`Need::ExactHessian`] too).
#[inline]
pub fn add(beta1: f64, p_tgt: &Vec3, v_tgt: &Vec3, z: &StageVars, need: Need, m: &mut StageModel) {
    let ep = z.p - p_tgt;
    let ev = z.v - v_tgt;
    m.value += beta1 * (ep.norm_squared() + ev.norm_squared());
    if need >= Need::Gradient {
        m.add_grad3(P, &ep, 2.0 * beta1);
        m.add_grad3(V, &ev, 2.0 * beta1);
    }
    if need >= Need::Hessian {
        m.add_diag3(P, 2.0 * beta1);
        m.add_diag3(V, 2.0 * beta1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cost::fd;

    #[test]
    fn gradient_matches_finite_differences() {
        let pt = Vec3::new(0.3, -1.0, 1.2);
        let vt = Vec3::new(0.1, 0.0, -0.2);
        let z = StageVars { p: Vec3::new(1.0, 2.0, 0.5), v: Vec3::new(-0.3, 0.2, 0.1), a: Vec3::zeros(), omega: 0.3 };
        fd::check(|z, n, m| add(0.3, &pt, &vt, z, n, m), &z, 1e-6);
    }

    #[test]
    fn curvature_is_the_exact_hessian() {
        let pt = Vec3::new(0.3, -1.0, 1.2);
        let vt = Vec3::new(0.1, 0.0, -0.2);
        let z = StageVars { p: Vec3::new(1.0, 2.0, 0.5), v: Vec3::new(-0.3, 0.2, 0.1), a: Vec3::zeros(), omega: 0.3 };
        fd::check_hessian(|z, n, m| add(0.3, &pt, &vt, z, n, m), &z, 1e-6);
        assert!(fd::hessian_error(|z, n, m| add(0.3, &pt, &vt, z, n, m), &z, Need::Hessian) <= 1e-6);
    }
}
