//! Planar x-y map of one or several runs, obstacles to scale (paper Fig. 12).

use super::backends::{self, Figure};
use super::layout::{self, MARGIN, X_LABEL_AREA, Y_LABEL_AREA};
use super::panel::{mesh, Scale};
use super::scene::{self, Flown};
use super::{marks, style};
use crate::error::Result;
use planners::Scenario;
use plotters::coord::Shift;
use plotters::prelude::*;
use sim::records::RunRecord;
use std::path::{Path, PathBuf};

/// Overlays the x-y paths of `runs` (e.g. DNMPC and Hybrid A*) on the obstacles, each drawn as
/// a translucent disc of its safety radius. Both axes use the same metres per pixel, so a disc
/// is round and a clearance that looks small is small. Starts are circles, targets crosses.
pub fn trajectories_xy(stem: &Path, title: &str, runs: &[RunRecord], scenario: &Scenario) -> Result<Vec<PathBuf>> {
    let fig = XyMap { title, flown: scene::flown(runs), n_runs: runs.len(), scenario };
    backends::both(stem, (1300, 1500), &fig)
}

struct XyMap<'a> {
    title: &'a str,
    flown: Vec<Flown>,
    n_runs: usize,
    scenario: &'a Scenario,
}

/// Widens the shorter of two ranges about its centre so that both map to `px` = (width,
/// height) pixels at the same scale (pixels per metre). Returns the new ranges.
pub fn equal_aspect(x: (f64, f64), y: (f64, f64), px: (u32, u32)) -> ((f64, f64), (f64, f64)) {
    let (w, h) = (px.0.max(1) as f64, px.1.max(1) as f64);
    let scale = (w / (x.1 - x.0)).min(h / (y.1 - y.0));
    let widen = |(lo, hi): (f64, f64), pixels: f64| {
        let (mid, half) = (0.5 * (lo + hi), 0.5 * pixels / scale);
        (mid - half, mid + half)
    };
    (widen(x, w), widen(y, h))
}

/// Pixel size of the plotting area a chart built on an area of `dim` pixels gets, with the
/// shared margin and label areas (what [`equal_aspect`] needs before the chart exists).
pub fn plot_pixels(dim: (u32, u32)) -> (u32, u32) {
    (dim.0.saturating_sub(2 * MARGIN + Y_LABEL_AREA), dim.1.saturating_sub(2 * MARGIN + X_LABEL_AREA))
}

impl Figure for XyMap<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let body = layout::titled(root, self.title)?;
        let plot = layout::with_legend(&body, &scene::legend(&self.flown, self.scenario), MARGIN as i32, 0)?;
        let (xr, yr) = scene::extent_xy(&self.flown, self.scenario);
        let (xr, yr) = equal_aspect(xr, yr, plot_pixels(plot.dim_in_pixel()));
        let mut chart = ChartBuilder::on(&plot)
            .margin(MARGIN)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
        mesh(&mut chart, ("x (m)", Scale::Linear), ("y (m)", Scale::Linear))?;
        for o in scene::obstacles(self.scenario) {
            let c = (o.center[0], o.center[1]);
            // Radius in pixels from the chart's own mapping, so the disc is exactly to scale.
            let r_px = (chart.backend_coord(&(c.0 + o.radius, c.1)).0 - chart.backend_coord(&c).0).unsigned_abs();
            let colour = if o.travel_to.is_some() { style::MOVING } else { style::OBSTACLE };
            let area = chart.plotting_area();
            area.draw(&Circle::new(c, r_px, colour.mix(style::OBSTACLE_ALPHA).filled()))?;
            area.draw(&Circle::new(c, r_px, colour.stroke_width(1)))?;
            area.draw(&Circle::new(c, 2, colour.filled()))?;
            if let Some(to) = o.travel_to {
                let travel = style::SeriesStyle { colour, dash: style::Dash::Dotted };
                marks::path(area, vec![c, (to[0], to[1])], travel)?;
            }
        }
        let area = chart.plotting_area();
        for f in &self.flown {
            marks::path(area, f.points.iter().map(|p| (p.x, p.y)).collect(), f.style)?;
        }
        for (i, u) in self.scenario.uavs.iter().enumerate() {
            let c = scene::marker_colour(i, self.n_runs);
            marks::start(area, (u.position.x, u.position.y), c)?;
            marks::target(area, (u.target_position.x, u.target_position.y), c)?;
        }
        Ok(())
    }
}
