//! Line charts: one or more panels stacked vertically, each with several series and a legend.
//!
//! ```no_run
//! use wecstudy::figures::{LineFigure, Panel, Series};
//! let t = vec![0.0, 1.0, 2.0];
//! LineFigure::new("Heave of the buoy, regular wave H = 2 m, T = 8 s")
//!     .share_x()
//!     .panel(Panel::new("t (s)", "η (m)").series(Series::line("η", t.clone(), vec![0.0, 1.0, 0.0])))
//!     .panel(Panel::new("t (s)", "q (m)").series(Series::dashed("heave", t, vec![0.0, 0.5, 0.0])))
//!     .save(std::path::Path::new("out"), "fig").unwrap();
//! ```
//!
//! Non-finite values break a line (they are not drawn and do not move the axes). Logarithmic
//! axes are drawn by plotting log₁₀ of the data on a linear axis labelled in powers of ten;
//! non-positive values on a log axis are left out.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::polyline::{min_max_decimate, split_at_sharp_turns};
use super::{
    Drawable, FONT_FAMILY, PALETTE, csv_field, csv_number, draw_err, save_with_data, titled,
};
use crate::{Error, Result};

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesStyle {
    /// A solid line.
    Line,
    /// A dashed line.
    Dashed,
    /// Markers only (one filled circle per point).
    Markers,
    /// A solid line with a marker at each point.
    LineMarkers,
}

/// One series of (x, y) points.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend entry; an empty label keeps the series out of the legend.
    pub label: String,
    /// Abscissae, same length as `y`.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Line or markers.
    pub style: SeriesStyle,
    /// Index into [`PALETTE`]; `None` takes the series' position in its panel.
    pub colour: Option<usize>,
    /// Line width in pixels (default 2).
    pub width: Option<u32>,
}

impl Series {
    /// A solid line.
    pub fn line(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            label: label.into(),
            x,
            y,
            style: SeriesStyle::Line,
            colour: None,
            width: None,
        }
    }
    /// A dashed line.
    pub fn dashed(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            style: SeriesStyle::Dashed,
            ..Series::line(label, x, y)
        }
    }
    /// Markers only.
    pub fn markers(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            style: SeriesStyle::Markers,
            ..Series::line(label, x, y)
        }
    }
    /// A line with markers.
    pub fn line_markers(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            style: SeriesStyle::LineMarkers,
            ..Series::line(label, x, y)
        }
    }
    /// Sets the palette colour.
    pub fn colour(mut self, index: usize) -> Self {
        self.colour = Some(index);
        self
    }
    /// Sets the line width in pixels.
    pub fn width(mut self, px: u32) -> Self {
        self.width = Some(px.max(1));
        self
    }
}

/// Where a panel's legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Legend {
    /// Inside the plot, top right.
    UpperRight,
    /// Inside the plot, top left.
    UpperLeft,
    /// Inside the plot, bottom right.
    LowerRight,
    /// Inside the plot, bottom left.
    LowerLeft,
    /// No legend.
    Hidden,
}

/// One set of axes.
#[derive(Debug, Clone)]
pub struct Panel {
    /// x-axis label with its unit, e.g. `t (s)`.
    pub x_label: String,
    /// y-axis label with its unit, e.g. `heave q (m)`.
    pub y_label: String,
    /// Optional panel title (drawn above the axes).
    pub title: Option<String>,
    /// The series, drawn in order.
    pub series: Vec<Series>,
    /// Logarithmic x-axis.
    pub log_x: bool,
    /// Logarithmic y-axis.
    pub log_y: bool,
    /// Legend position.
    pub legend: Legend,
    /// Fixed y range (data units); `None` fits the data.
    pub y_range: Option<(f64, f64)>,
}

impl Panel {
    /// Empty axes with these labels (units in brackets), legend top right.
    pub fn new(x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        Panel {
            x_label: x_label.into(),
            y_label: y_label.into(),
            title: None,
            series: Vec::new(),
            log_x: false,
            log_y: false,
            legend: Legend::UpperRight,
            y_range: None,
        }
    }
    /// Adds a series.
    pub fn series(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }
    /// Sets the panel title.
    pub fn title(mut self, t: impl Into<String>) -> Self {
        self.title = Some(t.into());
        self
    }
    /// Logarithmic x-axis.
    pub fn log_x(mut self) -> Self {
        self.log_x = true;
        self
    }
    /// Logarithmic y-axis.
    pub fn log_y(mut self) -> Self {
        self.log_y = true;
        self
    }
    /// Sets the legend position.
    pub fn legend(mut self, l: Legend) -> Self {
        self.legend = l;
        self
    }
    /// Fixes the y range.
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }
}

/// A figure of one or more panels stacked vertically under a title.
#[derive(Debug, Clone)]
pub struct LineFigure {
    /// Figure title: what the figure shows.
    pub title: String,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
    /// All panels use the same x range, and only the bottom one labels the x-axis.
    pub share_x: bool,
    /// Width in pixels.
    pub width: u32,
    /// Height of each panel in pixels.
    pub panel_height: u32,
}

impl LineFigure {
    /// An empty figure, 1000 px wide, 380 px per panel.
    pub fn new(title: impl Into<String>) -> Self {
        LineFigure {
            title: title.into(),
            panels: Vec::new(),
            share_x: false,
            width: 1000,
            panel_height: 380,
        }
    }
    /// Adds a panel below the others.
    pub fn panel(mut self, p: Panel) -> Self {
        self.panels.push(p);
        self
    }
    /// Panels share the x range; only the bottom one labels it.
    pub fn share_x(mut self) -> Self {
        self.share_x = true;
        self
    }

    /// Checks the figure: at least one panel, equal x and y lengths in each series.
    pub fn validate(&self) -> Result<()> {
        if self.panels.is_empty() {
            return Err(Error::invalid(
                "figure.panels",
                format!("figure `{}` has no panel", self.title),
            ));
        }
        for (k, p) in self.panels.iter().enumerate() {
            for s in &p.series {
                if s.x.len() != s.y.len() {
                    return Err(Error::invalid(
                        format!("panel {k} series `{}`", s.label),
                        format!("{} x values but {} y values", s.x.len(), s.y.len()),
                    ));
                }
            }
            if let Some((lo, hi)) = p.y_range
                && !(lo.is_finite() && hi.is_finite() && lo < hi)
            {
                return Err(Error::invalid(
                    format!("panel {k} y_range"),
                    format!("({lo}, {hi}) is not an interval"),
                ));
            }
        }
        Ok(())
    }

    /// The figure's data as CSV. When every series of every panel has the same abscissae (a
    /// set of time series), one column per series, headed `<y label>: <series>`, after the
    /// x column; otherwise one row per point with columns
    /// `panel,series,x_quantity,y_quantity,x,y`. Non-finite values are written empty.
    pub fn to_csv(&self) -> String {
        let all: Vec<(&Panel, &Series)> = self
            .panels
            .iter()
            .flat_map(|p| p.series.iter().map(move |s| (p, s)))
            .collect();
        let shared_x = all.first().is_some_and(|(_, first)| {
            all.iter()
                .all(|(_, s)| s.x.len() == first.x.len() && s.x == first.x)
        });
        let mut out = String::new();
        if shared_x && let Some((p0, first)) = all.first() {
            out.push_str(&csv_field(&p0.x_label));
            for (p, s) in &all {
                let head = if s.label.is_empty() {
                    p.y_label.clone()
                } else {
                    format!("{}: {}", p.y_label, s.label)
                };
                out.push(',');
                out.push_str(&csv_field(&head));
            }
            out.push('\n');
            for (i, x) in first.x.iter().enumerate() {
                out.push_str(&csv_number(*x));
                for (_, s) in &all {
                    out.push(',');
                    out.push_str(&csv_number(s.y[i]));
                }
                out.push('\n');
            }
            return out;
        }
        out.push_str("panel,series,x_quantity,y_quantity,x,y\n");
        for (k, p) in self.panels.iter().enumerate() {
            let xq = csv_field(&p.x_label);
            let yq = csv_field(&p.y_label);
            for s in &p.series {
                let label = csv_field(&s.label);
                for (x, y) in s.x.iter().zip(&s.y) {
                    let _ = writeln!(
                        out,
                        "{k},{label},{xq},{yq},{},{}",
                        csv_number(*x),
                        csv_number(*y)
                    );
                }
            }
        }
        out
    }

    /// Writes `<stem>.png`, `<stem>.svg` and `<stem>.csv` into `dir` (created if needed).
    /// Returns the three paths.
    pub fn save(&self, dir: &Path, stem: &str) -> Result<Vec<PathBuf>> {
        self.validate()?;
        save_with_data(self, &self.to_csv(), dir, stem)
    }
}

/// Maps a data value to its plotted coordinate (log₁₀ on a log axis; `None` if not drawable).
fn to_axis(v: f64, log: bool) -> Option<f64> {
    if log {
        if v > 0.0 && v.is_finite() {
            Some(v.log10())
        } else {
            None
        }
    } else if v.is_finite() {
        Some(v)
    } else {
        None
    }
}

/// The (min, max) of the drawable values, or `None` if there are none.
fn extent<'a>(values: impl Iterator<Item = &'a f64>, log: bool) -> Option<(f64, f64)> {
    values
        .filter_map(|v| to_axis(*v, log))
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// Widens a degenerate range and pads it by `pad` of its span on each side.
fn padded((lo, hi): (f64, f64), pad: f64) -> (f64, f64) {
    if hi > lo {
        let d = (hi - lo) * pad;
        (lo - d, hi + d)
    } else {
        let d = if lo.abs() > 0.0 { lo.abs() * 0.1 } else { 1.0 };
        (lo - d, hi + d)
    }
}

/// Number of decimals that resolves ticks over a span of `span` (about 5–10 ticks).
fn tick_decimals(span: f64) -> usize {
    if span.is_nan() || span <= 0.0 {
        return 1;
    }
    let step = span / 8.0;
    (-step.log10().floor()).clamp(0.0, 8.0) as usize
}

const SUPERSCRIPT: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];

/// A power of ten written with superscripts, e.g. `10⁻⁶`; a non-integer exponent as `3.2e-7`.
pub(crate) fn power_of_ten_label(exponent: f64) -> String {
    let r = exponent.round();
    if (exponent - r).abs() > 1e-6 {
        return plain_power_label(exponent);
    }
    let mut s = String::from("10");
    let e = r as i64;
    if e < 0 {
        s.push('⁻');
    }
    for c in e.unsigned_abs().to_string().chars() {
        let d = c.to_digit(10).unwrap_or(0) as usize;
        s.push(SUPERSCRIPT[d]);
    }
    s
}

/// 10^exponent with two significant digits, plainly where that reads well (`0.63`, `2.5`),
/// else as `3.2e-7`.
fn plain_power_label(exponent: f64) -> String {
    let v = 10f64.powf(exponent);
    if (1e-3..1e4).contains(&v) {
        // (1 + 1e-9): 10^0 computed as 0.99999… is a decade, not below it
        let d = (1.0 - (v * (1.0 + 1e-9)).log10().floor()).max(0.0) as usize;
        format!("{v:.d$}")
    } else {
        format!("{v:.1e}")
    }
}

/// Formats a tick at `v` on an axis (log: power of ten — plainly on an axis of under two
/// decades, whose ticks fall between decades, so that a decade among them reads `1.0`, not
/// `10⁰`; linear: `decimals` decimals).
fn tick_label(v: f64, log: bool, decimals: usize, short_log: bool) -> String {
    if log && short_log {
        plain_power_label(v)
    } else if log {
        power_of_ten_label(v)
    } else {
        let s = format!("{v:.decimals$}");
        // avoid "-0.0"
        if s.trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            s.trim_start_matches('-').to_string()
        } else {
            s
        }
    }
}

fn panel_x_extent(p: &Panel) -> Option<(f64, f64)> {
    p.series
        .iter()
        .filter_map(|s| extent(s.x.iter(), p.log_x))
        .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
}

fn panel_y_extent(p: &Panel) -> Option<(f64, f64)> {
    p.series
        .iter()
        .filter_map(|s| extent(s.y.iter(), p.log_y))
        .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
}

impl Drawable for LineFigure {
    fn size(&self) -> (u32, u32) {
        (
            self.width,
            60 + self.panel_height * self.panels.len().max(1) as u32,
        )
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), String> {
        let body = titled(root, &self.title, 26.0)?;
        let areas = body.split_evenly((self.panels.len().max(1), 1));
        let shared = if self.share_x {
            self.panels
                .iter()
                .filter_map(panel_x_extent)
                .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
        } else {
            None
        };
        let n = self.panels.len();
        for (k, (panel, area)) in self.panels.iter().zip(areas.iter()).enumerate() {
            let show_x_desc = !self.share_x || k + 1 == n;
            draw_panel(panel, area, shared, show_x_desc)?;
        }
        Ok(())
    }
}

fn draw_panel<DB: DrawingBackend>(
    p: &Panel,
    area: &DrawingArea<DB, Shift>,
    shared_x: Option<(f64, f64)>,
    show_x_desc: bool,
) -> std::result::Result<(), String> {
    // markers at the ends of the x range would be cut in half: pad a little for them
    let has_markers = p
        .series
        .iter()
        .any(|s| matches!(s.style, SeriesStyle::Markers | SeriesStyle::LineMarkers));
    let (x0, x1) = match shared_x.or_else(|| panel_x_extent(p)) {
        Some(r) if r.1 > r.0 => padded(r, if has_markers { 0.03 } else { 0.0 }),
        Some(r) => padded(r, 0.0),
        None => (0.0, 1.0),
    };
    let (y0, y1) = match p.y_range {
        Some((lo, hi)) => (
            to_axis(lo, p.log_y).unwrap_or(lo),
            to_axis(hi, p.log_y).unwrap_or(hi),
        ),
        None => {
            let (lo, hi) = padded(panel_y_extent(p).unwrap_or((0.0, 1.0)), 0.06);
            // headroom for the legend, so that it does not hide the data: about one line
            // of text per entry, at ~7 % of the panel's height each
            let entries = p.series.iter().filter(|s| !s.label.is_empty()).count();
            let room = if entries > 1 {
                0.04 + 0.08 * entries as f64
            } else {
                0.0
            };
            match p.legend {
                Legend::UpperLeft | Legend::UpperRight => (lo, hi + room * (hi - lo)),
                Legend::LowerLeft | Legend::LowerRight => (lo - room * (hi - lo), hi),
                Legend::Hidden => (lo, hi),
            }
        }
    };
    let mut builder = ChartBuilder::on(area);
    builder
        .margin_left(12)
        .margin_right(28)
        .margin_top(10)
        .margin_bottom(6);
    builder
        .x_label_area_size(if show_x_desc { 56 } else { 30 })
        .y_label_area_size(84);
    if let Some(t) = &p.title {
        builder.caption(t, (FONT_FAMILY, 19));
    }
    let mut chart = builder
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(draw_err)?;

    let xd = tick_decimals(x1 - x0);
    let yd = tick_decimals(y1 - y0);
    let (log_x, log_y) = (p.log_x, p.log_y);
    let (short_x, short_y) = (x1 - x0 < 2.0, y1 - y0 < 2.0);
    let fx = move |v: &f64| tick_label(*v, log_x, xd, short_x);
    let fy = move |v: &f64| tick_label(*v, log_y, yd, short_y);
    let mut mesh = chart.configure_mesh();
    mesh.label_style((FONT_FAMILY, 15))
        .axis_desc_style((FONT_FAMILY, 17))
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .y_desc(p.y_label.as_str())
        .light_line_style(RGBColor(238, 238, 238))
        .bold_line_style(RGBColor(215, 215, 215))
        .x_labels(10)
        .y_labels(8);
    // linear minor lines mean nothing on a log axis
    if p.log_x {
        mesh.x_max_light_lines(0);
    }
    if p.log_y {
        mesh.y_max_light_lines(0);
    }
    if show_x_desc {
        mesh.x_desc(p.x_label.as_str());
    }
    mesh.draw().map_err(draw_err)?;

    let mut any_label = false;
    let (plot_w, _) = chart.plotting_area().dim_in_pixel();
    for (i, s) in p.series.iter().enumerate() {
        let (r, g, b) = PALETTE[s.colour.unwrap_or(i) % PALETTE.len()];
        let colour = RGBColor(r, g, b);
        // thick polylines of many short segments render ragged: dense series get 1 px
        let line_style = colour.stroke_width(s.width.unwrap_or(2));
        // split into runs of drawable points
        let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for (x, y) in s.x.iter().zip(&s.y) {
            match (to_axis(*x, p.log_x), to_axis(*y, p.log_y)) {
                (Some(x), Some(y)) => {
                    if let Some(r) = runs.last_mut() {
                        r.push((x, y));
                    }
                }
                _ => {
                    if runs.last().is_some_and(|r| !r.is_empty()) {
                        runs.push(Vec::new());
                    }
                }
            }
        }
        let mut labelled = s.label.is_empty();
        let lines = matches!(s.style, SeriesStyle::Line | SeriesStyle::Dashed);
        let mut pieces = Vec::new();
        for run in runs.into_iter().filter(|r| !r.is_empty()) {
            if lines {
                // thick polylines of many short segments render ragged: thin dense lines to
                // the extremes of each pixel-wide bucket (the CSV keeps every point)
                let run = min_max_decimate(&run, plot_w as usize);
                pieces.extend(split_at_sharp_turns(run, |p| chart.backend_coord(p)));
            } else {
                pieces.push(run);
            }
        }
        for run in pieces {
            let anno = match s.style {
                SeriesStyle::Line => chart
                    .draw_series(LineSeries::new(run, line_style))
                    .map_err(draw_err)?,
                SeriesStyle::Dashed => chart
                    .draw_series(DashedLineSeries::new(run, 9, 5, line_style))
                    .map_err(draw_err)?,
                SeriesStyle::Markers => chart
                    .draw_series(
                        run.into_iter()
                            .map(|pt| Circle::new(pt, 3, colour.filled())),
                    )
                    .map_err(draw_err)?,
                SeriesStyle::LineMarkers => {
                    chart
                        .draw_series(LineSeries::new(run.iter().copied(), line_style))
                        .map_err(draw_err)?;
                    chart
                        .draw_series(
                            run.into_iter()
                                .map(|pt| Circle::new(pt, 4, colour.filled())),
                        )
                        .map_err(draw_err)?
                }
            };
            if !labelled {
                labelled = true;
                any_label = true;
                let style = s.style;
                anno.label(s.label.as_str()).legend(move |(x, y)| {
                    // a line (two touching pieces, or two apart when dashed) and a marker
                    // (transparent when the series has none): one element type for all styles
                    let gap = if style == SeriesStyle::Dashed { 6 } else { 0 };
                    let marker = if lines {
                        colour.mix(0.0)
                    } else {
                        colour.to_rgba()
                    };
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (9, 0)], line_style)
                        + PathElement::new(vec![(9 + gap, 0), (24, 0)], line_style)
                        + Circle::new((12, 0), 4, marker.filled())
                });
            }
        }
    }
    let pos = match p.legend {
        Legend::UpperRight => Some(SeriesLabelPosition::UpperRight),
        Legend::UpperLeft => Some(SeriesLabelPosition::UpperLeft),
        Legend::LowerRight => Some(SeriesLabelPosition::LowerRight),
        Legend::LowerLeft => Some(SeriesLabelPosition::LowerLeft),
        Legend::Hidden => None,
    };
    // a lone series is named by the axis label: no legend
    if let Some(pos) = pos
        && any_label
        && p.series.len() > 1
    {
        chart
            .configure_series_labels()
            .position(pos)
            .margin(8)
            .label_font((FONT_FAMILY, 15))
            .background_style(WHITE.mix(0.88))
            .border_style(RGBColor(160, 160, 160))
            .draw()
            .map_err(draw_err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_of_ten_labels_use_superscripts() {
        assert_eq!(power_of_ten_label(-6.0), "10⁻⁶");
        assert_eq!(power_of_ten_label(3.0), "10³");
        assert_eq!(power_of_ten_label(0.5), "3.2");
        assert_eq!(power_of_ten_label(-2.2), "0.0063");
        assert_eq!(power_of_ten_label(-4.5), "3.2e-5");
        // On an axis of under two decades a decade reads plainly among its neighbours.
        assert_eq!(tick_label(0.0, true, 0, true), "1.0");
        assert_eq!(tick_label(0.0, true, 0, false), "10⁰");
        assert_eq!(tick_label(-0.2, true, 0, true), "0.63");
        assert_eq!(tick_label(-1e-12, true, 0, true), "1.0");
    }

    #[test]
    fn mismatched_series_lengths_name_the_series() {
        let fig = LineFigure::new("t").panel(Panel::new("x", "y").series(Series::line(
            "bad",
            vec![1.0],
            vec![],
        )));
        let msg = fig.validate().unwrap_err().to_string();
        assert!(msg.contains("bad"), "{msg}");
    }

    #[test]
    fn csv_of_time_series_is_wide_with_missing_values_empty() {
        let t = vec![1.0, 2.0];
        let fig = LineFigure::new("t")
            .panel(Panel::new("t [s]", "y [m]").series(Series::line(
                "a,b",
                t.clone(),
                vec![f64::NAN, 3.0],
            )))
            .panel(Panel::new("t [s]", "v [m/s]").series(Series::line(
                "",
                t,
                vec![0.1 + 0.2, -4.0],
            )));
        assert_eq!(
            fig.to_csv(),
            "t [s],\"y [m]: a,b\",v [m/s]\n1,,0.3\n2,3,-4\n"
        );
    }

    #[test]
    fn csv_of_series_on_different_abscissae_is_long() {
        let fig = LineFigure::new("t")
            .panel(Panel::new("x [s]", "y [m]").series(Series::line("a", vec![1.0], vec![2.0])))
            .panel(Panel::new("H [m]", "P [kW]").series(Series::line("b", vec![3.0], vec![4.0])));
        assert_eq!(
            fig.to_csv(),
            "panel,series,x_quantity,y_quantity,x,y\n0,a,x [s],y [m],1,2\n1,b,H [m],P [kW],3,4\n"
        );
    }
}
