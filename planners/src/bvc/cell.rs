//! The buffered Voronoi cell (Zhou, Wang, Bandyopadhyay, Schwager, RA-L 2017, eq. 4) and its
//! faces as the MPC's linear constraints.
//!
//! UAV i's cell at positions p_i, p_j is {p : (p − (p_i + p_j)/2)ᵀ u_ij + r_s ≤ 0 ∀ j},
//! u_ij = (p_j − p_i)/‖p_j − p_i‖, with the buffer r_s = ξ_pr / 2: two UAVs each in its own
//! cell are at least ξ_pr apart. Cells are 3-D, as ξ_pr is a 3-D distance.
//!
//! Obstacles (the paper has agents only): a vertical cylinder of safety radius r is a
//! neighbour that never moves into the UAV's side, so its face is the tangent plane of the
//! safety circle nearest to the UAV, nᵀ(p − c) ≥ r, n the horizontal unit vector from the axis
//! to the UAV; for a moving cylinder the axis is predicted at constant velocity at each step.

use crate::geometry::Vec3;
use crate::luis_qp::Separation;
use crate::obstacle::ObstacleSnapshot;

/// One face of a cell: νᵀp ≥ β, ν a unit normal pointing into the cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Face {
    pub normal: Vec3,
    pub bound: f64,
    /// Index of the neighbour (in the caller's order) or `None` for an obstacle face.
    pub neighbour: Option<usize>,
}

impl Face {
    /// νᵀp − β: ≥ 0 inside, the distance to the face's plane.
    pub fn slack(&self, p: &Vec3) -> f64 {
        self.normal.dot(p) - self.bound
    }
}

/// The faces of UAV `p`'s cell against neighbours at `neighbours` that it can reach within
/// `reach` m (faces farther away cannot be active; coincident positions give no face).
pub fn neighbour_faces(p: &Vec3, neighbours: &[Vec3], xi_pr: f64, reach: f64) -> Vec<Face> {
    neighbours
        .iter()
        .enumerate()
        .filter_map(|(j, pj)| {
            let d = pj - p;
            let dist = d.norm();
            if dist < 1e-9 || dist / 2.0 - xi_pr / 2.0 > reach {
                return None;
            }
            let nu = -d / dist;
            let mid = (p + pj) / 2.0;
            Some(Face { normal: nu, bound: nu.dot(&mid) + xi_pr / 2.0, neighbour: Some(j) })
        })
        .collect()
}

/// The tangent half-space of one cylinder at `time_s` ahead, seen from `p`.
fn obstacle_face(p: &Vec3, o: &ObstacleSnapshot, time_s: f64) -> Option<Face> {
    let c = o.center_after(time_s);
    let n = Vec3::new(p.x - c[0], p.y - c[1], 0.0);
    let dist = n.norm();
    if dist < 1e-9 {
        return None;
    }
    let nu = n / dist;
    Some(Face { normal: nu, bound: nu.x * c[0] + nu.y * c[1] + o.radius, neighbour: None })
}

/// The MPC's constraints: every neighbour face at every step k = 1…K, and every obstacle within
/// reach at each step with its predicted axis, each relaxable by at most `relaxation` m.
pub fn constraints(
    p: &Vec3,
    faces: &[Face],
    obstacles: &[ObstacleSnapshot],
    h: f64,
    steps: usize,
    reach: f64,
    relaxation: f64,
) -> Vec<Separation> {
    let near: Vec<&ObstacleSnapshot> = obstacles
        .iter()
        .filter(|o| crate::geometry::horizontal_distance(p, &o.center) - o.radius <= reach + obstacle_travel(o, h, steps))
        .collect();
    let mut out = Vec::with_capacity(steps * (faces.len() + near.len()));
    for k in 1..=steps {
        for f in faces {
            out.push(Separation { k, normal: f.normal, bound: f.bound, relax_max: Some(relaxation) });
        }
        for o in &near {
            if let Some(f) = obstacle_face(p, o, k as f64 * h) {
                out.push(Separation { k, normal: f.normal, bound: f.bound, relax_max: Some(relaxation) });
            }
        }
    }
    out
}

fn obstacle_travel(o: &ObstacleSnapshot, h: f64, steps: usize) -> f64 {
    o.velocity[0].hypot(o.velocity[1]) * h * steps as f64
}

/// The right-hand rule of Zhou et al.: a UAV in deadlock — slow, far from its goal
/// and on a face of its cell — heads for a temporary goal `offset` to the right of the face it
/// is closest to, along the face: looking at the neighbour (along −ν), right is −ν rotated by
/// −90° about z. Returns `None` when the UAV is not on any neighbour face within `tolerance`,
/// or when that face is horizontal (a neighbour straight above or below: no right side).
pub fn right_hand_goal(p: &Vec3, faces: &[Face], tolerance: f64, offset: f64) -> Option<Vec3> {
    let f = faces.iter().filter(|f| f.neighbour.is_some()).min_by(|a, b| a.slack(p).total_cmp(&b.slack(p)))?;
    if f.slack(p) > tolerance {
        return None;
    }
    let toward = -f.normal;
    let right = Vec3::new(toward.y, -toward.x, 0.0);
    let n = right.norm();
    (n > 1e-6).then(|| p + right * (offset / n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_uavs_in_their_cells_are_xi_pr_apart() {
        let (a, b) = (Vec3::new(0.0, 0.0, 1.0), Vec3::new(1.0, 0.5, 1.2));
        let fa = neighbour_faces(&a, &[b], 0.35, 10.0)[0];
        let fb = neighbour_faces(&b, &[a], 0.35, 10.0)[0];
        // The two faces are parallel planes ξ_pr apart; their own positions are inside.
        assert!((fa.normal + fb.normal).norm() < 1e-12);
        let gap = -(fa.bound + fb.bound);
        assert!((gap.abs() - 0.35).abs() < 1e-12, "{gap}");
        assert!(fa.slack(&a) > 0.0 && fb.slack(&b) > 0.0);
        // Out of reach: no face.
        assert!(neighbour_faces(&a, &[b], 0.35, 0.1).is_empty());
    }

    #[test]
    fn the_right_hand_goal_is_to_the_right_of_the_neighbour() {
        let me = Vec3::new(0.0, 0.0, 1.0);
        // The neighbour straight ahead along +x, 0.4 m away: the face is 0.025 m ahead.
        let faces = neighbour_faces(&me, &[Vec3::new(0.4, 0.0, 1.0)], 0.35, 10.0);
        let g = right_hand_goal(&me, &faces, 0.05, 1.0).unwrap();
        assert!((g - Vec3::new(0.0, -1.0, 1.0)).norm() < 1e-12, "{g:?}");
        assert!(right_hand_goal(&me, &faces, 0.01, 1.0).is_none());
    }

    #[test]
    fn an_obstacle_face_is_tangent_to_the_safety_circle() {
        let o = ObstacleSnapshot { center: [2.0, 0.0], velocity: [0.0, 1.0], radius: 0.5 };
        let p = Vec3::new(0.0, 0.0, 1.0);
        let f = obstacle_face(&p, &o, 0.0).unwrap();
        assert!((f.slack(&p) - 1.5).abs() < 1e-12);
        assert!(f.slack(&Vec3::new(1.5, 0.0, 3.0)).abs() < 1e-12);
        let later = obstacle_face(&p, &o, 1.0).unwrap();
        assert!((later.slack(&Vec3::new(2.0, 1.0, 0.0)) + 0.5).abs() < 1e-12);
    }
}
