//! The double-integrator safety barrier of Wang, Ames, Egerstedt ("Safety barrier
//! certificates for collisions-free multirobot systems", T-RO 2017, Section IV).
//!
//! For a pair at relative position Δp = p_i − p_j, d = ‖Δp‖, n = Δp/d, relative velocity Δv,
//! safety distance D_s and braking accelerations α_i, α_j (A = α_i + α_j):
//!
//!   h = √(2A(d − D_s)) + nᵀΔv,
//!
//! h ≥ 0 iff the pair, braking at A along n, stops before d = D_s. The certificate is
//! ḣ ≥ −γh³, and ḣ is affine in the relative acceleration Δu:
//!
//!   ḣ = A·nᵀΔv/√(2A(d − D_s)) + (‖Δv‖² − (nᵀΔv)²)/d + nᵀΔu,
//!
//! so the certificate is the linear constraint −nᵀΔu ≤ b with
//! b = γh³ + A·nᵀΔv/√(2A(d − D_s)) + (‖Δv‖² − (nᵀΔv)²)/d (the paper's eq. multiplied by 1/d).
//! Each UAV of a pair takes its share α_i/A of b (the paper's distributed form). An obstacle
//! does not brake: A = α_i and the UAV takes all of b. The same formulas hold in the plane
//! (cylinders: horizontal Δp and Δv) and in space (UAVs).

use crate::geometry::Vec3;

/// One pair's barrier data at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pair {
    /// Δp = p_i − p_j (horizontal for an obstacle).
    pub dp: Vec3,
    /// Δv = v_i − v_j.
    pub dv: Vec3,
    /// D_s, m.
    pub ds: f64,
    /// A = α_i + α_j (α_i for an obstacle), m/s².
    pub a: f64,
}

/// Smallest value of 2A(d − D_s) under the square root: at or inside D_s the barrier is
/// evaluated at this floor (finite, strongly negative derivative terms) instead of NaN.
const FLOOR: f64 = 1e-12;

impl Pair {
    fn parts(&self) -> (f64, Vec3, f64) {
        let d = self.dp.norm().max(1e-12);
        let n = self.dp / d;
        let root = (2.0 * self.a * (d - self.ds)).max(FLOOR).sqrt();
        (d, n, root)
    }

    /// h(Δp, Δv).
    pub fn h(&self) -> f64 {
        let (_, n, root) = self.parts();
        root + n.dot(&self.dv)
    }

    /// The part of ḣ that does not depend on Δu (ḣ = drift + nᵀΔu), and n.
    pub fn drift(&self) -> (f64, Vec3) {
        let (d, n, root) = self.parts();
        let nv = n.dot(&self.dv);
        (self.a * nv / root + (self.dv.norm_squared() - nv * nv) / d, n)
    }

    /// The certificate as −nᵀΔu ≤ b: (n, b) for class-K gain γ (ḣ ≥ −γh³).
    pub fn constraint(&self, gamma: f64) -> (Vec3, f64) {
        let (drift, n) = self.drift();
        let h = self.h();
        (n, gamma * h * h * h + drift)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ḣ from [`Pair::drift`] + nᵀΔu against a central difference of h along the exact motion
    /// of the pair under constant relative acceleration Δu.
    #[test]
    fn the_barrier_derivative_matches_finite_differences() {
        let cases = [
            (Vec3::new(1.0, 0.3, 0.1), Vec3::new(-0.4, 0.1, 0.0), Vec3::new(0.2, -0.3, 0.05)),
            (Vec3::new(-0.5, 0.9, 0.0), Vec3::new(0.3, -0.6, 0.0), Vec3::new(-0.5, 0.5, 0.0)),
            (Vec3::new(0.2, -0.45, 0.3), Vec3::new(0.05, 0.2, -0.1), Vec3::zeros()),
        ];
        for (dp, dv, du) in cases {
            let at = |t: f64| Pair { dp: dp + dv * t + du * (0.5 * t * t), dv: dv + du * t, ds: 0.35, a: 0.6 }.h();
            let eps = 1e-5;
            let fd = (at(eps) - at(-eps)) / (2.0 * eps);
            let pair = Pair { dp, dv, ds: 0.35, a: 0.6 };
            let (drift, n) = pair.drift();
            let analytic = drift + n.dot(&du);
            assert!((fd - analytic).abs() < 1e-7 * (1.0 + analytic.abs()), "{dp:?}: fd {fd} vs {analytic}");
        }
    }

    #[test]
    fn h_is_the_stopping_margin() {
        // Closing at c along the line: h = 0 exactly when the braking distance c²/(2A) uses up
        // the clearance d − D_s.
        let (a, ds, c) = (0.6, 0.35, 0.5);
        let d = ds + c * c / (2.0 * a);
        let pair = Pair { dp: Vec3::new(d, 0.0, 0.0), dv: Vec3::new(-c, 0.0, 0.0), ds, a };
        assert!(pair.h().abs() < 1e-12, "{}", pair.h());
        // Receding pairs are safe whatever the distance beyond D_s.
        assert!(Pair { dv: Vec3::new(c, 0.0, 0.0), ..pair }.h() > 0.0);
        // Inside D_s the barrier stays finite.
        let inside = Pair { dp: Vec3::new(0.3, 0.0, 0.0), ..pair };
        assert!(inside.h().is_finite() && inside.constraint(1.0).1.is_finite());
    }
}
