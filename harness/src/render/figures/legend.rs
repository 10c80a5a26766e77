//! Legends, drawn in their own column beside the plot so they never cover data (plotters' own
//! series labels are drawn inside the plotting area).

use super::marks;
use super::style::{self, SeriesStyle};
use crate::error::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

/// What the sample beside a legend label looks like.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Swatch {
    Line(SeriesStyle),
    /// A start marker (hollow circle).
    Circle(RGBColor),
    /// A target marker (cross).
    Cross(RGBColor),
    /// A translucent filled disc (obstacles).
    Patch(RGBColor, f64),
}

/// One legend row.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    pub label: String,
    pub swatch: Swatch,
}

impl Entry {
    pub fn new(label: impl Into<String>, swatch: Swatch) -> Self {
        Self { label: label.into(), swatch }
    }
}

/// Length of the line sample, px.
const SAMPLE: i32 = 44;
/// Gap between sample and label, and the column's padding, px.
const PAD: i32 = 10;

/// Width the legend column needs for `entries` on `area`'s backend (text is measured with the
/// registered font, so long labels get a wider column).
pub fn width<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, entries: &[Entry]) -> u32 {
    let font = style::text(style::size::LEGEND);
    let widest = entries.iter().filter_map(|e| area.estimate_text_size(&e.label, &font).ok()).map(|(w, _)| w).max().unwrap_or(0);
    if entries.is_empty() {
        0
    } else {
        widest + (SAMPLE + 5 * PAD) as u32
    }
}

/// Draws `entries` top-down in `area`, starting `top` px from its top (to line up with the plot).
pub fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, entries: &[Entry], top: i32) -> Result<()> {
    let font = style::text(style::size::LEGEND)
        .pos(plotters::style::text_anchor::Pos::new(plotters::style::text_anchor::HPos::Left, plotters::style::text_anchor::VPos::Center));
    let row = (style::size::LEGEND as f64 * 1.6) as i32;
    for (k, e) in entries.iter().enumerate() {
        let y = top + row / 2 + k as i32 * row;
        let x0 = PAD;
        draw_swatch(area, e.swatch, (x0, y))?;
        area.draw(&Text::new(e.label.clone(), (x0 + SAMPLE + PAD, y), font.clone()))?;
    }
    Ok(())
}

fn draw_swatch<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, swatch: Swatch, (x, y): (i32, i32)) -> Result<()> {
    let mid = (x + SAMPLE / 2, y);
    match swatch {
        Swatch::Line(s) => marks::path(area, vec![(x, y), (x + SAMPLE, y)], s)?,
        Swatch::Circle(c) => marks::start(area, mid, c)?,
        Swatch::Cross(c) => marks::target(area, mid, c)?,
        Swatch::Patch(c, alpha) => {
            area.draw(&Circle::new(mid, style::size::MARKER + 3, c.mix(alpha).filled()))?;
            area.draw(&Circle::new(mid, style::size::MARKER + 3, c.stroke_width(1)))?;
        }
    }
    Ok(())
}
