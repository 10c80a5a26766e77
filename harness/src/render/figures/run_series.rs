//! Per-run line series of the time-history figures: one line per UAV or per pair, labelled
//! with the run when several runs share a figure. Sits above [`super::data`] (what is
//! plotted) and [`super::panel`] (how a line is drawn), so neither depends on the other.

use super::data::{pair_label, per_step, per_step_pair, uav_label};
use super::panel::Series;
use super::style::SeriesStyle;
use sim::records::{RunRecord, StepRecord};

/// Legend label of series `item` of `run` when `n_runs` runs share a figure: the run's planner
/// label is prefixed only when there are several runs.
pub fn run_label(run: &RunRecord, n_runs: usize, item: &str) -> String {
    if n_runs <= 1 {
        item.to_string()
    } else {
        format!("{} · {item}", run.planner)
    }
}

/// One series per UAV of run `k` among `n_runs`: (time, f(record)) at every step; at most
/// [`super::budget::MAX_UAV_SERIES`] UAVs.
pub fn uav_series(run: &RunRecord, k: usize, n_runs: usize, f: impl Fn(&StepRecord) -> f64) -> Vec<Series> {
    super::budget::shown_uavs(run.n_uavs)
        .into_iter()
        .map(|i| Series::line(run_label(run, n_runs, &uav_label(i)), SeriesStyle::of(k, n_runs, i), per_step(run, i, &f)))
        .collect()
}

/// One series per listed pair of run `k` among `n_runs`: (time, f(record i, record j)).
pub fn pair_series(
    run: &RunRecord,
    k: usize,
    n_runs: usize,
    pairs: &[(usize, usize)],
    f: impl Fn(&StepRecord, &StepRecord) -> f64,
) -> Vec<Series> {
    pairs
        .iter()
        .enumerate()
        .map(|(m, &(i, j))| {
            Series::line(run_label(run, n_runs, &pair_label(i, j)), SeriesStyle::of(k, n_runs, m), per_step_pair(run, i, j, &f))
        })
        .collect()
}
