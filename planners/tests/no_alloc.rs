//! The native backend's solve allocates nothing: on each of the 36 paper instances, after one
//! warm-up solve, `backend.solve(&mut UavNlp { inst, ws }, &mut x)` performs zero heap
//! allocations (counted by a global allocator; the instance, workspace, backend and start
//! point are built before counting). Its own test binary, so no other test's allocations are
//! counted; the one test runs its solves on one thread.

use planners::nlp::solve::{cold_start, UavNlp};
use planners::nlp::{Instance, Workspace};
use planners::solver::{Backend, Native, Settings};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::Path;

struct Counting;

thread_local! {
    /// Allocations (alloc, alloc_zeroed, realloc) made by this thread while counting.
    static COUNT: Cell<u64> = const { Cell::new(0) };
    static ON: Cell<bool> = const { Cell::new(false) };
}

fn note() {
    // `try_with`: the thread-locals may be gone while a thread shuts down.
    let _ = ON.try_with(|on| {
        if on.get() {
            let _ = COUNT.try_with(|c| c.set(c.get() + 1));
        }
    });
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(l) }
    }
    unsafe fn alloc_zeroed(&self, l: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc_zeroed(l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(p, l, n) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations `f` makes on this thread.
fn allocations(f: impl FnOnce()) -> u64 {
    COUNT.with(|c| c.set(0));
    ON.with(|on| on.set(true));
    f();
    ON.with(|on| on.set(false));
    COUNT.with(|c| c.get())
}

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
