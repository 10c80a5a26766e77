//! The planners crate's integration tests, one module per topic. One
//! test binary per crate keeps the link count low: each `tests/*.rs` file would be its own
//! binary linking the crate's whole dependency tree.

mod backend_agreement;
mod common;
mod exact_hessian;
mod ipopt_hs071;
mod native_objective_baseline;
mod no_alloc;
mod open_agreement;
mod open_allocations;
mod open_stall;
mod physical_ranges;
mod scenario_validation;

/// Counts allocations per thread for `no_alloc` and `open_allocations`; other threads pass
/// through to the system allocator untouched.
#[global_allocator]
static GLOBAL: common::counting_alloc::Counting = common::counting_alloc::Counting;
