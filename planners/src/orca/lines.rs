//! ORCA half-planes in 2-D velocity space, and the one between two discs.
//!
//! A [`Line`] admits the velocities on the left of its directed line. The one a disc builds
//! against another (van den Berg, Guy, Lin, Manocha, "Reciprocal n-body collision avoidance",
//! ISRR 2011, eq. 4) is the half-plane through v + s·u with normal along u, where u is the
//! smallest change of the relative velocity that takes it out of the velocity obstacle and s
//! the disc's share of it: ½ between two agents (the paper's ORCA_A|B), 1 against a disc that
//! does not react.

pub type V2 = nalgebra::Vector2<f64>;

/// Below this a determinant or a squared length counts as zero (RVO2's `RVO_EPSILON`).
pub const EPS: f64 = 1e-5;

/// The half-plane of velocities left of the line through `point` along the unit `direction`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    pub point: V2,
    pub direction: V2,
}

/// The 2-D cross product a × b: positive when b is counter-clockwise of a.
pub fn det(a: &V2, b: &V2) -> f64 {
    a.x * b.y - a.y * b.x
}

impl Line {
    /// How far `v` lies on the forbidden (right) side; negative inside the half-plane.
    pub fn violation(&self, v: &V2) -> f64 {
        det(&self.direction, &(self.point - v))
    }

    /// The line whose admitted side is the open side of the unit normal `n`, through `point`.
    pub fn from_normal(point: V2, n: V2) -> Self {
        Self { point, direction: V2::new(n.y, -n.x) }
    }
}

/// Everything a disc needs about one other disc: positions and velocities relative to it.
#[derive(Debug, Clone, Copy)]
pub struct Pair {
    /// The other's position minus ours.
    pub rel_p: V2,
    /// Our velocity minus the other's.
    pub rel_v: V2,
    /// The sum of both radii: the centres must stay this far apart.
    pub combined_radius: f64,
}

/// The ORCA half-plane for our velocity `v` against the other disc of `pair`, collision-free
/// for `tau` s (the velocity obstacle is the cone toward the other disc truncated by the
/// circle of radius R/τ about p_rel/τ). When the discs already overlap, the obstacle is the
/// disc of radius R/Δ about p_rel/Δ: a velocity outside it separates them within the step Δ.
/// `share` is our part of the change u. `None` when the relative state is degenerate (both
/// at one point with one velocity), where no side is better than another.
pub fn pair_line(pair: &Pair, v: &V2, tau: f64, dt: f64, share: f64) -> Option<Line> {
    let (p, rv, r) = (pair.rel_p, pair.rel_v, pair.combined_radius);
    let dist_sq = p.norm_squared();
    // Normal of the line and u, the change of relative velocity to the nearest boundary point.
    let (n, u) = if dist_sq > r * r {
        // w: from the centre of the cut-off circle to the relative velocity.
        let w = rv - p / tau;
        let along = w.dot(&p);
        if along < 0.0 && along * along > r * r * w.norm_squared() {
            // Nearest to the cut-off circle (the relative velocity is beyond the cone's apex
            // side of the circle): push radially to radius R/τ.
            let len = w.norm();
            let n = w / len;
            (n, n * (r / tau - len))
        } else {
            // Nearest to a leg: the tangent from the origin to the disc of radius R about p
            // on the side of w. The leg direction is p turned by the half-angle, whose sine
            // is R/|p|; the forbidden side is toward p.
            let leg = (dist_sq - r * r).sqrt();
            let d = if det(&p, &w) > 0.0 {
                V2::new(p.x * leg - p.y * r, p.x * r + p.y * leg) / dist_sq
            } else {
                -V2::new(p.x * leg + p.y * r, -p.x * r + p.y * leg) / dist_sq
            };
            let u = d * rv.dot(&d) - rv;
            let line = Line { point: v + u * share, direction: d };
            return Some(line);
        }
    } else {
        let w = rv - p / dt;
        let len = w.norm();
        if len <= 0.0 || !len.is_finite() {
            return None;
        }
        let n = w / len;
        (n, n * (r / dt - len))
    };
    if !n.iter().all(|x| x.is_finite()) {
        return None;
    }
    Some(Line::from_normal(v + u * share, n))
}
