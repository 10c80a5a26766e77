//! Solving every instance of a set with every configured backend variant.
//!
//! Each (instance, variant) pair is solved `repeats` times from the same start point, each
//! time with a fresh backend (so no solve warm-starts from another; building the backend is
//! outside the timing). The time of one solve is [`planners::nlp::Solution::solver_time_s`],
//! the `backend.solve` call alone (`planners::timing::time_solver`); the row reports the
//! median over the repeats. The objective, iterations, evaluations and status are the first
//! solve's (the backends are deterministic: a test checks the repeats agree).

use super::category::start_point;
use super::config::Config;
use super::instance_set::InstanceSet;
use super::record::SolveRecord;
use crate::error::Result;
use planners::cost::Need;
use planners::nlp::objective::{evaluate, Workspace};
use planners::nlp::solve_instance;

/// Median of a non-empty list.
pub fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// One row per (instance, variant), instances in set order, variants in config order.
/// `progress` is called after each instance with (done, total).
pub fn solve_all(set: &InstanceSet, config: &Config, mut progress: impl FnMut(usize, usize)) -> Result<Vec<SolveRecord>> {
    let mut rows = Vec::with_capacity(set.entries.len() * config.variants.len());
    for (k, (entry, inst)) in set.entries.iter().zip(&set.instances).enumerate() {
        let mut ws = Workspace::for_instance(inst);
        let start = start_point(inst);
        let objective_start = evaluate(inst, &start, Need::Value, &mut ws);
        for v in &config.variants {
            let mut times = Vec::with_capacity(config.repeats);
            let mut first = None;
            for _ in 0..config.repeats {
                let mut backend = v.build(inst.params.dim())?;
                let sol = solve_instance(inst, &mut ws, backend.as_mut());
                times.push(sol.solver_time.wall_s);
                first.get_or_insert(sol);
            }
            let sol = first.expect("repeats ≥ 1");
            rows.push(SolveRecord {
                instance: entry.id.clone(),
                backend: v.label.clone(),
                status: sol.report.outcome.as_str().into(),
                objective: sol.objective,
                objective_start,
                iterations: sol.report.iterations as i64,
                evaluations: sol.report.evaluations as i64,
                solve_time_s: median(&mut times),
                repeats: config.repeats as i64,
                x: sol.x,
            });
        }
        progress(k + 1, set.entries.len());
    }
    Ok(rows)
}
