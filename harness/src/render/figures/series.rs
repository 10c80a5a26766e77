//! Generic x-y line charts for sweeps: cost and computation time against M (Fig. 8), J_tgt and
//! J_form against β2 (Fig. 9), cost against delay (Fig. 13), step time against n (log-log).

use super::data::Points;
use super::panel::{Panel, PanelFigure, Scale, Series};
use super::style::SeriesStyle;
use crate::error::Result;
use std::path::{Path, PathBuf};

/// One named line of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedSeries {
    pub name: String,
    pub points: Points,
}

/// One panel of a sweep chart: its y label (with unit) and its lines.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesPanel {
    pub y_label: String,
    pub series: Vec<NamedSeries>,
}

/// Draws `panels` side by side over the same x quantity (`x_label`, with unit), every sample
/// marked since each is a separate run. `log_log` makes both axes logarithmic, for scaling laws
/// (a power law is then a straight line); non-positive values are then left out.
pub fn xy_series(stem: &Path, title: &str, x_label: &str, panels: &[SeriesPanel], log_log: bool) -> Result<Vec<PathBuf>> {
    let scale = if log_log { Scale::Log } else { Scale::Linear };
    let panels: Vec<Panel> = panels
        .iter()
        .map(|p| Panel {
            x_label: x_label.into(),
            y_label: p.y_label.clone(),
            x_scale: scale,
            y_scale: scale,
            x_pad: 0.05,
            series: p
                .series
                .iter()
                .enumerate()
                .map(|(k, s)| Series { label: s.name.clone(), style: SeriesStyle::nth(k), points: s.points.clone(), markers: true })
                .collect(),
            ..Panel::default()
        })
        .collect();
    let cols = panels.len().max(1);
    PanelFigure { title: title.into(), rows: 1, cols, panels }.write(stem, 900 * cols as u32, 700)
}
