//! The safety filter of one UAV at one step: the QP of Wang, Ames & Egerstedt (T-RO 2017,
//! eq. 18), min ‖u − u_nom‖² over the acceleration u subject to the barrier certificates
//! −nᵀu ≤ b_c and lo ≤ u ≤ hi, solved by Clarabel. When the certificates and the box have no
//! common point, each certificate gets a slack s_c ≥ 0 costing w·s_c² ([`filter`] reports it).

use crate::geometry::Vec3;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// How the filter ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Filtered {
    /// Every certificate holds; `full_accuracy` as Clarabel's `Solved` (else `AlmostSolved`).
    Safe { u: Vec3, iterations: u32, full_accuracy: bool },
    /// The certificates were infeasible with the box: the least-violating input, with the
    /// largest slack used.
    Relaxed { u: Vec3, iterations: u32, max_slack: f64 },
    /// Clarabel gave no usable solution even relaxed.
    Failed,
}

fn solve(u_nom: &Vec3, rows: &[(Vec3, f64)], lo: &Vec3, hi: &Vec3, slack_weight: Option<f64>) -> Option<(Vec<f64>, u32, SolverStatus)> {
    let m = rows.len();
    let n = 3 + if slack_weight.is_some() { m } else { 0 };
    let (mut pi, mut pj, mut pv) = (vec![0, 1, 2], vec![0, 1, 2], vec![2.0; 3]);
    let mut q = vec![-2.0 * u_nom.x, -2.0 * u_nom.y, -2.0 * u_nom.z];
    q.resize(n, 0.0);
    let (mut ai, mut aj, mut av, mut b) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut row = 0;
    for k in 0..3 {
        for (sign, rhs) in [(1.0, hi[k]), (-1.0, -lo[k])] {
            ai.push(row);
            aj.push(k);
            av.push(sign);
            b.push(rhs);
            row += 1;
        }
    }
    for (c, (normal, bound)) in rows.iter().enumerate() {
        for k in 0..3 {
            if normal[k] != 0.0 {
                ai.push(row);
                aj.push(k);
                av.push(-normal[k]);
            }
        }
        if let Some(w) = slack_weight {
            ai.push(row);
            aj.push(3 + c);
            av.push(-1.0);
            pi.push(3 + c);
            pj.push(3 + c);
            pv.push(2.0 * w);
        }
        b.push(*bound);
        row += 1;
    }
    if slack_weight.is_some() {
        for c in 0..m {
            ai.push(row);
            aj.push(3 + c);
            av.push(-1.0);
            b.push(0.0);
            row += 1;
        }
    }
    if q.iter().chain(&b).any(|x| !x.is_finite()) {
        return None;
    }
    let p = CscMatrix::new_from_triplets(n, n, pi, pj, pv);
    let a = CscMatrix::new_from_triplets(row, n, ai, aj, av);
    let settings = DefaultSettingsBuilder::default().verbose(false).build().ok()?;
    let cones = [SupportedConeT::NonnegativeConeT(row)];
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).ok()?;
    solver.solve();
    let sol = &solver.solution;
    if sol.x.iter().any(|x| !x.is_finite()) {
        return None;
    }
    Some((sol.x.clone(), sol.iterations, sol.status))
}

/// Filters `u_nom` through the certificates `rows` (n, b: −nᵀu ≤ b) and the box [lo, hi].
pub fn filter(u_nom: &Vec3, rows: &[(Vec3, f64)], lo: &Vec3, hi: &Vec3, slack_weight: f64) -> Filtered {
    if let Some((x, iterations, status)) = solve(u_nom, rows, lo, hi, None)
        && matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved)
    {
        return Filtered::Safe { u: Vec3::new(x[0], x[1], x[2]), iterations, full_accuracy: status == SolverStatus::Solved };
    }
    match solve(u_nom, rows, lo, hi, Some(slack_weight)) {
        Some((x, iterations, SolverStatus::Solved | SolverStatus::AlmostSolved)) => {
            let max_slack = x[3..].iter().copied().fold(0.0, f64::max);
            Filtered::Relaxed { u: Vec3::new(x[0], x[1], x[2]), iterations, max_slack }
        }
        _ => Filtered::Failed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_filter_projects_onto_the_certificates_and_the_box() {
        let (lo, hi) = (Vec3::repeat(-0.5), Vec3::repeat(0.5));
        // Unconstrained inside the box: the nominal input.
        let Filtered::Safe { u, .. } = filter(&Vec3::new(0.2, -0.1, 0.0), &[], &lo, &hi, 1e6) else { panic!() };
        assert!((u - Vec3::new(0.2, -0.1, 0.0)).norm() < 1e-6);
        // −u_x ≤ −0.3 (push along +x at least 0.3): the projection is u_x = 0.3.
        let rows = [(Vec3::x(), -0.3)];
        let Filtered::Safe { u, .. } = filter(&Vec3::new(-0.4, 0.1, 0.0), &rows, &lo, &hi, 1e6) else { panic!() };
        assert!((u - Vec3::new(0.3, 0.1, 0.0)).norm() < 1e-6, "{u:?}");
        // Asking for u_x ≥ 0.8 outside the box: relaxed, the box kept, slack 0.3.
        let rows = [(Vec3::x(), -0.8)];
        let Filtered::Relaxed { u, max_slack, .. } = filter(&Vec3::zeros(), &rows, &lo, &hi, 1e6) else { panic!() };
        assert!((u.x - 0.5).abs() < 1e-5 && (max_slack - 0.3).abs() < 1e-5, "{u:?} {max_slack}");
    }
}
