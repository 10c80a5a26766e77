//! A counting global allocator for the allocation tests (`no_alloc.rs`, `open_allocations.rs`):
//! the `it` test binary installs it as its `#[global_allocator]`, and a test counts one closure's
//! allocations. Counting is per thread, so tests running in parallel on other threads of the
//! binary do not enter the count; the counted solves run on the test's own thread.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// A global allocator that counts this thread's allocations while counting is on.
pub struct Counting;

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

/// Allocations `f` makes on this thread.
pub fn allocations(f: impl FnOnce()) -> u64 {
    COUNT.with(|c| c.set(0));
    ON.with(|on| on.set(true));
    f();
    ON.with(|on| on.set(false));
    COUNT.with(|c| c.get())
}

/// For each of the 36 checked-in paper instances: the allocations of one `backend.solve` from
/// the instance's start after a warm-up solve from the same start (instance, workspace,
/// backend and start are built before counting); `(file, allocations)` per instance, each
/// solve having evaluated the objective at least once.
pub fn solve_allocations_on_paper_instances<B: planners::solver::Backend>(
    make: impl Fn(&planners::nlp::Instance) -> B,
) -> Vec<(std::path::PathBuf, u64)> {
    use planners::nlp::solve::{cold_start, UavNlp};
    use planners::nlp::{Instance, Workspace};
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/paper_3uav_instances");
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    assert_eq!(files.len(), 36);
    files
        .into_iter()
        .map(|f| {
            let inst = Instance::load(&f).unwrap();
            let mut ws = Workspace::for_instance(&inst);
            let mut backend = make(&inst);
            let start = inst.warm_start.clone().unwrap_or_else(|| cold_start(&inst));
            let mut x = start.clone();
            backend.solve(&mut UavNlp { inst: &inst, ws: &mut ws }, &mut x);
            x.copy_from_slice(&start);
            let mut nlp = UavNlp { inst: &inst, ws: &mut ws };
            let mut report = None;
            let n = allocations(|| report = Some(backend.solve(&mut nlp, &mut x)));
            assert!(report.unwrap().evaluations > 0, "{}: no evaluation", f.display());
            (f, n)
        })
        .collect()
}
