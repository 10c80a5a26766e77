//! What the OpEn backend's solve allocates: on each of the 36 paper instances, after one
//! warm-up solve, `backend.solve(&mut UavNlp { inst, ws }, &mut x)` makes at most one heap
//! allocation — OpEn 0.12's Lipschitz estimator builds a `dim`-float workspace at the start of
//! every solve (`PANOCEngine::init`); every other buffer (PANOC cache, L-BFGS memory, bounds,
//! log-scaling) is built once in `Panoc::new`. Its own test binary, so no other test's
//! allocations are counted (the counter is per thread).
#![cfg(feature = "open")]

use planners::open_panoc::{OpenSettings, Panoc};

use crate::common::counting_alloc::solve_allocations_on_paper_instances;

#[test]
fn open_solve_allocates_at_most_opens_one_workspace_on_the_paper_instances() {
    let bad: Vec<String> = solve_allocations_on_paper_instances(|inst| Panoc::new(inst.params.dim(), OpenSettings::default()))
        .into_iter()
        .filter(|(_, n)| *n > 1)
        .map(|(f, n)| format!("{}: {n} allocations", f.display()))
        .collect();
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
