//! The one look every figure shares: font, palette, text sizes, line styles.
//!
//! Keeping these in one place is what makes figures of different experiments comparable
//! side by side (same colour for UAV 1 everywhere, same text sizes at the same pixel size).

use crate::error::{Error, Result};
use plotters::style::{Color, FontStyle, IntoFont, RGBColor, ShapeStyle, TextStyle};
use std::sync::OnceLock;

/// The font family every text element uses. It is the only family registered, so plotters'
/// ab_glyph backend finds it on any machine (no fontconfig, no system fonts).
pub const FONT: &str = "sans-serif";

/// DejaVu Sans, committed in `harness/assets/` (licence in `harness/assets/README.md`).
/// Embedding it makes the PNGs identical on every machine.
static FONT_BYTES: &[u8] = include_bytes!("../../../assets/DejaVuSans.ttf");

/// Registers [`FONT`] once per process. Every figure function calls this first; later calls
/// return the first outcome.
pub fn register_font() -> Result<()> {
    static REGISTERED: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES)
                .map_err(|_| "the embedded DejaVuSans.ttf is not a valid font".to_string())
        })
        .clone()
        .map_err(Error::Run)
}

/// Okabe–Ito palette (Okabe & Ito 2008), distinguishable under the common colour-vision
/// deficiencies. Black is left out of the cycle: it is reserved for bounds and thresholds.
/// Yellow comes last because it is the weakest on white.
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(240, 228, 66),  // yellow
];

/// Colour of reference lines (bounds, thresholds) and of obstacles.
pub const REFERENCE: RGBColor = RGBColor(0, 0, 0);
/// Obstacle fill, drawn translucent so trajectories stay visible through it.
pub const OBSTACLE: RGBColor = RGBColor(110, 110, 110);
/// A moving obstacle, set apart from the static ones.
pub const MOVING: RGBColor = RGBColor(140, 70, 20);
/// Opacity of obstacle fills.
pub const OBSTACLE_ALPHA: f64 = 0.25;

/// The `k`-th series colour, cycling through [`PALETTE`].
pub fn colour(k: usize) -> RGBColor {
    PALETTE[k % PALETTE.len()]
}

/// Text sizes in pixels, chosen for the default figure sizes of about 1600 px wide so that the
/// text stays readable when a figure is shrunk to half a page.
pub mod size {
    pub const TITLE: u32 = 30;
    pub const AXIS_LABEL: u32 = 24;
    pub const TICK: u32 = 20;
    pub const LEGEND: u32 = 20;
    /// Width of a data line.
    pub const LINE: u32 = 4;
    /// Radius of start / target markers.
    pub const MARKER: u32 = 9;
}

/// Text in [`FONT`] at `px` pixels.
pub fn text(px: u32) -> TextStyle<'static> {
    TextStyle::from((FONT, px as f64).into_font())
}

/// The stroke of a data line in colour `c`.
pub fn line(c: RGBColor) -> ShapeStyle {
    c.stroke_width(size::LINE)
}

/// How a series is dashed. Several runs in one figure use one colour per run and one dash
/// pattern per UAV, so that no two series share a style while colours stay few.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dash {
    Solid,
    Dashed,
    Dotted,
    DashDot,
}

impl Dash {
    /// The `k`-th pattern, cycling.
    pub fn nth(k: usize) -> Dash {
        [Dash::Solid, Dash::Dashed, Dash::Dotted, Dash::DashDot][k % 4]
    }

    /// (dash length, gap) in pixels for the dashed patterns; `None` for a solid line.
    pub fn pattern(self) -> Option<(u32, u32)> {
        match self {
            Dash::Solid => None,
            Dash::Dashed => Some((14, 8)),
            Dash::Dotted => Some((4, 6)),
            Dash::DashDot => Some((18, 6)),
        }
    }
}

/// The style of one plotted series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesStyle {
    pub colour: RGBColor,
    pub dash: Dash,
}

impl SeriesStyle {
    /// Solid line in the `k`-th palette colour.
    pub fn nth(k: usize) -> Self {
        Self { colour: colour(k), dash: Dash::Solid }
    }

    /// Series `item` of run `run` among `n_runs`: one colour per item for a single run, one
    /// colour per run and one dash per item for several (the four dash patterns repeat from the
    /// fifth item on; the legend still tells them apart by label).
    pub fn of(run: usize, n_runs: usize, item: usize) -> Self {
        if n_runs <= 1 {
            Self::nth(item)
        } else {
            Self { colour: colour(run), dash: Dash::nth(item) }
        }
    }

    /// A bound or threshold: black, dashed.
    pub fn reference() -> Self {
        Self { colour: REFERENCE, dash: Dash::Dashed }
    }
}
