//! The safety filter of one UAV at one step: the QP of Wang, Ames & Egerstedt (T-RO 2017,
//! eq. 18), min ‖u − u_nom‖² over the acceleration u subject to the barrier certificates
//! −nᵀu ≤ b_c and lo ≤ u ≤ hi.
//!
//! Clarabel solves it; when it does not report `Solved` (it may stall on a polyhedron that is
//! empty, or nearly so, by 10⁻⁶), the dual active-set method ([`active_set`]) solves the same
//! QP to the exact projection or proves it infeasible. When the certificates and the box have no
//! common point, each certificate gets a slack s_c ≥ 0 costing w·s_c², the box staying hard
//! (the relaxed QP, again Clarabel, then the active-set method). Both QPs are solved in the
//! projection form min ½‖x − x₀‖², G x ≤ h: u as is and the slacks scaled to y_c = √w·s_c.
//!
//! In the relaxed QP a certificate's b is raised to −(max over the box of nᵀu) − 1: a row
//! below that cannot hold anywhere in the box, and inside D_s b reaches −10⁴ (the floor of
//! [`super::barrier`]), a slack of 10⁴ at weight 10⁶ on which Clarabel reports a false
//! `PrimalInfeasible`. The raised row still costs a slack of at least 1 m/s².

use super::active_set::{self, Projection};
use crate::geometry::Vec3;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{DMatrix, DVector};

/// Which method gave the filter's input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solver {
    Clarabel,
    ActiveSet,
}

/// How the filter ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Filtered {
    /// Every certificate holds.
    Safe { u: Vec3, iterations: u32, solver: Solver },
    /// The certificates were infeasible with the box: the least-violating input, and the
    /// largest violation of a certificate by it (m/s², against the unraised b).
    Relaxed { u: Vec3, iterations: u32, max_slack: f64, solver: Solver },
    /// No method gave a finite input.
    Failed,
}

/// Clarabel's iteration cap: its solves of these filters take ≤ 30 iterations when they
/// succeed; the rest go to the active-set method.
const CLARABEL_MAX_ITER: u32 = 100;

/// min ½‖x − x₀‖² subject to G x ≤ h.
pub(super) struct Qp {
    pub(super) x0: DVector<f64>,
    pub(super) g: DMatrix<f64>,
    pub(super) h: DVector<f64>,
}

impl Qp {
    /// The filter (`slack_weight` None) or its relaxation; None on non-finite data.
    pub(super) fn new(u_nom: &Vec3, rows: &[(Vec3, f64)], lo: &Vec3, hi: &Vec3, slack_weight: Option<f64>) -> Option<Self> {
        let m = rows.len();
        let n = 3 + if slack_weight.is_some() { m } else { 0 };
        let n_rows = 6 + m + if slack_weight.is_some() { m } else { 0 };
        let mut g = DMatrix::zeros(n_rows, n);
        let mut h = DVector::zeros(n_rows);
        for k in 0..3 {
            (g[(2 * k, k)], h[2 * k]) = (1.0, hi[k]);
            (g[(2 * k + 1, k)], h[2 * k + 1]) = (-1.0, -lo[k]);
        }
        for (c, (normal, bound)) in rows.iter().enumerate() {
            let r = 6 + c;
            for k in 0..3 {
                g[(r, k)] = -normal[k];
            }
            h[r] = *bound;
            if let Some(w) = slack_weight {
                let reach: f64 = (0..3).map(|k| (normal[k] * hi[k]).max(normal[k] * lo[k])).sum();
                h[r] = bound.max(-reach - 1.0);
                g[(r, 3 + c)] = -1.0 / w.sqrt();
                g[(6 + m + c, 3 + c)] = -1.0;
            }
        }
        let mut x0 = DVector::zeros(n);
        x0.rows_mut(0, 3).copy_from(u_nom);
        let finite = x0.iter().chain(g.iter()).chain(h.iter()).all(|x| x.is_finite());
        finite.then_some(Self { x0, g, h })
    }

    pub(super) fn clarabel(&self) -> Option<(DVector<f64>, u32, SolverStatus)> {
        // Without iterative refinement Clarabel certifies the nearly empty filters as
        // infeasible in a few iterations instead of running to its cap.
        let settings =
            DefaultSettingsBuilder::default().verbose(false).iterative_refinement_enable(false).max_iter(CLARABEL_MAX_ITER).build().ok()?;
        self.clarabel_with(settings)
    }

    pub(super) fn clarabel_with(&self, settings: DefaultSettings<f64>) -> Option<(DVector<f64>, u32, SolverStatus)> {
        let (m, n) = self.g.shape();
        let p = CscMatrix::new_from_triplets(n, n, (0..n).collect(), (0..n).collect(), vec![1.0; n]);
        let (mut ai, mut aj, mut av) = (Vec::new(), Vec::new(), Vec::new());
        for j in 0..n {
            for i in (0..m).filter(|&i| self.g[(i, j)] != 0.0) {
                ai.push(i);
                aj.push(j);
                av.push(self.g[(i, j)]);
            }
        }
        let a = CscMatrix::new_from_triplets(m, n, ai, aj, av);
        let q: Vec<f64> = self.x0.iter().map(|x| -x).collect();
        let cones = [SupportedConeT::NonnegativeConeT(m)];
        let mut solver = DefaultSolver::new(&p, &q, &a, self.h.as_slice(), &cones, settings).ok()?;
        solver.solve();
        let sol = &solver.solution;
        sol.x.iter().all(|x| x.is_finite()).then(|| (DVector::from_column_slice(&sol.x), sol.iterations, sol.status))
    }

    pub(super) fn active_set(&self) -> Projection {
        active_set::project(&self.x0, &self.g, &self.h)
    }
}

fn input(x: &DVector<f64>) -> Vec3 {
    Vec3::new(x[0], x[1], x[2])
}

/// Filters `u_nom` through the certificates `rows` (n, b: −nᵀu ≤ b) and the box [lo, hi].
pub fn filter(u_nom: &Vec3, rows: &[(Vec3, f64)], lo: &Vec3, hi: &Vec3, slack_weight: f64) -> Filtered {
    let Some(exact) = Qp::new(u_nom, rows, lo, hi, None) else { return Filtered::Failed };
    if let Some((x, iterations, SolverStatus::Solved)) = exact.clarabel() {
        return Filtered::Safe { u: input(&x), iterations, solver: Solver::Clarabel };
    }
    if let Projection::Solved { x, iterations } = exact.active_set() {
        return Filtered::Safe { u: input(&x), iterations, solver: Solver::ActiveSet };
    }
    let Some(relaxed) = Qp::new(u_nom, rows, lo, hi, Some(slack_weight)) else { return Filtered::Failed };
    let max_slack = |u: &Vec3| rows.iter().map(|(n, b)| -n.dot(u) - b).fold(0.0, f64::max);
    let (x, iterations, solver) = match relaxed.clarabel() {
        Some((x, it, SolverStatus::Solved)) => (x, it, Solver::Clarabel),
        clarabel => match (relaxed.active_set(), clarabel) {
            (Projection::Solved { x, iterations }, _) => (x, iterations, Solver::ActiveSet),
            // Clarabel's last iterate, finite but not certified optimal, beats the APF backup.
            (_, Some((x, it, _))) => (x, it, Solver::Clarabel),
            (_, None) => return Filtered::Failed,
        },
    };
    let u = input(&x);
    Filtered::Relaxed { u, iterations, max_slack: max_slack(&u), solver }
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
