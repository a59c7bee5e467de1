//! Power matrices (IEC TS 62600-100 layout: Hs rows × Te columns), capture-width matrices,
//! the ratio matrix of two strategies, the occurrence table and the AEP, from cell records.
//!
//! ```no_run
//! use wecstudy::study::{Study, matrix::Matrices};
//! # fn demo(study: &Study, records: &[wecstudy::study::CellRecord]) {
//! let m = Matrices::build(study, records);
//! for a in &m.aep { println!("{}: {:.1} MWh/yr", a.strategy, a.aep_wh / 1e6); }
//! # }
//! ```
//!
//! A sea state's power is the mean over its seeds; a sea state where any seed failed has no
//! value (null), and the AEP counts it as zero and reports the occurrence it lost.

use crate::study::occurrence::occurrence_table;
use crate::study::sweep::{CellRecord, Status};
use crate::study::{Study, schema::GridKind};

/// A table of values over one grid's heights (rows) × periods (columns).
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    /// What it holds: `power_w`, `capture_width_m`, `ratio`, `occurrence`.
    pub quantity: String,
    /// The grid's name.
    pub grid: String,
    /// Regular or irregular (row/column labels are H/T or Hs/Te).
    pub kind: GridKind,
    /// Strategy name, or `a_over_b` for a ratio, or empty for the occurrence.
    pub strategy: String,
    /// Row labels: H or Hs, m.
    pub heights: Vec<f64>,
    /// Column labels: T or Te, s.
    pub periods: Vec<f64>,
    /// `values[i][j]`; `None` where not available.
    pub values: Vec<Vec<Option<f64>>>,
}

impl Matrix {
    /// `self`'s values over `other`'s, cell by cell (same grid): empty where either is, or
    /// where `other`'s is not positive (a ratio of powers, or a share of the bound's).
    pub fn quotient(&self, other: &Matrix) -> Vec<Vec<Option<f64>>> {
        self.values
            .iter()
            .zip(&other.values)
            .map(|(ra, rb)| {
                ra.iter()
                    .zip(rb)
                    .map(|(x, y)| match (x, y) {
                        (Some(x), Some(y)) if *y > 0.0 => Some(x / y),
                        _ => None,
                    })
                    .collect()
            })
            .collect()
    }

    /// P × occurrence × hours per year, Wh/yr, of a power matrix: each sea state's share of
    /// the AEP (the AEP of [`Matrices::build`] is the sum of this matrix).
    pub fn aep_contribution(&self, occ: &Matrix, hours: f64) -> Matrix {
        let values = self
            .values
            .iter()
            .zip(&occ.values)
            .map(|(rp, ro)| {
                rp.iter()
                    .zip(ro)
                    .map(|(w, o)| Some((*w)? * (*o)? * hours))
                    .collect()
            })
            .collect();
        Matrix {
            quantity: "aep_contribution_wh".into(),
            values,
            ..self.clone()
        }
    }

    /// A short file-name stem, `<quantity>_<grid>[_<strategy>]`.
    pub fn stem(&self) -> String {
        if self.strategy.is_empty() {
            format!("{}_{}", self.quantity, self.grid)
        } else {
            format!("{}_{}_{}", self.quantity, self.grid, self.strategy)
        }
    }
}

/// The annual energy of one strategy at the site.
#[derive(Debug, Clone, PartialEq)]
pub struct Aep {
    /// Strategy name.
    pub strategy: String,
    /// Σ P × occurrence × hours, Wh per year.
    pub aep_wh: f64,
    /// Σ occurrence over the grid (the part of the climate the grid covers).
    pub occurrence_covered: f64,
    /// Occurrence of sea states with no power value (failed cells), counted as zero.
    pub occurrence_missing: f64,
    /// Hours per year used.
    pub hours_per_year: f64,
}

/// Everything derived from the records.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrices {
    /// Power per grid and strategy, W.
    pub power: Vec<Matrix>,
    /// Capture width per grid and strategy, m.
    pub capture_width: Vec<Matrix>,
    /// The study's ratio (numerator / denominator power) per grid.
    pub ratio: Vec<Matrix>,
    /// The occurrence table of the site grid.
    pub occurrence: Option<Matrix>,
    /// AEP per strategy.
    pub aep: Vec<Aep>,
}

fn seed_mean(records: &[&CellRecord], f: impl Fn(&CellRecord) -> Option<f64>) -> Option<f64> {
    if records.is_empty() || records.iter().any(|r| r.status != Status::Ok) {
        return None;
    }
    let mut s = 0.0;
    for r in records {
        s += f(r)?;
    }
    Some(s / records.len() as f64)
}

impl Matrices {
    /// Builds the matrices of `study` from `records` (any order; missing cells are null).
    pub fn build(study: &Study, records: &[CellRecord]) -> Matrices {
        let obj = study.objective;
        let mut power = Vec::new();
        let mut capture_width = Vec::new();
        for (g, grid) in study.grids.iter().enumerate() {
            for (s, strat) in study.strategies.iter().enumerate() {
                let mut pv = vec![vec![None; grid.periods.len()]; grid.heights.len()];
                let mut cv = pv.clone();
                for (i, row) in pv.iter_mut().enumerate() {
                    for (j, v) in row.iter_mut().enumerate() {
                        let rs: Vec<&CellRecord> = records
                            .iter()
                            .filter(|r| {
                                r.key.grid == g
                                    && r.key.strategy == s
                                    && r.key.i_height == i
                                    && r.key.i_period == j
                            })
                            .collect();
                        *v = seed_mean(&rs, |r| r.metrics.and_then(|m| m.power(obj).ok()));
                        cv[i][j] = seed_mean(&rs, |r| r.capture_width_m(obj));
                    }
                }
                let mk = |quantity: &str, values| Matrix {
                    quantity: quantity.to_string(),
                    grid: grid.name.clone(),
                    kind: grid.kind,
                    strategy: strat.name.clone(),
                    heights: grid.heights.clone(),
                    periods: grid.periods.clone(),
                    values,
                };
                power.push(mk("power_w", pv));
                capture_width.push(mk("capture_width_m", cv));
            }
        }
        let ns = study.strategies.len();
        let mut ratio = Vec::new();
        if let Some((a, b)) = study.ratio {
            for g in 0..study.grids.len() {
                let (pa, pb) = (&power[g * ns + a], &power[g * ns + b]);
                let values = pa.quotient(pb);
                ratio.push(Matrix {
                    quantity: "ratio".into(),
                    strategy: format!(
                        "{}_over_{}",
                        study.strategies[a].name, study.strategies[b].name
                    ),
                    values,
                    ..pa.clone()
                });
            }
        }
        let mut occurrence = None;
        let mut aep = Vec::new();
        if let Some(site) = &study.site {
            let grid = &study.grids[site.grid];
            let table =
                occurrence_table(&site.model, &grid.heights, &grid.periods, study.te_over_tp);
            let covered: f64 = table.iter().flatten().sum();
            for (s, strat) in study.strategies.iter().enumerate() {
                let p = &power[site.grid * ns + s];
                let (mut e, mut missing) = (0.0, 0.0);
                for (i, row) in table.iter().enumerate() {
                    for (j, &occ) in row.iter().enumerate() {
                        match p.values[i][j] {
                            Some(w) => e += w * occ * site.hours_per_year,
                            None => missing += occ,
                        }
                    }
                }
                aep.push(Aep {
                    strategy: strat.name.clone(),
                    aep_wh: e,
                    occurrence_covered: covered,
                    occurrence_missing: missing,
                    hours_per_year: site.hours_per_year,
                });
            }
            occurrence = Some(Matrix {
                quantity: "occurrence".into(),
                grid: grid.name.clone(),
                kind: grid.kind,
                strategy: String::new(),
                heights: grid.heights.clone(),
                periods: grid.periods.clone(),
                values: table
                    .into_iter()
                    .map(|r| r.into_iter().map(Some).collect())
                    .collect(),
            });
        }
        Matrices {
            power,
            capture_width,
            ratio,
            occurrence,
            aep,
        }
    }
}
