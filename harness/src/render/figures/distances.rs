//! Distances to obstacles and between UAVs over time, against their thresholds (paper Fig. 6;
//! the moving-obstacle panel for Fig. 11).

use super::data::{neighbour_index, pairs};
use super::panel::{Panel, PanelFigure, RefLine};
use super::run_series::{pair_series, uav_series};
use crate::error::Result;
use planners::scenario::ObstacleSpec;
use sim::records::RunRecord;
use std::path::{Path, PathBuf};

/// Horizontal distance (to the axis, as the constraint measures it) from each UAV to its nearest
/// static obstacle, 3-D distance of every UAV pair, and, when an obstacle moves, each UAV's
/// distance to it: a separate panel, because its radius differs and it is the one that tests
/// the planner's prediction. Each threshold is drawn dashed with its value in the legend.
pub fn distances(stem: &Path, title: &str, run: &RunRecord, obstacles: &[ObstacleSpec], xi_pr: f64) -> Result<Vec<PathBuf>> {
    let is_static: Vec<bool> = obstacles.iter().map(|o| o.motion.is_none()).collect();
    let moving: Vec<usize> = (0..obstacles.len()).filter(|&k| !is_static[k]).collect();
    let mut panels = Vec::new();
    if is_static.iter().any(|s| *s) {
        let nearest = move |r: &sim::records::StepRecord| {
            r.obstacle_distances.iter().zip(&is_static).filter(|(_, s)| **s).map(|(d, _)| *d).fold(f64::INFINITY, f64::min)
        };
        let what = if moving.is_empty() { "nearest obstacle" } else { "nearest static obstacle" };
        let mut p = Panel::over_time(format!("distance to the {what}"), "distance to axis (m)").with_series(uav_series(run, 0, 1, nearest));
        for r in distinct(obstacles.iter().filter(|o| o.motion.is_none()).map(|o| o.radius)) {
            p = p.with_ref(RefLine::threshold("safety radius", r, "m"));
        }
        panels.push(p);
    }
    if run.n_uavs > 1 && !super::budget::pair_plots(run.n_uavs) {
        // Too many pairs to draw: the closest pair at each step (each UAV's nearest neighbour).
        let closest: super::data::Points =
            run.closest_pair_m.iter().enumerate().map(|(k, d)| (k as f64 * run.control_period_s, *d)).collect();
        panels.push(
            Panel::over_time("closest pair of UAVs", "inter-UAV distance (m)")
                .with_series([super::panel::Series::line("closest pair", super::style::SeriesStyle::of(0, 1, 0), closest)])
                .with_ref(RefLine::threshold("ξ_pr", xi_pr, "m")),
        );
    } else if run.n_uavs > 1 {
        let ps = pairs(run.n_uavs);
        let sep = |a: &sim::records::StepRecord, b: &sim::records::StepRecord| {
            a.neighbour_distances.get(neighbour_index(a.uav, b.uav)).copied().unwrap_or(f64::NAN)
        };
        panels.push(
            Panel::over_time("distance between UAVs", "inter-UAV distance (m)")
                .with_series(pair_series(run, 0, 1, &ps, sep))
                .with_ref(RefLine::threshold("ξ_pr", xi_pr, "m")),
        );
    }
    for &k in &moving {
        let mut p = Panel::over_time(format!("distance to moving obstacle {}", k + 1), "distance to axis (m)").with_series(uav_series(
            run,
            0,
            1,
            move |r| r.obstacle_distances.get(k).copied().unwrap_or(f64::NAN),
        ));
        p = p.with_ref(RefLine::threshold("safety radius", obstacles[k].radius, "m"));
        panels.push(p);
    }
    PanelFigure::column(title, panels).write(stem, 1500, 420)
}

/// The distinct values of `xs` (to 1e-9), in first-seen order.
fn distinct(xs: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for x in xs {
        if !out.iter().any(|y| (x - y).abs() < 1e-9) {
            out.push(x);
        }
    }
    out
}
