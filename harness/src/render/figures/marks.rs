//! Marks shared by charts and legends, generic over the coordinate system (2-D chart, 3-D
//! chart, or raw pixels), so a dashed line or a start marker looks the same everywhere.

use super::style::{self, SeriesStyle};
use crate::error::Result;
use plotters::coord::CoordTranslate;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// How far (px) a dropped vertex may lie from the segment that replaces it: more than the
/// ±1 px jitter of rounding to pixels, less than a wiggle worth seeing.
const SIMPLIFY_TOLERANCE_PX: f64 = 1.0;
/// Shortest segment kept, px (Chebyshev). Shorter thick segments render as spikes.
const MIN_SEGMENT_PX: i32 = 3;

/// A polyline in `area`'s coordinates with a series' colour and dash pattern, simplified in
/// pixel space ([`simplify`]): thick lines made of many sub-pixel segments render with a
/// saw-tooth edge in the bitmap backend, and the SVG gets smaller. Nothing visible is lost.
pub fn path<DB: DrawingBackend, CT: CoordTranslate>(area: &DrawingArea<DB, CT>, pts: Vec<CT::From>, s: SeriesStyle) -> Result<()>
where
    CT::From: Clone,
{
    let pts = simplify(pts, |p| area.map_coordinate(p));
    let stroke = style::line(s.colour);
    match s.dash.pattern() {
        None => area.draw(&PathElement::new(pts, stroke))?,
        Some((on, off)) => area.draw(&DashedPathElement::new(pts, on, off, stroke))?,
    }
    Ok(())
}

/// Drops every vertex that lies within [`SIMPLIFY_TOLERANCE_PX`] (in pixels under `to_px`) of
/// the segment joining its kept neighbours (Lang's simplification: grow each segment from the
/// last kept vertex while every skipped vertex stays within tolerance), and never keeps a vertex
/// closer than [`MIN_SEGMENT_PX`] to the previous one. First and last are kept, and so are real
/// wiggles (solver chatter) larger than the tolerance.
pub fn simplify<P>(pts: Vec<P>, to_px: impl Fn(&P) -> (i32, i32)) -> Vec<P> {
    let n = pts.len();
    if n < 3 {
        return pts;
    }
    let px: Vec<(i32, i32)> = pts.iter().map(&to_px).collect();
    let f = |k: usize| (px[k].0 as f64, px[k].1 as f64);
    let near = |a: usize, b: usize| (px[a].0 - px[b].0).abs().max((px[a].1 - px[b].1).abs()) < MIN_SEGMENT_PX;
    let mut keep = vec![false; n];
    keep[0] = true;
    let mut anchor = 0;
    for j in 2..n {
        let straight = (anchor + 1..j).all(|m| off_segment(f(m), f(anchor), f(j)) <= SIMPLIFY_TOLERANCE_PX);
        if !straight && !near(j - 1, anchor) {
            anchor = j - 1;
            keep[anchor] = true;
        }
    }
    if anchor != 0 && near(anchor, n - 1) {
        keep[anchor] = false;
    }
    keep[n - 1] = true;
    pts.into_iter().zip(keep).filter(|(_, k)| *k).map(|(p, _)| p).collect()
}

/// Distance from `p` to the segment a–b.
fn off_segment(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 { (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (p.0 - a.0 - t * dx).hypot(p.1 - a.1 - t * dy)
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
