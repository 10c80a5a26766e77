//! Reference attitude over time (eq. 2–3): what the inner attitude loop would be asked to track.

use super::panel::{Panel, PanelFigure};
use super::run_series::uav_series;
use crate::error::Result;
use sim::records::RunRecord;
use std::path::{Path, PathBuf};

/// Reference roll φ_c and pitch θ_c of every UAV, in degrees (the unit a flight controller's
/// tilt limit is given in), from the applied accelerations.
pub fn attitude(stem: &Path, title: &str, run: &RunRecord) -> Result<Vec<PathBuf>> {
    let panels = vec![
        Panel::over_time("reference roll", "φ_c (deg)").with_series(uav_series(run, 0, 1, |r| r.phi_c.to_degrees())),
        Panel::over_time("reference pitch", "θ_c (deg)").with_series(uav_series(run, 0, 1, |r| r.theta_c.to_degrees())),
    ];
    PanelFigure::column(title, panels).write(stem, 1500, 420)
}
