//! Outcome rates per planner with their 95 % intervals (e.g. success rate over a scenario
//! family): a bar per planner, an interval bar over it and the count "k / n" above, so a reader
//! sees at once how many instances the rate rests on.

use super::backends::{self, Figure};
use super::categorical::{self, CategoryAxis, CategoryMarks, CategoryPanel};
use super::layout;
use super::panel::Scale;
use super::style;
use crate::error::Result;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};

/// Half the width of a bar, in category units.
const HALF_WIDTH: f64 = 0.32;

/// One planner's rate: `count` of `trials` runs, with its interval (fractions in [0, 1]; the
/// caller computes it, e.g. Wilson's).
#[derive(Debug, Clone, PartialEq)]
pub struct RateBar {
    pub label: String,
    pub count: usize,
    pub trials: usize,
    pub lo: f64,
    pub hi: f64,
}

impl RateBar {
    /// The rate in percent (NaN without trials).
    pub fn percent(&self) -> f64 {
        if self.trials == 0 {
            f64::NAN
        } else {
            100.0 * self.count as f64 / self.trials as f64
        }
    }
}

struct Bars(Vec<RateBar>);

impl CategoryMarks for Bars {
    fn draw<DB: DrawingBackend, Y: Ranged<ValueType = f64>>(&self, area: &DrawingArea<DB, Cartesian2d<CategoryAxis, Y>>) -> Result<()> {
        let font = style::text(style::size::TICK).pos(Pos::new(HPos::Center, VPos::Bottom));
        for (k, b) in self.0.iter().enumerate() {
            let rate = b.percent();
            if !rate.is_finite() {
                continue;
            }
            let (x, c) = (k as f64, style::colour(k));
            area.draw(&Rectangle::new([(x - HALF_WIDTH, 0.0), (x + HALF_WIDTH, rate)], c.mix(0.55).filled()))?;
            let (lo, hi) = (100.0 * b.lo, 100.0 * b.hi);
            let black = style::REFERENCE.stroke_width(3);
            area.draw(&PathElement::new(vec![(x, lo), (x, hi)], black))?;
            for y in [lo, hi] {
                area.draw(&PathElement::new(vec![(x - HALF_WIDTH / 3.0, y), (x + HALF_WIDTH / 3.0, y)], black))?;
            }
            let label = EmptyElement::at((x, hi)) + Text::new(format!("{} / {}", b.count, b.trials), (0, -6), font.clone());
            area.draw(&label)?;
        }
        Ok(())
    }
}

struct RateFigure {
    title: String,
    panel: CategoryPanel,
    bars: Bars,
}

impl Figure for RateFigure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let body = layout::titled(root, &self.title)?;
        categorical::draw(&body, &self.panel, &self.bars)
    }
}

/// Draws one bar per planner: its rate (%) on a 0–100 % axis with the interval and "k / n".
pub fn rate_bars(stem: &Path, title: &str, x_label: &str, y_label: &str, bars: &[RateBar]) -> Result<Vec<PathBuf>> {
    let panel = CategoryPanel {
        title: String::new(),
        x_label: x_label.into(),
        categories: bars.iter().map(|b| b.label.clone()).collect(),
        y_label: y_label.into(),
        y_scale: Scale::Linear,
        y_values: Vec::new(),
        y_fixed: Some((0.0, 108.0)),
        legend: Vec::new(),
    };
    let width = (300 + 200 * bars.len() as u32).max(800);
    backends::both(stem, (width, 760), &RateFigure { title: title.into(), panel, bars: Bars(bars.to_vec()) })
}
