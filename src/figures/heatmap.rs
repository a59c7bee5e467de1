//! Heat maps of a matrix with the value printed in each cell and a colour bar — the way IEC
//! TS 62600-100 power matrices (and MHKiT's `plot_matrix`) are shown: Hs rows, Te columns.
//!
//! ```no_run
//! use wecstudy::figures::HeatMap;
//! let map = HeatMap::new("Mean mechanical power, phase control", "Te (s)", "Hs (m)", "P (kW)")
//!     .columns(vec![6.0, 8.0, 10.0])
//!     .rows(vec![1.0, 2.0])
//!     .values(vec![vec![10.0, 20.0, 15.0], vec![40.0, 80.0, f64::NAN]]); // NaN: not computed
//! map.save(std::path::Path::new("out"), "power").unwrap();
//! ```
//!
//! Rows are drawn with the first row at the bottom (Hs increasing upwards). Missing values
//! (NaN) are drawn as light grey cells marked "–" and are left out of the colour scale. The
//! colour scale is viridis (perceptually uniform, readable in grey and by colour-blind readers);
//! values are printed in black or white, whichever contrasts more with their cell.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{Drawable, FONT_FAMILY, csv_field, csv_number, draw_err, save_with_data, titled};
use crate::{Error, Result};

/// A matrix drawn as coloured cells with their values.
#[derive(Debug, Clone)]
pub struct HeatMap {
    /// Figure title.
    pub title: String,
    /// Label of the column axis with its unit (e.g. `Te (s)`).
    pub x_label: String,
    /// Label of the row axis with its unit (e.g. `Hs (m)`).
    pub y_label: String,
    /// Label of the colour bar: the quantity and its unit (e.g. `P (kW)`).
    pub value_label: String,
    /// Column coordinates (e.g. Te values), one per column.
    pub columns: Vec<f64>,
    /// Row coordinates (e.g. Hs values), one per row.
    pub rows: Vec<f64>,
    /// `values[row][column]`; NaN marks a missing cell.
    pub values: Vec<Vec<f64>>,
    /// Decimals printed in the cells; `None` chooses from the magnitude of the values.
    pub decimals: Option<usize>,
    /// Fixed colour range; `None` spans the finite values.
    pub range: Option<(f64, f64)>,
}

impl HeatMap {
    /// An empty map with its labels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        value_label: impl Into<String>,
    ) -> Self {
        HeatMap {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            value_label: value_label.into(),
            columns: Vec::new(),
            rows: Vec::new(),
            values: Vec::new(),
            decimals: None,
            range: None,
        }
    }
    /// Sets the column coordinates.
    pub fn columns(mut self, c: Vec<f64>) -> Self {
        self.columns = c;
        self
    }
    /// Sets the row coordinates.
    pub fn rows(mut self, r: Vec<f64>) -> Self {
        self.rows = r;
        self
    }
    /// Sets the values, `values[row][column]`.
    pub fn values(mut self, v: Vec<Vec<f64>>) -> Self {
        self.values = v;
        self
    }
    /// Fixes the decimals printed in each cell.
    pub fn decimals(mut self, d: usize) -> Self {
        self.decimals = Some(d);
        self
    }
    /// Fixes the colour range.
    pub fn range(mut self, lo: f64, hi: f64) -> Self {
        self.range = Some((lo, hi));
        self
    }

    /// Checks shapes: at least one row and column, `values` is rows × columns.
    pub fn validate(&self) -> Result<()> {
        if self.rows.is_empty() || self.columns.is_empty() {
            return Err(Error::invalid(
                "heatmap",
                format!(
                    "`{}` has {} rows and {} columns; it needs at least one of each",
                    self.title,
                    self.rows.len(),
                    self.columns.len()
                ),
            ));
        }
        if self.values.len() != self.rows.len() {
            return Err(Error::invalid(
                "heatmap.values",
                format!(
                    "{} rows of values for {} row coordinates",
                    self.values.len(),
                    self.rows.len()
                ),
            ));
        }
        for (i, r) in self.values.iter().enumerate() {
            if r.len() != self.columns.len() {
                return Err(Error::invalid(
                    format!("heatmap.values[{i}]"),
                    format!("{} values for {} columns", r.len(), self.columns.len()),
                ));
            }
        }
        if let Some((lo, hi)) = self.range
            && !(lo.is_finite() && hi.is_finite() && lo < hi)
        {
            return Err(Error::invalid(
                "heatmap.range",
                format!("({lo}, {hi}) is not an interval"),
            ));
        }
        Ok(())
    }

    /// The colour range: the fixed one, or the span of the finite values (widened if flat).
    pub fn colour_range(&self) -> (f64, f64) {
        if let Some(r) = self.range {
            return r;
        }
        let (lo, hi) = self
            .values
            .iter()
            .flatten()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        if !lo.is_finite() {
            (0.0, 1.0)
        } else if hi - lo > 1e-9 * lo.abs().max(hi.abs()) {
            (lo, hi)
        } else {
            let d = if lo.abs() > 0.0 { lo.abs() * 0.1 } else { 1.0 };
            (lo - d, hi + d)
        }
    }

    /// The text of a cell: "–" when missing; with the fixed decimals if set, otherwise three
    /// significant digits (no decimals from 100 up), so small and large values both read.
    pub fn cell_text(&self, v: f64) -> String {
        if !v.is_finite() {
            return "–".to_string();
        }
        let d = match self.decimals {
            Some(d) => d,
            None => {
                let m = v.abs();
                if m >= 100.0 || m == 0.0 {
                    0
                } else if m >= 10.0 {
                    1
                } else if m >= 1.0 {
                    2
                } else {
                    3
                }
            }
        };
        format!("{v:.d$}")
    }

    /// The matrix as CSV: a header row `<y_label> \ <x_label>` then the column coordinates, then
    /// one row per row coordinate; missing values are empty.
    pub fn to_csv(&self) -> String {
        let mut out = csv_field(&format!("{} \\ {}", self.y_label, self.x_label));
        for c in &self.columns {
            let _ = write!(out, ",{}", csv_number(*c));
        }
        out.push('\n');
        for (r, row) in self.rows.iter().zip(&self.values) {
            out.push_str(&csv_number(*r));
            for v in row {
                let _ = write!(out, ",{}", csv_number(*v));
            }
            out.push('\n');
        }
        out
    }

    /// Writes `<stem>.png`, `<stem>.svg` and `<stem>.csv` into `dir`; returns the paths.
    pub fn save(&self, dir: &Path, stem: &str) -> Result<Vec<PathBuf>> {
        self.validate()?;
        save_with_data(self, &self.to_csv(), dir, stem)
    }
}

/// Viridis at eleven equally spaced stops (matplotlib's table, sampled).
const VIRIDIS: [(u8, u8, u8); 11] = [
    (68, 1, 84),
    (72, 35, 116),
    (64, 67, 135),
    (52, 94, 141),
    (41, 120, 142),
    (32, 144, 140),
    (34, 167, 132),
    (68, 190, 112),
    (121, 209, 81),
    (189, 222, 38),
    (253, 231, 37),
];

/// The viridis colour at `u` ∈ [0, 1] (clamped), linearly interpolated between stops.
pub fn viridis(u: f64) -> RGBColor {
    let u = if u.is_finite() {
        u.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = u * (VIRIDIS.len() - 1) as f64;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let mix = |p: u8, q: u8| (p as f64 + f * (q as f64 - p as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Black or white, whichever reads better on `c` (relative luminance threshold).
fn text_colour_on(c: RGBColor) -> RGBColor {
    let lum = 0.2126 * c.0 as f64 + 0.7152 * c.1 as f64 + 0.0722 * c.2 as f64;
    if lum > 140.0 { BLACK } else { WHITE }
}

/// Formats a coordinate for an axis tick: as short as it can be without losing it.
fn coord_label(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

const MISSING: RGBColor = RGBColor(225, 225, 225);

impl Drawable for HeatMap {
    fn size(&self) -> (u32, u32) {
        // wide enough for the cells and for the title (DejaVu Sans at 24 px: ~13 px a character)
        let title_w = 60 + 13 * self.title.chars().count() as u32;
        let w = (140 + 150 + 72 * self.columns.len() as u32)
            .max(title_w)
            .clamp(700, 2000);
        let h = (150 + 44 * self.rows.len() as u32).clamp(450, 1400);
        (w, h)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), String> {
        let body = titled(root, &self.title, 24.0)?;
        let (w, _) = body.dim_in_pixel();
        let (main, bar) = body.split_horizontally(w.saturating_sub(150));
        let (nc, nr) = (self.columns.len(), self.rows.len());
        let (lo, hi) = self.colour_range();

        let mut chart = ChartBuilder::on(&main)
            .margin_left(10)
            .margin_right(10)
            .margin_top(10)
            .margin_bottom(6)
            .x_label_area_size(60)
            .y_label_area_size(80)
            .build_cartesian_2d(-0.5..nc as f64 - 0.5, -0.5..nr as f64 - 0.5)
            .map_err(draw_err)?;
        let cols = self.columns.clone();
        let rows = self.rows.clone();
        let fx = move |v: &f64| index_label(*v, &cols);
        let fy = move |v: &f64| index_label(*v, &rows);
        chart
            .configure_mesh()
            .disable_mesh()
            .label_style((FONT_FAMILY, 15))
            .axis_desc_style((FONT_FAMILY, 17))
            .x_labels(nc + 1)
            .y_labels(nr + 1)
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .draw()
            .map_err(draw_err)?;

        let (pw, ph) = chart.plotting_area().dim_in_pixel();
        let cell_w = pw as f64 / nc as f64;
        let cell_h = ph as f64 / nr as f64;
        let texts: Vec<Vec<String>> = self
            .values
            .iter()
            .map(|row| row.iter().map(|v| self.cell_text(*v)).collect())
            .collect();
        let longest = texts
            .iter()
            .flatten()
            .map(|s| s.chars().count())
            .max()
            .unwrap_or(1)
            .max(1);
        // DejaVu Sans digits are about 0.64 em wide
        let font_px = (cell_w * 0.9 / (0.64 * longest as f64))
            .min(cell_h * 0.5)
            .clamp(7.0, 18.0);

        for (r, row) in self.values.iter().enumerate() {
            for (c, v) in row.iter().enumerate() {
                let fill = if v.is_finite() {
                    viridis((v - lo) / (hi - lo))
                } else {
                    MISSING
                };
                let (x, y) = (c as f64, r as f64);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)],
                        fill.filled(),
                    )))
                    .map_err(draw_err)?;
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)],
                        WHITE.stroke_width(1),
                    )))
                    .map_err(draw_err)?;
                let ink = if v.is_finite() {
                    text_colour_on(fill)
                } else {
                    RGBColor(90, 90, 90)
                };
                let style = TextStyle::from((FONT_FAMILY, font_px).into_font())
                    .color(&ink)
                    .pos(Pos::new(HPos::Center, VPos::Center));
                chart
                    .draw_series(std::iter::once(Text::new(
                        texts[r][c].clone(),
                        (x, y),
                        style,
                    )))
                    .map_err(draw_err)?;
            }
        }

        // colour bar
        let mut cb = ChartBuilder::on(&bar)
            .margin_left(10)
            .margin_right(10)
            .margin_top(10)
            .margin_bottom(66)
            .y_label_area_size(0)
            .right_y_label_area_size(100)
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(draw_err)?
            .set_secondary_coord(0.0..1.0, lo..hi);
        let steps = 120;
        cb.draw_series((0..steps).map(|i| {
            let a = lo + (hi - lo) * i as f64 / steps as f64;
            let b = lo + (hi - lo) * (i + 1) as f64 / steps as f64;
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                viridis((i as f64 + 0.5) / steps as f64).filled(),
            )
        }))
        .map_err(draw_err)?;
        let d = tick_decimals_for(hi - lo);
        // the leading space keeps the label clear of its tick mark (which would read as a minus)
        let fmt = move |v: &f64| format!(" {v:.d$}");
        cb.configure_secondary_axes()
            .label_style((FONT_FAMILY, 14))
            .axis_desc_style((FONT_FAMILY, 16))
            .y_labels(8)
            .y_label_formatter(&fmt)
            .y_desc(self.value_label.as_str())
            .draw()
            .map_err(draw_err)?;
        Ok(())
    }
}

/// Label of an index-axis tick: the coordinate at an integer index, nothing elsewhere.
fn index_label(v: f64, coords: &[f64]) -> String {
    let i = v.round();
    if (v - i).abs() > 1e-6 || i < 0.0 {
        return String::new();
    }
    coords
        .get(i as usize)
        .map(|c| coord_label(*c))
        .unwrap_or_default()
}

fn tick_decimals_for(span: f64) -> usize {
    if span.is_nan() || span <= 0.0 {
        return 1;
    }
    (-(span / 8.0).log10().floor()).clamp(0.0, 6.0) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_ends_are_matplotlibs() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(2.0), RGBColor(253, 231, 37));
    }

    #[test]
    fn csv_is_rows_by_columns_with_missing_empty() {
        let m = HeatMap::new("t", "Te [s]", "Hs [m]", "P [kW]")
            .columns(vec![6.0, 8.0])
            .rows(vec![1.5])
            .values(vec![vec![1.25, f64::NAN]]);
        assert_eq!(m.to_csv(), "Hs [m] \\ Te [s],6,8\n1.5,1.25,\n");
    }

    #[test]
    fn ragged_values_are_rejected_naming_the_row() {
        let m = HeatMap::new("t", "x", "y", "v")
            .columns(vec![1.0, 2.0])
            .rows(vec![1.0])
            .values(vec![vec![1.0]]);
        assert!(m.validate().unwrap_err().to_string().contains("values[0]"));
    }

    #[test]
    fn flat_values_to_rounding_get_a_widened_colour_range() {
        let m = HeatMap::new("t", "x", "y", "v")
            .columns(vec![1.0, 2.0])
            .rows(vec![1.0])
            .values(vec![vec![2.5, 2.5 + 4e-16]]);
        let (lo, hi) = m.colour_range();
        assert!(
            (lo - 2.25).abs() < 1e-12 && (hi - 2.75).abs() < 1e-12,
            "({lo}, {hi})"
        );
    }

    #[test]
    fn index_labels_only_at_integers() {
        let c = [6.5, 8.0];
        assert_eq!(index_label(0.0, &c), "6.5");
        assert_eq!(index_label(1.0, &c), "8");
        assert_eq!(index_label(0.5, &c), "");
        assert_eq!(index_label(2.0, &c), "");
    }
}
