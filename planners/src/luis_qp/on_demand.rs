//! On-demand avoidance (Luis & Schoellig 2019, Section IV): check the previous predicted
//! horizons for the FIRST step with a violation and linearize the separation requirement at
//! that step only, for every neighbour (or obstacle) in violation there.
//!
//! Each linearized requirement is a half-space νᵀ·p_k ≥ β + ε on the position at step k, with
//! the relaxation ε ∈ [−ε_max, 0] a QP variable penalized in the cost.
//!
//! - Neighbours: the ellipsoidal distance ξ(d) = ‖E⁻¹·d‖, E = diag(1, 1, c), d = p_i − p_j,
//!   must stay ≥ r_min. Linearized at the UAV's own previous prediction p̄_i with the
//!   neighbour at its previous prediction p̂_j: ξ̄ + νᵀ(p_k − p̄_i) ≥ r_min + ε,
//!   ν = E⁻²·d̄ / ξ̄.
//! - Obstacles (our extension; the original handles agents only): the horizontal distance to
//!   a cylinder's axis, predicted at constant velocity, must stay ≥ its safety radius r.
//!   Linearized at p̄_i it is the tangent half-space nᵀ(p_k − c_k) ≥ r + ε, n the horizontal
//!   unit vector from the axis to p̄_i. Checked in the same on-demand way, separately from
//!   the neighbours (its own first violating step).

use crate::geometry::Vec3;
use crate::obstacle::ObstacleSnapshot;

/// A linearized, relaxed separation requirement νᵀ·p_k ≥ β + ε.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Separation {
    /// The step k ≥ 1 of the QP horizon it constrains.
    pub k: usize,
    pub normal: Vec3,
    pub bound: f64,
}

/// The ellipsoidal distance ‖E⁻¹·d‖ with E = diag(1, 1, c).
#[inline]
pub fn ellipsoidal_distance(d: &Vec3, c: f64) -> f64 {
    (d.x * d.x + d.y * d.y + (d.z / c) * (d.z / c)).sqrt()
}

/// The first step k ∈ 1…K where the own prediction `own[k]` comes closer than `r_min` to a
/// neighbour's `neighbours[j][k]`, and the constraints at that step for every such neighbour.
pub fn neighbour_separations(own: &[Vec3], neighbours: &[Vec<Vec3>], c: f64, r_min: f64) -> Vec<Separation> {
    for k in 1..own.len() {
        let out: Vec<Separation> = neighbours
            .iter()
            .filter_map(|pj| {
                let d = own[k] - pj[k];
                let xi = ellipsoidal_distance(&d, c);
                (xi < r_min).then(|| {
                    // Coincident predictions give no direction; +x is a fixed, documented pick.
                    let nu = if xi > 1e-9 { Vec3::new(d.x, d.y, d.z / (c * c)) / xi } else { Vec3::x() };
                    Separation { k, normal: nu, bound: r_min - xi + nu.dot(&own[k]) }
                })
            })
            .collect();
        if !out.is_empty() {
            return out;
        }
    }
    Vec::new()
}

/// The first step k ∈ 1…K where `own[k]` is inside an obstacle's safety radius (the axis at
/// its constant-velocity prediction for k·h), and the tangent constraints at that step.
pub fn obstacle_separations(own: &[Vec3], obstacles: &[ObstacleSnapshot], h: f64) -> Vec<Separation> {
    for (k, pk) in own.iter().enumerate().skip(1) {
        let out: Vec<Separation> = obstacles
            .iter()
            .filter_map(|o| {
                let c = o.center_after(k as f64 * h);
                let (dx, dy) = (pk.x - c[0], pk.y - c[1]);
                let d = dx.hypot(dy);
                (d < o.radius).then(|| {
                    let n = if d > 1e-9 { Vec3::new(dx / d, dy / d, 0.0) } else { Vec3::x() };
                    Separation { k, normal: n, bound: o.radius + n.x * c[0] + n.y * c[1] }
                })
            })
            .collect();
        if !out.is_empty() {
            return out;
        }
    }
    Vec::new()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_violation_only_and_the_linearization_is_tangent() {
        let own: Vec<Vec3> = (0..5).map(|k| Vec3::new(0.0, 0.1 * k as f64, 1.0)).collect();
        // A neighbour 0.3 m ahead-right at every step but closing in: first below 0.35 at k = 2.
        let nb: Vec<Vec3> = (0..5).map(|k| own[k] + Vec3::new(0.5 - 0.1 * k as f64, 0.0, 0.0)).collect();
        let s = neighbour_separations(&own, std::slice::from_ref(&nb), 2.0, 0.35);
        assert_eq!(s.len(), 1);
        assert_eq!(s[0].k, 2);
        // At the linearization point the constraint reads ξ̄ ≥ r_min (+ε).
        let xi = ellipsoidal_distance(&(own[2] - nb[2]), 2.0);
        assert!((s[0].normal.dot(&own[2]) - s[0].bound - (xi - 0.35)).abs() < 1e-12);
        // Vertically the ellipsoid halves the distance: 0.6 m above counts as 0.3.
        let above: Vec<Vec3> = own.iter().map(|p| p + Vec3::new(0.0, 0.0, 0.6)).collect();
        assert_eq!(neighbour_separations(&own, &[above], 2.0, 0.35)[0].k, 1);
        let o = ObstacleSnapshot { center: [0.3, 0.3], velocity: [0.0, 0.0], radius: 0.35 };
        let s = obstacle_separations(&own, &[o], 0.2);
        assert_eq!(s[0].k, 2);
        // The tangent half-space holds on the circle's point nearest to p̄ with equality.
        let touch = Vec3::new(0.3, 0.3, 1.0) + (own[2] - Vec3::new(0.3, 0.3, 1.0)).normalize() * 0.35;
        assert!((s[0].normal.dot(&touch) - s[0].bound).abs() < 1e-12);
    }
}
