//! The δ·ω^β term of the NLP objective (eq. 22–23): it drives ω, and with it the penalty
//! relaxation ω^γ·W, towards zero while the penalty weight ω^(−α) grows.

use crate::scenario::Penalty;

/// δ·ω^β and its first and second derivatives in ω.
#[inline]
pub fn omega_cost(pen: &Penalty, omega: f64) -> (f64, f64, f64) {
    let (d, b) = (pen.delta, pen.beta);
    let w2 = omega.powf(b - 2.0);
    (d * w2 * omega * omega, d * b * w2 * omega, d * b * (b - 1.0) * w2)
}

/// Adds δ·ω^β to an objective whose variable `iw` is ω: returns the value, and with `need`
/// adds its derivatives to `grad[iw]` and `hess[(iw, iw)]`. Shared by the per-UAV and the
/// joint NLPs.
pub fn add_omega_cost(
    pen: &Penalty,
    omega: f64,
    iw: usize,
    need: super::Need,
    grad: &mut nalgebra::DVector<f64>,
    hess: &mut nalgebra::DMatrix<f64>,
) -> f64 {
    let (value, d1, d2) = omega_cost(pen, omega);
    if need >= super::Need::Gradient {
        grad[iw] += d1;
    }
    if need >= super::Need::Hessian {
        hess[(iw, iw)] += d2;
    }
    value
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_match_finite_differences() {
        let pen = Penalty { alpha: 1.5, gamma: 3.0, w: 0.3, beta: 3.0, delta: 1e8, omega_min: 1e-6, omega_max: 1.0 };
        for w in [1e-4, 0.01, 0.5] {
            let (v, d1, d2) = omega_cost(&pen, w);
            assert!((v - 1e8 * w * w * w).abs() <= 1e-9 * v);
            let e = 1e-6 * w;
            let fd1 = (omega_cost(&pen, w + e).0 - omega_cost(&pen, w - e).0) / (2.0 * e);
            let fd2 = (omega_cost(&pen, w + e).1 - omega_cost(&pen, w - e).1) / (2.0 * e);
            assert!((d1 - fd1).abs() <= 1e-6 * d1.abs() && (d2 - fd2).abs() <= 1e-6 * d2.abs());
        }
    }
}
