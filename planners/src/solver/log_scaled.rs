//! Solving in logarithmic coordinates for the variables a problem marks as log-scaled.
//!
//! The penalty variable ω of the exact-penalty NLPs spans [1e-6, 1] and the objective's
//! dependence on it spans ω^(−1.5) ≈ 1e9 to 1: in s = ln ω it is smooth and well scaled, so
//! the Newton iteration does not stall at the stiff lower end. The map is exact (chain rule:
//! ∂/∂s = ω ∂/∂ω, ∂²/∂s² = ω² ∂²/∂ω² + ω ∂/∂ω, ∂²/∂x∂s = ω ∂²/∂x∂ω); the problem's own
//! objective code is evaluated unchanged.

use super::projected_newton::BoxProblem;
use crate::cost::Need;
use nalgebra::DMatrix;

/// `inner` seen in y, where y_i = ln x_i for the log-scaled variables and y_i = x_i otherwise.
pub struct LogScaled<'a, P: BoxProblem + ?Sized> {
    pub inner: &'a mut P,
    /// Which variables are log-scaled.
    log: Vec<bool>,
    /// The point in natural coordinates.
    x: Vec<f64>,
    grad: Vec<f64>,
}

impl<'a, P: BoxProblem + ?Sized> LogScaled<'a, P> {
    pub fn new(inner: &'a mut P) -> Self {
        let n = inner.dim();
        let log = (0..n).map(|i| inner.log_scaled(i)).collect();
        Self { inner, log, x: vec![0.0; n], grad: vec![0.0; n] }
    }

    /// y from x.
    pub fn to_inner(&self, x: &[f64], y: &mut [f64]) {
        for i in 0..x.len() {
            y[i] = if self.log[i] { x[i].ln() } else { x[i] };
        }
    }

    /// x from y.
    pub fn to_natural(&self, y: &[f64], x: &mut [f64]) {
        for i in 0..y.len() {
            x[i] = if self.log[i] { y[i].exp() } else { y[i] };
        }
    }
}

impl<P: BoxProblem + ?Sized> BoxProblem for LogScaled<'_, P> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }

    fn bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        self.inner.bounds(lower, upper);
        for i in 0..lower.len() {
            if self.log[i] {
                lower[i] = lower[i].ln();
                upper[i] = upper[i].ln();
            }
        }
    }

    fn eval(&mut self, y: &[f64], need: Need, grad: &mut [f64], hess: &mut DMatrix<f64>) -> f64 {
        let mut x = std::mem::take(&mut self.x);
        self.to_natural(y, &mut x);
        let mut g = std::mem::take(&mut self.grad);
        let f = self.inner.eval(&x, need, &mut g, hess);
        if need >= Need::Gradient {
            for i in 0..y.len() {
                grad[i] = if self.log[i] { x[i] * g[i] } else { g[i] };
            }
        }
        if need >= Need::Hessian {
            let n = y.len();
            for i in 0..n {
                if !self.log[i] {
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
        self.x = x;
        self.grad = g;
        f
    }
}
