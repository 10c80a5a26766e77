//! The native backend's solve allocates nothing: on each of the 36 paper instances, after one
//! warm-up solve, `backend.solve(&mut UavNlp { inst, ws }, &mut x)` performs zero heap
//! allocations (counted by a global allocator; the instance, workspace, backend and start
//! point are built before counting). Its own test binary, so no other test's allocations are
//! counted; the one test runs its solves on one thread.

use planners::solver::{Native, Settings};

use crate::common::counting_alloc::{allocations, solve_allocations_on_paper_instances};

#[test]
fn counter_sees_allocations() {
    let n = allocations(|| {
        std::hint::black_box(vec![1u8; 16]);
    });
    assert_eq!(n, 1);
}

#[test]
fn native_solve_allocates_nothing_on_the_paper_instances() {
    let bad: Vec<String> = solve_allocations_on_paper_instances(|inst| Native::new(inst.params.dim(), Settings::default()))
        .into_iter()
        .filter(|(_, n)| *n != 0)
        .map(|(f, n)| format!("{}: {n} allocations", f.display()))
        .collect();
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
