//! 3-D view of one run's paths among the cylinders (paper Fig. 3).

use super::backends::{self, Figure};
use super::data::finite_range;
use super::layout::{self, MARGIN};
use super::marks;
use super::panel::{tick_label, Scale};
use super::scene::{self, Flown};
use super::style;
use crate::error::Result;
use planners::Scenario;
use plotters::coord::cartesian::Cartesian3d;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use sim::records::RunRecord;
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};

/// Paths of every UAV of `run` in x, y, z with the obstacles as wire-frame cylinders of their
/// safety radius (rings at three heights joined by vertical lines), starts as circles and
/// targets as crosses. The axes are scaled alike, so the view is not stretched.
///
/// plotters' 3-D charts put their second axis upwards, so points are passed as (x, z, y).
pub fn trajectories_3d(stem: &Path, title: &str, run: &RunRecord, scenario: &Scenario) -> Result<Vec<PathBuf>> {
    let fig = View3d { title, flown: scene::flown(std::slice::from_ref(run)), scenario };
    backends::both(stem, (1500, 1200), &fig)
}

struct View3d<'a> {
    title: &'a str,
    flown: Vec<Flown>,
    scenario: &'a Scenario,
}

/// Points on a ring of each cylinder.
const RING_POINTS: usize = 48;
/// Vertical lines per cylinder.
const RODS: usize = 8;

impl View3d<'_> {
    /// The vertical range: from the ground (or lower) to half a metre above the highest point.
    fn z_range(&self) -> (f64, f64) {
        let zs = self.flown.iter().flat_map(|f| f.points.iter().map(|p| p.z));
        let targets = self.scenario.uavs.iter().flat_map(|u| [u.position.z, u.target_position.z]);
        let (lo, hi) = finite_range(zs.chain(targets)).unwrap_or((0.0, 1.0));
        (lo.min(0.0), hi + 0.5)
    }
}

impl Figure for View3d<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let body = layout::titled(root, self.title)?;
        let plot = layout::with_legend(&body, &scene::legend(&self.flown, self.scenario), MARGIN as i32, 0)?;
        let (xr, yr) = scene::extent_xy(&self.flown, self.scenario);
        let zr = self.z_range();
        let mut chart = ChartBuilder::on(&plot).margin(MARGIN).build_cartesian_3d(xr.0..xr.1, zr.0..zr.1, yr.0..yr.1)?;
        // Same pixels per metre on every axis (plotters would otherwise make a cube).
        let (w, h) = plot.dim_in_pixel();
        let longest = (xr.1 - xr.0).max(yr.1 - yr.0).max(zr.1 - zr.0);
        let ppm = 0.8 * w.min(h) as f64 / longest;
        let px = |r: (f64, f64)| ((r.1 - r.0) * ppm).round() as i32;
        chart.set_3d_pixel_range((px(xr), px(zr), px(yr)));
        chart.with_projection(|mut p| {
            p.yaw = 0.65;
            p.pitch = 0.45;
            p.scale = 1.0;
            p.into_matrix()
        });
        let (xs, zs, ys) = (xr.1 - xr.0, zr.1 - zr.0, yr.1 - yr.0);
        let (fx, fy, fz) = (
            move |v: &f64| tick_label(*v, xs, Scale::Linear),
            move |v: &f64| tick_label(*v, ys, Scale::Linear),
            move |v: &f64| tick_label(*v, zs, Scale::Linear),
        );
        chart
            .configure_axes()
            .label_style(style::text(style::size::TICK))
            .x_formatter(&fx)
            .y_formatter(&fz)
            .z_formatter(&fy)
            .x_labels(6)
            .y_labels(4)
            .z_labels(6)
            .max_light_lines(0)
            .bold_grid_style(RGBColor(215, 215, 215))
            .axis_panel_style(RGBColor(248, 248, 248))
            .draw()?;
        let area = chart.plotting_area();
        axis_titles(area, xr, yr, zr)?;
        for o in scene::obstacles(self.scenario) {
            let colour = if o.travel_to.is_some() { style::MOVING } else { style::OBSTACLE };
            cylinder(area, o.center, o.radius, zr, colour)?;
        }
        for f in &self.flown {
            marks::path(area, f.points.iter().map(|p| (p.x, p.z, p.y)).collect(), f.style)?;
        }
        for (i, u) in self.scenario.uavs.iter().enumerate() {
            let c = scene::marker_colour(i, 1);
            marks::start(area, (u.position.x, u.position.z, u.position.y), c)?;
            marks::target(area, (u.target_position.x, u.target_position.z, u.target_position.y), c)?;
        }
        Ok(())
    }
}

/// The plotting area of a 3-D chart over f64 axes.
type Area3d<DB> = DrawingArea<DB, Cartesian3d<RangedCoordf64, RangedCoordf64, RangedCoordf64>>;

/// A wire-frame cylinder over the whole vertical range.
fn cylinder<DB: DrawingBackend>(area: &Area3d<DB>, c: [f64; 2], r: f64, (z0, z1): (f64, f64), colour: RGBColor) -> Result<()> {
    let at = |a: f64, z: f64| (c[0] + r * a.cos(), z, c[1] + r * a.sin());
    for z in [z0, 0.5 * (z0 + z1), z1] {
        let ring: Vec<_> = (0..=RING_POINTS).map(|k| at(TAU * k as f64 / RING_POINTS as f64, z)).collect();
        area.draw(&PathElement::new(ring, colour.mix(0.8).stroke_width(2)))?;
    }
    for k in 0..RODS {
        let a = TAU * k as f64 / RODS as f64;
        area.draw(&PathElement::new(vec![at(a, z0), at(a, z1)], colour.mix(0.5).stroke_width(1)))?;
    }
    Ok(())
}

/// "x (m)", "y (m)", "z (m)" just outside the edges plotters puts the tick labels on (with this
/// projection: x along the front edge at the largest y, y along the edge at the largest x, z up
/// the front-left corner); plotters' 3-D axes have no descriptions of their own.
fn axis_titles<DB: DrawingBackend>(area: &Area3d<DB>, xr: (f64, f64), yr: (f64, f64), zr: (f64, f64)) -> Result<()> {
    let font = style::text(style::size::AXIS_LABEL);
    let (dx, dy) = (0.12 * (xr.1 - xr.0), 0.12 * (yr.1 - yr.0));
    area.draw(&Text::new("x (m)", (0.5 * (xr.0 + xr.1), zr.0, yr.1 + 1.5 * dy), font.clone()))?;
    area.draw(&Text::new("y (m)", (xr.1 + 1.5 * dx, zr.0, 0.5 * (yr.0 + yr.1)), font.clone()))?;
    area.draw(&Text::new("z (m)", (xr.0 - 0.3 * dx, zr.1 + 0.12 * (zr.1 - zr.0), yr.1), font))?;
    Ok(())
}
