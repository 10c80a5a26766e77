//! Median lines with interval bands over a swept quantity: a sweep flown over a scenario family
//! (cost against M over the paper's layouts, Fig. 8 as a distribution) or a success rate against
//! swarm size. Each sample is marked (it is a group of runs); the band is the interval the
//! caller computed (a bootstrap interval of the median, a Wilson interval of a rate).

use super::panel::{Band, Panel, PanelFigure, Scale, Series};
use super::style::SeriesStyle;
use crate::error::Result;
use std::path::{Path, PathBuf};

/// A sample: the centre value at x and its interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandPoint {
    pub x: f64,
    pub mid: f64,
    pub lo: f64,
    pub hi: f64,
}

/// One named line with its band.
#[derive(Debug, Clone, PartialEq)]
pub struct BandSeries {
    pub name: String,
    pub points: Vec<BandPoint>,
}

/// One panel: its y label (with unit), scale and lines.
#[derive(Debug, Clone, PartialEq)]
pub struct BandPanel {
    pub y_label: String,
    pub y_scale: Scale,
    pub series: Vec<BandSeries>,
}

/// Draws `panels` side by side over the same x quantity (`x_label` with unit).
pub fn band_lines(stem: &Path, title: &str, x_label: &str, x_scale: Scale, panels: &[BandPanel]) -> Result<Vec<PathBuf>> {
    let panels: Vec<Panel> = panels
        .iter()
        .map(|p| {
            let mut sorted: Vec<Vec<BandPoint>> = p.series.iter().map(|s| s.points.clone()).collect();
            for pts in &mut sorted {
                pts.sort_by(|a, b| a.x.total_cmp(&b.x));
            }
            Panel {
                x_label: x_label.into(),
                y_label: p.y_label.clone(),
                x_scale,
                y_scale: p.y_scale,
                x_pad: 0.05,
                series: p
                    .series
                    .iter()
                    .zip(&sorted)
                    .enumerate()
                    .map(|(k, (s, pts))| Series {
                        label: s.name.clone(),
                        style: SeriesStyle::nth(k),
                        points: pts.iter().map(|q| (q.x, q.mid)).collect(),
                        markers: true,
                    })
                    .collect(),
                bands: sorted
                    .iter()
                    .enumerate()
                    .map(|(k, pts)| Band { colour: SeriesStyle::nth(k).colour, points: pts.iter().map(|q| (q.x, q.lo, q.hi)).collect() })
                    .collect(),
                ..Panel::default()
            }
        })
        .collect();
    let cols = panels.len().max(1);
    PanelFigure { title: title.into(), rows: 1, cols, panels }.write(stem, 900 * cols as u32, 700)
}
