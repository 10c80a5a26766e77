//! ORCA half-spaces in 3-D velocity space, and the one between two spheres (RVO2-3D's rule:
//! the 2-D construction of [`super::lines`] with the cone and cut-off sphere in space).

use super::lines::Line;

pub type V3 = nalgebra::Vector3<f64>;

/// The half-space of velocities x with (x − point)·normal ≥ 0 (`normal` of unit length).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    pub point: V3,
    pub normal: V3,
}

impl Plane {
    /// How far `v` lies on the forbidden side; negative inside the half-space.
    pub fn violation(&self, v: &V3) -> f64 {
        self.normal.dot(&(self.point - v))
    }

    /// A horizontal-velocity half-plane as the vertical half-space over it: it constrains
    /// (v_x, v_y) and leaves v_z free (a vertical cylinder of infinite height).
    pub fn vertical(line: &Line) -> Self {
        Self { point: V3::new(line.point.x, line.point.y, 0.0), normal: V3::new(-line.direction.y, line.direction.x, 0.0) }
    }
}

/// Two spheres as seen from ours: relative position and velocity, and the sum of the radii.
#[derive(Debug, Clone, Copy)]
pub struct Pair3 {
    /// The other's position minus ours.
    pub rel_p: V3,
    /// Our velocity minus the other's.
    pub rel_v: V3,
    pub combined_radius: f64,
}

/// The ORCA half-space for our velocity `v` against the other sphere of `pair`, collision-free
/// for `tau` s; overlapping spheres separate within `dt`. The velocity obstacle is the cone
/// from the origin tangent to the sphere of radius R about p_rel, truncated by the sphere of
/// radius R/τ about p_rel/τ; u is the smallest change of the relative velocity that leaves it,
/// and the half-space passes through v + share·u with normal along u. `None` when degenerate.
pub fn pair_plane(pair: &Pair3, v: &V3, tau: f64, dt: f64, share: f64) -> Option<Plane> {
    let (p, rv, r) = (pair.rel_p, pair.rel_v, pair.combined_radius);
    let dist_sq = p.norm_squared();
    let (n, u) = if dist_sq > r * r {
        let w = rv - p / tau;
        let along = w.dot(&p);
        if along < 0.0 && along * along > r * r * w.norm_squared() {
            // Nearest to the cut-off sphere.
            let len = w.norm();
            let n = w / len;
            (n, n * (r / tau - len))
        } else {
            // Nearest to the cone's mantle. The cone is the union of the spheres of radius
            // R·t about t·p_rel (t ≥ 0); rel_v's distance to it is the least over t of
            // |rel_v − t·p_rel| − R·t, whose stationary point is the larger root of
            // a t² − 2 b t + c = 0 below.
            let a = dist_sq;
            let b = p.dot(&rv);
            let c = rv.norm_squared() - p.cross(&rv).norm_squared() / (dist_sq - r * r);
            let t = (b + (b * b - a * c).max(0.0).sqrt()) / a;
            let ww = rv - p * t;
            let len = ww.norm();
            let n = ww / len;
            (n, n * (r * t - len))
        }
    } else {
        let w = rv - p / dt;
        let len = w.norm();
        let n = w / len;
        (n, n * (r / dt - len))
    };
    (n.iter().chain(u.iter()).all(|x| x.is_finite())).then(|| Plane { point: v + u * share, normal: n })
}
