//! The stage cost L (eq. 11–12) and the exact-penalty terms (eq. 16–21) of the paper, each in
//! its own file with its analytic derivatives.
//!
//! Every term is a function of one stage's variables z = (p, v, a) and the penalty variable ω
//! ([`StageVars`]) and adds its value, gradient and a curvature model into a [`StageModel`]:
//! the gradient is exact; the curvature is exact where the term is quadratic and a
//! Gauss-Newton (positive semi-definite) model elsewhere, which is what the projected Newton
//! solver needs. Tests compare every gradient with central finite differences.

pub mod collision;
pub mod control;
pub mod formation;
pub mod obstacle;
pub mod omega;
pub mod relaxed;
pub mod stage;
pub mod target;
pub mod velocity;

use crate::geometry::Vec3;
use nalgebra::{SMatrix, SVector};

/// Offsets of p, v, a and ω in the 10-vector of one stage.
pub const P: usize = 0;
pub const V: usize = 3;
pub const A: usize = 6;
pub const W: usize = 9;
/// Length of a stage's variable vector (p, v, a, ω).
pub const NZ: usize = 10;

/// One stage's variables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageVars {
    pub p: Vec3,
    pub v: Vec3,
    pub a: Vec3,
    pub omega: f64,
}

/// What an evaluation must produce: the value alone, also the gradient, or also the
/// curvature model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Need {
    Value,
    Gradient,
    Hessian,
}

/// Value, gradient and curvature model of a sum of terms at one stage.
#[derive(Debug, Clone, PartialEq)]
pub struct StageModel {
    pub value: f64,
    pub grad: SVector<f64, NZ>,
    pub hess: SMatrix<f64, NZ, NZ>,
}

impl Default for StageModel {
    fn default() -> Self {
        Self { value: 0.0, grad: SVector::zeros(), hess: SMatrix::zeros() }
    }
}

impl StageModel {
    /// Resets what an evaluation with `need` will accumulate.
    pub fn clear(&mut self, need: Need) {
        self.value = 0.0;
        if need >= Need::Gradient {
            self.grad.fill(0.0);
        }
        if need >= Need::Hessian {
            self.hess.fill(0.0);
        }
    }

    /// Adds `c` times the gradient block `g` at offset `at`.
    #[inline]
    pub fn add_grad3(&mut self, at: usize, g: &Vec3, c: f64) {
        for k in 0..3 {
            self.grad[at + k] += c * g[k];
        }
    }

    /// Adds `c·u·uᵀ` to the (at, at) 3×3 block.
    #[inline]
    pub fn add_outer3(&mut self, at: usize, u: &Vec3, c: f64) {
        for r in 0..3 {
            for s in 0..3 {
                self.hess[(at + r, at + s)] += c * u[r] * u[s];
            }
        }
    }

    /// Adds `c` to the diagonal of the (at, at) 3×3 block.
    #[inline]
    pub fn add_diag3(&mut self, at: usize, c: f64) {
        for k in 0..3 {
            self.hess[(at + k, at + k)] += c;
        }
    }

    /// Adds the cross curvature `c·u` between the block at `at` and ω, symmetrically.
    #[inline]
    pub fn add_cross_omega3(&mut self, at: usize, u: &Vec3, c: f64) {
        for k in 0..3 {
            self.hess[(at + k, W)] += c * u[k];
            self.hess[(W, at + k)] += c * u[k];
        }
    }
}

#[cfg(test)]
pub(crate) mod fd {
    //! Central finite differences over a stage's 10 variables, for the gradient tests.
    use super::*;

    pub fn perturb(z: &StageVars, k: usize, e: f64) -> StageVars {
        let mut z = *z;
        match k {
            0..=2 => z.p[k] += e,
            3..=5 => z.v[k - 3] += e,
            6..=8 => z.a[k - 6] += e,
            _ => z.omega += e,
        }
        z
    }

    /// Asserts that `term`'s gradient matches central differences of its value, relative error
    /// ≤ `tol` per component (scaled by the gradient's largest component).
    pub fn check(term: impl Fn(&StageVars, Need, &mut StageModel), z: &StageVars, tol: f64) {
        let mut m = StageModel::default();
        term(z, Need::Gradient, &mut m);
        let scale = m.grad.amax().max(1e-8);
        for k in 0..NZ {
            let e = if k == W { 1e-6 * z.omega.max(1e-12) } else { 1e-6 };
            let mut plus = StageModel::default();
            let mut minus = StageModel::default();
            term(&perturb(z, k, e), Need::Value, &mut plus);
            term(&perturb(z, k, -e), Need::Value, &mut minus);
            let fd = (plus.value - minus.value) / (2.0 * e);
            let s = if k == W { m.grad[k].abs().max(fd.abs()).max(1e-12) } else { scale };
            let err = (fd - m.grad[k]).abs() / s;
            assert!(err <= tol, "component {k}: analytic {} vs finite difference {fd} (rel err {err:.2e})", m.grad[k]);
        }
    }
}
