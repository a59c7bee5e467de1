//! Heat maps of the matrices a sweep wrote: mean power, capture width, the study's ratio of
//! two strategies, each strategy's share of the bound (a study with `latch_optimal`) and,
//! where the study has a site, each sea state's contribution to the
//! annual energy (power × occurrence × hours).
//!
//! ```no_run
//! use wecstudy::figures::matrix::plot_matrices;
//! use wecstudy::output::{matrices::read_matrices, read_cells};
//! let dir = std::path::Path::new("results/north_sea");
//! let (records, _) = read_cells(&dir.join("cells.parquet"))?;
//! let matrices = read_matrices(dir, &records)?;
//! let report = plot_matrices(&matrices, "mechanical", 8766.0, &dir.join("plots"))?;
//! for line in &report.lines { println!("{line}"); }
//! # Ok::<(), wecstudy::Error>(())
//! ```
//!
//! The values are the sweep's own: a sea state where any seed failed is null in the
//! sweep's matrix and blank here. Rows are Hs (increasing upwards), columns Te.

use std::path::{Path, PathBuf};

use super::HeatMap;
use crate::Result;
use crate::study::matrix::Matrix;

/// What [`plot_matrices`] wrote and found.
#[derive(Debug, Clone, Default)]
pub struct PlotReport {
    /// Every file written.
    pub files: Vec<PathBuf>,
    /// One line per matrix with its headline number (for the terminal).
    pub lines: Vec<String>,
}

/// A file-name-safe form of a name.
fn slug(s: &str) -> String {
    let s: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() { "unnamed".into() } else { s }
}

/// The values with null as NaN (a blank cell of the heat map), scaled by `k`.
fn dense(m: &Matrix, k: f64) -> Vec<Vec<f64>> {
    m.values
        .iter()
        .map(|r| r.iter().map(|v| v.map_or(f64::NAN, |v| v * k)).collect())
        .collect()
}

fn nanmax(m: &[Vec<f64>]) -> f64 {
    m.iter()
        .flatten()
        .filter(|v| v.is_finite())
        .fold(f64::NAN, |a, &b| if a.is_nan() || b > a { b } else { a })
}

fn map(title: String, legend: &str, m: &Matrix, values: Vec<Vec<f64>>) -> HeatMap {
    HeatMap::new(title, "Te [s]", "Hs [m]", legend)
        .columns(m.periods.clone())
        .rows(m.heights.clone())
        .values(values)
}

/// Draws every matrix in `matrices` (as [`crate::output::matrices::read_matrices`] returns
/// them) into `dir`: per grid and strategy the mean power (kW; `power` names it, e.g.
/// `mechanical`) and capture width (m); the study's ratio matrices; and, where the grid has
/// an occurrence matrix, each strategy's contribution to the annual energy (MWh/yr).
pub fn plot_matrices(
    matrices: &[Matrix],
    power: &str,
    hours_per_year: f64,
    dir: &Path,
) -> Result<PlotReport> {
    let mut report = PlotReport::default();
    let of = |q: &'static str| matrices.iter().filter(move |m| m.quantity == q);
    for p in of("power_w") {
        let (grid, s) = (&p.grid, &p.strategy);
        let prefix = format!("{}_{}", slug(grid), slug(s));
        let p_kw = dense(p, 1e-3);
        report.files.extend(
            map(
                format!("Mean {power} power, {s} (grid {grid})"),
                "mean power [kW]",
                p,
                p_kw.clone(),
            )
            .save(dir, &format!("{prefix}_power"))?,
        );
        report.lines.push(format!(
            "{grid} / {s}: power matrix, max {:.1} kW",
            nanmax(&p_kw)
        ));
        let same = |m: &&Matrix| m.grid == *grid && m.strategy == *s;
        if let Some(cw) = of("capture_width_m").find(same) {
            let v = dense(cw, 1.0);
            if v.iter().flatten().any(|v| v.is_finite()) {
                report.files.extend(
                    map(
                        format!("Capture width, {s} (grid {grid})"),
                        "capture width [m]",
                        cw,
                        v.clone(),
                    )
                    .save(dir, &format!("{prefix}_capture_width"))?,
                );
                report.lines.push(format!(
                    "{grid} / {s}: capture width, max {:.2} m",
                    nanmax(&v)
                ));
            }
        }
        if let Some(occ) = of("occurrence").find(|o| o.grid == *grid) {
            // Wh/yr → MWh/yr
            let e = dense(&p.aep_contribution(occ, hours_per_year), 1e-6);
            let total: f64 = e.iter().flatten().filter(|v| v.is_finite()).sum();
            report.files.extend(
                map(
                    format!(
                        "Contribution to annual energy, {s} (grid {grid}): total {total:.0} MWh/yr"
                    ),
                    "energy [MWh/yr]",
                    p,
                    e,
                )
                .save(dir, &format!("{prefix}_aep"))?,
            );
            report
                .lines
                .push(format!("{grid} / {s}: AEP {total:.1} MWh/yr"));
        }
    }
    for r in of("ratio") {
        let (grid, s) = (&r.grid, &r.strategy);
        let words = s.replace("_over_", " / ");
        let v = dense(r, 1.0);
        report.files.extend(
            map(
                format!("Power ratio {words} (grid {grid})"),
                "power ratio [-]",
                r,
                v.clone(),
            )
            .decimals(2)
            .save(dir, &format!("{}_ratio_{}", slug(grid), slug(s)))?,
        );
        let (min, max) = finite_range(&v);
        report
            .lines
            .push(format!("{grid} / ratio {words}: {min:.2} … {max:.2}"));
    }
    for r in of(crate::output::bound_share::QUANTITY) {
        let (grid, s) = (&r.grid, &r.strategy);
        let v = dense(r, 100.0);
        report.files.extend(
            map(
                format!("Share of the bound, {s} (grid {grid})"),
                "share of the bound [%]",
                r,
                v.clone(),
            )
            .save(dir, &format!("{}_{}_share_of_bound", slug(grid), slug(s)))?,
        );
        let (min, max) = finite_range(&v);
        report.lines.push(format!(
            "{grid} / {s}: share of the bound {min:.1} … {max:.1} %"
        ));
    }
    Ok(report)
}

/// The least and greatest finite values of a dense matrix (∞, −∞ when it has none): what
/// `plot` prints of a ratio or share map.
fn finite_range(v: &[Vec<f64>]) -> (f64, f64) {
    v.iter()
        .flatten()
        .copied()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        })
}
