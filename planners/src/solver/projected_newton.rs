//! A projected Newton method for min f(y) subject to l ≤ y ≤ u (Bertsekas, SIAM J. Control
//! Optim. 20(2), 1982), with a Levenberg–Marquardt safeguard and a projected Armijo search
//! whose trials after the first model the penalty "walls" of the objective (see
//! `ProjectedNewton::line_search`).
//!
//! Why this method: the DNMPC program has only 3M + 1 variables and box constraints, its
//! objective is a sum of squares plus a few smooth terms, and the exact penalty makes it stiff
//! (penalty weights ω^(−α) up to 1e9). First-order methods crawl on such a problem; a Newton
//! step with a Gauss-Newton curvature model scales the stiff directions away and converges in
//! a handful of iterations, and the dense (3M + 1)² system is tiny. Per iteration: identify the
//! ε-active bounds (at a bound with the gradient pushing outward), solve the Newton system on
//! the free variables (Cholesky, regularised until positive definite), search along the
//! projection arc. Every trial is evaluated with gradient and curvature, so the accepted one
//! is the next iterate as it is (one evaluation per iteration when the Newton step is
//! accepted). All buffers are allocated once in [`ProjectedNewton::new`].

use crate::cost::Need;
use nalgebra::{Cholesky, DMatrix, DVector};

/// A box-constrained problem the solver can evaluate.
pub trait BoxProblem {
    fn dim(&self) -> usize;
    /// Lower and upper bounds of every variable.
    fn bounds(&self, lower: &mut [f64], upper: &mut [f64]);
    /// Value at y; with `need` ≥ Gradient fills `grad`, with Hessian also `hess` (a symmetric
    /// curvature model; it need not be positive definite).
    fn eval(&mut self, y: &[f64], need: Need, grad: &mut [f64], hess: &mut DMatrix<f64>) -> f64;
    /// Whether variable `i` is best searched in ln-coordinates (a positive variable spanning
    /// decades, like the penalty variable ω); backends may ignore it.
    fn log_scaled(&self, _i: usize) -> bool {
        false
    }
}

/// Stopping rules and limits.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Settings {
    pub max_iterations: u32,
    /// Converged when the projected gradient's largest component is below this.
    pub gradient_tolerance: f64,
    /// Converged when the Newton decrement −gᵀd/2 is below this times (1 + |f|).
    pub decrement_tolerance: f64,
    /// Armijo constant.
    pub armijo: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self { max_iterations: 100, gradient_tolerance: 1e-9, decrement_tolerance: 1e-13, armijo: 1e-4 }
    }
}

impl Settings {
    /// Rejects stopping rules the solver cannot run with; `prefix` is the field path (`solver.`).
    pub fn validate_at(&self, prefix: &str) -> Result<(), crate::error::FieldError> {
        use crate::error::FieldError;
        if self.max_iterations == 0 {
            return Err(FieldError::new(format!("{prefix}max_iterations"), "expected at least 1 iteration"));
        }
        for (name, v) in [("gradient_tolerance", self.gradient_tolerance), ("decrement_tolerance", self.decrement_tolerance)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(FieldError::new(format!("{prefix}{name}"), format!("expected a finite number ≥ 0, got {v}")));
            }
        }
        if !(self.armijo > 0.0 && self.armijo < 0.5) {
            return Err(FieldError::new(format!("{prefix}armijo"), format!("expected 0 < armijo < 0.5, got {}", self.armijo)));
        }
        Ok(())
    }
}

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    Converged,
    MaxIterations,
    /// No decrease along the Newton arc nor the gradient arc.
    Stalled,
    /// Converged in the objective, not in the gradient: the last few steps each decreased f by
    /// less than a relative tolerance (see `STAGNATION_DECREASE`), as at a kink of a penalty
    /// where the projected gradient cannot reach its tolerance.
    Stagnated,
    /// The objective or its gradient was not finite at the start.
    NonFinite,
    /// The solver reported an error outside its iterations (e.g. an invalid option, a
    /// panicking callback); the start is returned unchanged.
    Failed,
}

impl Outcome {
    /// Every outcome.
    pub const ALL: [Outcome; 6] =
        [Outcome::Converged, Outcome::MaxIterations, Outcome::Stalled, Outcome::Stagnated, Outcome::NonFinite, Outcome::Failed];

    /// The outcome's name in results and command output (`status` of `solve` and of the
    /// solver comparison's rows).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Converged => "converged",
            Self::MaxIterations => "max_iterations",
            Self::Stalled => "stalled",
            Self::Stagnated => "stagnated",
            Self::NonFinite => "non_finite",
            Self::Failed => "failed",
        }
    }

    /// Whether a stopping tolerance was met: converged, or stagnated at a penalty's kink.
    pub fn met_tolerance(self) -> bool {
        matches!(self, Self::Converged | Self::Stagnated)
    }
}

/// Result of one solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Report {
    pub outcome: Outcome,
    pub iterations: u32,
    pub evaluations: u32,
    pub objective: f64,
}

/// The largest projected gradient at which the start point may be declared converged by the
/// (relative) decrement test without a single step; see `solve`.
pub const ZERO_STEP_GRADIENT: f64 = 1e-6;

/// A point of the search with what the solver needs there.
#[derive(Debug, Clone)]
struct Point {
    y: Vec<f64>,
    f: f64,
    grad: Vec<f64>,
    hess: DMatrix<f64>,
}

impl Point {
    fn new(dim: usize) -> Self {
        Self { y: vec![0.0; dim], f: f64::NAN, grad: vec![0.0; dim], hess: DMatrix::zeros(dim, dim) }
    }

    /// Evaluates value, gradient and curvature at `self.y`.
    fn eval(&mut self, prob: &mut (impl BoxProblem + ?Sized)) {
        self.f = prob.eval(&self.y, Need::Hessian, &mut self.grad, &mut self.hess);
    }
}

/// The step of a variable held at its bound (within ε of it, the gradient pushing out): onto
/// that bound.
///
/// Why not zero (as before): a held variable that is not exactly at its bound then never gets
/// there, and the solve converges (by the decrement test, which sees only the free variables)
/// at a point that is not stationary. On the paper layouts a σ component held 5e-4 inside its
/// bound with gradient 0.018 ended a solve 3e-6 relative above the optimum.
fn held_step(g: f64, y: f64, lower: f64, upper: f64) -> f64 {
    if g > 0.0 {
        lower - y
    } else {
        upper - y
    }
}

/// Solver with preallocated buffers for problems of one dimension.
#[derive(Debug, Clone)]
pub struct ProjectedNewton {
    pub settings: Settings,
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// The current iterate.
    cur: Point,
    /// The trial point being evaluated, and the best accepted trial of this iteration.
    trial: Point,
    best: Point,
    free: Vec<bool>,
    work: DMatrix<f64>,
    step: DVector<f64>,
    /// The trial's displacement from the current iterate.
    delta: Vec<f64>,
    /// The Levenberg–Marquardt shift μ the last Newton direction needed (0: none, or the
    /// scaled gradient direction); see `line_search`.
    shift: f64,
}

/// How much faster than its model the objective may fall along an accepted full step before
/// the search tries the doubled step (see `line_search`).
const EXTRAPOLATE_RATIO: f64 = 1.1;

/// Trials per line search (each one objective evaluation).
const MAX_TRIALS: u32 = 60;

/// The stagnation test: a solve whose last `STAGNATION_ITERATIONS` accepted steps each
/// decreased f by at most `STAGNATION_DECREASE`·(1 + |f|) ends as [`Outcome::Stagnated`].
///
/// Why: the obstacle term's velocity factor 1 + λ·max(0, −(v − c_v)·n) has a kink, and where
/// the optimum lies on it (a UAV inside a safety radius, moving tangentially) the gradient
/// jumps there and the projected-gradient test cannot be met. The Newton step, whose model
/// does not see the kink, crosses it every iteration, the search cuts it back, and the iterates
/// creep along the kink: on the 48 paper layouts such solves (main's solver: 154 at the cap)
/// decreased f by 1–7e-10 relative per iteration for ~90 iterations up to the cap, ~6e-8
/// relative in all. Smooth Newton convergence passes through such decreases in one or two
/// iterations, so ten in a row mark the creep. Looser settings stopped too early: with 1e-9 and
/// 5 (or 10, or 20) iterations, two of 3663 instances of two layouts ended 1.5e-6 relative
/// above main's result, which crept on and then sped up; with 1e-10 and 10 none did.
const STAGNATION_DECREASE: f64 = 1e-10;
const STAGNATION_ITERATIONS: u32 = 10;

/// The smallest fraction of the arc step a wall fit may propose (see `wall_fit`).
const WALL_MIN_FRACTION: f64 = 0.01;

impl ProjectedNewton {
    pub fn new(dim: usize, settings: Settings) -> Self {
        Self {
            settings,
            lower: vec![0.0; dim],
            upper: vec![0.0; dim],
            cur: Point::new(dim),
            trial: Point::new(dim),
            best: Point::new(dim),
            free: vec![true; dim],
            work: DMatrix::zeros(dim, dim),
            step: DVector::zeros(dim),
            delta: vec![0.0; dim],
            shift: 0.0,
        }
    }

    pub fn dim(&self) -> usize {
        self.cur.y.len()
    }

    /// Minimises `prob` from `y` (projected into the box first); `y` holds the result.
    pub fn solve(&mut self, prob: &mut (impl BoxProblem + ?Sized), y: &mut [f64]) -> Report {
        let n = self.dim();
        assert_eq!(prob.dim(), n, "solver built for another dimension");
        prob.bounds(&mut self.lower, &mut self.upper);
        for i in 0..n {
            self.cur.y[i] = y[i].clamp(self.lower[i], self.upper[i]);
        }
        let mut evaluations = 1;
        self.cur.eval(prob);
        let report = |outcome, iterations, evaluations, cur: &Point, y: &mut [f64]| {
            y.copy_from_slice(&cur.y);
            Report { outcome, iterations, evaluations, objective: cur.f }
        };
        if !self.cur.f.is_finite() || self.cur.grad.iter().any(|g| !g.is_finite()) {
            return report(Outcome::NonFinite, 0, evaluations, &self.cur, y);
        }
        let s = self.settings;
        // Consecutive iterations whose decrease was below `STAGNATION_DECREASE`.
        let mut slow = 0;
        for it in 0..s.max_iterations {
            let f = self.cur.f;
            let pg = self.projected_gradient();
            if pg <= s.gradient_tolerance {
                return report(Outcome::Converged, it, evaluations, &self.cur, y);
            }
            self.mark_free(pg.min(1e-3));
            let decrement = self.newton_direction();
            // The decrement test is relative to |f|. At the start point with a large projected
            // gradient, that is no evidence of an optimum: with a huge term in f (δ = 1e300
            // made f ≈ 1e282) every decrement is "small" and the warm start came back
            // unchanged as "converged" after 0 iterations. There, take the step instead.
            let start_unproven = it == 0 && pg > ZERO_STEP_GRADIENT;
            if decrement <= s.decrement_tolerance * (1.0 + f.abs()) && !start_unproven {
                return report(Outcome::Converged, it, evaluations, &self.cur, y);
            }
            let (mut accepted, evals) = self.line_search(prob);
            evaluations += evals;
            if !accepted {
                // Fall back to the scaled gradient arc once.
                self.gradient_direction();
                let (a, e) = self.line_search(prob);
                evaluations += e;
                accepted = a;
            }
            if !accepted {
                return report(Outcome::Stalled, it, evaluations, &self.cur, y);
            }
            // The accepted trial was evaluated with its curvature: it becomes the iterate.
            std::mem::swap(&mut self.cur, &mut self.best);
            // No change in f: converged to rounding (or at a kink of a penalty, where the
            // projected gradient need not reach its tolerance).
            if (f - self.cur.f).abs() <= 1e-15 * (1.0 + self.cur.f.abs()) {
                return report(Outcome::Converged, it + 1, evaluations, &self.cur, y);
            }
            // Creeping along a kink (see `STAGNATION_DECREASE`): stop, as its own outcome.
            slow = if f - self.cur.f <= STAGNATION_DECREASE * (1.0 + self.cur.f.abs()) { slow + 1 } else { 0 };
            if slow >= STAGNATION_ITERATIONS {
                return report(Outcome::Stagnated, it + 1, evaluations, &self.cur, y);
            }
        }
        report(Outcome::MaxIterations, s.max_iterations, evaluations, &self.cur, y)
    }

    /// max_i |y_i − P(y_i − g_i)|.
    fn projected_gradient(&self) -> f64 {
        let (y, g) = (&self.cur.y, &self.cur.grad);
        (0..y.len()).map(|i| (y[i] - (y[i] - g[i]).clamp(self.lower[i], self.upper[i])).abs()).fold(0.0, f64::max)
    }

    /// A variable is held at its bound when within `eps` of it with the gradient pushing out.
    fn mark_free(&mut self, eps: f64) {
        let (y, g) = (&self.cur.y, &self.cur.grad);
        for i in 0..y.len() {
            let at_lower = y[i] <= self.lower[i] + eps && g[i] > 0.0;
            let at_upper = y[i] >= self.upper[i] - eps && g[i] < 0.0;
            self.free[i] = !(at_lower || at_upper);
        }
    }

    /// Newton step on the free variables (onto their bound on the held ones, see
    /// [`held_step`]); returns −gᵀd/2.
    fn newton_direction(&mut self) -> f64 {
        let n = self.dim();
        let (hess, grad) = (&self.cur.hess, &self.cur.grad);
        let max_diag = (0..n).map(|i| hess[(i, i)].abs()).fold(0.0, f64::max).max(1e-300);
        let mut mu = 0.0;
        loop {
            self.work.copy_from(hess);
            for i in 0..n {
                if self.free[i] {
                    self.work[(i, i)] += mu;
                    self.step[i] = -grad[i];
                } else {
                    for j in 0..n {
                        self.work[(i, j)] = 0.0;
                        self.work[(j, i)] = 0.0;
                    }
                    self.work[(i, i)] = 1.0;
                    self.step[i] = held_step(grad[i], self.cur.y[i], self.lower[i], self.upper[i]);
                }
            }
            let m = std::mem::replace(&mut self.work, DMatrix::zeros(0, 0));
            let chol = Cholesky::new_unchecked(m);
            let ok = (0..n).all(|i| {
                let d = chol.l_dirty()[(i, i)];
                d.is_finite() && d > 0.0
            });
            if ok {
                chol.solve_mut(&mut self.step);
            }
            self.work = chol.unpack_dirty();
            if ok && self.step.iter().all(|d| d.is_finite()) {
                self.shift = mu;
                break;
            }
            mu = if mu == 0.0 { 1e-10 * max_diag } else { mu * 10.0 };
            if mu > 1e20 * max_diag {
                self.gradient_direction();
                break;
            }
        }
        -0.5 * (0..n).map(|i| self.cur.grad[i] * self.step[i]).sum::<f64>()
    }

    /// d = −g / max(H_ii, tiny) on the free variables, onto their bound on the held ones.
    fn gradient_direction(&mut self) {
        self.shift = 0.0;
        for i in 0..self.dim() {
            let hii = self.cur.hess[(i, i)].abs().max(1e-12);
            let (g, y) = (self.cur.grad[i], self.cur.y[i]);
            self.step[i] = if self.free[i] { -g / hii } else { held_step(g, y, self.lower[i], self.upper[i]) };
        }
    }

    /// Sets `trial.y` = P(y + t·d) and `delta` = trial.y − y; returns gᵀΔ.
    fn arc_point(&mut self, t: f64) -> f64 {
        let mut slope = 0.0;
        for i in 0..self.dim() {
            let yi = self.cur.y[i];
            self.trial.y[i] = (yi + t * self.step[i]).clamp(self.lower[i], self.upper[i]);
            self.delta[i] = self.trial.y[i] - yi;
            slope += self.cur.grad[i] * self.delta[i];
        }
        slope
    }

    /// ΔᵀHΔ at the current iterate (H the curvature model).
    fn model_curvature(&self) -> f64 {
        let n = self.dim();
        (0..n).map(|i| self.delta[i] * (0..n).map(|k| self.cur.hess[(i, k)] * self.delta[k]).sum::<f64>()).sum()
    }

    /// The search along the direction in `step`: on success `best` holds the accepted point,
    /// evaluated with its curvature (so an accepted trial is the next iterate without another
    /// evaluation). Returns (whether a trial was accepted, evaluations).
    ///
    /// Why not plain halving: the penalty terms make the objective piecewise — a velocity or
    /// distance penalty that is inactive at y contributes nothing to the curvature model, and
    /// with weight ω^(−α) ≈ 1e9 it rises like a wall once the step activates it. The Newton
    /// step from the inactive side runs far into the wall, halving needs many trials to get
    /// back in front of it, lands short of it, and the next iteration does the same again
    /// (such trials dominate the evaluations; docs/performance.md). So the first trial is
    /// the Newton arc point P(y + d); when it fails, the segment ψ(s) = f(y + s·Δ), s ∈ [0, 1],
    /// to it is modelled as the quadratic model plus a one-sided wall, ψ(s) ≈ q(s) +
    /// K·max(0, s − s_w)², whose two unknowns (K, s_w) follow from the trial's value and slope
    /// (the trial is evaluated with its gradient anyway); the next trial is the arc point at
    /// s*·t, s* that model's minimiser, just past the wall, where the following Newton step
    /// sees the now active penalty's curvature. (The trials stay on the projected arc: where
    /// the projection bends it, the segment to a trial can be nearly orthogonal to the
    /// gradient and searching along it made no progress.) Where the fit does not apply (the
    /// trial is not above the model, or is not steeper), t is halved as before.
    ///
    /// And when the full step is accepted with the objective falling faster than the model
    /// predicted (ρ ≥ 1.1: along ln ω the term δ·ω^β is exponential and the Newton step is
    /// −1/β whatever the distance, so a cold start would take dozens of iterations of one third
    /// each), the doubled arc step is tried while it keeps improving.
    ///
    /// The doubled steps are also tried after an accepted full step that needed a shift μ
    /// (an indefinite curvature model), up to the unshifted model's minimiser along the step,
    /// −gᵀΔ/ΔᵀHΔ (unbounded where the model has no positive curvature along it): there the
    /// shift, not the model, set the step's length. An active exact penalty makes the model
    /// indefinite: ω^(−α)·r² has, in (r, ln ω), the Hessian determinant −2α²r²ω^(−2α) < 0, and
    /// near ω's lower bound the objective falls almost linearly in ln ω towards an optimum
    /// decades of ω up (the penalty weight that balances δ·ω^β). The shift, 1e-10 of the
    /// largest diagonal (a wall's σ curvature, ~1e7), is ~1e3 times the ln ω curvature, so
    /// each step moved ln ω by ~5e-4 and matched its model (ρ ≈ 1, no doubling), and f fell by
    /// 1e-10 to 6e-8 relative per iteration (above the stagnation test's threshold) up to the
    /// iteration cap: on the 48 paper layouts 19 of the 31 solves at the cap did so, ending
    /// 2e-7 to 3e-3 relative above the point this search reaches in 13 to 60 iterations.
    ///
    /// `planners/tests/it/native_objective_baseline.rs` holds every objective on the 36 paper instances to
    /// its recorded baseline (within 1e-11 relative); the evaluation counts are in
    /// docs/performance.md.
    fn line_search(&mut self, prob: &mut (impl BoxProblem + ?Sized)) -> (bool, u32) {
        let f = self.cur.f;
        let armijo = self.settings.armijo;
        let mut t = 1.0;
        let mut slope = self.arc_point(t);
        let mut evals = 0;
        let mut first = true;
        while evals < MAX_TRIALS {
            if slope.is_nan() || slope >= 0.0 {
                return (false, evals);
            }
            let curv = self.model_curvature().max(0.0);
            evals += 1;
            self.trial.eval(prob);
            let ft = self.trial.f;
            if ft.is_finite() && ft <= f + armijo * slope {
                std::mem::swap(&mut self.trial, &mut self.best);
                if first {
                    let predicted = -(slope + 0.5 * curv);
                    if predicted > 0.0 && f - ft >= EXTRAPOLATE_RATIO * predicted {
                        evals += self.extrapolate(prob, f64::INFINITY);
                    } else if self.shift > 0.0 {
                        // The shift, not the model, set this step's length: search on up to
                        // the unshifted model's minimiser along the step.
                        let t_model = if curv > 0.0 { -slope / curv } else { f64::INFINITY };
                        if t_model >= 2.0 {
                            evals += self.extrapolate(prob, t_model);
                        }
                    }
                }
                return (true, evals);
            }
            first = false;
            let c = if ft.is_finite() { self.wall_fit(slope, curv) } else { None };
            t *= c.unwrap_or(0.5);
            slope = self.arc_point(t);
        }
        (false, evals)
    }

    /// The minimiser s* ∈ (0, 1) of q(s) + K·max(0, s − s_w)² on the segment to the rejected
    /// trial (see `line_search`), q(s) = f + a·s + b·s²/2 with a = gᵀΔ, b = ΔᵀHΔ; `None` where
    /// the trial's value and slope do not fit such a wall.
    fn wall_fit(&self, a: f64, b: f64) -> Option<f64> {
        let ft = self.trial.f;
        let slope_t: f64 = (0..self.dim()).map(|i| self.trial.grad[i] * self.delta[i]).sum();
        // Excess of value and slope at s = 1 over the model: K(1 − s_w)² and 2K(1 − s_w).
        let excess = ft - (self.cur.f + a + 0.5 * b);
        let excess_slope = slope_t - (a + b);
        if !(excess > 0.0 && excess_slope > 0.0 && slope_t.is_finite()) {
            return None;
        }
        let width = 2.0 * excess / excess_slope; // 1 − s_w
        let k = excess_slope * excess_slope / (4.0 * excess);
        let s_wall = 1.0 - width;
        // A wall that starts at or behind the current point is no quadratic wall in front of
        // it but a kink there (the obstacle term's velocity factor λ·max(0, −(v − c_v)·n) has
        // one): the objective rises with a slope jump right away, the fit's minimiser is ~0,
        // and the steps it took (clamped to 1e-12 of the arc) made no progress, iteration after
        // iteration, until the cap. There halving applies.
        if s_wall.is_nan() || s_wall <= 0.0 {
            return None;
        }
        // Stationary point on the wall side; if the model's own minimiser comes before the
        // wall, that one.
        let s = if b > 0.0 && -a / b <= s_wall { -a / b } else { (2.0 * k * s_wall - a) / (b + 2.0 * k) };
        // At most a factor 100 per trial: a fit that is off costs one more trial, not a step
        // too short to make progress.
        s.is_finite().then_some(s.clamp(WALL_MIN_FRACTION, 0.9))
    }

    /// After an accepted full step, tries P(y + t·d) for t = 2, 4, … up to `t_max` while the
    /// objective keeps falling; `best` holds the best point. Returns the evaluations.
    fn extrapolate(&mut self, prob: &mut (impl BoxProblem + ?Sized), t_max: f64) -> u32 {
        let mut evals = 0;
        let mut t = 1.0;
        while evals < MAX_TRIALS {
            t *= 2.0;
            if t > t_max {
                break;
            }
            self.arc_point(t);
            if self.trial.y == self.best.y {
                break;
            }
            evals += 1;
            self.trial.eval(prob);
            if self.trial.f.is_nan() || self.trial.f >= self.best.f {
                break;
            }
            std::mem::swap(&mut self.trial, &mut self.best);
        }
        evals
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock in a box whose optimum is on the boundary.
    struct Rosen;
    impl BoxProblem for Rosen {
        fn dim(&self) -> usize {
            2
        }
        fn bounds(&self, l: &mut [f64], u: &mut [f64]) {
            l.copy_from_slice(&[-2.0, -2.0]);
            u.copy_from_slice(&[0.5, 2.0]);
        }
        fn eval(&mut self, y: &[f64], need: Need, g: &mut [f64], h: &mut DMatrix<f64>) -> f64 {
            let (a, b) = (y[0], y[1]);
            if need >= Need::Gradient {
                g[0] = -2.0 * (1.0 - a) - 400.0 * a * (b - a * a);
                g[1] = 200.0 * (b - a * a);
            }
            if need >= Need::Hessian {
                h[(0, 0)] = 2.0 - 400.0 * (b - 3.0 * a * a);
                h[(0, 1)] = -400.0 * a;
                h[(1, 0)] = -400.0 * a;
                h[(1, 1)] = 200.0;
            }
            (1.0 - a).powi(2) + 100.0 * (b - a * a).powi(2)
        }
    }

    #[test]
    fn finds_the_constrained_rosenbrock_optimum() {
        let mut s = ProjectedNewton::new(2, Settings::default());
        let mut y = [-1.2, 1.0];
        let r = s.solve(&mut Rosen, &mut y);
        assert_eq!(r.outcome, Outcome::Converged, "{r:?}");
        // With a ≤ 0.5 the optimum is a = 0.5, b = 0.25.
        assert!((y[0] - 0.5).abs() < 1e-8 && (y[1] - 0.25).abs() < 1e-8, "{y:?}");
    }

    /// f = A·ω³ + (σ − 1)², ω ∈ [1e-6, 1], with A = 1e300 (as δ = 1e300 makes the DNMPC
    /// objective): |f| ≈ 1e282 hides every decrement, so the old relative test declared the
    /// start σ = 0 (gradient −2) converged after 0 iterations.
    struct Swamped;
    impl BoxProblem for Swamped {
        fn dim(&self) -> usize {
            2
        }
        fn bounds(&self, l: &mut [f64], u: &mut [f64]) {
            l.copy_from_slice(&[-10.0, 1e-6]);
            u.copy_from_slice(&[10.0, 1.0]);
        }
        fn eval(&mut self, y: &[f64], need: Need, g: &mut [f64], h: &mut DMatrix<f64>) -> f64 {
            let (s, w) = (y[0], y[1]);
            if need >= Need::Gradient {
                g[0] = 2.0 * (s - 1.0);
                g[1] = 3e300 * w * w;
            }
            if need >= Need::Hessian {
                h.fill(0.0);
                h[(0, 0)] = 2.0;
                h[(1, 1)] = 6e300 * w;
            }
            1e300 * w.powi(3) + (s - 1.0).powi(2)
        }
    }

    #[test]
    fn a_swamping_term_does_not_make_the_start_converged() {
        let mut s = ProjectedNewton::new(2, Settings::default());
        let mut y = [0.0, 1e-6];
        let r = s.solve(&mut Swamped, &mut y);
        assert!(!(r.outcome == Outcome::Converged && r.iterations == 0), "start declared converged: {r:?}");
        assert!(r.outcome != Outcome::Converged || (y[0] - 1.0).abs() < 1e-6, "{r:?} at {y:?}");
    }

    /// f = (a − 2)² + (b − 0.3)² on a ∈ [−1, 1]: started 5e-4 below the bound a = 1 (with the
    /// gradient pushing out, so a is held), the solve must still end on the bound.
    struct NearBound;
    impl BoxProblem for NearBound {
        fn dim(&self) -> usize {
            2
        }
        fn bounds(&self, l: &mut [f64], u: &mut [f64]) {
            l.copy_from_slice(&[-1.0, -1.0]);
            u.copy_from_slice(&[1.0, 1.0]);
        }
        fn eval(&mut self, y: &[f64], need: Need, g: &mut [f64], h: &mut DMatrix<f64>) -> f64 {
            if need >= Need::Gradient {
                g[0] = 2.0 * (y[0] - 2.0);
                g[1] = 2.0 * (y[1] - 0.3);
            }
            if need >= Need::Hessian {
                h.fill(0.0);
                h[(0, 0)] = 2.0;
                h[(1, 1)] = 2.0;
            }
            (y[0] - 2.0).powi(2) + (y[1] - 0.3).powi(2)
        }
    }

    #[test]
    fn a_held_variable_near_its_bound_is_moved_onto_it() {
        let mut s = ProjectedNewton::new(2, Settings::default());
        let mut y = [1.0 - 5e-4, 0.0];
        let r = s.solve(&mut NearBound, &mut y);
        assert_eq!(r.outcome, Outcome::Converged, "{r:?}");
        assert_eq!(y[0], 1.0, "{y:?}");
        assert!((y[1] - 0.3).abs() < 1e-12, "{y:?}");
    }

    /// f = (a − 2)² + b² + 10·max(0, a − b): the exact penalty puts the minimum on the kink
    /// a = b, at (1, 1) (there the smooth gradient (−2, 2) is balanced by 0.2 of the penalty's
    /// (10, −10)). The curvature model never sees the kink, so the Newton step crosses it every
    /// iteration and the search cuts it back: the iterates creep along the kink with shrinking
    /// decreases and the projected gradient (≥ 2 at every point near the kink) never meets its
    /// tolerance. The solve must end as `Stagnated` near (1, 1), not at the iteration cap.
    struct Kink;
    impl BoxProblem for Kink {
        fn dim(&self) -> usize {
            2
        }
        fn bounds(&self, l: &mut [f64], u: &mut [f64]) {
            l.copy_from_slice(&[-10.0, -10.0]);
            u.copy_from_slice(&[10.0, 10.0]);
        }
        fn eval(&mut self, y: &[f64], need: Need, g: &mut [f64], h: &mut DMatrix<f64>) -> f64 {
            let active = y[0] > y[1];
            if need >= Need::Gradient {
                g[0] = 2.0 * (y[0] - 2.0) + if active { 10.0 } else { 0.0 };
                g[1] = 2.0 * y[1] - if active { 10.0 } else { 0.0 };
            }
            if need >= Need::Hessian {
                h.fill(0.0);
                h[(0, 0)] = 2.0;
                h[(1, 1)] = 2.0;
            }
            (y[0] - 2.0).powi(2) + y[1].powi(2) + 10.0 * (y[0] - y[1]).max(0.0)
        }
    }

    #[test]
    fn creeping_along_a_penalty_kink_ends_as_stagnated() {
        let mut s = ProjectedNewton::new(2, Settings::default());
        let mut y = [-1.0, 3.0];
        let r = s.solve(&mut Kink, &mut y);
        assert_eq!(r.outcome, Outcome::Stagnated, "{r:?} at {y:?}");
        assert!(r.iterations < Settings::default().max_iterations, "{r:?}");
        assert!((y[0] - 1.0).abs() < 1e-3 && (y[1] - 1.0).abs() < 1e-3, "{r:?} at {y:?}");
        assert!((r.objective - 2.0).abs() < 1e-5, "{r:?}");
    }

    /// f = 1 + K·e^(−1.5s)·x² − λx + δ·e^(3s), s = ln ω ∈ [ln 1e-6, 0]: an active exact
    /// penalty ω^(−α)·x² (α = 1.5) against a pull λ, and the δ·ω^β term, searched in ln ω as the
    /// native backend does. Its Hessian is indefinite near ω's lower bound (the penalty is not
    /// convex in (x, ln ω)), and the reduced objective 1 − λ²·e^(1.5s)/(4K) + δ·e^(3s) falls
    /// almost linearly in s up to its minimiser, e^(1.5s*) = λ²/(8Kδ), s* = −9. The shift that
    /// makes the Newton system positive definite set every step in s (~5e-4 at the start), and
    /// without searching on the solve crept to the iteration cap at s ≈ −13.8, 4.6e-4 above
    /// the optimum; it must converge at s*.
    struct ShiftedCreep;
    const CREEP_K: f64 = 1e-2;
    const CREEP_LAMBDA: f64 = 5.16;
    fn creep_delta() -> f64 {
        CREEP_LAMBDA * CREEP_LAMBDA / (8.0 * CREEP_K * (1.5f64 * -9.0).exp())
    }
    impl BoxProblem for ShiftedCreep {
        fn dim(&self) -> usize {
            2
        }
        fn bounds(&self, l: &mut [f64], u: &mut [f64]) {
            l.copy_from_slice(&[-1.0, 1e-6f64.ln()]);
            u.copy_from_slice(&[1.0, 0.0]);
        }
        fn eval(&mut self, y: &[f64], need: Need, g: &mut [f64], h: &mut DMatrix<f64>) -> f64 {
            let (x, s) = (y[0], y[1]);
            let (w, d) = (CREEP_K * (-1.5 * s).exp(), creep_delta() * (3.0 * s).exp());
            if need >= Need::Gradient {
                g[0] = 2.0 * w * x - CREEP_LAMBDA;
                g[1] = -1.5 * w * x * x + 3.0 * d;
            }
            if need >= Need::Hessian {
                h[(0, 0)] = 2.0 * w;
                h[(0, 1)] = -3.0 * w * x;
                h[(1, 0)] = -3.0 * w * x;
                h[(1, 1)] = 2.25 * w * x * x + 9.0 * d;
            }
            1.0 + w * x * x - CREEP_LAMBDA * x + d
        }
    }

    #[test]
    fn a_shift_limited_step_in_an_indefinite_model_is_searched_on() {
        let mut s = ProjectedNewton::new(2, Settings::default());
        let mut y = [0.0, 1e-6f64.ln()];
        let r = s.solve(&mut ShiftedCreep, &mut y);
        assert!(r.outcome.met_tolerance(), "{r:?} at {y:?}");
        assert!((y[1] + 9.0).abs() < 1e-3, "{r:?} at {y:?}");
    }
}
