//! Power matrices from a sweep's cells: mean power, capture width, the phase-control / damping
//! ratio and the occurrence-weighted contribution to the annual energy, as heat maps.
//!
//! ```no_run
//! use wecstudy::figures::matrix::{Cell, PowerKind, plot_cells};
//! let cells = vec![Cell {
//!     grid: String::new(), strategy: "latching".into(), kind: Some("latch_threshold".into()),
//!     hs_m: 2.0, te_s: 8.0, power_mech_w: 50e3, power_elec_w: f64::NAN,
//!     capture_width_m: 1.2, ok: true,
//! }];
//! let report = plot_cells(&cells, None, PowerKind::Mechanical, std::path::Path::new("plots")).unwrap();
//! for line in &report.lines { println!("{line}"); }
//! ```
//!
//! Cells are averaged over seeds (every cell with the same grid, strategy, Hs and Te); cells
//! whose status is not `ok`, or whose value is not finite, are left out and their matrix
//! entry is blank if none remains. Rows are Hs (increasing upwards), columns Te.

use std::path::{Path, PathBuf};

use super::HeatMap;
use crate::{Error, Result};

/// One evaluated sea state of one strategy, as read from `cells.parquet`.
#[derive(Debug, Clone)]
pub struct Cell {
    /// The grid's name (empty when the results have no `grid` column).
    pub grid: String,
    /// The strategy's name (the `strategy` column).
    pub strategy: String,
    /// The strategy's kind (`none`, `linear_damping`, `latch_threshold`, `latch_duration`) when known.
    pub kind: Option<String>,
    /// Significant wave height (or regular wave height) (m).
    pub hs_m: f64,
    /// Energy period (or regular wave period) (s).
    pub te_s: f64,
    /// Mean mechanical power (W).
    pub power_mech_w: f64,
    /// Mean electrical power (W) (NaN when not computed).
    pub power_elec_w: f64,
    /// Capture width (m) (NaN when not computed).
    pub capture_width_m: f64,
    /// The cell finished (status `ok`).
    pub ok: bool,
}

/// Which mean power the matrices show.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PowerKind {
    /// Mean mechanical (absorbed) power.
    #[value(name = "mech")]
    Mechanical,
    /// Mean electrical power.
    #[value(name = "elec")]
    Electrical,
}

impl PowerKind {
    fn of(self, c: &Cell) -> f64 {
        match self {
            PowerKind::Mechanical => c.power_mech_w,
            PowerKind::Electrical => c.power_elec_w,
        }
    }
    fn word(self) -> &'static str {
        match self {
            PowerKind::Mechanical => "mechanical",
            PowerKind::Electrical => "electrical",
        }
    }
}

/// Probability of occurrence of sea states, for the contribution to the annual energy.
#[derive(Debug, Clone)]
pub struct Occurrence {
    /// `(Hs (m), Te (s), probability)` entries; probabilities of one grid sum to at most 1.
    pub entries: Vec<(f64, f64, f64)>,
    /// Hours in a year (8766 for 365.25 days).
    pub hours_per_year: f64,
    /// The grid the table belongs to; `None` applies it to every grid.
    pub grid: Option<String>,
}

impl Occurrence {
    /// The probability of the sea state (hs, te), matched to within 1e-6 relative.
    pub fn probability(&self, hs: f64, te: f64) -> Option<f64> {
        self.entries
            .iter()
            .find(|(h, t, _)| same(*h, hs) && same(*t, te))
            .map(|e| e.2)
    }
}

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1.0)
}

/// The sorted distinct values of `v` (values within 1e-6 relative are one).
pub fn distinct(v: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut all: Vec<f64> = v.filter(|x| x.is_finite()).collect();
    all.sort_by(f64::total_cmp);
    all.dedup_by(|a, b| same(*a, *b));
    all
}

/// The mean of `value` over the ok cells at each (Hs, Te) of the axes: `m[row = Hs][col = Te]`,
/// NaN where no ok cell has a finite value.
pub fn mean_matrix(
    cells: &[&Cell],
    hs: &[f64],
    te: &[f64],
    value: impl Fn(&Cell) -> f64,
) -> Vec<Vec<f64>> {
    let mut sum = vec![vec![0.0; te.len()]; hs.len()];
    let mut n = vec![vec![0usize; te.len()]; hs.len()];
    for c in cells.iter().filter(|c| c.ok) {
        let v = value(c);
        if !v.is_finite() {
            continue;
        }
        let (Some(i), Some(j)) = (
            hs.iter().position(|h| same(*h, c.hs_m)),
            te.iter().position(|t| same(*t, c.te_s)),
        ) else {
            continue;
        };
        sum[i][j] += v;
        n[i][j] += 1;
    }
    sum.iter()
        .zip(&n)
        .map(|(s, n)| {
            s.iter()
                .zip(n)
                .map(|(s, n)| if *n > 0 { s / *n as f64 } else { f64::NAN })
                .collect()
        })
        .collect()
}

/// What [`plot_cells`] wrote and found.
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

/// A latching strategy: by its kind, or (without a `kind` column) a name with "latch" or "phase".
fn is_latching(c: &Cell) -> bool {
    match &c.kind {
        Some(k) => k.starts_with("latch"),
        None => {
            let n = c.strategy.to_ascii_lowercase();
            n.contains("latch") || n.contains("phase")
        }
    }
}

fn is_damping(c: &Cell) -> bool {
    match &c.kind {
        Some(k) => k == "linear_damping",
        None => c.strategy.to_ascii_lowercase().contains("damp"),
    }
}

fn nanmax(m: &[Vec<f64>]) -> f64 {
    m.iter()
        .flatten()
        .filter(|v| v.is_finite())
        .fold(f64::NAN, |a, &b| if a.is_nan() || b > a { b } else { a })
}

fn scale(m: &[Vec<f64>], k: f64) -> Vec<Vec<f64>> {
    m.iter()
        .map(|r| r.iter().map(|v| v * k).collect())
        .collect()
}

/// Draws every matrix of a sweep into `dir`: per grid and strategy the mean power (kW) and
/// capture width (m); per grid the ratio of the first latching strategy's power to the first
/// linear-damping strategy's; and, given `occurrence`, each strategy's contribution to the
/// annual energy [MWh/yr] per sea state.
pub fn plot_cells(
    cells: &[Cell],
    occurrence: Option<&Occurrence>,
    power: PowerKind,
    dir: &Path,
) -> Result<PlotReport> {
    let ok = cells.iter().filter(|c| c.ok).count();
    if ok == 0 {
        return Err(Error::invalid(
            "status",
            format!("none of the {} cells has status `ok`", cells.len()),
        ));
    }
    if power == PowerKind::Electrical && !cells.iter().any(|c| c.ok && c.power_elec_w.is_finite()) {
        return Err(Error::invalid(
            "mean_power_elec_w",
            "no ok cell has an electrical power; use `--power mech`",
        ));
    }
    let mut report = PlotReport::default();
    let mut grids: Vec<&str> = Vec::new();
    for c in cells {
        if !grids.contains(&c.grid.as_str()) {
            grids.push(&c.grid);
        }
    }
    for grid in grids {
        let in_grid: Vec<&Cell> = cells.iter().filter(|c| c.grid == grid).collect();
        let hs = distinct(in_grid.iter().map(|c| c.hs_m));
        let te = distinct(in_grid.iter().map(|c| c.te_s));
        let prefix = if grid.is_empty() {
            String::new()
        } else {
            format!("{}_", slug(grid))
        };
        let grid_words = if grid.is_empty() {
            String::new()
        } else {
            format!(" (grid {grid})")
        };
        let mut strategies: Vec<&str> = Vec::new();
        for c in &in_grid {
            if !strategies.contains(&c.strategy.as_str()) {
                strategies.push(&c.strategy);
            }
        }
        let mut power_of: Vec<(&str, Vec<Vec<f64>>)> = Vec::new();
        for s in &strategies {
            let sc: Vec<&Cell> = in_grid
                .iter()
                .copied()
                .filter(|c| c.strategy == *s)
                .collect();
            let p = mean_matrix(&sc, &hs, &te, |c| power.of(c));
            let p_kw = scale(&p, 1e-3);
            report.files.extend(
                HeatMap::new(
                    format!("Mean {} power, {s}{grid_words}", power.word()),
                    "Te [s]",
                    "Hs [m]",
                    "mean power [kW]",
                )
                .columns(te.clone())
                .rows(hs.clone())
                .values(p_kw.clone())
                .save(dir, &format!("{prefix}{}_power", slug(s)))?,
            );
            report.lines.push(format!(
                "{grid}{}{s}: power matrix, max {:.1} kW",
                if grid.is_empty() { "" } else { " / " },
                nanmax(&p_kw)
            ));
            let cw = mean_matrix(&sc, &hs, &te, |c| c.capture_width_m);
            if cw.iter().flatten().any(|v| v.is_finite()) {
                report.files.extend(
                    HeatMap::new(
                        format!("Capture width, {s}{grid_words}"),
                        "Te [s]",
                        "Hs [m]",
                        "capture width [m]",
                    )
                    .columns(te.clone())
                    .rows(hs.clone())
                    .values(cw.clone())
                    .save(dir, &format!("{prefix}{}_capture_width", slug(s)))?,
                );
                report.lines.push(format!(
                    "{grid}{}{s}: capture width, max {:.2} m",
                    if grid.is_empty() { "" } else { " / " },
                    nanmax(&cw)
                ));
            }
            if let Some(occ) = occurrence.filter(|o| o.grid.as_deref().is_none_or(|g| g == grid)) {
                let mut e = vec![vec![f64::NAN; te.len()]; hs.len()];
                let mut total = 0.0;
                let mut matched = 0;
                for (i, h) in hs.iter().enumerate() {
                    for (j, t) in te.iter().enumerate() {
                        if let Some(prob) = occ.probability(*h, *t) {
                            matched += 1;
                            let v = p[i][j] * prob * occ.hours_per_year / 1e6; // W·h → MWh
                            e[i][j] = v;
                            if v.is_finite() {
                                total += v;
                            }
                        }
                    }
                }
                if matched > 0 {
                    report.files.extend(
                        HeatMap::new(
                            format!("Contribution to annual energy, {s}{grid_words}: total {total:.0} MWh/yr"),
                            "Te [s]",
                            "Hs [m]",
                            "energy [MWh/yr]",
                        )
                        .columns(te.clone())
                        .rows(hs.clone())
                        .values(e)
                        .save(dir, &format!("{prefix}{}_aep", slug(s)))?,
                    );
                    report.lines.push(format!(
                        "{grid}{}{s}: AEP {total:.1} MWh/yr over {matched} sea states",
                        if grid.is_empty() { "" } else { " / " }
                    ));
                }
            }
            power_of.push((s, p));
        }
        // the ratio map
        let num = in_grid
            .iter()
            .find(|c| is_latching(c))
            .map(|c| c.strategy.as_str());
        let den = in_grid
            .iter()
            .find(|c| is_damping(c))
            .map(|c| c.strategy.as_str());
        if let (Some(num), Some(den)) = (num, den) {
            let pn = &power_of.iter().find(|(s, _)| *s == num).map(|x| &x.1);
            let pd = &power_of.iter().find(|(s, _)| *s == den).map(|x| &x.1);
            if let (Some(pn), Some(pd)) = (pn, pd) {
                let ratio: Vec<Vec<f64>> = pn
                    .iter()
                    .zip(pd.iter())
                    .map(|(a, b)| {
                        a.iter()
                            .zip(b)
                            .map(|(a, b)| if *b > 0.0 { a / b } else { f64::NAN })
                            .collect()
                    })
                    .collect();
                report.files.extend(
                    HeatMap::new(
                        format!("Power ratio {num} / {den}{grid_words}"),
                        "Te [s]",
                        "Hs [m]",
                        "power ratio [-]",
                    )
                    .columns(te.clone())
                    .rows(hs.clone())
                    .values(ratio.clone())
                    .decimals(2)
                    .save(
                        dir,
                        &format!("{prefix}ratio_{}_over_{}", slug(num), slug(den)),
                    )?,
                );
                let finite: Vec<f64> = ratio
                    .iter()
                    .flatten()
                    .copied()
                    .filter(|v| v.is_finite())
                    .collect();
                let min = finite.iter().copied().fold(f64::INFINITY, f64::min);
                let max = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                report.lines.push(format!(
                    "{grid}{}ratio {num}/{den}: {min:.2} … {max:.2}",
                    if grid.is_empty() { "" } else { " / " }
                ));
            }
        }
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(strategy: &str, hs: f64, te: f64, p: f64, ok: bool) -> Cell {
        Cell {
            grid: String::new(),
            strategy: strategy.into(),
            kind: None,
            hs_m: hs,
            te_s: te,
            power_mech_w: p,
            power_elec_w: f64::NAN,
            capture_width_m: f64::NAN,
            ok,
        }
    }

    #[test]
    fn mean_matrix_averages_seeds_and_skips_failed_cells() {
        let cells = [
            cell("a", 1.0, 6.0, 10.0, true),
            cell("a", 1.0, 6.0, 20.0, true),
            cell("a", 1.0, 6.0, 1e9, false),
            cell("a", 2.0, 8.0, 5.0, true),
        ];
        let refs: Vec<&Cell> = cells.iter().collect();
        let m = mean_matrix(&refs, &[1.0, 2.0], &[6.0, 8.0], |c| c.power_mech_w);
        assert_eq!(m[0][0], 15.0);
        assert!(m[0][1].is_nan());
        assert!(m[1][0].is_nan());
        assert_eq!(m[1][1], 5.0);
    }

    #[test]
    fn distinct_merges_values_equal_to_rounding() {
        assert_eq!(
            distinct([2.0, 1.0, 1.0 + 1e-12, 2.0].into_iter()),
            vec![1.0, 2.0]
        );
    }
}
