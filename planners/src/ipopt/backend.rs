//! Ipopt as a [`Backend`] for any [`BoxProblem`] (m = 0 constraints, the problem's bounds).
//!
//! It calls the same [`BoxProblem::eval`] as the native solver — same objective, same exact
//! gradient — and works in the natural variables (ω itself; [`BoxProblem::log_scaled`] is
//! ignored), so a difference between the backends is a difference of the solvers.
//!
//! Hessian ([`IpoptSettings::hessian`]): by default the exact one, from `eval` with
//! [`Need::ExactHessian`] (the cost terms' exact second derivatives, mapped through the linear
//! prediction, so the objective's Hessian is exact too), handed over as the dense lower
//! triangle — the problems have 3M + 1 (DNMPC) or 3M·n + 1 (CNMPC) variables and every pair
//! of them can be coupled (ω with everything, the UAVs through the collision terms). Not the
//! native solver's Gauss-Newton model ([`Need::Hessian`]): Ipopt's inertia correction and
//! convergence theory assume the true Hessian. `limited_memory` selects L-BFGS instead.
//!
//! Objective scaling off by default (`nlp_scaling_method none`), so that the stopping rules of
//! [`IpoptSettings`] are in the objective's own units, like the native solver's. Ipopt's
//! default, gradient-based scaling divides f by max|∇f(x₀)|/100 at the start point, which is
//! 3e8/100 from the cold start (∂(δω^β)/∂ω at ω = 1) and orders of magnitude less from a warm
//! start: `tol` 1e-8 then meant anything from 1e-8 to 3e-2 on the gradient, depending on the
//! start, and Ipopt stopped with ω 30 times the native optimum on the first paper instance.

use super::options::{HessianMode, OptionValue, Options};
use super::problem::{solve, Multipliers, Nlp};
pub use super::settings::{IpoptSettings, ObjectiveScaling};
use super::status::Status;
use crate::cost::Need;
use crate::solver::{Backend, BoxProblem, Outcome, Report};
use nalgebra::DMatrix;

/// The Ipopt backend; keeps the last multipliers for warm starts.
#[derive(Debug, Clone)]
pub struct Ipopt {
    pub settings: IpoptSettings,
    last: Option<Multipliers>,
}

impl Ipopt {
    pub fn new(settings: IpoptSettings) -> Self {
        Self { settings, last: None }
    }

    /// The options of one solve.
    fn options(&self) -> Options {
        let s = &self.settings;
        let num = |k: &str, v: f64| (k.to_string(), OptionValue::Num(v));
        let extra = vec![
            (
                "nlp_scaling_method".to_string(),
                OptionValue::Str(
                    match s.objective_scaling {
                        ObjectiveScaling::None => "none",
                        ObjectiveScaling::GradientBased => "gradient-based",
                    }
                    .to_string(),
                ),
            ),
            num("acceptable_tol", s.acceptable_tol),
            ("acceptable_iter".to_string(), OptionValue::Int(s.acceptable_iter)),
            num("acceptable_obj_change_tol", s.acceptable_obj_change_tol),
        ];
        Options { tol: s.tol, max_iter: s.max_iter, hessian: s.hessian, extra }
    }
}

/// A `BoxProblem` seen as an [`Nlp`] without constraints.
struct BoxNlp<'a> {
    prob: &'a mut dyn BoxProblem,
    exact: bool,
    /// The exact Hessian at `hess_at` (empty: none yet). Ipopt asks for the Hessian at the
    /// point where it just asked for the gradient, so in exact mode the gradient call
    /// evaluates both and the Hessian call reuses them.
    hess: DMatrix<f64>,
    hess_at: Vec<f64>,
    grad: Vec<f64>,
}

impl BoxNlp<'_> {
    /// Fills `hess` (and `grad`) at x with the exact Hessian, unless they already hold it.
    fn exact_at(&mut self, x: &[f64]) {
        if self.hess_at.as_slice() != x {
            self.prob.eval(x, Need::ExactHessian, &mut self.grad, &mut self.hess);
            self.hess_at.clear();
            self.hess_at.extend_from_slice(x);
        }
    }
}

impl Nlp for BoxNlp<'_> {
    fn num_vars(&self) -> usize {
        self.prob.dim()
    }
    fn var_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        self.prob.bounds(lower, upper);
    }
    fn objective(&mut self, x: &[f64]) -> Option<f64> {
        let f = self.prob.eval(x, Need::Value, &mut self.grad, &mut self.hess);
        f.is_finite().then_some(f)
    }
    fn gradient(&mut self, x: &[f64], grad: &mut [f64]) -> bool {
        if self.exact {
            self.exact_at(x);
            grad.copy_from_slice(&self.grad);
        } else {
            self.prob.eval(x, Need::Gradient, grad, &mut self.hess);
        }
        grad.iter().all(|g| g.is_finite())
    }
    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        let n = self.prob.dim();
        self.exact.then(|| (0..n).flat_map(|r| (0..=r).map(move |c| (r, c))).collect())
    }
    fn hessian_values(&mut self, x: &[f64], obj_factor: f64, _lambda: &[f64], values: &mut [f64]) -> bool {
        if !self.exact {
            return false;
        }
        self.exact_at(x);
        let n = self.prob.dim();
        let mut k = 0;
        for r in 0..n {
            for c in 0..=r {
                values[k] = obj_factor * self.hess[(r, c)];
                k += 1;
            }
        }
        values.iter().all(|v| v.is_finite())
    }
}

/// Ipopt's status as an [`Outcome`].
pub fn outcome(status: Status) -> Outcome {
    use Status::*;
    match status {
        SolveSucceeded | SolvedToAcceptableLevel => Outcome::Converged,
        MaximumIterationsExceeded | MaximumCpuTimeExceeded => Outcome::MaxIterations,
        InvalidNumberDetected => Outcome::NonFinite,
        s if s.has_iterate() => Outcome::Stalled,
        _ => Outcome::Failed,
    }
}

impl Backend for Ipopt {
    fn name(&self) -> &'static str {
        "ipopt"
    }

    fn solve(&mut self, prob: &mut dyn BoxProblem, x: &mut [f64]) -> Report {
        let n = prob.dim();
        let exact = self.settings.hessian == HessianMode::Exact;
        let hess = if exact { DMatrix::zeros(n, n) } else { DMatrix::zeros(0, 0) };
        let mut nlp = BoxNlp { prob, exact, hess, hess_at: Vec::with_capacity(n), grad: vec![0.0; n] };
        let opts = self.options();
        let warm = if self.settings.warm_start { self.last.as_ref().filter(|w| w.x_l.len() == n) } else { None };
        let start = x.to_vec();
        let sol = solve(&mut nlp, x, warm, &opts);
        let outcome = outcome(sol.status);
        if outcome == Outcome::Failed || x.iter().any(|v| !v.is_finite()) {
            // Nothing usable came back: leave the caller's start in place.
            x.copy_from_slice(&start);
        }
        self.last = sol.status.is_success().then_some(sol.multipliers);
        let objective = if sol.objective.is_finite() { sol.objective } else { f64::NAN };
        Report { outcome, iterations: sol.iterations, evaluations: sol.evaluations, objective }
    }
}
