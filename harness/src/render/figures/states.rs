//! Velocity and acceleration per axis over time (paper Figs. 4–5).

use super::panel::{Panel, PanelFigure, RefLine};
use super::run_series::uav_series;
use crate::error::Result;
use planners::scenario::Bounds;
use sim::records::RunRecord;
use std::path::{Path, PathBuf};

const AXES: [&str; 3] = ["x", "y", "z"];

/// Velocity (left column) and applied acceleration (right column) on each axis, one line per
/// UAV, with the bounds of the scenario dashed: the figure shows at a glance whether a planner
/// stays inside its boxes and how hard it pushes against them.
pub fn states_per_axis(stem: &Path, title: &str, run: &RunRecord, bounds: &Bounds) -> Result<Vec<PathBuf>> {
    let mut panels = Vec::new();
    for (m, axis) in AXES.iter().enumerate() {
        panels.push(
            Panel::over_time(format!("velocity, {axis} axis"), format!("v_{axis} (m/s)"))
                .with_series(uav_series(run, 0, 1, |r| r.state.v[m]))
                .with_ref(RefLine::bounds(bounds.v_min[m], bounds.v_max[m], "m/s")),
        );
        panels.push(
            Panel::over_time(format!("acceleration, {axis} axis"), format!("a_{axis} (m/s²)"))
                .with_series(uav_series(run, 0, 1, |r| r.input[m]))
                .with_ref(RefLine::bounds(bounds.a_min[m], bounds.a_max[m], "m/s²")),
        );
    }
    PanelFigure { title: title.into(), rows: 3, cols: 2, panels }.write(stem, 1800, 420)
}
