//! Computation time of each UAV's plan at every control step (paper Fig. 18c, Table 3).

use super::panel::{Panel, PanelFigure, RefLine};
use super::run_series::uav_series;
use crate::error::Result;
use sim::records::RunRecord;
use std::path::{Path, PathBuf};

/// Each UAV's compute time per step in milliseconds (the harness's timing boundary: from the
/// observation to the plan), against the control period Δ — the real-time budget the flight
/// experiment's planner had to meet (the paper's maximum, 39 ms, is just below Δ = 40 ms).
pub fn compute_time(stem: &Path, title: &str, run: &RunRecord) -> Result<Vec<PathBuf>> {
    let panel = Panel::over_time("computation time per step", "computation time (ms)")
        .with_series(uav_series(run, 0, 1, |r| r.compute_time_s * 1e3))
        .with_ref(RefLine::threshold("Δ", run.control_period_s * 1e3, "ms"));
    PanelFigure::column(title, vec![panel]).write(stem, 1500, 500)
}
