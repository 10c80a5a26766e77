//! The Ipopt binding on HS071: exact Hessian, L-BFGS, warm start, iteration cap, a
//! panicking callback, bad sizes. (A rejected option prints, so it is tested in
//! `ipopt_isolation`, with stdout captured.)
#![cfg(feature = "ipopt")]

use crate::common;

use common::hs071::{Hs071, F_STAR, START, X_STAR};
use planners::ipopt::{solve, HessianMode, Options, Status};

/// Records a measured figure in `$CARGO_TARGET_TMPDIR/ipopt_hs071_<name>.txt` (not printed).
fn record(name: &str, text: String) {
    let _ = std::fs::write(std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("ipopt_hs071_{name}.txt")), text);
}

fn close_to_optimum(x: &[f64], f: f64) {
    assert!((f - F_STAR).abs() < 1e-6, "f = {f}");
    for k in 0..4 {
        assert!((x[k] - X_STAR[k]).abs() < 1e-5, "x = {x:?}");
    }
}

#[test]
fn hs071_with_the_exact_hessian_reaches_the_known_optimum() {
    let mut x = START;
    let mut p = Hs071::default();
    let sol = solve(&mut p, &mut x, None, &Options::default());
    assert_eq!(sol.status, Status::SolveSucceeded);
    close_to_optimum(&x, sol.objective);
    assert!(p.hess_evals > 0, "the exact mode must use the problem's Hessian");
    record("exact", format!("{} iterations, f = {:.9}\n", sol.iterations, sol.objective));
    // Ipopt's documented run takes 8 iterations.
    assert!(sol.iterations <= 12, "{} iterations", sol.iterations);
    assert!(sol.g[0] >= 25.0 - 1e-6 && (sol.g[1] - 40.0).abs() < 1e-6, "{:?}", sol.g);
}

#[test]
fn hs071_with_lbfgs_reaches_the_known_optimum() {
    let mut x = START;
    let opts = Options { hessian: HessianMode::LimitedMemory, ..Options::default() };
    let mut p = Hs071::default();
    let sol = solve(&mut p, &mut x, None, &opts);
    assert_eq!(p.hess_evals, 0, "L-BFGS must not ask for the Hessian");
    assert_eq!(sol.status, Status::SolveSucceeded);
    close_to_optimum(&x, sol.objective);
    record("lbfgs", format!("{} iterations, f = {:.9}\n", sol.iterations, sol.objective));
    assert!(sol.iterations <= 60, "{} iterations", sol.iterations);
}

#[test]
fn warm_start_from_the_optimum_takes_few_iterations() {
    let mut x = START;
    let cold = solve(&mut Hs071::default(), &mut x, None, &Options::default());
    let mut x2 = x;
    let warm = solve(&mut Hs071::default(), &mut x2, Some(&cold.multipliers), &Options::default());
    assert_eq!(warm.status, Status::SolveSucceeded);
    close_to_optimum(&x2, warm.objective);
    record("warm", format!("{} iterations (cold {})\n", warm.iterations, cold.iterations));
    assert!(warm.iterations < cold.iterations, "warm {} vs cold {}", warm.iterations, cold.iterations);
}

#[test]
fn max_iter_is_reported() {
    let mut x = START;
    let opts = Options { max_iter: 2, ..Options::default() };
    let sol = solve(&mut Hs071::default(), &mut x, None, &opts);
    assert_eq!(sol.status, Status::MaximumIterationsExceeded);
}

#[test]
fn a_panicking_callback_stops_the_solve_without_unwinding_through_ipopt() {
    for at in [1, 5] {
        let mut x = START;
        let mut p = Hs071 { panic_at_eval: Some(at), ..Hs071::default() };
        let sol = solve(&mut p, &mut x, None, &Options::default());
        assert_eq!(sol.status, Status::CallbackPanicked, "panic at evaluation {at}");
    }
}

#[test]
fn inconsistent_sizes_are_rejected() {
    let mut x = [1.0; 3];
    let sol = solve(&mut Hs071::default(), &mut x, None, &Options::default());
    assert_eq!(sol.status, Status::BadProblem);
}
