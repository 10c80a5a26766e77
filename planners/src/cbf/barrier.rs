//! The double-integrator safety barrier of Wang, Ames, Egerstedt ("Safety barrier
//! certificates for collisions-free multirobot systems", T-RO 2017, Section IV).
//!
//! For a pair at relative position Δp = p_i − p_j, d = ‖Δp‖, n = Δp/d, relative velocity Δv,
//! safety distance D_s and braking accelerations α_i along n and α_j along −n
//! (A = α_i + α_j, [`capability`](super::capability)):
//!
//!   h = √(2A(d − D_s)) + nᵀΔv,
//!
//! h ≥ 0 iff the pair, braking at A along n, stops before d = D_s. The certificate is
//! ḣ ≥ −γh³, and ḣ is affine in the relative acceleration Δu:
//!
//!   ḣ = A·nᵀΔv/√(2A(d − D_s)) + (d − D_s)·Ȧ/√(2A(d − D_s)) + (‖Δv‖² − (nᵀΔv)²)/d + nᵀΔu,
//!
//! where Ȧ = ∇A·ṅ, ṅ = (Δv − n·nᵀΔv)/d, is zero for a constant A and whenever A does not vary
//! along the pair's turn (a planar pair in a box symmetric in the plane). So the certificate is
//! the linear constraint −nᵀΔu ≤ b with b = γh³ + the Δu-free terms (the paper's eq.
//! multiplied by 1/d). Each UAV of a pair takes its share α_i/A of b (the paper's distributed
//! form; both compute the same A, so the shares add up to b). An obstacle does not brake:
//! A = α_i and the UAV takes all of b. The same formulas hold in the plane (cylinders:
//! horizontal Δp and Δv) and in space (UAVs).

use super::capability::Capability;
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
    /// A = α_i + α_j (α_i for an obstacle) along the current n, m/s².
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

    /// The part of ḣ that does not depend on Δu (ḣ = drift + nᵀΔu), and n; `grad_a` = ∇A with
    /// respect to n (zero for a constant A).
    pub fn drift(&self, grad_a: &Vec3) -> (f64, Vec3) {
        let (d, n, root) = self.parts();
        let nv = n.dot(&self.dv);
        let clearance = d - self.ds;
        // At the floor the root no longer varies with A.
        let a_rate = if 2.0 * self.a * clearance > FLOOR {
            let n_dot = (self.dv - n * nv) / d;
            clearance * grad_a.dot(&n_dot) / root
        } else {
            0.0
        };
        (self.a * nv / root + a_rate + (self.dv.norm_squared() - nv * nv) / d, n)
    }

    /// The certificate as −nᵀΔu ≤ b: (n, b) for class-K gain γ (ḣ ≥ −γh³).
    pub fn constraint(&self, gamma: f64, grad_a: &Vec3) -> (Vec3, f64) {
        let (drift, n) = self.drift(grad_a);
        let h = self.h();
        (n, gamma * h * h * h + drift)
    }
}

/// UAV i's certificate against a neighbour or an obstacle, with A from the braking
/// capabilities along the pair's line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Certificate {
    pub pair: Pair,
    /// ∇A with respect to n.
    pub grad_a: Vec3,
    /// UAV i's share α_i/A of b.
    pub share: f64,
}

impl Certificate {
    /// UAV i braking with `own` along n = Δp/d against j braking with `other` along −n; `None`
    /// for an obstacle, which does not brake.
    pub fn new(dp: Vec3, dv: Vec3, ds: f64, own: &Capability, other: Option<&Capability>) -> Self {
        let n = dp / dp.norm().max(1e-12);
        let (a_i, g_i) = own.along(&n);
        // ∂/∂n of α_j(−n) is −(∇α_j)(−n).
        let (a_j, g_j) = other.map_or((0.0, Vec3::zeros()), |c| c.along(&-n));
        let a = a_i + a_j;
        Self { pair: Pair { dp, dv, ds, a }, grad_a: g_i - g_j, share: a_i / a }
    }

    /// UAV i's row −nᵀu ≤ share·b: (n, share·b).
    pub fn row(&self, gamma: f64) -> (Vec3, f64) {
        let (n, b) = self.pair.constraint(gamma, &self.grad_a);
        (n, self.share * b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ḣ from [`Pair::drift`] + nᵀΔu against a central difference of h along the exact motion
    /// of the pair under constant relative acceleration Δu, A re-evaluated along n(t): constant,
    /// a pair in an asymmetric box and a UAV against an obstacle (where A varies with n).
    #[test]
    fn the_barrier_derivative_matches_finite_differences() {
        let cases = [
            (Vec3::new(1.0, 0.3, 0.1), Vec3::new(-0.4, 0.1, 0.0), Vec3::new(0.2, -0.3, 0.05)),
            (Vec3::new(-0.5, 0.9, 0.0), Vec3::new(0.3, -0.6, 0.0), Vec3::new(-0.5, 0.5, 0.0)),
            (Vec3::new(0.2, -0.45, 0.3), Vec3::new(0.05, 0.2, -0.1), Vec3::zeros()),
            (Vec3::new(0.4, 0.1, -0.6), Vec3::new(-0.3, 0.25, 0.2), Vec3::new(0.1, 0.0, -0.1)),
        ];
        let boxed = Capability::Box { a_min: Vec3::new(-0.3, -0.7, -0.1), a_max: Vec3::new(0.6, 0.2, 0.4) };
        let constant = Capability::Constant(0.3);
        let braking: [(&Capability, Option<&Capability>); 3] = [(&constant, Some(&constant)), (&boxed, Some(&boxed)), (&boxed, None)];
        for (dp, dv, du) in cases {
            for (own, other) in braking {
                let at = |t: f64| Certificate::new(dp + dv * t + du * (0.5 * t * t), dv + du * t, 0.35, own, other).pair.h();
                let eps = 1e-5;
                let fd = (at(eps) - at(-eps)) / (2.0 * eps);
                let c = Certificate::new(dp, dv, 0.35, own, other);
                let (drift, n) = c.pair.drift(&c.grad_a);
                let analytic = drift + n.dot(&du);
                assert!((fd - analytic).abs() < 1e-7 * (1.0 + analytic.abs()), "{dp:?} {own:?}: fd {fd} vs {analytic}");
            }
        }
    }

    #[test]
    fn the_shares_of_a_pair_add_up_to_its_certificate() {
        let boxed = Capability::Box { a_min: Vec3::new(-0.3, -0.7, -0.1), a_max: Vec3::new(0.6, 0.2, 0.4) };
        let (dp, dv) = (Vec3::new(0.4, 0.1, -0.6), Vec3::new(-0.3, 0.25, 0.2));
        let (ci, cj) = (Certificate::new(dp, dv, 0.35, &boxed, Some(&boxed)), Certificate::new(-dp, -dv, 0.35, &boxed, Some(&boxed)));
        assert!((ci.pair.a - cj.pair.a).abs() < 1e-15);
        let (_, b) = ci.pair.constraint(1.0, &ci.grad_a);
        let (bi, bj) = (ci.row(1.0).1, cj.row(1.0).1);
        assert!((bi + bj - b).abs() < 1e-12 * b.abs().max(1.0), "{bi} + {bj} vs {b}");
        assert!(ci.share != 0.5, "the box is asymmetric along this line");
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
        assert!(inside.h().is_finite() && inside.constraint(1.0, &Vec3::x()).1.is_finite());
    }
}
