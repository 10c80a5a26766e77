//! Flies DNMPC (Jacobi) on one scenario file through the runner, without the harness, and
//! prints the run's outcome and mean whole-swarm step time: the short runs profiled with
//! `valgrind --tool=callgrind` for the scaling work.
//!
//! `cargo run --release -p sim --example fly_scenario -- FILE.toml [--time-cap S] [--threads K]`

use planners::Scenario;
use sim::runner::{run, Quiet, RunOptions};
use std::path::Path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let file = args.first().ok_or("usage: fly_scenario FILE.toml [--time-cap S] [--threads K]")?;
    let flag = |name: &str| args.iter().position(|a| a == name).and_then(|k| args.get(k + 1));
    let mut s = Scenario::load(Path::new(file))?;
    if let Some(cap) = flag("--time-cap") {
        s.termination.time_cap_s = cap.parse()?;
    }
    let threads: i64 = flag("--threads").map_or(Ok(0), |t| t.parse())?;
    let params = toml::toml! { update = "jacobi" threads = threads };
    let mut planner = sim::registry::planner("dnmpc", &s, &params)?;
    let opts = RunOptions { record_predictions: false, ..RunOptions::default() };
    let started = std::time::Instant::now();
    let rec = run(&s, planner.as_mut(), "dnmpc", &opts, &mut Quiet)?;
    let wall = started.elapsed().as_secs_f64();
    let n = rec.n_uavs.max(1);
    let step_wall: Vec<f64> = rec.records.chunks(n).map(|c| c[0].step_wall_time_s).collect();
    let mean_step = step_wall.iter().sum::<f64>() / step_wall.len().max(1) as f64;
    let per_uav = rec.records.iter().map(|r| r.compute_time_s).sum::<f64>() / rec.records.len().max(1) as f64;
    println!(
        "n = {} reached = {} t_final = {:.2} s steps = {} wall = {wall:.1} s  mean plan() = {:.2} ms  mean per-UAV = {:.1} µs  complexity = {}",
        rec.n_uavs,
        rec.reached,
        rec.t_final_s,
        rec.steps,
        mean_step * 1e3,
        per_uav * 1e6,
        rec.complexity.complexity
    );
    Ok(())
}
