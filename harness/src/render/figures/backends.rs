//! Drawing one figure to both PNG and SVG from one piece of drawing code.
//!
//! A closure cannot be generic over the backend type, so a figure is a value implementing
//! [`Figure`], whose `draw` is generic over any [`DrawingBackend`]; [`both`] calls it once with a
//! bitmap backend and once with an SVG backend. Each figure is thus drawn by one function and the
//! two files cannot drift apart.

use super::style;
use crate::error::{Error, Result};
use crate::results::output::write_file;
use image::ImageEncoder;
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
/// folder as one unit ([`crate::results::staging`]).
pub fn both(stem: &Path, size: Size, fig: &impl Figure) -> Result<Vec<PathBuf>> {
    style::register_font()?;
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    let dir = png.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    crate::results::open_staging::create_dir_all(dir).map_err(Error::io(format!("creating {}", dir.display())))?;

    // SVG: rendered into a string, then written atomically.
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        render(&root, fig)?;
    }
    write_file(&svg, text.as_bytes())?;

    // PNG: drawn into memory and encoded here, then written like every other result file, so
    // that a write error (a full disk) is an error naming the file. The bitmap backend's own
    // `present` to a path would drop such an error while flushing, leaving a truncated PNG.
    let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        render(&root, fig)?;
    }
    let mut encoded = Vec::new();
    image::codecs::png::PngEncoder::new(&mut encoded)
        .write_image(&rgb, size.0, size.1, image::ColorType::Rgb8)
        .map_err(|e| Error::Run(format!("encoding {}: {e}", png.display())))?;
    write_file(&png, &encoded)?;
    Ok(vec![png, svg])
}

fn render<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &impl Figure) -> Result<()> {
    root.fill(&WHITE)?;
    fig.draw(root)?;
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Blank;
    impl Figure for Blank {
        fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
            root.draw(&Rectangle::new([(1, 1), (10, 10)], BLACK.filled()))?;
            Ok(())
        }
    }

    /// A PNG that cannot be written (here: its path is a link to /dev/full, which answers
    /// every write with ENOSPC) is an error that names the file and its cause.
    #[test]
    fn a_full_disk_while_writing_a_png_names_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("figure");
        std::os::unix::fs::symlink("/dev/full", stem.with_extension("png")).unwrap();
        let err = both(&stem, (64, 48), &Blank).expect_err("a PNG on a full disk must fail").to_string();
        assert!(err.contains(&stem.with_extension("png").display().to_string()), "{err}");
        assert!(err.to_lowercase().contains("space"), "the cause is named: {err}");
    }
}
