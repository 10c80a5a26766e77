//! OpEn's PANOC (Stella, Themelis, Sopasakis & Patrinos, CDC 2017; the `optimization_engine`
//! crate of Sopasakis et al.) as a [`Backend`] for any [`BoxProblem`]: the box as OpEn's
//! `Rectangle`, the cost and gradient closures calling the same [`BoxProblem::eval`] as the
//! native solver (same objective, same exact gradient; PANOC needs no curvature).
//!
//! Configured as OpEn's authors would for this problem:
//! - their code generator's defaults ([`OpenSettings`]): tolerance 1e-5, L-BFGS memory 10;
//! - the problem scaled first: the log-scaled variables (ω) are searched in ln-coordinates,
//!   the native backend's exact change of variables (`solver::log_scaled`), by default;
//! - the cache built once per dimension and reused by every solve (OpEn's `PANOCCache`; PANOC
//!   itself resets its L-BFGS memory and Lipschitz estimate at the start of each solve);
//! - warm-started from the `x` the seam passes (the planner's shifted previous solution);
//! - no restarts (OpEn's plain solve) unless `restarts` asks for them.
//!
//! Stopping rules compared. PANOC stops when ‖y − Π(y − γ∇f(y))‖₂ < `tolerance`, with the
//! step γ = 0.95/L from its backtracked Lipschitz estimate L: in gradient units that is a
//! projected-gradient norm below `tolerance`·L/0.95, so the rule loosens as the problem
//! stiffens. The native projected Newton stops when the unit-step projected gradient
//! max_i |y_i − Π(y_i − ∂_i f)| ≤ 1e-9 or the Newton decrement −gᵀd/2 ≤ 1e-13·(1 + |f|).
//! `planners/tests/it/open_agreement.rs` evaluates the native rule's projected gradient at
//! both backends' results.
//!
//! # Known limitation on this NLP: the closed-loop paper flight cuts into an obstacle
//!
//! Flown on the paper scenario, DNMPC with this backend comes within 0.240 m of an obstacle
//! axis of safety radius 0.5 (native: 0.477; both reach the targets, no failed solve). This
//! is a property of PANOC as OpEn 0.12 implements it, at its authors' defaults, on the exact-
//! penalty NLP (23) — not of this wrapper: PANOC sees the very objective and gradient native
//! minimises (same closures; the gradient matches central differences in the search
//! coordinates), the same warm start, the same box, and reports `Converged`.
//!
//! Mechanism. PANOC's step is γ = 0.95/L, L its Lipschitz estimate of ∇f, which only grows
//! within a run (doubled, ≤ 10 times an iteration, up to 1e9). Where an exact penalty is
//! active — velocity or inter-UAV, weight ω^(−α) ≈ 6e8 at ω ≈ 1.4e-6 — the curvature is ~1e7;
//! a step away it is ~10. A run that starts in, or steps into, that region keeps γ ≈ 1e-7, and
//! ‖γ·FPR‖ < 1e-5 is then met with gradients of up to ~1e-5·L ≈ 100 in the soft directions,
//! where the obstacle repulsion lives. In closed loop it feeds itself: PANOC's plans leave v
//! just above v_max (it stops before resolving that penalty), so the next warm start starts
//! in the stiff region. On the instance of step 85, UAV 3 (`planners/tests/it/open_stall.rs`):
//! the warm start overshoots v_max by 4e-4 (largest curvature > 1e6); PANOC stops after 2
//! iterations, 4e-4 from the start, at objective 15.21 where native (braking and sidestepping
//! at the box corner) reaches 3.90; at PANOC's point ∂f/∂σ_x = −19 (the obstacle's push),
//! the unit-step projected gradient is 0.5 (native stops at ≤ 1e-9) and the local curvature
//! 14, so its γ came from the start. From the same warm starts of the OpEn flight, PANOC ends
//! above native by > 1 % on 216 of 1686 solves, up to 4.1× on steps 75–120 where UAV 3 flies
//! into the obstacle at (−1, −1.45) (`sim/tests/it/open_flight.rs`); from native's flight, on 63
//! of 1689 (the 33 warm-started instances of `tests/data/paper_3uav_instances`, dumped from a
//! native flight, agree within 2.5e-4). Because PANOC returns the half step with the smallest ‖γ·FPR‖, not the lowest
//! cost, it can even end `Converged` above its own start (native flight, step 265, UAV 2:
//! 1.359 from 0.729). The same happens in the ln ω coordinate: on 9 solves of the OpEn flight
//! (steps 57–215) PANOC ends `Converged` with ω ≈ 0.01–0.03 (δω³ up to 2.7e3, up to 1e3×
//! native's objective), a penalty weight ω^(−α) of a few hundred instead of ~1e9.
//!
//! What does not help, measured on that instance (native 3.90): tolerance 1e-9 with 1000
//! iterations 15.15 (only 10 000 iterations at 1e-12 reach 4.01); ln-ω off 15.21; L-BFGS
//! memory 20 15.21; 3 restarts (re-estimating L) 11.27 at the 500-iteration cap. OpEn's AKKT tolerance
//! (`with_akkt_tolerance`) is an additional exit condition, γ-scaled as well, so it can only
//! lengthen such crawling runs. The ln-ω search is not the cause of the cut (ω is left where the warm
//! start put it, 1.43e-6 instead of native's 1e-6: the penalty weight is 1.7× lower, but the
//! obstacle term has no ω). OpEn's own route for constraints is its augmented-Lagrangian /
//! penalty outer loop with a growing penalty, a different formulation from eq. (23); not
//! done here. So the defaults stay OpEn's, and the benchmark reports the flight as it is.
//!
//! Allocation: nothing is allocated per solve except one vector of `dim` floats inside
//! OpEn (its Lipschitz estimator's workspace, made at each solve's start); the rest lives in
//! [`Panoc`] (`planners/tests/it/open_agreement.rs` counts it).

use super::settings::OpenSettings;
use crate::cost::Need;
use crate::solver::log_scaled::{LogBuffers, LogScaled};
use crate::solver::{Backend, BoxProblem, Outcome, Report};
use nalgebra::DMatrix;
use optimization_engine::constraints::Rectangle;
use optimization_engine::core::ExitStatus;
use optimization_engine::panoc::{PANOCCache, PANOCOptimizer};
use optimization_engine::{Problem, SolverError as OpenError};
use std::cell::{Cell, RefCell};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The OpEn PANOC backend, with every buffer for problems of one dimension.
#[derive(Debug)]
pub struct Panoc {
    settings: OpenSettings,
    cache: PANOCCache,
    scaling: LogBuffers,
    /// The point in search coordinates (ln ω for the log-scaled variables).
    y: Vec<f64>,
    /// The start in search coordinates, restored when PANOC returns nothing usable.
    start: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// The gradient argument of value-only evaluations (not read).
    scratch: Vec<f64>,
}

impl Panoc {
    /// A backend for problems of `dim` variables; `settings` must have passed
    /// [`OpenSettings::validate_at`] (OpEn panics on a zero tolerance or L-BFGS memory).
    pub fn new(dim: usize, settings: OpenSettings) -> Self {
        let cache = PANOCCache::new(dim, settings.tolerance, settings.lbfgs_memory);
        let buf = || vec![0.0; dim];
        Self { settings, cache, scaling: LogBuffers::new(dim), y: buf(), start: buf(), lo: buf(), hi: buf(), scratch: buf() }
    }

    pub fn settings(&self) -> &OpenSettings {
        &self.settings
    }
}

impl Backend for Panoc {
    fn name(&self) -> &'static str {
        "open"
    }

    fn solve(&mut self, prob: &mut dyn BoxProblem, x: &mut [f64]) -> Report {
        assert_eq!(x.len(), self.y.len(), "OpEn backend built for another dimension");
        // OpEn's Rectangle asserts lo ≤ hi (and NaN fails it), so does `clamp`: a recorded
        // failure, not a panic.
        prob.bounds(&mut self.lo, &mut self.hi);
        if self.lo.iter().zip(&self.hi).any(|(l, h)| l.is_nan() || h.is_nan() || l > h) {
            return Report { outcome: Outcome::Failed, iterations: 0, evaluations: 0, objective: f64::NAN };
        }
        if self.settings.log_scaled {
            let Self { settings, cache, scaling, y, start, lo, hi, scratch } = self;
            let mut scaled = LogScaled::new(prob, scaling);
            // Clamp in natural coordinates first: ln of a non-positive ω start is not finite.
            scaled.inner.bounds(lo, hi);
            for i in 0..x.len() {
                x[i] = x[i].clamp(lo[i], hi[i]);
            }
            scaled.to_inner(x, y);
            let report = panoc(settings, cache, &mut scaled, y, start, lo, hi, scratch);
            scaled.to_natural(y, x);
            report
        } else {
            let Self { settings, cache, y, start, lo, hi, scratch, .. } = self;
            y.copy_from_slice(x);
            let report = panoc(settings, cache, prob, y, start, lo, hi, scratch);
            x.copy_from_slice(y);
            report
        }
    }
}

/// Runs PANOC on `prob` from `y` (clamped into the box); `y` holds the result, or the clamped
/// start when PANOC fails.
fn panoc<P: BoxProblem + ?Sized>(
    settings: &OpenSettings,
    cache: &mut PANOCCache,
    prob: &mut P,
    y: &mut [f64],
    start: &mut [f64],
    lo: &mut [f64],
    hi: &mut [f64],
    scratch: &mut [f64],
) -> Report {
    prob.bounds(lo, hi);
    for i in 0..y.len() {
        y[i] = y[i].clamp(lo[i], hi[i]);
    }
    start.copy_from_slice(y);

    // OpEn takes the cost and the gradient as two `Fn` closures; both evaluate the one
    // problem, so it sits in a RefCell (they are never called re-entrantly).
    let evaluations = Cell::new(0u32);
    let shared = RefCell::new((prob, scratch, DMatrix::<f64>::zeros(0, 0)));
    let cost = |u: &[f64], c: &mut f64| {
        evaluations.set(evaluations.get() + 1);
        let (p, g, h) = &mut *shared.borrow_mut();
        *c = p.eval(u, Need::Value, g, h);
        Ok(())
    };
    let gradient = |u: &[f64], g: &mut [f64]| {
        evaluations.set(evaluations.get() + 1);
        let (p, _, h) = &mut *shared.borrow_mut();
        p.eval(u, Need::Gradient, g, h);
        Ok(())
    };
    let rectangle = Rectangle::new(Some(lo), Some(hi));
    let problem = Problem::new(&rectangle, gradient, cost);
    let mut optimizer =
        PANOCOptimizer::new(problem, cache).with_tolerance(settings.tolerance).with_max_iter(settings.max_iterations as usize);
    // OpEn reports non-finite values itself (as errors); a panic inside it is a failure too.
    let mut iterations = 0usize;
    let mut result = catch_unwind(AssertUnwindSafe(|| optimizer.solve(y)));
    for _ in 0..settings.restarts {
        // A restart re-estimates L at the new point; one that converges at once ends it.
        match &result {
            Ok(Ok(status)) if status.has_converged() && status.iterations() > 0 => iterations += status.iterations(),
            _ => break,
        }
        result = catch_unwind(AssertUnwindSafe(|| optimizer.solve(y)));
    }
    let evaluations = evaluations.get();
    match result {
        Ok(Ok(status)) => Report {
            outcome: outcome(status.exit_status()),
            iterations: u32::try_from(iterations + status.iterations()).unwrap_or(u32::MAX),
            evaluations,
            objective: status.cost_value(),
        },
        Ok(Err(e)) => {
            y.copy_from_slice(start);
            let outcome = if matches!(e, OpenError::NotFiniteComputation(_)) { Outcome::NonFinite } else { Outcome::Failed };
            Report { outcome, iterations: 0, evaluations, objective: f64::NAN }
        }
        Err(_) => {
            y.copy_from_slice(start);
            Report { outcome: Outcome::Failed, iterations: 0, evaluations, objective: f64::NAN }
        }
    }
}

/// OpEn's exit status as an [`Outcome`] (no time limit is set, so out-of-time cannot occur;
/// it would be a limit like the iteration cap).
pub fn outcome(status: ExitStatus) -> Outcome {
    match status {
        ExitStatus::Converged => Outcome::Converged,
        ExitStatus::NotConvergedIterations | ExitStatus::NotConvergedOutOfTime => Outcome::MaxIterations,
    }
}
