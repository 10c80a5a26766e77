//! ORCA half-planes against static polygons, by RVO2's rules for obstacle edges.
//!
//! A polygon is solid and wound counter-clockwise; an agent sees an edge only from outside
//! (strictly right of it). The velocity obstacle of an edge for τ_obst is the set of
//! velocities that bring the agent's disc onto the edge within τ_obst: a cone from the apex
//! bounded by two legs (tangents to the discs of radius r about the edge's ends) and, at 1/τ,
//! by the edge scaled (the cut-off segment between two cut-off circles). The obstacle does not
//! react, so the agent takes the whole change: the half-plane touches the velocity obstacle
//! (and, unlike between agents, is not placed on the current velocity). Legs that would point
//! into the neighbouring edge are replaced by that edge ("foreign": the neighbour's own line
//! covers them, so none is added), and a vertex where the outline turns inward (non-convex)
//! adds no cone of its own. Edges are taken nearest first; an edge whose whole velocity
//! obstacle is already excluded by earlier lines adds none.

use super::lines::{det, Line, EPS, V2};

/// A vertex of a polygon with the unit direction of the edge that leaves it.
#[derive(Debug, Clone, Copy)]
struct Vertex {
    point: V2,
    dir: V2,
    /// The outline turns left (or goes straight) here.
    convex: bool,
}

/// A solid polygon prepared for edge queries.
#[derive(Debug, Clone)]
pub struct Polygon {
    vertices: Vec<Vertex>,
}

impl Polygon {
    /// The polygon of `points`, counter-clockwise, at least 3 of them.
    pub fn new(points: &[[f64; 2]]) -> Self {
        let n = points.len();
        let at = |k: usize| V2::new(points[k % n][0], points[k % n][1]);
        let vertices = (0..n)
            .map(|k| {
                let (prev, here, next) = (at(k + n - 1), at(k), at(k + 1));
                let (into, out) = (here - prev, next - here);
                // A vertex on a straight edge (RVO2 adds them where its obstacle tree splits an
                // edge, and counts them convex) must not turn reflex by rounding: a turn of less
                // than 1e-5 rad counts as straight.
                let convex = det(&into, &out) >= -1e-5 * into.norm() * out.norm();
                Vertex { point: here, dir: out.normalize(), convex }
            })
            .collect();
        Self { vertices }
    }

    fn len(&self) -> usize {
        self.vertices.len()
    }

    fn vertex(&self, k: usize) -> &Vertex {
        &self.vertices[k % self.len()]
    }
}

/// The squared distance from `p` to the segment a–b.
fn dist_sq_segment(a: &V2, b: &V2, p: &V2) -> f64 {
    let e = b - a;
    let s = ((p - a).dot(&e) / e.norm_squared()).clamp(0.0, 1.0);
    (p - (a + e * s)).norm_squared()
}

/// The edges (polygon, first vertex) the agent at `p` sees within `range`, nearest first.
fn visible_edges(polygons: &[Polygon], p: &V2, range: f64) -> Vec<(usize, usize)> {
    let mut edges: Vec<(f64, (usize, usize))> = Vec::new();
    for (k, poly) in polygons.iter().enumerate() {
        for j in 0..poly.len() {
            let (a, b) = (poly.vertex(j).point, poly.vertex(j + 1).point);
            if det(&(b - a), &(p - a)) >= 0.0 {
                continue;
            }
            let d = dist_sq_segment(&a, &b, p);
            if d < range * range {
                edges.push((d, (k, j)));
            }
        }
    }
    // Stable: equal distances keep the polygons' order.
    edges.sort_by(|x, y| x.0.total_cmp(&y.0));
    edges.into_iter().map(|(_, e)| e).collect()
}

/// Unit directions of the two tangents from the origin to the disc of radius `r` about `c`:
/// (left, right) as seen looking at `c`.
fn tangents(c: &V2, r: f64) -> (V2, V2) {
    let d2 = c.norm_squared();
    let leg = (d2 - r * r).sqrt();
    let left = V2::new(c.x * leg - c.y * r, c.x * r + c.y * leg) / d2;
    let right = V2::new(c.x * leg + c.y * r, -c.x * r + c.y * leg) / d2;
    (left, right)
}

/// The unit vector turned a quarter counter-clockwise from `d`.
fn left_normal(d: &V2) -> V2 {
    V2::new(-d.y, d.x)
}

/// The obstacle lines of an agent at `p` with velocity `v` and radius `r`, collision-free for
/// `tau` s, against the edges of `polygons` within `range` (RVO2: τ_obst·v_max + r).
pub fn obstacle_lines(polygons: &[Polygon], p: &V2, v: &V2, r: f64, tau: f64, range: f64) -> Vec<Line> {
    let mut lines: Vec<Line> = Vec::new();
    for (k, j) in visible_edges(polygons, p, range) {
        let poly = &polygons[k];
        if let Some(line) = edge_line(poly, j, p, v, r, tau, &lines) {
            lines.push(line);
        }
    }
    lines
}

/// The line of edge `j` of `poly`, or none (already covered, or left to a neighbour edge).
fn edge_line(poly: &Polygon, j: usize, p: &V2, v: &V2, r: f64, tau: f64, earlier: &[Line]) -> Option<Line> {
    let (mut left, mut right) = (*poly.vertex(j), *poly.vertex(j + 1));
    let (rel1, rel2) = (left.point - p, right.point - p);
    // Both cut-off circles already wholly excluded by one earlier line: nothing to add.
    let excluded = |l: &Line, c: &V2| l.violation(&(c / tau)) - r / tau >= -EPS;
    if earlier.iter().any(|l| excluded(l, &rel1) && excluded(l, &rel2)) {
        return None;
    }
    let r_sq = r * r;
    let (d1, d2) = (rel1.norm_squared(), rel2.norm_squared());
    let e = right.point - left.point;
    // Where the agent's foot falls along the edge (0 at the left vertex, 1 at the right).
    let s = -rel1.dot(&e) / e.norm_squared();
    let d_line = (-rel1 - e * s).norm_squared();
    // Already overlapping: the half-plane through the origin that moves straight away.
    if s < 0.0 && d1 <= r_sq {
        return left.convex.then(|| Line { point: V2::zeros(), direction: left_normal(&rel1).normalize() });
    }
    if s > 1.0 && d2 <= r_sq {
        // Where the next edge turns away, that edge's own line takes care of it.
        return (right.convex && det(&rel2, &right.dir) >= 0.0)
            .then(|| Line { point: V2::zeros(), direction: left_normal(&rel2).normalize() });
    }
    if (0.0..=1.0).contains(&s) && d_line <= r_sq {
        return Some(Line { point: V2::zeros(), direction: -left.dir });
    }
    // The legs. Seen end-on (the foot beyond one vertex and the line within r), that vertex
    // alone bounds the velocity obstacle.
    let one_vertex = !(0.0..=1.0).contains(&s) && d_line <= r_sq;
    // The vertex before the left end, whose edge the left leg must not cut into.
    let mut before = *poly.vertex(j + poly.len() - 1);
    let (mut left_leg, mut right_leg) = if one_vertex {
        let end = if s < 0.0 { left } else { right };
        if !end.convex {
            return None;
        }
        if s > 1.0 {
            before = left;
        }
        (left, right) = (end, end);
        tangents(&(end.point - p), r)
    } else {
        // A non-convex end continues the cut-off line instead of a tangent.
        let l = if left.convex { tangents(&rel1, r).0 } else { -left.dir };
        let r = if right.convex { tangents(&rel2, r).1 } else { left.dir };
        (l, r)
    };
    let (mut left_foreign, mut right_foreign) = (false, false);
    if left.convex && det(&left_leg, &-before.dir) >= 0.0 {
        left_leg = -before.dir;
        left_foreign = true;
    }
    if right.convex && det(&right_leg, &right.dir) <= 0.0 {
        right_leg = right.dir;
        right_foreign = true;
    }
    let lc = (left.point - p) / tau;
    let rc = (right.point - p) / tau;
    let cut = rc - lc;
    let t = if one_vertex { 0.5 } else { (v - lc).dot(&cut) / cut.norm_squared() };
    let t_left = (v - lc).dot(&left_leg);
    let t_right = (v - rc).dot(&right_leg);
    // Nearest to a cut-off circle: the half-plane tangent to it, facing the velocity.
    let circle = |c: V2| {
        let n = (v - c).normalize();
        Line::from_normal(c + n * (r / tau), n)
    };
    if t < 0.0 && t_left < 0.0 || one_vertex && t_left < 0.0 && t_right < 0.0 {
        return Some(circle(lc));
    }
    if t > 1.0 && t_right < 0.0 {
        return Some(circle(rc));
    }
    let inf = f64::INFINITY;
    let to_cut = if !(0.0..=1.0).contains(&t) || one_vertex { inf } else { (v - (lc + cut * t)).norm_squared() };
    let to_left = if t_left < 0.0 { inf } else { (v - (lc + left_leg * t_left)).norm_squared() };
    let to_right = if t_right < 0.0 { inf } else { (v - (rc + right_leg * t_right)).norm_squared() };
    // The line along the nearest of cut-off segment and legs, pushed out by r/τ.
    let along = |origin: V2, d: V2| Line { point: origin + left_normal(&d) * (r / tau), direction: d };
    if to_cut <= to_left && to_cut <= to_right {
        return Some(along(lc, -left.dir));
    }
    if to_left <= to_right {
        return (!left_foreign).then(|| along(lc, left_leg));
    }
    (!right_foreign).then(|| along(rc, -right_leg))
}
