//! Hock & Schittkowski problem 71, the example of Ipopt's documentation:
//! min x1·x4·(x1 + x2 + x3) + x3 s.t. x1·x2·x3·x4 ≥ 25, Σ xi² = 40, 1 ≤ x ≤ 5,
//! start (1, 5, 5, 1); optimum f* = 17.0140173 at (1, 4.743, 3.8211, 1.3794).

use planners::ipopt::{Nlp, INF};

pub const F_STAR: f64 = 17.014017289;
pub const X_STAR: [f64; 4] = [1.0, 4.74299963, 3.82114998, 1.37940829];
pub const START: [f64; 4] = [1.0, 5.0, 5.0, 1.0];

/// HS071; `panic_at_eval` makes the objective callback panic on that call (for the
/// panic-safety test).
#[derive(Default)]
pub struct Hs071 {
    pub panic_at_eval: Option<u32>,
    pub evals: u32,
    /// Calls of `hessian_values` (zero under L-BFGS).
    pub hess_evals: u32,
}

impl Nlp for Hs071 {
    fn num_vars(&self) -> usize {
        4
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn var_bounds(&self, l: &mut [f64], u: &mut [f64]) {
        l.fill(1.0);
        u.fill(5.0);
    }
    fn constraint_bounds(&self, l: &mut [f64], u: &mut [f64]) {
        l.copy_from_slice(&[25.0, 40.0]);
        u.copy_from_slice(&[INF, 40.0]);
    }
    fn objective(&mut self, x: &[f64]) -> Option<f64> {
        self.evals += 1;
        if self.panic_at_eval == Some(self.evals) {
            panic!("deliberate panic in the objective callback");
        }
        Some(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
    }
    fn gradient(&mut self, x: &[f64], g: &mut [f64]) -> bool {
        g[0] = x[3] * (2.0 * x[0] + x[1] + x[2]);
        g[1] = x[0] * x[3];
        g[2] = x[0] * x[3] + 1.0;
        g[3] = x[0] * (x[0] + x[1] + x[2]);
        true
    }
    fn constraints(&mut self, x: &[f64], g: &mut [f64]) -> bool {
        g[0] = x[0] * x[1] * x[2] * x[3];
        g[1] = x.iter().map(|v| v * v).sum();
        true
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        (0..2).flat_map(|r| (0..4).map(move |c| (r, c))).collect()
    }
    fn jacobian_values(&mut self, x: &[f64], v: &mut [f64]) -> bool {
        v[..4].copy_from_slice(&[x[1] * x[2] * x[3], x[0] * x[2] * x[3], x[0] * x[1] * x[3], x[0] * x[1] * x[2]]);
        for k in 0..4 {
            v[4 + k] = 2.0 * x[k];
        }
        true
    }
    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        Some((0..4).flat_map(|r| (0..=r).map(move |c| (r, c))).collect())
    }
    fn hessian_values(&mut self, x: &[f64], s: f64, l: &[f64], v: &mut [f64]) -> bool {
        self.hess_evals += 1;
        // Order: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) (3,1) (3,2) (3,3).
        v[0] = s * 2.0 * x[3] + l[1] * 2.0;
        v[1] = s * x[3] + l[0] * x[2] * x[3];
        v[2] = l[1] * 2.0;
        v[3] = s * x[3] + l[0] * x[1] * x[3];
        v[4] = l[0] * x[0] * x[3];
        v[5] = l[1] * 2.0;
        v[6] = s * (2.0 * x[0] + x[1] + x[2]) + l[0] * x[1] * x[2];
        v[7] = s * x[0] + l[0] * x[0] * x[2];
        v[8] = s * x[0] + l[0] * x[0] * x[1];
        v[9] = l[1] * 2.0;
        true
    }
}
