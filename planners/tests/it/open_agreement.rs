//! The OpEn PANOC backend against the native one on the 36 single-UAV instances dumped from a
//! paper-scenario run, from the same start (the instance's warm start, else the cold start).
//! Both objectives are re-evaluated by the same code at the returned points, and so is the
//! native stopping rule's measure (the projected gradient in the native search coordinates,
//! ln ω for ω) at both results.
//!
//! - With OpEn's recommended settings (the defaults: ‖γ·FPR‖ < 1e-5, L-BFGS memory 10) every
//!   solve must end usable, and on the 33 warm-started instances agree with native within
//!   1e-3 relative (or be lower). On the 3 cold starts (ω = 1, δω³ = 1e8) PANOC's Lipschitz
//!   estimate is huge, its step γ tiny, and the FPR test is met far from the optimum: those
//!   gaps are recorded, not asserted.
//! - With a tight rule (1e-9, 3 restarts re-estimating L) all 36 must agree within 1e-3: the
//!   backend solves the same problem, the gaps above are its stopping rule.
//!
//! The figures (gaps, outcomes, iterations, evaluations, per-solve times of both backends in
//! this one process, PANOC in natural ω for comparison) are written to
//! `$CARGO_TARGET_TMPDIR/open_agreement.txt`, not printed. The two ignored tests solve every
//! instance with one backend only, for instruction counts under callgrind.
#![cfg(feature = "open")]

use planners::cost::Need;
use planners::nlp::objective::evaluate;
use planners::nlp::solve::{cold_start, UavNlp};
use planners::nlp::{Instance, Workspace};
use planners::open_panoc::{OpenSettings, Panoc};
use planners::solver::log_scaled::{LogBuffers, LogScaled};
use planners::solver::{Backend, BoxProblem, Native, Outcome, Report, Settings};
use std::path::Path;
use std::time::Instant;

const REL_TOL: f64 = 1e-3;

fn instances() -> Vec<(String, Instance)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/paper_3uav_instances");
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    files.into_iter().map(|f| (f.file_name().unwrap().to_string_lossy().into_owned(), Instance::load(&f).unwrap())).collect()
}

fn start(inst: &Instance) -> Vec<f64> {
    inst.warm_start.clone().unwrap_or_else(|| cold_start(inst))
}

/// One solve from the instance's start: the point, the report, the wall time in seconds.
fn solve(inst: &Instance, ws: &mut Workspace, backend: &mut dyn Backend) -> (Vec<f64>, Report, f64) {
    let mut x = start(inst);
    let t = Instant::now();
    let report = backend.solve(&mut UavNlp { inst, ws }, &mut x);
    (x, report, t.elapsed().as_secs_f64())
}

/// max_i |y_i − Π(y_i − ∂f/∂y_i)| in the native search coordinates (ln ω for ω): the measure
/// the native backend stops on (≤ 1e-9, or a small Newton decrement).
fn native_projected_gradient(inst: &Instance, ws: &mut Workspace, x: &[f64]) -> f64 {
    let n = x.len();
    let mut nlp = UavNlp { inst, ws };
    let mut buf = LogBuffers::new(n);
    let mut scaled = LogScaled::new(&mut nlp, &mut buf);
    let (mut lo, mut hi, mut y, mut g) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    scaled.bounds(&mut lo, &mut hi);
    scaled.to_inner(x, &mut y);
    scaled.eval(&y, Need::Gradient, &mut g, &mut nalgebra::DMatrix::zeros(0, 0));
    (0..n).map(|i| (y[i] - (y[i] - g[i]).clamp(lo[i], hi[i])).abs()).fold(0.0, f64::max)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Repetitions of each solve for the time medians (alternating the backends).
const REPS: usize = 9;

#[test]
fn open_agrees_with_the_native_backend_on_the_paper_instances() {
    let all = instances();
    assert_eq!(all.len(), 36);
    let natural = OpenSettings { log_scaled: false, ..OpenSettings::default() };
    let (mut t_native, mut t_open, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    let (mut max_gap, mut max_gap_natural, mut open_lower, mut native_lower) = (0.0f64, 0.0f64, 0, 0);
    let (mut bad, mut lines) = (Vec::new(), Vec::new());
    for (name, inst) in &all {
        let dim = inst.params.dim();
        let mut ws = Workspace::for_instance(inst);
        let mut native = Native::new(dim, Settings::default());
        let mut open = Panoc::new(dim, OpenSettings::default());
        let (mut tn, mut to) = (Vec::new(), Vec::new());
        let (mut xn, mut rn, mut xo, mut ro) = (Vec::new(), None, Vec::new(), None);
        for _ in 0..REPS {
            let (x, r, t) = solve(inst, &mut ws, &mut native);
            (xn, rn) = (x, Some(r));
            tn.push(t);
            let (x, r, t) = solve(inst, &mut ws, &mut open);
            (xo, ro) = (x, Some(r));
            to.push(t);
        }
        let (rn, ro) = (rn.unwrap(), ro.unwrap());
        let (tn, to) = (median(tn), median(to));
        t_native.push(tn);
        t_open.push(to);
        ratios.push(to / tn);
        let fn_ = evaluate(inst, &xn, Need::Value, &mut ws);
        let fo = evaluate(inst, &xo, Need::Value, &mut ws);
        let (pgn, pgo) = (native_projected_gradient(inst, &mut ws, &xn), native_projected_gradient(inst, &mut ws, &xo));
        let (xa, ra, _) = solve(inst, &mut ws, &mut Panoc::new(dim, natural));
        let fa = evaluate(inst, &xa, Need::Value, &mut ws);
        let gap = (fo - fn_) / fn_.abs().max(1e-12);
        let gap_natural = (fa - fn_) / fn_.abs().max(1e-12);
        max_gap = max_gap.max(gap.abs());
        max_gap_natural = max_gap_natural.max(gap_natural.abs());
        if fn_ < fo {
            native_lower += 1;
        } else if fo < fn_ {
            open_lower += 1;
        }
        lines.push(format!(
            "{name}: native {fn_:.9e} ({:?}, {} it, {} ev, pg {pgn:.1e}, {tn:.2e} s)  open {fo:.9e} ({:?}, {} it, {} ev, pg {pgo:.1e}, {to:.2e} s)  \
             rel gap {gap:+.2e}  | open in natural ω: {:?}, {} it, rel gap {gap_natural:+.2e}",
            rn.outcome, rn.iterations, rn.evaluations, ro.outcome, ro.iterations, ro.evaluations, ra.outcome, ra.iterations
        ));
        let usable = fo.is_finite() && !matches!(ro.outcome, Outcome::Failed | Outcome::NonFinite);
        if !usable || (inst.warm_start.is_some() && !(gap.abs() <= REL_TOL || fo < fn_)) {
            bad.push(lines.last().unwrap().clone());
        }
        // The reported objective is the objective at the returned point.
        assert!((ro.objective - fo).abs() <= 1e-9 * fo.abs().max(1.0), "{name}: reported {} vs {fo}", ro.objective);
    }
    let summary = format!(
        "instances {}\nmax |relative gap| open vs native {max_gap:.3e} (open in natural ω: {max_gap_natural:.3e})\n\
         native lower {native_lower}, open lower {open_lower}, equal {}\n\
         per-solve time, median over instances of the median of {REPS} solves: native {:.3e} s, open {:.3e} s; \
         median per-instance ratio open/native {:.2}\n\n{}\n",
        all.len(),
        all.len() - native_lower - open_lower,
        median(t_native),
        median(t_open),
        median(ratios),
        lines.join("\n")
    );
    let _ = std::fs::write(Path::new(env!("CARGO_TARGET_TMPDIR")).join("open_agreement.txt"), &summary);
    assert!(
        bad.is_empty(),
        "OpEn unusable, or above native by more than {REL_TOL} relative from a warm start:\n{}\n\n{summary}",
        bad.join("\n")
    );
    assert_eq!(all.iter().filter(|(_, i)| i.warm_start.is_none()).count(), 3, "the cold starts are the three step-0 instances");
}

/// The tight rule: every instance, cold starts included, within `REL_TOL` of native.
#[test]
fn open_with_a_tight_stopping_rule_agrees_on_every_paper_instance() {
    let tight = OpenSettings { tolerance: 1e-9, restarts: 3, ..OpenSettings::default() };
    let mut bad = Vec::new();
    for (name, inst) in &instances() {
        let mut ws = Workspace::for_instance(inst);
        let (xn, _, _) = solve(inst, &mut ws, &mut Native::new(inst.params.dim(), Settings::default()));
        let (xo, ro, _) = solve(inst, &mut ws, &mut Panoc::new(inst.params.dim(), tight));
        let fn_ = evaluate(inst, &xn, Need::Value, &mut ws);
        let fo = evaluate(inst, &xo, Need::Value, &mut ws);
        let gap = (fo - fn_) / fn_.abs().max(1e-12);
        if !(fo.is_finite() && (gap.abs() <= REL_TOL || fo < fn_)) {
            bad.push(format!("{name}: native {fn_:.9e} open {fo:.9e} ({ro:?}) rel gap {gap:+.2e}"));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// An iteration cap that is hit is a recorded status with a usable point inside the box.
#[test]
fn an_exhausted_iteration_cap_is_reported_not_raised() {
    let (_, inst) = &instances()[3];
    let mut ws = Workspace::for_instance(inst);
    let mut open = Panoc::new(inst.params.dim(), OpenSettings { max_iterations: 1, tolerance: 1e-14, ..OpenSettings::default() });
    let (x, r, _) = solve(inst, &mut ws, &mut open);
    assert_eq!(r.outcome, Outcome::MaxIterations, "{r:?}");
    assert_eq!(r.iterations, 1);
    assert!(r.evaluations >= 3, "cost and gradient calls are counted: {r:?}");
    let (mut lo, mut hi) = (vec![0.0; x.len()], vec![0.0; x.len()]);
    UavNlp { inst, ws: &mut ws }.bounds(&mut lo, &mut hi);
    assert!((0..x.len()).all(|i| lo[i] <= x[i] && x[i] <= hi[i]), "{x:?}");
    assert!((r.objective - evaluate(inst, &x, Need::Value, &mut ws)).abs() <= 1e-9 * r.objective.abs());
}

/// A problem whose objective is NaN beyond x = 0.5, and whose bounds may be crossed.
struct NanBeyond {
    lo: f64,
    hi: f64,
}

impl BoxProblem for NanBeyond {
    fn dim(&self) -> usize {
        2
    }
    fn bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(self.lo);
        upper.fill(self.hi);
    }
    fn eval(&mut self, y: &[f64], need: Need, grad: &mut [f64], _: &mut nalgebra::DMatrix<f64>) -> f64 {
        if need >= Need::Gradient {
            grad.copy_from_slice(&[2.0 * (y[0] - 1.0), 2.0 * y[1]]);
        }
        if y[0] > 0.5 {
            f64::NAN
        } else {
            (y[0] - 1.0).powi(2) + y[1] * y[1]
        }
    }
}

#[test]
fn non_finite_values_and_crossed_bounds_are_recorded_statuses_leaving_the_start() {
    let mut open = Panoc::new(2, OpenSettings::default());
    // The start is fine, the minimiser's region is NaN: PANOC meets a NaN cost on the way.
    let mut x = [0.0, 0.3];
    let r = open.solve(&mut NanBeyond { lo: -2.0, hi: 2.0 }, &mut x);
    assert_eq!(r.outcome, Outcome::NonFinite, "{r:?}");
    assert_eq!(x, [0.0, 0.3]);
    // lower > upper: OpEn's Rectangle would assert; the backend reports a failure instead.
    let r = open.solve(&mut NanBeyond { lo: 1.0, hi: -1.0 }, &mut x);
    assert_eq!(r.outcome, Outcome::Failed, "{r:?}");
    assert_eq!(x, [0.0, 0.3]);
    // And the same backend still solves a good problem afterwards (the cache is reset).
    let r = open.solve(&mut NanBeyond { lo: -2.0, hi: 0.25 }, &mut x);
    assert_eq!(r.outcome, Outcome::Converged, "{r:?}");
    assert!((x[0] - 0.25).abs() < 1e-6 && x[1].abs() < 1e-5, "{x:?}");
}

/// Every instance solved `REPS` times by one backend, for `valgrind --tool=callgrind`.
fn solve_all(make: impl Fn(usize) -> Box<dyn Backend>) {
    for (_, inst) in &instances() {
        let mut ws = Workspace::for_instance(inst);
        let mut b = make(inst.params.dim());
        for _ in 0..REPS {
            std::hint::black_box(solve(inst, &mut ws, b.as_mut()));
        }
    }
}

#[test]
#[ignore = "for callgrind instruction counts: cargo test --release -p planners --test it -- --ignored --exact open_agreement::callgrind_native"]
fn callgrind_native() {
    solve_all(|dim| Box::new(Native::new(dim, Settings::default())));
}

#[test]
#[ignore = "for callgrind instruction counts: cargo test --release -p planners --test it -- --ignored --exact open_agreement::callgrind_open"]
fn callgrind_open() {
    solve_all(|dim| Box::new(Panoc::new(dim, OpenSettings::default())));
}

/// The settings sweep behind the defaults: max gap, instances above `REL_TOL`, median time.
#[test]
#[ignore = "settings sweep: cargo test --release -p planners --test it -- --ignored --exact open_agreement::settings_sweep"]
fn settings_sweep() {
    let all = instances();
    let mut out = Vec::new();
    for log_scaled in [true, false] {
        for tolerance in [1e-4, 1e-5, 1e-7, 1e-9, 1e-11] {
            for restarts in [0, 3, 10] {
                let s = OpenSettings { tolerance, restarts, log_scaled, ..OpenSettings::default() };
                let (mut max_gap, mut above, mut times, mut its) = (0.0f64, 0, Vec::new(), Vec::new());
                for (_, inst) in &all {
                    let mut ws = Workspace::for_instance(inst);
                    let (xn, _, _) = solve(inst, &mut ws, &mut Native::new(inst.params.dim(), Settings::default()));
                    let mut open = Panoc::new(inst.params.dim(), s);
                    let mut t = Vec::new();
                    let mut xo = Vec::new();
                    let mut it = 0;
                    for _ in 0..3 {
                        let (x, r, dt) = solve(inst, &mut ws, &mut open);
                        (xo, it) = (x, r.iterations);
                        t.push(dt);
                    }
                    let fn_ = evaluate(inst, &xn, Need::Value, &mut ws);
                    let fo = evaluate(inst, &xo, Need::Value, &mut ws);
                    let gap = (fo - fn_) / fn_.abs().max(1e-12);
                    max_gap = max_gap.max(gap);
                    above += usize::from(gap > REL_TOL);
                    times.push(median(t));
                    its.push(it as f64);
                }
                out.push(format!(
                    "log_scaled {log_scaled} tol {tolerance:.0e} restarts {restarts:2}: max gap {max_gap:+.2e}, above {REL_TOL}: {above}, median time {:.2e} s, median it {}, max it {}",
                    median(times),
                    median(its.clone()),
                    its.iter().cloned().fold(0.0, f64::max)
                ));
            }
        }
    }
    let _ = std::fs::write(Path::new(env!("CARGO_TARGET_TMPDIR")).join("open_sweep.txt"), out.join("\n") + "\n");
}
