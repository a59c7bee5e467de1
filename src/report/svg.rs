//! Heat maps of matrices as inline SVG: one `<rect>` per sea state with its value printed
//! in it and as a hover `<title>`, and `data-i`/`data-j` (row, column) for a page's clicks.
//! Used by `report.html` and by the web app's study page, so both show the same picture.
//!
//! ```
//! use wecstudy::report::svg::heatmap;
//! use wecstudy::study::{matrix::Matrix, schema::GridKind};
//! let m = Matrix { quantity: "power_w".into(), grid: "g".into(), kind: GridKind::Irregular,
//!     strategy: "s".into(), heights: vec![1.0, 2.0], periods: vec![6.0, 8.0],
//!     values: vec![vec![Some(1e4), None], vec![Some(3e4), Some(5e4)]] };
//! let svg = heatmap(&m);
//! assert!(svg.starts_with("<svg") && svg.contains("50.00 kW"));
//! ```

use std::fmt::Write as _;

use crate::study::matrix::Matrix;
use crate::study::schema::GridKind;

const CELL_W: f64 = 48.0;
const CELL_H: f64 = 24.0;
const LEFT: f64 = 56.0;
const TOP: f64 = 30.0;
const BOTTOM: f64 = 40.0;
const BAR: f64 = 90.0;

/// How a quantity is shown: (display unit, factor from the stored SI value, title).
pub fn display_unit(quantity: &str) -> (&'static str, f64, &'static str) {
    match quantity {
        "power_w" => ("kW", 1e-3, "mean power"),
        "capture_width_m" => ("m", 1.0, "capture width"),
        "ratio" => ("", 1.0, "power ratio"),
        "share_of_bound" => ("%", 100.0, "share of the bound"),
        "occurrence" => ("%", 100.0, "occurrence"),
        "aep_contribution_wh" => ("MWh/yr", 1e-6, "AEP contribution"),
        "power_difference_w" => ("kW", 1e-3, "mean power difference"),
        "tuned_damping_n_s_per_m" => ("kN·s/m", 1e-3, "tuned damping"),
        "tuned_latch_threshold_m" => ("m", 1.0, "tuned latching threshold"),
        "tuned_latch_duration_s" => ("s", 1.0, "tuned latching duration"),
        _ => ("", 1.0, "value"),
    }
}

/// A value in its display unit, with about three significant digits.
pub fn format_value(quantity: &str, v: f64) -> String {
    let (unit, f, _) = display_unit(quantity);
    let x = v * f;
    let a = x.abs();
    let s = if a == 0.0 || (0.1..1000.0).contains(&a) {
        let dec = if a >= 100.0 {
            1
        } else if a >= 10.0 || a == 0.0 {
            2
        } else {
            3
        };
        format!("{x:.dec$}")
    } else if a >= 1000.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.2e}")
    };
    if unit.is_empty() {
        s
    } else {
        format!("{s} {unit}")
    }
}

/// A heading for a matrix: `mean power, phase_control (grid iec), kW`.
pub fn caption(m: &Matrix) -> String {
    let (unit, _, title) = display_unit(&m.quantity);
    let mut s = title.to_string();
    if !m.strategy.is_empty() {
        let _ = write!(
            s,
            ", {}",
            m.strategy
                .replace("_over_", " / ")
                .replace("_minus_", " − ")
        );
    }
    let _ = write!(s, " (grid {})", m.grid);
    if !unit.is_empty() {
        let _ = write!(s, ", {unit}");
    }
    s
}

/// A colour on a perceptually ordered dark-blue → green → yellow scale for `x` in [0, 1].
fn colour(x: f64) -> (u8, u8, u8) {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let x = x.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let k = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |p: f64, q: f64| (p + f * (q - p)).round() as u8;
    (mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// `s` escaped for HTML and SVG text and attributes.
pub fn esc_html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn label(t: f64) -> String {
    format!("{t}")
}

/// The colour scale of maps `ms` shown together: from the least value (or 0, when all are
/// positive) to the largest, over every finite value of them all; (0, 1) when there is none.
pub fn scale_of<'a>(ms: impl IntoIterator<Item = &'a Matrix>) -> (f64, f64) {
    let finite: Vec<f64> = ms
        .into_iter()
        .flat_map(|m| m.values.iter().flatten().flatten().copied())
        .filter(|v| v.is_finite())
        .collect();
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if finite.is_empty() {
        (0.0, 1.0)
    } else {
        (lo.min(0.0), hi)
    }
}

/// The colour scale of a quantity's maps shown on one scale: the share of the bound on
/// 0–100 % (a little beyond when a share passes 1), every other quantity on [`scale_of`].
pub fn shared_scale<'a>(quantity: &str, ms: impl IntoIterator<Item = &'a Matrix>) -> (f64, f64) {
    let (lo, hi) = scale_of(ms);
    if quantity == crate::output::bound_share::QUANTITY {
        (lo.min(0.0), hi.max(1.0))
    } else {
        (lo, hi)
    }
}

/// The heat map of `m` (rows: H or Hs from the bottom up; columns: T or Te) on its own
/// colour scale.
pub fn heatmap(m: &Matrix) -> String {
    heatmap_on(m, scale_of([m]))
}

/// The heat map of `m` with the colours of the scale `(lo, hi)` (shared between maps, so
/// that one colour is one value on all of them; [`scale_of`]).
pub fn heatmap_on(m: &Matrix, (lo, hi): (f64, f64)) -> String {
    let (unit, _, _) = display_unit(&m.quantity);
    let (nr, nc) = (m.heights.len(), m.periods.len());
    let span = if hi > lo { hi - lo } else { 1.0 };
    // Wide enough for its title too (12 px bold: about 7.5 px a character), not clipped.
    let title_w = LEFT + 7.5 * caption(m).chars().count() as f64;
    let w = (LEFT + nc as f64 * CELL_W + BAR).max(title_w);
    let h = TOP + nr as f64 * CELL_H + BOTTOM;
    let (hn, tn) = match m.kind {
        GridKind::Irregular => ("Hs", "Te"),
        GridKind::Regular => ("H", "T"),
    };
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" class="heatmap" data-quantity="{}" data-grid="{}" data-strategy="{}" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="10">"#,
        esc_html(&m.quantity),
        esc_html(&m.grid),
        esc_html(&m.strategy)
    );
    let _ = write!(
        s,
        r#"<text x="{LEFT}" y="16" font-size="12" font-weight="bold">{}</text>"#,
        esc_html(&caption(m))
    );
    for (i, row) in m.values.iter().enumerate() {
        // Row 0 (smallest height) at the bottom, as in the IEC layout.
        let y = TOP + (nr - 1 - i) as f64 * CELL_H;
        let _ = write!(
            s,
            r#"<text x="{}" y="{}" text-anchor="end">{}</text>"#,
            LEFT - 4.0,
            y + CELL_H * 0.65,
            label(m.heights[i])
        );
        for (j, v) in row.iter().enumerate() {
            let x = LEFT + j as f64 * CELL_W;
            let where_ = format!(
                "{hn} {} m, {tn} {} s",
                label(m.heights[i]),
                label(m.periods[j])
            );
            match v {
                Some(v) if v.is_finite() => {
                    let c = (v - lo) / span;
                    let (r, g, b) = colour(c);
                    let txt = format_value(&m.quantity, *v);
                    let ink = if c > 0.6 { "#000" } else { "#fff" };
                    let short = txt.trim_end_matches(unit).trim();
                    let _ = write!(
                        s,
                        r##"<g class="cell" data-i="{i}" data-j="{j}" data-value="{v:e}"><rect x="{x}" y="{y}" width="{CELL_W}" height="{CELL_H}" fill="rgb({r},{g},{b})" stroke="#fff" stroke-width="0.5"/><text x="{}" y="{}" text-anchor="middle" fill="{ink}" font-size="9">{}</text><title>{}: {}</title></g>"##,
                        x + CELL_W / 2.0,
                        y + CELL_H * 0.65,
                        esc_html(short),
                        esc_html(&where_),
                        esc_html(&txt)
                    );
                }
                _ => {
                    let _ = write!(
                        s,
                        r##"<g class="cell missing" data-i="{i}" data-j="{j}"><rect x="{x}" y="{y}" width="{CELL_W}" height="{CELL_H}" fill="#ddd" stroke="#fff" stroke-width="0.5"/><text x="{}" y="{}" text-anchor="middle" fill="#888" font-size="9">–</text><title>{}: no value</title></g>"##,
                        x + CELL_W / 2.0,
                        y + CELL_H * 0.65,
                        esc_html(&where_)
                    );
                }
            }
        }
    }
    let yb = TOP + nr as f64 * CELL_H;
    for (j, t) in m.periods.iter().enumerate() {
        let _ = write!(
            s,
            r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
            LEFT + (j as f64 + 0.5) * CELL_W,
            yb + 12.0,
            label(*t)
        );
    }
    let _ = write!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">{tn} (s)</text><text x="12" y="{}" text-anchor="middle" transform="rotate(-90 12 {})">{hn} (m)</text>"#,
        LEFT + nc as f64 * CELL_W / 2.0,
        yb + 30.0,
        TOP + nr as f64 * CELL_H / 2.0,
        TOP + nr as f64 * CELL_H / 2.0
    );
    // Colour bar.
    let bx = LEFT + nc as f64 * CELL_W + 14.0;
    let bh = nr as f64 * CELL_H;
    let steps = 24;
    for k in 0..steps {
        let (r, g, b) = colour((k as f64 + 0.5) / steps as f64);
        let _ = write!(
            s,
            r#"<rect x="{bx}" y="{}" width="12" height="{}" fill="rgb({r},{g},{b})"/>"#,
            TOP + bh * (1.0 - (k + 1) as f64 / steps as f64),
            bh / steps as f64 + 0.5
        );
    }
    for (v, y, class) in [(hi, TOP + 8.0, "bar-hi"), (lo, TOP + bh, "bar-lo")] {
        let _ = write!(
            s,
            r#"<text class="{class}" x="{}" y="{y}">{}</text>"#,
            bx + 16.0,
            esc_html(&format_value(&m.quantity, v))
        );
    }
    s.push_str("</svg>");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_shown_in_their_display_unit() {
        assert_eq!(format_value("power_w", 123_456.0), "123.5 kW");
        assert_eq!(format_value("occurrence", 0.0123), "1.230 %");
        assert_eq!(format_value("aep_contribution_wh", 2.5e7), "25.00 MWh/yr");
        assert_eq!(format_value("ratio", 1.5), "1.500");
        assert_eq!(format_value("share_of_bound", 0.91624), "91.62 %");
    }

    #[test]
    fn every_cell_of_a_heatmap_has_its_value_on_hover() {
        let m = Matrix {
            quantity: "capture_width_m".into(),
            grid: "g".into(),
            kind: GridKind::Regular,
            strategy: "a".into(),
            heights: vec![1.0, 2.0, 3.0],
            periods: vec![5.0, 7.0],
            values: vec![
                vec![Some(1.0), Some(2.0)],
                vec![None, Some(3.0)],
                vec![Some(4.0), Some(5.0)],
            ],
        };
        let svg = heatmap(&m);
        assert_eq!(svg.matches("<title>").count(), 6);
        assert!(svg.contains("<title>H 3 m, T 7 s: 5.000 m</title>"));
        assert!(svg.contains("<title>H 2 m, T 5 s: no value</title>"));
    }
}
