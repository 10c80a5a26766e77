//! One UAV's DNMPC solve (native backend) on instances dumped from the paper-scenario run, at
//! three phases of the flight; and one objective + gradient evaluation.
//!
//! Run with `make bench` (or `cargo bench -p harness --bench dnmpc_step`).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use planners::cost::Need;
use planners::nlp::objective::{evaluate, Workspace};
use planners::nlp::solve::cold_start;
use planners::nlp::{solve_instance, Instance};
use planners::solver::{Native, Settings};
use std::hint::black_box;
use std::path::Path;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../planners/tests/data/paper_3uav_instances");

fn load(step: usize, uav: usize) -> Instance {
    Instance::load(&Path::new(DATA).join(format!("step{step:05}_uav{uav}.json"))).expect("instance")
}

fn dnmpc_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("dnmpc_step");
    // Start (cold start, hover broadcasts), among the obstacles, near the targets.
    for (phase, step) in [("start", 0), ("obstacles", 200), ("targets", 500)] {
        let inst = load(step, 1);
        let mut ws = Workspace::for_instance(&inst);
        let mut backend = Native::new(inst.params.dim(), Settings::default());
        g.bench_with_input(BenchmarkId::new("native_m2", phase), &inst, |b, inst| {
            b.iter(|| black_box(solve_instance(black_box(inst), &mut ws, &mut backend).objective))
        });
    }
    g.finish();
}

fn cost_gradient(c: &mut Criterion) {
    let inst = load(200, 1);
    let mut ws = Workspace::for_instance(&inst);
    let x = inst.warm_start.clone().unwrap_or_else(|| cold_start(&inst));
    c.bench_function("objective_gradient_m2", |b| b.iter(|| black_box(evaluate(&inst, black_box(&x), Need::Gradient, &mut ws))));
    c.bench_function("objective_gradient_curvature_m2", |b| b.iter(|| black_box(evaluate(&inst, black_box(&x), Need::Hessian, &mut ws))));
}

criterion_group!(benches, dnmpc_step, cost_gradient);
criterion_main!(benches);
