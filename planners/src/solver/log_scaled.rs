//! Solving in logarithmic coordinates for the variables a problem marks as log-scaled.
//!
//! The penalty variable ω of the exact-penalty NLPs spans [1e-6, 1] and the objective's
//! dependence on it spans ω^(−1.5) ≈ 1e9 to 1: in s = ln ω it is smooth and well scaled, so
//! the Newton iteration does not stall at the stiff lower end. The map is exact (chain rule:
//! ∂/∂s = ω ∂/∂ω, ∂²/∂s² = ω² ∂²/∂ω² + ω ∂/∂ω, ∂²/∂x∂s = ω ∂²/∂x∂ω); the problem's own
//! objective code is evaluated unchanged.
//!
//! The wrapper's buffers live in a [`LogBuffers`] the caller allocates once per dimension
//! (the [`super::Native`] backend owns one), so wrapping a problem allocates nothing.

use super::projected_newton::BoxProblem;
use crate::cost::Need;
use nalgebra::DMatrix;

/// The buffers of a [`LogScaled`] wrapper, for problems of one dimension.
#[derive(Debug, Clone)]
pub struct LogBuffers {
    /// Which variables are log-scaled (filled from the problem on every wrap).
    log: Vec<bool>,
    /// The point in natural coordinates.
    x: Vec<f64>,
    grad: Vec<f64>,
}

impl LogBuffers {
    pub fn new(dim: usize) -> Self {
        Self { log: vec![false; dim], x: vec![0.0; dim], grad: vec![0.0; dim] }
    }

    pub fn dim(&self) -> usize {
        self.log.len()
    }
}

/// `inner` seen in y, where y_i = ln x_i for the log-scaled variables and y_i = x_i otherwise.
pub struct LogScaled<'a, P: BoxProblem + ?Sized> {
    pub inner: &'a mut P,
    buf: &'a mut LogBuffers,
}

impl<'a, P: BoxProblem + ?Sized> LogScaled<'a, P> {
    /// Wraps `inner` using `buf` (which must have `inner`'s dimension); allocates nothing.
    pub fn new(inner: &'a mut P, buf: &'a mut LogBuffers) -> Self {
        let n = inner.dim();
        assert_eq!(buf.dim(), n, "log-scaling buffers built for another dimension");
        for i in 0..n {
            buf.log[i] = inner.log_scaled(i);
        }
        Self { inner, buf }
    }

    /// y from x.
    pub fn to_inner(&self, x: &[f64], y: &mut [f64]) {
        to_inner(&self.buf.log, x, y);
    }

    /// x from y.
    pub fn to_natural(&self, y: &[f64], x: &mut [f64]) {
        to_natural(&self.buf.log, y, x);
    }
}

fn to_inner(log: &[bool], x: &[f64], y: &mut [f64]) {
    for i in 0..x.len() {
        y[i] = if log[i] { x[i].ln() } else { x[i] };
    }
}

fn to_natural(log: &[bool], y: &[f64], x: &mut [f64]) {
    for i in 0..y.len() {
        x[i] = if log[i] { y[i].exp() } else { y[i] };
    }
}

impl<P: BoxProblem + ?Sized> BoxProblem for LogScaled<'_, P> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }

    fn bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        self.inner.bounds(lower, upper);
        for i in 0..lower.len() {
            if self.buf.log[i] {
                lower[i] = lower[i].ln();
                upper[i] = upper[i].ln();
            }
        }
    }

    fn eval(&mut self, y: &[f64], need: Need, grad: &mut [f64], hess: &mut DMatrix<f64>) -> f64 {
        let LogBuffers { log, x, grad: g } = &mut *self.buf;
        to_natural(log, y, x);
        let f = self.inner.eval(x, need, g, hess);
        if need >= Need::Gradient {
            for i in 0..y.len() {
                grad[i] = if log[i] { x[i] * g[i] } else { g[i] };
            }
        }
        if need >= Need::Hessian {
            let n = y.len();
            for i in 0..n {
                if !log[i] {
                    continue;
                }
                for k in 0..n {
                    if k != i {
                        hess[(i, k)] *= x[i];
                        hess[(k, i)] *= x[i];
                    }
                }
                hess[(i, i)] = x[i] * x[i] * hess[(i, i)] + x[i] * g[i];
            }
        }
        f
    }
}
