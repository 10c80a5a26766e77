//! Control part of the stage cost (eq. 12): β3·‖a‖².

use super::{Need, StageModel, StageVars, A};

/// Adds β3·‖a‖² (exactly quadratic: the curvature model is the exact Hessian, for
/// [`Need::ExactHessian`] too).
#[inline]
pub fn add(beta3: f64, z: &StageVars, need: Need, m: &mut StageModel) {
    m.value += beta3 * z.a.norm_squared();
    if need >= Need::Gradient {
        m.add_grad3(A, &z.a, 2.0 * beta3);
    }
    if need >= Need::Hessian {
        m.add_diag3(A, 2.0 * beta3);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{cost::fd, Vec3};

    #[test]
    fn gradient_matches_finite_differences() {
        let z = StageVars { p: Vec3::zeros(), v: Vec3::zeros(), a: Vec3::new(0.4, -0.2, 0.05), omega: 0.1 };
        fd::check(|z, n, m| add(0.01, z, n, m), &z, 1e-6);
    }

    #[test]
    fn curvature_is_the_exact_hessian() {
        let z = StageVars { p: Vec3::zeros(), v: Vec3::zeros(), a: Vec3::new(0.4, -0.2, 0.05), omega: 0.1 };
        fd::check_hessian(|z, n, m| add(0.01, z, n, m), &z, 1e-6);
        assert!(fd::hessian_error(|z, n, m| add(0.01, z, n, m), &z, Need::Hessian) <= 1e-6);
    }
}
