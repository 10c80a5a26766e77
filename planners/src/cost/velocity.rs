//! Velocity penalty J_v (eq. 16, ERRATA formula 2): for each axis m,
//! E(v_m − v_max,m, ω) + E(v_min,m − v_m, ω) with the relaxed term E of [`super::relaxed`].

use super::{Need, StageModel, StageVars, V, W};
use crate::geometry::Vec3;
use crate::scenario::Penalty;

/// Adds J_v. Each constraint is linear in v, so the curvature model is the exact Hessian (E's
/// exact partials in g and ω), for [`Need::ExactHessian`] too.
#[inline]
pub fn add(v_min: &Vec3, v_max: &Vec3, pen: &Penalty, z: &StageVars, need: Need, m: &mut StageModel) {
    for k in 0..3 {
        for (g, dg) in [(z.v[k] - v_max[k], 1.0), (v_min[k] - z.v[k], -1.0)] {
            let e = m.relaxed(g, z.omega, pen);
            if e.value == 0.0 {
                continue;
            }
            m.value += e.value;
            if need >= Need::Gradient {
                m.grad[V + k] += e.dg * dg;
                m.grad[W] += e.domega;
            }
            if need >= Need::Hessian {
                m.hess[(V + k, V + k)] += e.dgg;
                m.hess[(V + k, W)] += e.dgw * dg;
                m.hess[(W, V + k)] += e.dgw * dg;
                m.hess[(W, W)] += e.dww;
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
        let lo = Vec3::repeat(-0.4);
        let hi = Vec3::repeat(0.4);
        // x above its bound, y below, z inside.
        let z = StageVars { p: Vec3::zeros(), v: Vec3::new(0.45, -0.47, 0.1), a: Vec3::zeros(), omega: 0.2 };
        fd::check(|z, n, m| add(&lo, &hi, &pen, z, n, m), &z, 1e-6);
        let z = StageVars { omega: 1e-3, ..z };
        fd::check(|z, n, m| add(&lo, &hi, &pen, z, n, m), &z, 1e-6);
    }

    #[test]
    fn curvature_is_the_exact_hessian() {
        let pen = Penalty { alpha: 1.5, gamma: 3.0, w: 0.3, beta: 3.0, delta: 1e8, omega_min: 1e-6, omega_max: 1.0 };
        let lo = Vec3::repeat(-0.4);
        let hi = Vec3::repeat(0.4);
        for (v, omega) in [(Vec3::new(0.45, -0.47, 0.1), 0.2), (Vec3::new(0.45, -0.47, 0.41), 1e-3)] {
            let z = StageVars { p: Vec3::zeros(), v, a: Vec3::zeros(), omega };
            let mut m = StageModel::default();
            add(&lo, &hi, &pen, &z, Need::Value, &mut m);
            assert!(m.value > 0.0, "the term is active");
            fd::check_hessian(|z, n, m| add(&lo, &hi, &pen, z, n, m), &z, 1e-6);
            assert!(fd::hessian_error(|z, n, m| add(&lo, &hi, &pen, z, n, m), &z, Need::Hessian) <= 1e-6);
        }
    }
}
