//! The stage cost L (eq. 11–12) and the exact-penalty terms (eq. 16–21) of the paper, each in
//! its own file with its analytic derivatives.
//!
//! Every term is a function of one stage's variables z = (p, v, a) and the penalty variable ω
//! ([`StageVars`]) and adds its value, gradient and a curvature model into a [`StageModel`]:
//! the gradient is exact; the curvature is exact where the term is quadratic and a
//! Gauss-Newton (positive semi-definite) model elsewhere, which is what the projected Newton
//! solver needs. With [`Need::ExactHessian`] each term gives its exact Hessian instead (the
//! Gauss-Newton model plus the second-order parts it drops), for a solver that handles
//! indefinite curvature itself (Ipopt's inertia correction). Tests compare every gradient with
//! central finite differences of the value, and every exact Hessian with central differences
//! of the gradient ([`fd`]).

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
use nalgebra::{Matrix3, SMatrix, SVector};

/// A 3×3 block of a stage Hessian.
pub type Mat3 = Matrix3<f64>;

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

/// What an evaluation must produce: the value alone, also the gradient, also the curvature
/// model, or also the exact Hessian. Ordered: every `need >= Need::Hessian` branch fills the
/// curvature buffers for both curvature variants, so code that only maps a stage's curvature
/// to other variables (the objectives, the log-scaling wrapper) carries the exact Hessian
/// unchanged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Need {
    Value,
    Gradient,
    /// The curvature model: exact for quadratic terms, Gauss-Newton (PSD) otherwise.
    Hessian,
    /// The exact Hessian of every term (may be indefinite).
    ExactHessian,
}

/// Value, gradient and curvature model of a sum of terms at one stage.
#[derive(Debug, Clone, PartialEq)]
pub struct StageModel {
    pub value: f64,
    pub grad: SVector<f64, NZ>,
    pub hess: SMatrix<f64, NZ, NZ>,
    /// ω's powers for the relaxed terms, kept across [`StageModel::clear`] so that the stages
    /// of one evaluation, which share ω, compute them once (see [`relaxed::OmegaPowers`]).
    pub omega_powers: relaxed::OmegaPowers,
}

impl Default for StageModel {
    fn default() -> Self {
        Self { value: 0.0, grad: SVector::zeros(), hess: SMatrix::zeros(), omega_powers: relaxed::OmegaPowers::NONE }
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

    /// The relaxed term E(g, ω) of [`relaxed::relaxed`], with ω's powers from
    /// `omega_powers` (recomputed only if ω or the penalty changed).
    #[inline]
    pub fn relaxed(&mut self, g: f64, omega: f64, pen: &crate::scenario::Penalty) -> relaxed::Relaxed {
        if g <= 0.0 {
            return relaxed::Relaxed::default();
        }
        relaxed::relaxed_with(g, self.omega_powers.at(omega, pen))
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

    /// Adds `c·b` to the (r, s) 3×3 block and `c·bᵀ` to the (s, r) block (once if r = s, so
    /// `b` must then be symmetric).
    #[inline]
    pub fn add_block3(&mut self, r: usize, s: usize, b: &Mat3, c: f64) {
        for i in 0..3 {
            for j in 0..3 {
                self.hess[(r + i, s + j)] += c * b[(i, j)];
                if r != s {
                    self.hess[(s + j, r + i)] += c * b[(i, j)];
                }
            }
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
    //! Central finite differences over a stage's 10 variables, for the gradient and Hessian
    //! tests.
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

    /// The largest error of `term`'s curvature for `need` (the exact Hessian, or the model)
    /// against central differences of its exact gradient, relative to the largest entry. The
    /// comparison is in the variables (p, v, a, ω/ω₀), i.e. the ω row and column are scaled by
    /// ω₀, so that the stiff ω entries (ω^(−α−2)) do not swamp the others.
    pub fn hessian_error(term: impl Fn(&StageVars, Need, &mut StageModel), z: &StageVars, need: Need) -> f64 {
        let mut m = StageModel::default();
        term(z, need, &mut m);
        let sc = |k: usize| if k == W { z.omega } else { 1.0 };
        let mut fd = SMatrix::<f64, NZ, NZ>::zeros();
        for k in 0..NZ {
            let e = 1e-6 * sc(k);
            let mut plus = StageModel::default();
            let mut minus = StageModel::default();
            term(&perturb(z, k, e), Need::Gradient, &mut plus);
            term(&perturb(z, k, -e), Need::Gradient, &mut minus);
            for r in 0..NZ {
                fd[(r, k)] = (plus.grad[r] - minus.grad[r]) / (2.0 * e) * sc(r) * sc(k);
            }
        }
        let an = SMatrix::<f64, NZ, NZ>::from_fn(|r, k| m.hess[(r, k)] * sc(r) * sc(k));
        let scale = an.amax().max(fd.amax()).max(1e-12);
        (an - fd).amax() / scale
    }

    /// Asserts that `term`'s exact Hessian matches central differences of its gradient (see
    /// [`hessian_error`]) to `tol`, and that it is symmetric.
    pub fn check_hessian(term: impl Fn(&StageVars, Need, &mut StageModel), z: &StageVars, tol: f64) {
        let mut m = StageModel::default();
        term(z, Need::ExactHessian, &mut m);
        let asym = (m.hess - m.hess.transpose()).amax();
        assert!(asym <= 1e-12 * m.hess.amax().max(1e-300), "exact Hessian not symmetric (by {asym:.2e})");
        let err = hessian_error(&term, z, Need::ExactHessian);
        assert!(err <= tol, "exact Hessian vs finite differences of the gradient: rel err {err:.2e}");
    }
}
