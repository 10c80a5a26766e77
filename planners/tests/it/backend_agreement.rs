//! The native and Ipopt backends on the 36 single-UAV instances dumped from a paper-scenario
//! run, from the same start (the instance's warm start, else the cold start); every objective
//! is re-evaluated by the same code at the returned point.
//!
//! - Ipopt with the exact Hessian (the default) must converge on every instance and agree with
//!   the native optimum to [`EXACT_TOL`]·(1 + |f|), either way: both solvers run Newton steps
//!   to tight stopping rules (see `IpoptSettings`), so they must find the same optimum. The
//!   1 + |f| (the native decrement test's scale) because late in the flight f is ~1e-3 and
//!   Ipopt's interior iterate keeps ω a few 1e-6 above its bound ω_min = 1e-6 (an excess
//!   of δ·ω³ ≈ 1e-9 in f), which the native solver, projecting onto the bound, does not.
//! - Ipopt with L-BFGS must agree within [`LBFGS_REL_TOL`] relative or the native objective
//!   must be lower: L-BFGS stalls in the stiff ω direction and may stop early (at the
//!   iteration cap) above the optimum.
//!
//! The figures (max relative gap, which backend was lower how often, iterations, median solve
//! times) are written to `$CARGO_TARGET_TMPDIR/backend_agreement_{exact,lbfgs}.txt`, not
//! printed.
#![cfg(feature = "ipopt")]

use planners::cost::Need;
use planners::ipopt::{HessianMode, Ipopt, IpoptSettings};
use planners::nlp::objective::evaluate;
use planners::nlp::solve::{cold_start, UavNlp};
use planners::nlp::{Instance, Workspace};
use planners::solver::{Backend, Native, Outcome, Settings};
use std::path::Path;
use std::time::Instant;

/// Exact-Hessian Ipopt vs native: |f_ipopt − f_native| ≤ this · (1 + |f_native|).
const EXACT_TOL: f64 = 1e-7;
/// L-BFGS Ipopt vs native: within this relative, or native lower.
const LBFGS_REL_TOL: f64 = 1e-3;

fn instances() -> Vec<(String, Instance)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/paper_3uav_instances");
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    files.into_iter().map(|f| (f.file_name().unwrap().to_string_lossy().into_owned(), Instance::load(&f).unwrap())).collect()
}

/// One solve: objective at the result, outcome, wall time (s), iterations, evaluations.
struct Run {
    f: f64,
    outcome: Outcome,
    time_s: f64,
    iterations: u32,
    evaluations: u32,
}

impl std::fmt::Display for Run {
    fn fmt(&self, out: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(out, "{:.9e} ({:?}, {:.2e} s, {} it, {} ev)", self.f, self.outcome, self.time_s, self.iterations, self.evaluations)
    }
}

/// Solves from the instance's start.
fn run(inst: &Instance, backend: &mut dyn Backend) -> Run {
    let mut ws = Workspace::for_instance(inst);
    let mut x = inst.warm_start.clone().unwrap_or_else(|| cold_start(inst));
    let t = Instant::now();
    let report = backend.solve(&mut UavNlp { inst, ws: &mut ws }, &mut x);
    let time_s = t.elapsed().as_secs_f64();
    Run {
        f: evaluate(inst, &x, Need::Value, &mut ws),
        outcome: report.outcome,
        time_s,
        iterations: report.iterations,
        evaluations: report.evaluations,
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Runs native and Ipopt with `hessian` on every instance; returns the lines that fail
/// `ok(native, ipopt, relative gap)` and the summary, which is also written to `file`.
fn compare(hessian: HessianMode, file: &str, ok: impl Fn(&Run, &Run) -> bool) -> (Vec<String>, String) {
    let all = instances();
    assert_eq!(all.len(), 36);
    let settings = IpoptSettings { hessian, ..IpoptSettings::default() };
    let (mut t_native, mut t_ipopt, mut it_native, mut it_ipopt) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut max_gap, mut max_abs_gap, mut native_lower, mut ipopt_lower, mut ipopt_unconverged) = (0.0f64, 0.0f64, 0, 0, 0);
    let (mut bad, mut lines) = (Vec::new(), Vec::new());
    for (name, inst) in &all {
        let native = run(inst, &mut Native::new(inst.params.dim(), Settings::default()));
        let ipopt = run(inst, &mut Ipopt::new(settings));
        t_native.push(native.time_s);
        t_ipopt.push(ipopt.time_s);
        it_native.push(native.iterations as f64);
        it_ipopt.push(ipopt.iterations as f64);
        ipopt_unconverged += (ipopt.outcome != Outcome::Converged) as usize;
        let gap = (ipopt.f - native.f) / native.f.abs().max(1e-12);
        max_gap = max_gap.max(gap.abs());
        max_abs_gap = max_abs_gap.max(((ipopt.f - native.f) / (1.0 + native.f.abs())).abs());
        if native.f < ipopt.f {
            native_lower += 1;
        } else if ipopt.f < native.f {
            ipopt_lower += 1;
        }
        lines.push(format!("{name}: native {native}  ipopt {ipopt}  rel gap {gap:+.2e}"));
        if !ok(&native, &ipopt) || !ipopt.f.is_finite() {
            bad.push(lines.last().unwrap().clone());
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let summary = format!(
        "ipopt hessian {hessian:?}, instances {}\nmax |relative gap| {max_gap:.3e}, max |gap|/(1 + |f|) {max_abs_gap:.3e}\nnative lower {native_lower}, ipopt lower {ipopt_lower}, equal {}\n\
         ipopt not converged {ipopt_unconverged}\nmean iterations: native {:.2}, ipopt {:.2}\n\
         median solve time: native {:.3e} s, ipopt {:.3e} s\n\n{}\n",
        all.len(),
        all.len() - native_lower - ipopt_lower,
        mean(&it_native),
        mean(&it_ipopt),
        median(t_native),
        median(t_ipopt),
        lines.join("\n")
    );
    let _ = std::fs::write(Path::new(env!("CARGO_TARGET_TMPDIR")).join(file), &summary);
    (bad, summary)
}

#[test]
fn exact_hessian_ipopt_converges_to_the_native_optimum_on_the_paper_instances() {
    let (bad, summary) = compare(HessianMode::Exact, "backend_agreement_exact.txt", |native, ipopt| {
        ipopt.outcome == Outcome::Converged && (ipopt.f - native.f).abs() <= EXACT_TOL * (1.0 + native.f.abs())
    });
    assert!(
        bad.is_empty(),
        "exact-Hessian Ipopt not converged or off the native optimum by more than {EXACT_TOL}·(1 + |f|):\n{}\n\n{summary}",
        bad.join("\n")
    );
}

#[test]
fn lbfgs_ipopt_is_not_lower_than_the_native_backend_on_the_paper_instances() {
    let (bad, summary) = compare(HessianMode::LimitedMemory, "backend_agreement_lbfgs.txt", |native, ipopt| {
        (ipopt.f - native.f).abs() <= LBFGS_REL_TOL * native.f.abs() || native.f < ipopt.f
    });
    assert!(bad.is_empty(), "L-BFGS Ipopt lower than native by more than {LBFGS_REL_TOL} relative:\n{}\n\n{summary}", bad.join("\n"));
}
