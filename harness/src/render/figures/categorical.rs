//! Charts whose x axis is a list of categories (planners) rather than a number: box plots and
//! rate bars. This module builds the axes in the shared style; the figures only say what marks
//! to draw at each category's position (0, 1, 2, … on the x axis).

use super::data::finite_range;
use super::layout::{self, MARGIN, X_LABEL_AREA, Y_LABEL_AREA};
use super::legend::Entry;
use super::panel::{self, log_axis, padded, Scale};
use super::style;
use crate::error::Result;
use plotters::coord::ranged1d::{AsRangedCoord, KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::ops::Range;

/// The x axis of a categorical chart: category k sits at x = k, ticks (and grid lines) only
/// there, so every category gets its name whatever the tick density plotters would choose.
#[derive(Clone)]
pub struct CategoryAxis {
    inner: RangedCoordf64,
    n: usize,
}

impl CategoryAxis {
    /// Positions 0 … n − 1 with room for a box or bar on each side.
    pub fn new(n: usize) -> Self {
        Self { inner: (-0.6..n.max(1) as f64 - 0.4).into(), n }
    }
}

impl Ranged for CategoryAxis {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;
    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(v, limit)
    }
    fn key_points<Hint: KeyPointHint>(&self, _hint: Hint) -> Vec<f64> {
        (0..self.n).map(|k| k as f64).collect()
    }
    fn range(&self) -> Range<f64> {
        self.inner.range()
    }
}

impl ValueFormatter<f64> for CategoryAxis {
    fn format(v: &f64) -> String {
        format!("{v}")
    }
}

/// What a categorical figure draws at the categories' positions, for any y axis type (linear
/// or logarithmic).
pub trait CategoryMarks {
    fn draw<DB: DrawingBackend, Y: Ranged<ValueType = f64>>(&self, area: &DrawingArea<DB, Cartesian2d<CategoryAxis, Y>>) -> Result<()>;
}

/// Axes of one categorical panel.
#[derive(Debug, Clone, PartialEq)]
pub struct CategoryPanel {
    pub title: String,
    pub x_label: String,
    pub categories: Vec<String>,
    pub y_label: String,
    pub y_scale: Scale,
    /// Every y value the marks draw (sets the y range; non-finite and, on a log axis,
    /// non-positive values are left out).
    pub y_values: Vec<f64>,
    /// Fixed y range instead of the data's (e.g. 0–100 % for rates).
    pub y_fixed: Option<(f64, f64)>,
    pub legend: Vec<Entry>,
}

impl CategoryPanel {
    fn y_range(&self) -> (f64, f64) {
        if let Some(r) = self.y_fixed {
            return r;
        }
        let visible = |v: &f64| v.is_finite() && (self.y_scale == Scale::Linear || *v > 0.0);
        padded(finite_range(self.y_values.iter().copied().filter(visible)), self.y_scale, 0.06)
    }
}

/// Draws `panel`'s axes into `area` and `marks` on them.
pub fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &CategoryPanel, marks: &impl CategoryMarks) -> Result<()> {
    let top = MARGIN as i32;
    let plot = layout::with_legend(area, &panel.legend, top, 0)?;
    let x = CategoryAxis::new(panel.categories.len());
    let (y0, y1) = panel.y_range();
    match panel.y_scale {
        Scale::Linear => draw_on(&plot, panel, x, y0..y1, marks),
        Scale::Log => draw_on(&plot, panel, x, log_axis(y0, y1), marks),
    }
}

fn draw_on<DB, Y>(plot: &DrawingArea<DB, Shift>, panel: &CategoryPanel, x: CategoryAxis, y: Y, marks: &impl CategoryMarks) -> Result<()>
where
    DB: DrawingBackend,
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let mut builder = ChartBuilder::on(plot);
    builder.margin(MARGIN).x_label_area_size(X_LABEL_AREA).y_label_area_size(Y_LABEL_AREA);
    if !panel.title.is_empty() {
        builder.caption(&panel.title, style::text(style::size::AXIS_LABEL));
    }
    let mut chart = builder.build_cartesian_2d(x, y)?;
    let names = panel.categories.clone();
    let name = move |v: &f64| {
        let k = v.round();
        if (v - k).abs() < 1e-6 && k >= 0.0 {
            names.get(k as usize).cloned().unwrap_or_default()
        } else {
            String::new()
        }
    };
    panel::mesh_with_x_ticks(&mut chart, (&panel.x_label, &name, panel.categories.len()), (&panel.y_label, panel.y_scale))?;
    marks.draw(chart.plotting_area())
}
