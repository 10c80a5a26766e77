//! One UAV's DNMPC solve with the native and the Ipopt backend, on UAV 1's instances at three
//! phases of the paper flight (cold start at t = 0, among the obstacles at t = 8 s, near the
//! targets at t = 20 s) for M ∈ {2, 4, 10}; and one objective + gradient (and + curvature)
//! evaluation at M = 2.
//!
//! M = 2: the instances checked in under `planners/tests/data/paper_3uav_instances` (the paper
//! run). M = 4, 10: generated in the set-up by flying the paper scenario with that M in the
//! runner's closed loop (DNMPC, native backend) and keeping UAV 1's instances at the same steps.
//!
//! Run with `make bench` (or `cargo bench -p harness --bench dnmpc_step`).

mod common;

use common::{load, paper_instances, PHASES};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use planners::cost::Need;
use planners::ipopt::{Ipopt, IpoptSettings};
use planners::nlp::objective::{evaluate, Workspace};
use planners::nlp::solve::cold_start;
use planners::nlp::{solve_instance, Instance};
use planners::solver::{Backend, Native, Settings};
use std::hint::black_box;
use std::time::Duration;

fn instances(segments: usize) -> Vec<(&'static str, Instance)> {
    if segments == 2 {
        PHASES
            .iter()
            .map(|&(phase, step)| {
                let inst = load(step, 1);
                common::describe(phase, 2, &inst);
                (phase, inst)
            })
            .collect()
    } else {
        paper_instances(segments)
    }
}

fn dnmpc_step(c: &mut Criterion) {
    for segments in [2, 4, 10] {
        let all = instances(segments);
        let mut g = c.benchmark_group(format!("dnmpc_step_m{segments}"));
        g.measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1));
        for (phase, inst) in &all {
            let mut ws = Workspace::for_instance(inst);
            let mut native = Native::new(inst.params.dim(), Settings::default());
            let r = solve_instance(inst, &mut ws, &mut native).report;
            eprintln!("  native {phase}: {} iterations, {} evaluations, {:?}", r.iterations, r.evaluations, r.outcome);
            g.bench_with_input(BenchmarkId::new("native", phase), inst, |b, inst| {
                b.iter(|| black_box(solve_instance(black_box(inst), &mut ws, &mut native).objective))
            });
        }
        g.finish();
        let mut g = c.benchmark_group(format!("dnmpc_step_m{segments}"));
        g.measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1)).sample_size(20);
        for (phase, inst) in &all {
            let mut ws = Workspace::for_instance(inst);
            let mut ipopt = Ipopt::new(IpoptSettings::default());
            let r = solve_instance(inst, &mut ws, &mut ipopt).report;
            eprintln!("  ipopt  {phase}: {} iterations, {} evaluations, {:?}", r.iterations, r.evaluations, r.outcome);
            g.bench_with_input(BenchmarkId::new("ipopt", phase), inst, |b, inst| {
                b.iter(|| black_box(solve_instance(black_box(inst), &mut ws, &mut ipopt as &mut dyn Backend).objective))
            });
        }
        g.finish();
    }
}

fn cost_gradient(c: &mut Criterion) {
    let inst = load(200, 1);
    let mut ws = Workspace::for_instance(&inst);
    let x = inst.warm_start.clone().unwrap_or_else(|| cold_start(&inst));
    let mut g = c.benchmark_group("objective");
    g.measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1));
    g.bench_function("value_m2", |b| b.iter(|| black_box(evaluate(&inst, black_box(&x), Need::Value, &mut ws))));
    g.bench_function("gradient_m2", |b| b.iter(|| black_box(evaluate(&inst, black_box(&x), Need::Gradient, &mut ws))));
    g.bench_function("gradient_curvature_m2", |b| b.iter(|| black_box(evaluate(&inst, black_box(&x), Need::Hessian, &mut ws))));
    g.finish();
}

criterion_group!(benches, dnmpc_step, cost_gradient);
criterion_main!(benches);
