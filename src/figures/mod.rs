//! Figures: a small plotting layer over `plotters` with an embedded font, and the thesis's figures.
//!
//! Every figure is written three times beside each other — `<stem>.png`, `<stem>.svg` and
//! `<stem>.csv` (the data drawn) — so a plot can always be checked against its numbers.
//!
//! ```no_run
//! use wecstudy::figures::{LineFigure, Panel, Series};
//! let t: Vec<f64> = (0..200).map(|i| i as f64 * 0.1).collect();
//! let eta: Vec<f64> = t.iter().map(|t| (t * 0.785).cos()).collect();
//! let fig = LineFigure::new("Regular wave H = 2 m, T = 8 s")
//!     .panel(Panel::new("t (s)", "η (m)").series(Series::line("η", t, eta)));
//! let files = fig.save(std::path::Path::new("out"), "eta").unwrap();
//! assert_eq!(files.len(), 3); // eta.png, eta.svg, eta.csv
//! ```
//!
//! Text is drawn with DejaVu Sans (Bitstream Vera licence, `fonts/LICENSE-DejaVu.txt`),
//! compiled into the binary and registered with plotters on first use, so no system font
//! library is needed.
//!
//! - [`mod@line`]: line charts with one or more panels stacked vertically (optionally sharing x).
//! - [`heatmap`]: matrices (Hs rows × Te columns) with the value printed in each cell and a
//!   colour bar, the way IEC TS 62600-100 power matrices are shown.
//! - [`thesis`]: the figures of the thesis's chapters 2 and 4, built from data computed by the
//!   library; [`large_motions`]: linear against nonlinear hydrostatics; [`prediction`]: latching
//!   with wave prediction against its horizon.

pub mod heatmap;
pub mod large_motions;
pub mod line;
pub mod matrix;
pub mod prediction;
mod polyline;
pub mod thesis;

pub use heatmap::HeatMap;
pub use line::{LineFigure, Panel, Series, SeriesStyle};

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::{
    BitMapBackend, DrawingArea, DrawingBackend, IntoDrawingArea, IntoFont, SVGBackend, TextStyle,
    WHITE,
};

use crate::{Error, Result};

/// The embedded font (DejaVu Sans, Bitstream Vera licence).
static FONT_REGULAR: &[u8] = include_bytes!("fonts/DejaVuSans.ttf");

/// The font family every figure uses; registered by [`ensure_font`].
pub const FONT_FAMILY: &str = "sans-serif";

static FONT_ONCE: Once = Once::new();

/// Registers the embedded font with plotters (idempotent, thread-safe).
///
/// Drawing text with plotters' `ab_glyph` backend panics when no font is registered; every
/// drawing function of this module calls this first.
pub fn ensure_font() -> Result<()> {
    let mut ok = true;
    FONT_ONCE.call_once(|| {
        ok = plotters::style::register_font(
            FONT_FAMILY,
            plotters::style::FontStyle::Normal,
            FONT_REGULAR,
        )
        .is_ok();
    });
    if ok {
        Ok(())
    } else {
        Err(Error::numerical("the embedded font could not be parsed"))
    }
}

/// The colours of successive series (the "tab10" palette of matplotlib, readable in print).
pub const PALETTE: [(u8, u8, u8); 8] = [
    (31, 119, 180),
    (214, 39, 40),
    (44, 160, 44),
    (255, 127, 14),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
];

pub(crate) use crate::atomic::write_atomic;

/// Creates `dir` (and its parents) if needed.
pub(crate) fn ensure_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir)
        .map_err(|e| Error::file(dir.display(), format!("cannot create directory: {e}")))
}

/// Quotes a CSV field when it holds a comma, quote or newline (RFC 4180).
pub(crate) fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Formats a number for CSV: 10 significant digits (far beyond what any figure resolves),
/// empty for NaN (a missing value).
pub(crate) fn csv_number(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else if v == 0.0 || !v.is_finite() {
        format!("{v}")
    } else {
        // 10 significant digits, in the shortest form that reads back to them
        let rounded: f64 = format!("{v:.9e}").parse().unwrap_or(v);
        format!("{rounded}")
    }
}

/// Something that can draw itself on any plotters backend: a figure before it is rendered.
pub(crate) trait Drawable {
    /// Size of the bitmap in pixels (the SVG uses the same user units).
    fn size(&self) -> (u32, u32);
    /// Draws on `root` (already filled white).
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), String>;
}

/// Turns any drawing error into its message (plotters' errors are generic over the backend).
pub(crate) fn draw_err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Draws `title` centred at the top of `root` in the largest size up to `max_px` that fits
/// its width, and returns the area below it.
pub(crate) fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    max_px: f64,
) -> std::result::Result<DrawingArea<DB, Shift>, String> {
    let (w, _) = root.dim_in_pixel();
    let mut px = max_px;
    while px > 12.0 {
        let style = TextStyle::from((FONT_FAMILY, px).into_font());
        let (tw, _) = root.estimate_text_size(title, &style).map_err(draw_err)?;
        // the estimate runs ~4 % short of the drawn width
        if tw * 106 / 100 + 24 <= w {
            break;
        }
        px -= 1.0;
    }
    root.titled(title, (FONT_FAMILY, px)).map_err(draw_err)
}

/// Renders `fig` to `<dir>/<stem>.png` and `<dir>/<stem>.svg` (each written to a temporary
/// name, then renamed). Returns the two paths.
pub(crate) fn render_both(fig: &impl Drawable, dir: &Path, stem: &str) -> Result<Vec<PathBuf>> {
    ensure_font()?;
    ensure_dir(dir)?;
    let size = fig.size();
    let png = dir.join(format!("{stem}.png"));
    let png_tmp = dir.join(format!("{stem}.tmp.png"));
    // A leftover (or a link planted under the name: removed itself, never written through).
    if std::fs::symlink_metadata(&png_tmp).is_ok_and(|m| !m.is_dir()) {
        let _ = std::fs::remove_file(&png_tmp);
    }
    let drawn = (|| {
        let root = BitMapBackend::new(&png_tmp, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        fig.draw(&root)?;
        root.present().map_err(|e| e.to_string())
    })();
    if let Err(e) = drawn {
        let _ = std::fs::remove_file(&png_tmp);
        return Err(Error::file(png.display(), e));
    }
    std::fs::rename(&png_tmp, &png).map_err(|e| Error::file(png.display(), e))?;

    let svg = dir.join(format!("{stem}.svg"));
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| Error::file(svg.display(), e))?;
        fig.draw(&root).map_err(|e| Error::file(svg.display(), e))?;
        root.present().map_err(|e| Error::file(svg.display(), e))?;
    }
    write_atomic(&svg, text.as_bytes())?;
    Ok(vec![png, svg])
}

/// Renders `fig` as PNG and SVG and writes its data `csv` beside them as `<stem>.csv`;
/// returns the three paths.
pub(crate) fn save_with_data(
    fig: &impl Drawable,
    csv: &str,
    dir: &Path,
    stem: &str,
) -> Result<Vec<PathBuf>> {
    let mut files = render_both(fig, dir, stem)?;
    let path = dir.join(format!("{stem}.csv"));
    write_atomic(&path, csv.as_bytes())?;
    files.push(path);
    Ok(files)
}
