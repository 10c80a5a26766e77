//! Inter-UAV collision penalty J_col (eq. 20–21, ERRATA formula 2):
//! E(g_ij, ω) with g_ij = ξ_pr − ‖p_i − p_j‖ (3-D distance) for one neighbour j.

use super::{Need, StageModel, StageVars, P, W};
use crate::geometry::Vec3;
use crate::scenario::Penalty;

/// Adds J_col for a neighbour at `p_j` (fixed). The curvature model is Gauss-Newton:
/// E_gg·∇g∇gᵀ, dropping E_g·∇²g (g is concave in p, so dropping it keeps the model PSD).
/// [`Need::ExactHessian`] adds that part, E_g·∇²g = −(E_g/‖r‖)·(I − n nᵀ) with r = p − p_j,
/// n = r/‖r‖ (negative semi-definite: the exact Hessian may be indefinite). The (p, ω) and
/// (ω, ω) entries are exact in both modes (E's exact partials, ∇²_pω g = 0).
#[inline]
pub fn add(xi_pr: f64, p_j: &Vec3, pen: &Penalty, z: &StageVars, need: Need, m: &mut StageModel) {
    let rel = z.p - p_j;
    let dist = rel.norm();
    let e = m.relaxed(xi_pr - dist, z.omega, pen);
    if e.value == 0.0 {
        return;
    }
    m.value += e.value;
    if need >= Need::Gradient {
        // ∇_p g = −rel/‖rel‖; on top of the neighbour any direction is a subgradient.
        let grad_g = if dist > 1e-12 { -rel / dist } else { Vec3::new(-1.0, 0.0, 0.0) };
        m.add_grad3(P, &grad_g, e.dg);
        m.grad[W] += e.domega;
        if need >= Need::Hessian {
            m.add_outer3(P, &grad_g, e.dgg);
            m.add_cross_omega3(P, &grad_g, e.dgw);
            m.hess[(W, W)] += e.dww;
            if need >= Need::ExactHessian && dist > 1e-12 {
                // ∇²g = −(I − grad_g·grad_gᵀ)/‖r‖ (|grad_g| = 1, the sign of n is immaterial).
                m.add_diag3(P, -e.dg / dist);
                m.add_outer3(P, &grad_g, e.dg / dist);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cost::fd;

    #[test]
    fn gradient_matches_finite_differences() {
        let pen = Penalty { alpha: 1.5, gamma: 3.0, w: 0.3, beta: 3.0, delta: 1e8, omega_min: 1e-6, omega_max: 1.0 };
        let pj = Vec3::new(0.2, 0.1, 1.0);
        let z = StageVars { p: Vec3::new(0.0, 0.0, 1.05), v: Vec3::zeros(), a: Vec3::zeros(), omega: 0.05 };
        fd::check(|z, n, m| add(0.35, &pj, &pen, z, n, m), &z, 1e-6);
    }

    #[test]
    fn exact_hessian_matches_finite_differences_of_the_gradient() {
        let pen = Penalty { alpha: 1.5, gamma: 3.0, w: 0.3, beta: 3.0, delta: 1e8, omega_min: 1e-6, omega_max: 1.0 };
        let pj = Vec3::new(0.2, 0.1, 1.0);
        for (p, omega) in [(Vec3::new(0.0, 0.0, 1.05), 0.05), (Vec3::new(0.1, 0.3, 0.9), 0.2), (Vec3::new(0.25, 0.05, 1.1), 1e-3)] {
            let z = StageVars { p, v: Vec3::zeros(), a: Vec3::zeros(), omega };
            let term = |z: &StageVars, n, m: &mut StageModel| add(0.35, &pj, &pen, z, n, m);
            assert!(z.p.metric_distance(&pj) < 0.35 - pen.w * omega.powf(pen.gamma), "the term is active");
            fd::check_hessian(term, &z, 1e-6);
            // The points exercise the dropped part: the Gauss-Newton model is not the Hessian.
            assert!(fd::hessian_error(term, &z, Need::Hessian) > 1e-3);
        }
    }
}
