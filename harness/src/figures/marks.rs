//! Marks shared by charts and legends, generic over the coordinate system (2-D chart, 3-D
//! chart, or raw pixels), so a dashed line or a start marker looks the same everywhere.

use super::style::{self, SeriesStyle};
use crate::error::Result;
use plotters::coord::CoordTranslate;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// A polyline in `area`'s coordinates with a series' colour and dash pattern.
pub fn path<DB: DrawingBackend, CT: CoordTranslate>(area: &DrawingArea<DB, CT>, pts: Vec<CT::From>, s: SeriesStyle) -> Result<()>
where
    CT::From: Clone,
{
    let stroke = style::line(s.colour);
    match s.dash.pattern() {
        None => area.draw(&PathElement::new(pts, stroke))?,
        Some((on, off)) => area.draw(&DashedPathElement::new(pts, on, off, stroke))?,
    }
    Ok(())
}

/// A start marker: hollow circle.
pub fn start<DB: DrawingBackend, CT: CoordTranslate>(area: &DrawingArea<DB, CT>, at: CT::From, c: RGBColor) -> Result<()> {
    area.draw(&Circle::new(at, style::size::MARKER, c.stroke_width(3)))?;
    Ok(())
}

/// A target marker: diagonal cross.
pub fn target<DB: DrawingBackend, CT: CoordTranslate>(area: &DrawingArea<DB, CT>, at: CT::From, c: RGBColor) -> Result<()> {
    area.draw(&Cross::new(at, style::size::MARKER, c.stroke_width(3)))?;
    Ok(())
}

/// A filled point (sweep samples).
pub fn dot<DB: DrawingBackend, CT: CoordTranslate>(area: &DrawingArea<DB, CT>, at: CT::From, c: RGBColor) -> Result<()> {
    area.draw(&Circle::new(at, style::size::MARKER - 3, c.filled()))?;
    Ok(())
}
