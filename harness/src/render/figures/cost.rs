//! Trajectory cost and formation error over time, for one run or several (paper Figs. 7, 10).

use super::data::pairs;
use super::panel::{Panel, PanelFigure};
use super::run_series::{pair_series, uav_series};
use crate::error::Result;
use planners::scenario::FormationOffsets;
use sim::records::RunRecord;
use std::path::{Path, PathBuf};

/// J_i(t), the cost of the plan each UAV made at each step, and the formation error
/// ‖p_i − p_j − θ_ij‖ of every pair with a desired offset. Several runs (e.g. undisturbed,
/// sinusoidal, Gaussian) share the panels with one colour per run and one dash pattern per UAV
/// or pair, so the effect of the disturbance reads directly; the legend names each run by its
/// `planner` label, so give the runs distinct labels.
pub fn cost_and_formation(stem: &Path, title: &str, runs: &[RunRecord], formation: &FormationOffsets) -> Result<Vec<PathBuf>> {
    let n = runs.len();
    let mut cost = Panel::over_time("trajectory cost of each step's plan", "J_i(t) (dimensionless)");
    let mut form = Panel::over_time("formation error", "‖p_i − p_j − θ_ij‖ (m)");
    for (k, run) in runs.iter().enumerate() {
        cost = cost.with_series(uav_series(run, k, n, |r| r.trajectory_cost));
        if !super::budget::pair_plots(run.n_uavs) {
            continue; // n(n−1)/2 pair lines: left out (see budget)
        }
        let ps: Vec<(usize, usize)> = pairs(run.n_uavs).into_iter().filter(|&(i, j)| formation.get(i, j).is_some()).collect();
        form = form.with_series(pair_series(run, k, n, &ps, |a, b| match formation.get(a.uav, b.uav) {
            Some(th) => (a.state.p - b.state.p - th).norm(),
            None => f64::NAN,
        }));
    }
    let panels = if form.series.is_empty() { vec![cost] } else { vec![cost, form] };
    PanelFigure::column(title, panels).write(stem, 1500, 480)
}
