//! What the OpEn backend's solve allocates: on each of the 36 paper instances, after one
//! warm-up solve, `backend.solve(&mut UavNlp { inst, ws }, &mut x)` makes at most one heap
//! allocation — OpEn 0.12's Lipschitz estimator builds a `dim`-float workspace at the start of
//! every solve (`PANOCEngine::init`); every other buffer (PANOC cache, L-BFGS memory, bounds,
//! log-scaling) is built once in `Panoc::new`. Its own test binary, so no other test's
//! allocations are counted (the counter is per thread).
#![cfg(feature = "open")]

use planners::nlp::solve::{cold_start, UavNlp};
use planners::nlp::{Instance, Workspace};
use planners::open_panoc::{OpenSettings, Panoc};
use planners::solver::Backend;
use std::path::Path;

#[path = "common/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::{allocations, Counting};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn open_solve_allocates_at_most_opens_one_workspace_on_the_paper_instances() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/paper_3uav_instances");
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    assert_eq!(files.len(), 36);
    let mut bad = Vec::new();
    for f in &files {
        let inst = Instance::load(f).unwrap();
        let mut ws = Workspace::for_instance(&inst);
        let mut backend = Panoc::new(inst.params.dim(), OpenSettings::default());
        let start = inst.warm_start.clone().unwrap_or_else(|| cold_start(&inst));
        let mut x = start.clone();
        backend.solve(&mut UavNlp { inst: &inst, ws: &mut ws }, &mut x);
        x.copy_from_slice(&start);
        let mut nlp = UavNlp { inst: &inst, ws: &mut ws };
        let mut report = None;
        let n = allocations(|| report = Some(backend.solve(&mut nlp, &mut x)));
        assert!(report.unwrap().evaluations > 0);
        if n > 1 {
            bad.push(format!("{}: {n} allocations", f.display()));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
