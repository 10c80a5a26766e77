//! Box plots of one metric per planner over a scenario family: the distribution the family's
//! verdicts rest on, not a single flight.
//!
//! Box = quartiles (linear interpolation between order statistics, Hyndman & Fan type 7, the
//! default of NumPy and R), line = median, whiskers = the most extreme values within 1.5 IQR of
//! the box (Tukey), dots = values beyond the whiskers. Each category's label carries its n.

use super::backends::{self, Figure};
use super::categorical::{self, CategoryAxis, CategoryMarks, CategoryPanel};
use super::layout;
use super::panel::Scale;
use super::style;
use crate::error::Result;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Half the width of a box, in category units.
const HALF_WIDTH: f64 = 0.3;
/// Opacity of a box's fill.
const FILL_ALPHA: f64 = 0.25;

/// Five-number summary with Tukey whiskers and outliers.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxStats {
    pub n: usize,
    pub q1: f64,
    pub median: f64,
    pub q3: f64,
    pub whisker_lo: f64,
    pub whisker_hi: f64,
    pub outliers: Vec<f64>,
}

pub use crate::results::stats::bootstrap::quantile;

impl BoxStats {
    /// The summary of the finite values among `values` (`None` if there are none; a run that
    /// has no value for the metric, e.g. no time to goal, is left out and the n says so).
    pub fn of(values: &[f64]) -> Option<Self> {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let (q1, median, q3) = (quantile(&v, 0.25), quantile(&v, 0.5), quantile(&v, 0.75));
        let (lo_fence, hi_fence) = (q1 - 1.5 * (q3 - q1), q3 + 1.5 * (q3 - q1));
        let inside = || v.iter().copied().filter(|x| (lo_fence..=hi_fence).contains(x));
        // Interpolated quartiles can lie beyond every value inside the fences (few, skewed
        // values); the whisker then ends at the box, as in matplotlib.
        let whisker_lo = inside().fold(f64::INFINITY, f64::min).min(q1);
        let whisker_hi = inside().fold(f64::NEG_INFINITY, f64::max).max(q3);
        let outliers = v.iter().copied().filter(|x| !(lo_fence..=hi_fence).contains(x)).collect();
        Some(Self { n: v.len(), q1, median, q3, whisker_lo, whisker_hi, outliers })
    }

    fn values(&self) -> impl Iterator<Item = f64> + '_ {
        [self.whisker_lo, self.q1, self.median, self.q3, self.whisker_hi].into_iter().chain(self.outliers.iter().copied())
    }
}

/// One box: a planner's values of the metric.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxGroup {
    pub label: String,
    pub values: Vec<f64>,
}

/// One panel: a metric (y label with unit) over the groups.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxPanel {
    pub y_label: String,
    pub y_scale: Scale,
    pub groups: Vec<BoxGroup>,
}

struct Boxes(Vec<Option<BoxStats>>);

impl CategoryMarks for Boxes {
    fn draw<DB: DrawingBackend, Y: Ranged<ValueType = f64>>(&self, area: &DrawingArea<DB, Cartesian2d<CategoryAxis, Y>>) -> Result<()> {
        for (k, b) in self.0.iter().enumerate() {
            let Some(b) = b else { continue };
            let (x, c) = (k as f64, style::colour(k));
            let stroke = c.stroke_width(3);
            let (x0, x1) = (x - HALF_WIDTH, x + HALF_WIDTH);
            area.draw(&Rectangle::new([(x0, b.q1), (x1, b.q3)], c.mix(FILL_ALPHA).filled()))?;
            area.draw(&Rectangle::new([(x0, b.q1), (x1, b.q3)], stroke))?;
            area.draw(&PathElement::new(vec![(x0, b.median), (x1, b.median)], c.stroke_width(style::size::LINE + 1)))?;
            for (from, to) in [(b.q3, b.whisker_hi), (b.q1, b.whisker_lo)] {
                area.draw(&PathElement::new(vec![(x, from), (x, to)], stroke))?;
                area.draw(&PathElement::new(vec![(x - HALF_WIDTH / 2.0, to), (x + HALF_WIDTH / 2.0, to)], stroke))?;
            }
            for &o in &b.outliers {
                area.draw(&Circle::new((x, o), 5, c.stroke_width(2)))?;
            }
        }
        Ok(())
    }
}

struct BoxFigure {
    title: String,
    panels: Vec<(CategoryPanel, Boxes)>,
}

impl Figure for BoxFigure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let body = layout::titled(root, &self.title)?;
        let cells = layout::grid(&body, 1, self.panels.len());
        for (cell, (panel, boxes)) in cells.iter().zip(&self.panels) {
            categorical::draw(cell, panel, boxes)?;
        }
        Ok(())
    }
}

/// Draws one box-plot panel per metric side by side; the x labels are the groups' labels with
/// their n (finite values), e.g. `dnmpc (n = 48)`.
pub fn box_plots(stem: &Path, title: &str, x_label: &str, panels: &[BoxPanel]) -> Result<Vec<PathBuf>> {
    let panels: Vec<(CategoryPanel, Boxes)> = panels
        .iter()
        .map(|p| {
            let stats: Vec<Option<BoxStats>> = p.groups.iter().map(|g| BoxStats::of(&g.values)).collect();
            let categories =
                p.groups.iter().zip(&stats).map(|(g, s)| format!("{} (n = {})", g.label, s.as_ref().map_or(0, |s| s.n))).collect();
            let y_values = stats.iter().flatten().flat_map(|s| s.values().collect::<Vec<_>>()).collect();
            let panel = CategoryPanel {
                title: String::new(),
                x_label: x_label.into(),
                categories,
                y_label: p.y_label.clone(),
                y_scale: p.y_scale,
                y_values,
                y_fixed: None,
                legend: Vec::new(),
            };
            (panel, Boxes(stats))
        })
        .collect();
    let cols = panels.len().max(1) as u32;
    let width = panels.iter().map(|(p, _)| 260 + 190 * p.categories.len() as u32).max().unwrap_or(900).max(700);
    let fig = BoxFigure { title: title.into(), panels };
    backends::both(stem, (width * cols, 760), &fig)
}
