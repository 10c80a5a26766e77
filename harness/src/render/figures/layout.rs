//! Splitting a figure into title, panels and legend column, with the same spacing everywhere.

use super::legend::{self, Entry};
use super::style;
use crate::error::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Space around each chart, px.
pub const MARGIN: u32 = 16;
/// Height of the x tick labels plus the x axis description, px.
pub const X_LABEL_AREA: u32 = 70;
/// Width of the y tick labels plus the y axis description, px.
pub const Y_LABEL_AREA: u32 = 100;

/// Draws `title` centred in a strip at the top of `root` and returns the rest.
pub fn titled<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, title: &str) -> Result<DrawingArea<DB, Shift>> {
    if title.is_empty() {
        return Ok(root.clone());
    }
    let h = style::size::TITLE * 2;
    let (strip, rest) = root.split_vertically(h);
    let (w, _) = strip.dim_in_pixel();
    let font = style::text(style::size::TITLE).pos(Pos::new(HPos::Center, VPos::Center));
    strip.draw(&Text::new(title.to_string(), ((w / 2) as i32, (h / 2) as i32), font))?;
    Ok(rest)
}

/// Splits `area` into the plot (left) and a legend column (right) at least `min_width` px and
/// wide enough for `entries`, draws the legend aligned with the plot's top, and returns the
/// plot part. Panels stacked in one figure pass the widest of their legends as `min_width` so
/// that their time axes line up.
pub fn with_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    top: i32,
    min_width: u32,
) -> Result<DrawingArea<DB, Shift>> {
    let w = legend::width(area, entries).max(if entries.is_empty() { 0 } else { min_width });
    if w == 0 {
        return Ok(area.clone());
    }
    let (aw, _) = area.dim_in_pixel();
    let (plot, col) = area.split_horizontally(aw.saturating_sub(w));
    legend::draw(&col, entries, top)?;
    Ok(plot)
}

/// `rows` × `cols` equal panels, row-major.
pub fn grid<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, rows: usize, cols: usize) -> Vec<DrawingArea<DB, Shift>> {
    area.split_evenly((rows.max(1), cols.max(1)))
}
