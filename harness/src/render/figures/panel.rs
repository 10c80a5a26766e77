//! The line-chart panel every 2-D figure but the x-y map is made of: labelled axes, data series,
//! dashed reference lines (bounds, thresholds) and a legend column.
//!
//! Figures only describe panels (what to plot, labels with units); this module alone decides how
//! a panel looks, so every figure of every experiment looks the same.

use super::backends::{self, Figure, Size};
use super::data::{finite_range, num, Points};
use super::layout::{self, MARGIN, X_LABEL_AREA, Y_LABEL_AREA};
use super::legend::{self, Entry, Swatch};
use super::marks;
use super::style::{self, SeriesStyle};
use crate::error::Result;
use plotters::coord::combinators::{BindKeyPoints, LogCoord, WithKeyPoints};
use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Linear or logarithmic axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scale {
    #[default]
    Linear,
    /// Base-10 logarithmic; non-positive values are left out.
    Log,
}

/// One named line.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub style: SeriesStyle,
    pub points: Points,
    /// Mark every point (sweeps have few points, each one a run).
    pub markers: bool,
}

impl Series {
    /// A line of at most [`super::budget::MAX_POINTS`] points (decimated).
    pub fn line(label: impl Into<String>, style: SeriesStyle, points: Points) -> Self {
        Self { label: label.into(), style, points: super::budget::decimate(points), markers: false }
    }
}

/// Horizontal reference lines sharing one legend entry (e.g. both velocity bounds).
#[derive(Debug, Clone, PartialEq)]
pub struct RefLine {
    pub label: String,
    pub values: Vec<f64>,
}

impl RefLine {
    /// A lower and an upper bound, labelled with their values ("bounds ±0.4 m/s" when symmetric).
    pub fn bounds(lo: f64, hi: f64, unit: &str) -> Self {
        let label = if (lo + hi).abs() < 1e-12 {
            format!("bounds ±{} {unit}", num(hi))
        } else {
            format!("bounds {} to {} {unit}", num(lo), num(hi))
        };
        Self { label, values: vec![lo, hi] }
    }

    /// One threshold, labelled with its name and value ("ξ_pr = 0.35 m").
    pub fn threshold(name: &str, value: f64, unit: &str) -> Self {
        Self { label: format!("{name} = {} {unit}", num(value)), values: vec![value] }
    }
}

/// A translucent band between a lower and an upper line (an interval around a series), in the
/// colour of the series it belongs to; it has no legend row of its own.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    pub colour: RGBColor,
    /// (x, lower, upper), x ascending.
    pub points: Vec<(f64, f64, f64)>,
}

/// Opacity of interval bands: light enough that overlapping bands of two series stay readable.
const BAND_ALPHA: f64 = 0.18;

/// A panel: axes with units, series, reference lines.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// Short caption above the panel (may be empty).
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Interval bands, drawn under the series.
    pub bands: Vec<Band>,
    pub refs: Vec<RefLine>,
    pub x_scale: Scale,
    pub y_scale: Scale,
    /// Margin added on each side of the x data range, as a fraction of it: 0 for time axes
    /// (the run starts and ends at the frame), a little for sweeps so end samples stay visible.
    pub x_pad: f64,
}

/// x-axis label of every time series.
pub const TIME_LABEL: &str = "time (s)";

impl Panel {
    /// A panel over time, the x axis of most figures.
    pub fn over_time(title: impl Into<String>, y_label: impl Into<String>) -> Self {
        Self { title: title.into(), x_label: TIME_LABEL.into(), y_label: y_label.into(), ..Self::default() }
    }

    /// Adds reference lines (bounds, a threshold) drawn dashed in black.
    pub fn with_ref(mut self, r: RefLine) -> Self {
        self.refs.push(r);
        self
    }

    /// Adds data series.
    pub fn with_series(mut self, s: impl IntoIterator<Item = Series>) -> Self {
        self.series.extend(s);
        self
    }

    /// The legend rows: series first, then reference lines.
    pub fn legend(&self) -> Vec<Entry> {
        let series = self.series.iter().map(|s| Entry::new(s.label.clone(), Swatch::Line(s.style)));
        let refs = self.refs.iter().map(|r| Entry::new(r.label.clone(), Swatch::Line(SeriesStyle::reference())));
        series.chain(refs).collect()
    }

    fn visible(&self, v: f64, scale: Scale) -> bool {
        v.is_finite() && (scale == Scale::Linear || v > 0.0)
    }

    fn x_range(&self) -> (f64, f64) {
        let xs = self.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)).filter(|x| self.visible(*x, self.x_scale));
        padded(finite_range(xs), self.x_scale, self.x_pad)
    }

    fn y_range(&self) -> (f64, f64) {
        let ys = self.series.iter().flat_map(|s| s.points.iter().map(|p| p.1));
        let refs = self.refs.iter().flat_map(|r| r.values.iter().copied());
        let bands = self.bands.iter().flat_map(|b| b.points.iter().flat_map(|p| [p.1, p.2]));
        padded(finite_range(ys.chain(refs).chain(bands).filter(|y| self.visible(*y, self.y_scale))), self.y_scale, 0.06)
    }
}

/// A data range widened by `pad` of its span on each side (by a factor on log axes), never empty.
pub fn padded(range: Option<(f64, f64)>, scale: Scale, pad: f64) -> (f64, f64) {
    match (scale, range) {
        (Scale::Linear, None) => (0.0, 1.0),
        (Scale::Log, None) => (1.0, 10.0),
        (Scale::Linear, Some((lo, hi))) => {
            let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) * 0.1 };
            let mid_pad = if hi > lo { 0.0 } else { span };
            (lo - span * pad - mid_pad, hi + span * pad + mid_pad)
        }
        (Scale::Log, Some((lo, hi))) => {
            let f = if hi > lo { (hi / lo).powf(pad).max(1.0 + pad) } else { 2.0 };
            (lo / f, hi * f)
        }
    }
}

/// Tick label text. Linear axes: enough decimals for the axis span (so float noise near zero
/// prints as 0), no trailing zeros. Log axes: three significant digits of the value itself.
/// Scientific notation for very small or large magnitudes.
pub fn tick_label(v: f64, span: f64, scale: Scale) -> String {
    let a = v.abs();
    let decimals = match scale {
        Scale::Linear if a < span * 1e-9 => return "0".into(),
        _ if !(1e-3..1e5).contains(&a) => {
            // Mantissa digits enough to tell ticks `span` apart (one for log axes' 1-2-5 ticks).
            let digits = match scale {
                Scale::Linear => (a.log10().floor() - span.log10().floor() + 1.0).clamp(0.0, 3.0) as usize,
                Scale::Log => 1,
            };
            let s = format!("{v:.digits$e}");
            return match s.split_once('e') {
                Some((m, e)) if m.contains('.') => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
                _ => s,
            };
        }
        Scale::Linear if span >= 20.0 => 0,
        Scale::Linear => (2.0 - span.log10().floor()).clamp(0.0, 6.0) as usize,
        Scale::Log => (2.0 - a.log10().floor()).clamp(0.0, 6.0) as usize,
    };
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Ticks of a log axis over [lo, hi]: (labelled, grid-only). Labelled are 1, 2, 5 × 10^k, or every
/// integer multiple when the range holds fewer than three of those (plotters' own log axis
/// labels only powers of ten, which leaves a range of one decade with a single label).
pub fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let mut all = Vec::new();
    if lo > 0.0 && hi > lo && hi.is_finite() {
        for k in lo.log10().floor() as i32..=hi.log10().ceil() as i32 {
            for m in 1..10 {
                let v = m as f64 * 10f64.powi(k);
                if v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9) {
                    all.push((m, v));
                }
            }
        }
    }
    let main: Vec<f64> = all.iter().filter(|(m, _)| [1, 2, 5].contains(m)).map(|(_, v)| *v).collect();
    let values: Vec<f64> = all.iter().map(|(_, v)| *v).collect();
    let labelled = if main.len() >= 3 { main } else { values.clone() };
    (labelled, values)
}

/// Draws `panel` into `area`, its legend column at least `legend_width` px wide.
pub fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel, legend_width: u32) -> Result<()> {
    let top = (MARGIN + if panel.title.is_empty() { 0 } else { caption_height() }) as i32;
    let plot = layout::with_legend(area, &panel.legend(), top, legend_width)?;
    let (x0, x1) = panel.x_range();
    let (y0, y1) = panel.y_range();
    match (panel.x_scale, panel.y_scale) {
        (Scale::Linear, Scale::Linear) => draw_on(&plot, panel, x0..x1, y0..y1),
        (Scale::Log, Scale::Log) => draw_on(&plot, panel, log_axis(x0, x1), log_axis(y0, y1)),
        (Scale::Linear, Scale::Log) => draw_on(&plot, panel, x0..x1, log_axis(y0, y1)),
        (Scale::Log, Scale::Linear) => draw_on(&plot, panel, log_axis(x0, x1), y0..y1),
    }
}

/// A log axis over [lo, hi] with the ticks of [`log_ticks`].
pub(crate) fn log_axis(lo: f64, hi: f64) -> WithKeyPoints<LogCoord<f64>> {
    let (labelled, grid) = log_ticks(lo, hi);
    (lo..hi).log_scale().with_key_points(labelled).with_light_points(grid)
}

/// Height plotters gives a chart caption of the axis-label size.
fn caption_height() -> u32 {
    style::size::AXIS_LABEL + 10
}

fn draw_on<DB, X, Y>(plot: &DrawingArea<DB, Shift>, panel: &Panel, x: X, y: Y) -> Result<()>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let mut builder = ChartBuilder::on(plot);
    builder.margin(MARGIN).x_label_area_size(X_LABEL_AREA).y_label_area_size(Y_LABEL_AREA);
    if !panel.title.is_empty() {
        builder.caption(&panel.title, style::text(style::size::AXIS_LABEL));
    }
    let mut chart = builder.build_cartesian_2d(x, y)?;
    let xr = chart.x_range();
    mesh(&mut chart, (&panel.x_label, panel.x_scale), (&panel.y_label, panel.y_scale))?;
    let area = chart.plotting_area();
    for b in &panel.bands {
        let pts: Vec<(f64, f64, f64)> = b
            .points
            .iter()
            .copied()
            .filter(|(x, lo, hi)| {
                panel.visible(*x, panel.x_scale) && panel.visible(*lo, panel.y_scale) && panel.visible(*hi, panel.y_scale)
            })
            .collect();
        if pts.len() >= 2 {
            let outline: Vec<(f64, f64)> = pts.iter().map(|p| (p.0, p.1)).chain(pts.iter().rev().map(|p| (p.0, p.2))).collect();
            area.draw(&Polygon::new(outline, b.colour.mix(BAND_ALPHA).filled()))?;
        }
    }
    for r in &panel.refs {
        for v in r.values.iter().filter(|v| panel.visible(**v, panel.y_scale)) {
            marks::path(area, vec![(xr.start, *v), (xr.end, *v)], SeriesStyle::reference())?;
        }
    }
    for s in &panel.series {
        let pts: Points =
            s.points.iter().copied().filter(|(x, y)| panel.visible(*x, panel.x_scale) && panel.visible(*y, panel.y_scale)).collect();
        marks::path(area, pts.clone(), s.style)?;
        if s.markers {
            for p in pts {
                marks::dot(area, p, s.style.colour)?;
            }
        }
    }
    Ok(())
}

/// A figure made of panels in a grid under one title.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelFigure {
    pub title: String,
    pub rows: usize,
    pub cols: usize,
    /// Row-major; missing cells stay empty.
    pub panels: Vec<Panel>,
}

impl Figure for PanelFigure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let body = layout::titled(root, &self.title)?;
        let legend_width = self.panels.iter().map(|p| legend::width(root, &p.legend())).max().unwrap_or(0);
        for (cell, panel) in layout::grid(&body, self.rows, self.cols).iter().zip(&self.panels) {
            draw(cell, panel, legend_width)?;
        }
        Ok(())
    }
}

impl PanelFigure {
    /// `panels` stacked in one column.
    pub fn column(title: impl Into<String>, panels: Vec<Panel>) -> Self {
        Self { title: title.into(), rows: panels.len(), cols: 1, panels }
    }

    /// Writes `<stem>.png` and `<stem>.svg`, `height_per_row` px per row.
    pub fn write(&self, stem: &Path, width: u32, height_per_row: u32) -> Result<Vec<PathBuf>> {
        let size: Size = (width, height_per_row * self.rows.max(1) as u32 + style::size::TITLE * 2);
        backends::both(stem, size, self)
    }
}

/// Grid, ticks and axis descriptions of a 2-D chart, in the shared style.
pub fn mesh<DB, X, Y>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    (x_label, xs): (&str, Scale),
    (y_label, ys): (&str, Scale),
) -> Result<()>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let xspan = chart.x_range().end - chart.x_range().start;
    let xfmt = move |v: &f64| tick_label(*v, xspan, xs);
    mesh_with_x_ticks(chart, (x_label, &xfmt, 8), (y_label, ys))
}

/// The text of a tick at a value.
pub type TickText<'a> = &'a dyn Fn(&f64) -> String;

/// [`mesh`] with the x ticks' text and count given: the categorical axes of box plots and
/// bar charts name their categories instead of printing numbers.
pub fn mesh_with_x_ticks<DB, X, Y>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    (x_label, xfmt, x_ticks): (&str, TickText<'_>, usize),
    (y_label, ys): (&str, Scale),
) -> Result<()>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let yr = chart.y_range();
    let yspan = yr.end - yr.start;
    let yfmt = |v: &f64| tick_label(*v, yspan, ys);
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .axis_desc_style(style::text(style::size::AXIS_LABEL))
        .label_style(style::text(style::size::TICK))
        .x_label_formatter(xfmt)
        .y_label_formatter(&yfmt)
        .x_labels(x_ticks)
        .y_labels(6)
        .max_light_lines(1)
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()?;
    Ok(())
}
