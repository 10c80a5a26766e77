//! A UAV's braking acceleration along a direction, the α of the barrier (Wang, Ames & Egerstedt
//! leave it to the vehicle).
//!
//! In a per-axis acceleration box the exact capability along a unit n, the largest s with s·n in
//! the box, is min_k β_k/|n_k| (β_k = a_max_k for n_k ≥ 0, −a_min_k otherwise): piecewise, with
//! kinks where the minimising axis changes, and the barrier's ḣ needs its derivative. We use the
//! smooth lower bound
//!
//!   r(n) = (Σ_k (n_k/β_k)²)^(−1/2),
//!
//! the radial extent along n of the ellipsoid with semi-axes β_k (one per orthant), inscribed
//! in the box: r ≤ the exact capability (Σ_k (n_k/β_k)² ≥ max_k (n_k/β_k)²), r = β_k along an
//! axis, and r is C¹ (each term and its derivative vanish at n_k = 0 whichever β_k applies).
//! In the field's box (±0.5 horizontally, ±0.1 vertically) it is exactly 0.5 for every
//! horizontal n, where the ball inside the box would give 0.1.

use crate::geometry::Vec3;
use crate::scenario::Bounds;

/// A UAV's braking acceleration along a unit direction, m/s².
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Capability {
    /// The same α in every direction (the `alpha_m_s2` override).
    Constant(f64),
    /// r(n) within the acceleration box [a_min, a_max].
    Box { a_min: Vec3, a_max: Vec3 },
}

impl Capability {
    pub fn of_box(b: &Bounds) -> Self {
        Self::Box { a_min: b.a_min, a_max: b.a_max }
    }

    /// The capability along n and its gradient with respect to n (r is defined, and
    /// differentiated, on all of ℝ³∖{0}: r(λn) = r(n)/λ).
    pub fn along(&self, n: &Vec3) -> (f64, Vec3) {
        match self {
            Self::Constant(a) => (*a, Vec3::zeros()),
            Self::Box { a_min, a_max } => {
                let beta = Vec3::from_fn(|k, _| if n[k] >= 0.0 { a_max[k] } else { -a_min[k] });
                let s: f64 = (0..3).map(|k| (n[k] / beta[k]).powi(2)).sum();
                let r = s.powf(-0.5);
                // ∂r/∂n_k = −½ s^(−3/2) · 2 n_k/β_k².
                (r, Vec3::from_fn(|k, _| -r * r * r * n[k] / (beta[k] * beta[k])))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field_box() -> Capability {
        Capability::Box { a_min: Vec3::new(-0.5, -0.5, -0.1), a_max: Vec3::new(0.5, 0.5, 0.1) }
    }

    #[test]
    fn the_field_box_brakes_at_half_a_metre_per_second_squared_horizontally() {
        let c = field_box();
        for deg in [0.0, 17.0, 45.0, 130.0, 200.0, 315.0] {
            let t: f64 = f64::to_radians(deg);
            let (r, _) = c.along(&Vec3::new(t.cos(), t.sin(), 0.0));
            assert!((r - 0.5).abs() < 1e-15, "{deg}°: {r}");
        }
        assert!((c.along(&Vec3::z()).0 - 0.1).abs() < 1e-15);
        assert!((c.along(&-Vec3::z()).0 - 0.1).abs() < 1e-15);
    }

    /// r never exceeds the exact capability min_k β_k/|n_k|, on an asymmetric box.
    #[test]
    fn r_is_a_lower_bound_of_the_exact_capability() {
        let (a_min, a_max) = (Vec3::new(-0.3, -0.7, -0.1), Vec3::new(0.6, 0.2, 0.4));
        let c = Capability::Box { a_min, a_max };
        for i in 0..200 {
            let t = i as f64 * 0.731;
            let n = Vec3::new(t.cos() * (1.3 * t).sin(), t.sin() * (1.3 * t).sin(), (1.3 * t).cos()).normalize();
            let exact = (0..3)
                .filter(|&k| n[k] != 0.0)
                .map(|k| if n[k] > 0.0 { a_max[k] / n[k] } else { a_min[k] / n[k] })
                .fold(f64::INFINITY, f64::min);
            let (r, _) = c.along(&n);
            assert!(r <= exact * (1.0 + 1e-12) && r > 0.0, "{n:?}: {r} vs {exact}");
        }
    }

    /// The gradient against central differences, including directions with a zero component
    /// (where β switches: the difference there is off by O(ε), hence the small ε).
    #[test]
    fn the_gradient_of_r_matches_finite_differences() {
        let c = Capability::Box { a_min: Vec3::new(-0.3, -0.7, -0.1), a_max: Vec3::new(0.6, 0.2, 0.4) };
        let dirs = [
            Vec3::new(0.3, -0.8, 0.5),
            Vec3::new(-0.6, 0.1, -0.2),
            Vec3::new(0.0, 0.7, -0.7),
            Vec3::new(0.9, 0.0, 0.0),
            Vec3::new(-0.2, -0.3, 0.0),
        ];
        let eps = 1e-8;
        for n in dirs {
            let (_, g) = c.along(&n);
            for k in 0..3 {
                let e = Vec3::from_fn(|j, _| if j == k { eps } else { 0.0 });
                let fd = (c.along(&(n + e)).0 - c.along(&(n - e)).0) / (2.0 * eps);
                assert!((fd - g[k]).abs() < 1e-6 * (1.0 + g.norm()), "{n:?} axis {k}: fd {fd} vs {}", g[k]);
            }
        }
    }
}
