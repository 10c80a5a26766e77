//! Formation part of the stage cost (eq. 12): β2·‖p_i − p_j − θ_ij‖² for one neighbour j.
//!
//! The term depends on the relative position p_i − p_j only; [`add`] treats p_j as fixed (the
//! distributed problem, where it is the neighbour's broadcast), and a joint planner adds the
//! opposite gradient to p_j.

use super::{Need, StageModel, StageVars, P};
use crate::geometry::Vec3;

/// The unweighted formation error ‖p_i − p_j − θ_ij‖².
#[inline]
pub fn formation_error_sq(p_i: &Vec3, p_j: &Vec3, theta_ij: &Vec3) -> f64 {
    (p_i - p_j - theta_ij).norm_squared()
}

/// Adds β2·‖p − p_j − θ_ij‖² with p_j fixed (exactly quadratic: the curvature model is the
/// exact Hessian, for [`Need::ExactHessian`] too).
#[inline]
pub fn add(beta2: f64, p_j: &Vec3, theta_ij: &Vec3, z: &StageVars, need: Need, m: &mut StageModel) {
    let e = z.p - p_j - theta_ij;
    m.value += beta2 * e.norm_squared();
    if need >= Need::Gradient {
        m.add_grad3(P, &e, 2.0 * beta2);
    }
    if need >= Need::Hessian {
        m.add_diag3(P, 2.0 * beta2);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cost::fd;

    #[test]
    fn gradient_matches_finite_differences() {
        let pj = Vec3::new(0.84, -3.0, 1.0);
        let th = Vec3::new(-0.8, 0.42, 0.0);
        let z = StageVars { p: Vec3::new(0.1, -2.5, 1.1), v: Vec3::zeros(), a: Vec3::zeros(), omega: 0.5 };
        fd::check(|z, n, m| add(0.7, &pj, &th, z, n, m), &z, 1e-6);
    }

    #[test]
    fn curvature_is_the_exact_hessian() {
        let pj = Vec3::new(0.84, -3.0, 1.0);
        let th = Vec3::new(-0.8, 0.42, 0.0);
        let z = StageVars { p: Vec3::new(0.1, -2.5, 1.1), v: Vec3::zeros(), a: Vec3::zeros(), omega: 0.5 };
        fd::check_hessian(|z, n, m| add(0.7, &pj, &th, z, n, m), &z, 1e-6);
        assert!(fd::hessian_error(|z, n, m| add(0.7, &pj, &th, z, n, m), &z, Need::Hessian) <= 1e-6);
    }
}
