//! One whole planner step (every UAV's plan) on the runner's first observation of a scenario
//! (obstacle snapshots at t = 0, hover broadcasts of every other UAV), each planner freshly
//! built (so cold-started) for every measured step: DNMPC (native and Ipopt), CNMPC (the joint
//! NLP) for 3 and 5 UAVs, luis_nlp, luis_qp, and one Hybrid A* plan, on the paper scenario
//! (and `five_uav_line.toml` for the 5-UAV cases). Parameters are the registry defaults.
//!
//! Run with `cargo bench -p harness --bench planner_step`.

mod common;

use common::{planner, scenario, FirstObservation};
use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use std::hint::black_box;
use std::time::Duration;

fn planner_step(c: &mut Criterion) {
    let cases: [(&str, &str, &str, &str); 8] = [
        ("dnmpc_3uav", "dnmpc", "paper_3uav.toml", ""),
        ("dnmpc_ipopt_3uav", "dnmpc", "paper_3uav.toml", "backend = \"ipopt\""),
        ("dnmpc_5uav", "dnmpc", "five_uav_line.toml", ""),
        ("cnmpc_3uav", "cnmpc", "paper_3uav.toml", ""),
        ("cnmpc_5uav", "cnmpc", "five_uav_line.toml", ""),
        ("luis_nlp_3uav", "luis_nlp", "paper_3uav.toml", ""),
        ("luis_qp_3uav", "luis_qp", "paper_3uav.toml", ""),
        ("hybrid_astar_3uav", "hybrid_astar", "paper_3uav.toml", ""),
    ];
    let mut g = c.benchmark_group("planner_step");
    g.measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1)).sample_size(20);
    for (name, kind, file, params) in cases {
        let s = scenario(file);
        let first = FirstObservation::new(&s);
        let obs = first.get();
        {
            let plans = planner(kind, &s, params).plan(&obs);
            let iters: Vec<u32> = plans.iter().map(|p| p.iterations).collect();
            let status: Vec<&str> = plans.iter().map(|p| p.status.as_str()).collect();
            eprintln!("{name}: iterations {iters:?}, status {status:?}");
        }
        g.bench_function(name, |b| {
            b.iter_batched(|| planner(kind, &s, params), |mut p| black_box(p.plan(black_box(&obs))), BatchSize::PerIteration)
        });
    }
    g.finish();
}

criterion_group!(benches, planner_step);
criterion_main!(benches);
