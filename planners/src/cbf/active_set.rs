//! The dual active-set method of Goldfarb & Idnani ("A numerically stable dual method for
//! solving strictly convex quadratic programs", Math. Programming 27, 1983) for the projection
//!
//!   min ½‖x − x₀‖²  subject to  G x ≤ h,
//!
//! the form of every safety filter once its variables are scaled to an identity Hessian
//! ([`super::qp`]). The filter's fallback when Clarabel does not report `Solved`: for these tiny
//! dense problems the method ends in finitely many steps with either the exact projection (to
//! rounding) or a proof of infeasibility, where an interior-point method may stall on a
//! polyhedron that is empty or nearly so by 10⁻⁶.
//!
//! The method starts at the unconstrained minimiser x₀ and keeps a set of active rows whose
//! normals are linearly independent and whose multipliers are non-negative. Each outer step
//! picks the most violated row p and moves along z, the part of g_p orthogonal to the active
//! normals N (x ← x − t·z, multipliers ← u − t·r with r = N⁺g_p, u_p ← u_p + t). The step is the
//! smaller of the full step t₂ = (g_pᵀx − h_p)/‖z‖², which makes p active, and t₁, where an
//! active multiplier reaches zero and that row is dropped (then p is tried again). When z = 0
//! (g_p in the span of N) and no multiplier can decrease, p can never be satisfied together with
//! the active rows: the problem is infeasible. With H = I the method's J = L⁻ᵀQ is the Q of the
//! QR factorization of N, recomputed at each step (N has at most as many columns as there are
//! variables: 3, or 3 + one slack per certificate).

use nalgebra::{DMatrix, DVector};

/// How a projection ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Projection {
    /// The projection, and the number of primal and dual steps taken.
    Solved { x: DVector<f64>, iterations: u32 },
    /// No x satisfies G x ≤ h.
    Infeasible,
    /// The step cap (10·(rows + variables)) was hit, or the active normals became numerically
    /// dependent: no answer.
    Unsolved,
}

/// A row is violated if g_pᵀx − h_p exceeds this fraction of 1 + |h_p| (rows scaled to unit
/// norm): the rounding level of the products, with room.
const VIOLATION: f64 = 1e-11;
/// z counts as zero below this fraction of ‖g_p‖ = 1 (g_p then lies in the span of N).
const PARALLEL: f64 = 1e-7;
/// A multiplier's rate counts as positive above this.
const POSITIVE: f64 = 1e-14;

/// Projects `x0` onto {x : G x ≤ h}.
pub fn project(x0: &DVector<f64>, g: &DMatrix<f64>, h: &DVector<f64>) -> Projection {
    let (m, n) = g.shape();
    // Unit rows: the tolerances are then distances.
    let mut gs = g.clone();
    let mut hs = h.clone();
    for i in 0..m {
        let norm = g.row(i).norm();
        if norm > 0.0 {
            gs.row_mut(i).unscale_mut(norm);
            hs[i] /= norm;
        } else if h[i] < 0.0 {
            return Projection::Infeasible;
        }
    }
    let mut x = x0.clone();
    let mut active: Vec<usize> = Vec::new();
    let mut u: Vec<f64> = Vec::new();
    let cap = 10 * (m + n) as u32;
    let mut iterations = 0;
    while iterations < cap {
        iterations += 1;
        let Some(p) = most_violated(&gs, &hs, &x, &active) else {
            return Projection::Solved { x, iterations };
        };
        let gp = gs.row(p).transpose();
        let mut up = 0.0;
        loop {
            iterations += 1;
            if iterations > cap {
                return Projection::Unsolved;
            }
            let Some((z, r)) = split(&gs, &active, &gp) else { return Projection::Unsolved };
            let zz = z.norm_squared();
            let full = if zz > PARALLEL * PARALLEL { (gp.dot(&x) - hs[p]) / zz } else { f64::INFINITY };
            let (partial, blocking) = r
                .iter()
                .zip(&u)
                .enumerate()
                .filter(|(_, (rj, _))| **rj > POSITIVE)
                .map(|(l, (rj, uj))| (uj / rj, l))
                .fold((f64::INFINITY, usize::MAX), |best, c| if c.0 < best.0 { c } else { best });
            if !full.is_finite() && !partial.is_finite() {
                return Projection::Infeasible;
            }
            if full <= partial {
                x -= &z * full;
                for (uj, rj) in u.iter_mut().zip(r.iter()) {
                    *uj -= full * rj;
                }
                active.push(p);
                u.push(up + full);
                break;
            }
            if full.is_finite() {
                x -= &z * partial;
            }
            for (uj, rj) in u.iter_mut().zip(r.iter()) {
                *uj -= partial * rj;
            }
            up += partial;
            active.remove(blocking);
            u.remove(blocking);
        }
    }
    Projection::Unsolved
}

/// The inactive row violated the most (by more than the tolerance), if any.
fn most_violated(g: &DMatrix<f64>, h: &DVector<f64>, x: &DVector<f64>, active: &[usize]) -> Option<usize> {
    let mut worst = None;
    let mut worst_excess = 0.0;
    for i in (0..g.nrows()).filter(|i| !active.contains(i)) {
        let violation = g.row(i).transpose().dot(x) - h[i];
        let excess = violation - VIOLATION * (1.0 + h[i].abs());
        if excess > worst_excess {
            (worst, worst_excess) = (Some(i), excess);
        }
    }
    worst
}

/// gp = z + N·r with z orthogonal to the active normals N (columns g_j, j ∈ active); None if
/// N is numerically rank-deficient.
fn split(g: &DMatrix<f64>, active: &[usize], gp: &DVector<f64>) -> Option<(DVector<f64>, DVector<f64>)> {
    if active.is_empty() {
        return Some((gp.clone(), DVector::zeros(0)));
    }
    let cols: Vec<DVector<f64>> = active.iter().map(|&j| g.row(j).transpose()).collect();
    let qr = DMatrix::from_columns(&cols).qr();
    let (q, rr) = (qr.q(), qr.r());
    let qg = q.transpose() * gp;
    let z = gp - &q * &qg;
    let r = rr.solve_upper_triangular(&qg)?;
    r.iter().all(|x| x.is_finite()).then_some((z, r))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solved(p: Projection) -> DVector<f64> {
        match p {
            Projection::Solved { x, .. } => x,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn small_projections_by_hand() {
        // Onto x ≤ 1, y ≤ 1 from (2, 3): the corner.
        let g = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1.0]);
        let x = solved(project(&DVector::from_vec(vec![2.0, 3.0]), &g, &DVector::from_vec(vec![1.0, 1.0])));
        assert!((x - DVector::from_vec(vec![1.0, 1.0])).norm() < 1e-14);
        // Onto x + y ≤ 0 from (1, 1): the origin; a redundant row x + y ≤ 5 changes nothing.
        let g = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 2.0, 2.0]);
        let x = solved(project(&DVector::from_vec(vec![1.0, 1.0]), &g, &DVector::from_vec(vec![0.0, 10.0])));
        assert!(x.norm() < 1e-14, "{x}");
        // Onto x + y ≤ 2, y ≤ 1, x ≥ −1 from (−3, 4): the corner (−1, 1).
        let g = DMatrix::from_row_slice(3, 2, &[1.0, 1.0, 0.0, 1.0, -1.0, 0.0]);
        let x = solved(project(&DVector::from_vec(vec![-3.0, 4.0]), &g, &DVector::from_vec(vec![2.0, 1.0, 1.0])));
        assert!((&x - DVector::from_vec(vec![-1.0, 1.0])).norm() < 1e-14, "{x}");
    }

    #[test]
    fn empty_sets_are_reported_infeasible() {
        // x ≤ 0 and x ≥ 1e-6.
        let g = DMatrix::from_row_slice(2, 1, &[1.0, -1.0]);
        assert_eq!(project(&DVector::from_vec(vec![0.5]), &g, &DVector::from_vec(vec![0.0, -1e-6])), Projection::Infeasible);
        // Three half-planes of the plane with no common point (a triangle turned inside out).
        let g = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, -1.0, -1.0]);
        let h = DVector::from_vec(vec![0.0, 0.0, -1e-5]);
        assert_eq!(project(&DVector::from_vec(vec![3.0, -2.0]), &g, &h), Projection::Infeasible);
    }
}
