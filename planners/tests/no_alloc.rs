//! The native backend's solve allocates nothing: on each of the 36 paper instances, after one
//! warm-up solve, `backend.solve(&mut UavNlp { inst, ws }, &mut x)` performs zero heap
//! allocations (counted by a global allocator; the instance, workspace, backend and start
//! point are built before counting). Its own test binary, so no other test's allocations are
//! counted; the one test runs its solves on one thread.

use planners::nlp::solve::{cold_start, UavNlp};
use planners::nlp::{Instance, Workspace};
use planners::solver::{Backend, Native, Settings};
use std::path::Path;

#[path = "common/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::{allocations, Counting};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn counter_sees_allocations() {
    let n = allocations(|| {
        std::hint::black_box(vec![1u8; 16]);
    });
    assert_eq!(n, 1);
}

#[test]
fn native_solve_allocates_nothing_on_the_paper_instances() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/paper_3uav_instances");
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    assert_eq!(files.len(), 36);
    let mut bad = Vec::new();
    for f in &files {
        let inst = Instance::load(f).unwrap();
        let mut ws = Workspace::for_instance(&inst);
        let mut backend = Native::new(inst.params.dim(), Settings::default());
        let start = inst.warm_start.clone().unwrap_or_else(|| cold_start(&inst));
        let mut x = start.clone();
        // Warm-up solve (nothing should allocate here either, but it is not counted).
        backend.solve(&mut UavNlp { inst: &inst, ws: &mut ws }, &mut x);
        x.copy_from_slice(&start);
        let mut nlp = UavNlp { inst: &inst, ws: &mut ws };
        let mut report = None;
        let n = allocations(|| report = Some(backend.solve(&mut nlp, &mut x)));
        let report = report.unwrap();
        assert!(report.evaluations > 0);
        if n != 0 {
            bad.push(format!("{}: {n} allocations", f.display()));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
