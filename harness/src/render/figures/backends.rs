//! Drawing one figure to both PNG and SVG from one piece of drawing code.
//!
//! A closure cannot be generic over the backend type, so a figure is a value implementing
//! [`Figure`], whose `draw` is generic over any [`DrawingBackend`]; [`both`] calls it once with a
//! bitmap backend and once with an SVG backend. Each figure is thus drawn by one function and the
//! two files cannot drift apart.

use super::style;
use crate::error::{Error, Result};
use crate::results::output::write_file;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Plotting errors carry the backend's error type; the harness reports them as run errors
/// (exit code 1) with the backend's message, so `?` works inside every drawing function.
impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for Error {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        Error::Run(format!("drawing a figure: {e}"))
    }
}

/// A figure that can be drawn on any backend.
pub trait Figure {
    /// Draws the whole figure on `root` (already filled white).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>;
}

/// Pixel size of a figure, (width, height).
pub type Size = (u32, u32);

/// Draws `fig` into `<stem>.png` and `<stem>.svg` (same pixel size) and returns both paths.
/// Figures are written straight into the run's staging folder, which replaces the results
/// folder as one unit ([`crate::results::staging`]); a failed drawing removes its half-written PNG.
pub fn both(stem: &Path, size: Size, fig: &impl Figure) -> Result<Vec<PathBuf>> {
    style::register_font()?;
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    let dir = png.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(Error::io(format!("creating {}", dir.display())))?;

    // SVG: rendered into a string, then written atomically.
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        render(&root, fig)?;
    }
    write_file(&svg, text.as_bytes())?;

    // PNG: the bitmap backend encodes by file extension and writes the file on `present`.
    let drawn = {
        let root = BitMapBackend::new(&png, size).into_drawing_area();
        render(&root, fig)
    };
    if let Err(e) = drawn {
        // The backend saves what it has on drop; do not leave that half-drawn file behind.
        let _ = std::fs::remove_file(&png);
        return Err(e);
    }
    crate::platform::fault::op(&format_args!("write {}", png.display()));
    Ok(vec![png, svg])
}

fn render<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &impl Figure) -> Result<()> {
    root.fill(&WHITE)?;
    fig.draw(root)?;
    root.present()?;
    Ok(())
}
