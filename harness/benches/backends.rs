//! One solve of one UAV's DNMPC NLP by every backend variant of
//! `experiments/solvers/backends.toml` (native, Ipopt L-BFGS, and whatever else the file
//! lists: `ipopt_exact`, `open`, …), on the checked-in M = 2 instances of the paper flight at
//! three phases (cold start at t = 0, among the obstacles at t = 8 s, near the targets at
//! t = 20 s; UAV 1). Variants this build cannot run (no `ipopt` feature, a kind not yet in
//! planners) are skipped with a note, so the bench compiles and runs everywhere.
//!
//! The backend is built once per (variant, phase) and reused across iterations, as a planner
//! reuses its backend from step to step; every iteration solves from the instance's warm start
//! (Ipopt's multiplier warm start is off by default, so iterations do not feed each other). Run with `make bench` or
//! `cargo bench -p harness --bench backends`.

mod common;

use common::{load, PHASES};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use harness::solvers::config::Config;
use planners::nlp::{objective::Workspace, solve_instance};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

fn backends(c: &mut Criterion) {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments/solvers/backends.toml");
    let (config, skipped) = Config::load_available(&file).expect("experiments/solvers/backends.toml loads");
    if !skipped.is_empty() {
        eprintln!("backends: not available in this build, skipped: {}", skipped.join(", "));
    }
    let mut g = c.benchmark_group("backend_solve_m2");
    g.measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1)).sample_size(20);
    for v in &config.variants {
        for &(phase, step) in &PHASES {
            let inst = load(step, 1);
            let mut ws = Workspace::for_instance(&inst);
            let mut backend = v.build(inst.params.dim()).expect("backend builds");
            let r = solve_instance(&inst, &mut ws, backend.as_mut()).report;
            eprintln!(
                "  {} {phase}: {:?}, {} iterations, {} evaluations, objective {:.6e}",
                v.label, r.outcome, r.iterations, r.evaluations, r.objective
            );
            g.bench_with_input(BenchmarkId::new(&v.label, phase), &inst, |b, inst| {
                b.iter(|| black_box(solve_instance(black_box(inst), &mut ws, backend.as_mut()).objective))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, backends);
criterion_main!(benches);
