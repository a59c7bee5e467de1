//! Two studies of the same grid side by side — typically the same study with linear and with
//! nonlinear hydrostatics (`wecstudy compare results/north_sea results/north_sea_nonlinear`):
//! per strategy the ratio of the power matrices (B over A), the AEP of each and their ratio,
//! and how many sea states moved by more than [`MOVED`].
//!
//! ```no_run
//! use std::path::Path;
//! use wecstudy::report::{compare::compare, results::StudyResults};
//! # fn main() -> wecstudy::Result<()> {
//! let a = StudyResults::load(Path::new("results/north_sea"))?;
//! let b = StudyResults::load(Path::new("results/north_sea_nonlinear"))?;
//! let c = compare(&a, &b)?;
//! println!("{}", c.markdown());
//! # Ok(()) }
//! ```

use super::results::StudyResults;
use crate::study::matrix::Matrix;
use crate::{Error, Result};

/// A sea state "moved" when its mean power changed by more than this fraction.
pub const MOVED: f64 = 0.05;

/// One strategy of one grid in both studies.
#[derive(Debug, Clone, PartialEq)]
pub struct StrategyComparison {
    /// The grid's name.
    pub grid: String,
    /// The strategy's name.
    pub strategy: String,
    /// AEP in study A and B, Wh/yr (`None` without a site).
    pub aep_wh: (Option<f64>, Option<f64>),
    /// Sea states with a power in both.
    pub cells: usize,
    /// Of those, how many moved by more than [`MOVED`].
    pub moved: usize,
    /// The smallest and largest power ratio B/A.
    pub ratio_range: (f64, f64),
}

/// The comparison of two studies.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The studies' names (A, B).
    pub names: (String, String),
    /// Per grid and strategy present in both.
    pub strategies: Vec<StrategyComparison>,
    /// The power ratio matrices B/A (quantity `ratio`, strategy `<B>_over_<A>_<strategy>`).
    pub ratios: Vec<Matrix>,
}

/// Compares study `b` against study `a` (module docs). Errors when they share no power
/// matrix of the same grid and strategy, or a shared grid's sea states differ.
pub fn compare(a: &StudyResults, b: &StudyResults) -> Result<Comparison> {
    let mut strategies = Vec::new();
    let mut ratios = Vec::new();
    for pa in a.matrices.iter().filter(|m| m.quantity == "power_w") {
        let Some(pb) = b
            .matrices
            .iter()
            .find(|m| m.quantity == "power_w" && m.grid == pa.grid && m.strategy == pa.strategy)
        else {
            continue;
        };
        if pa.heights != pb.heights || pa.periods != pb.periods {
            return Err(Error::invalid(
                "compare",
                format!(
                    "grid `{}` has other sea states in {} than in {}",
                    pa.grid, b.name, a.name
                ),
            ));
        }
        let (mut cells, mut moved) = (0, 0);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let values: Vec<Vec<Option<f64>>> = pa
            .values
            .iter()
            .zip(&pb.values)
            .map(|(ra, rb)| {
                ra.iter()
                    .zip(rb)
                    .map(|(x, y)| {
                        let (x, y) = ((*x)?, (*y)?);
                        let r = (x > 0.0).then(|| y / x)?;
                        cells += 1;
                        if (r - 1.0).abs() > MOVED {
                            moved += 1;
                        }
                        lo = lo.min(r);
                        hi = hi.max(r);
                        Some(r)
                    })
                    .collect()
            })
            .collect();
        let aep = |s: &StudyResults| {
            s.aep
                .iter()
                .find(|x| x.strategy == pa.strategy)
                .map(|x| x.aep_wh)
        };
        strategies.push(StrategyComparison {
            grid: pa.grid.clone(),
            strategy: pa.strategy.clone(),
            aep_wh: (aep(a), aep(b)),
            cells,
            moved,
            ratio_range: (lo, hi),
        });
        ratios.push(Matrix {
            quantity: "ratio".into(),
            strategy: format!("{}_over_{}_{}", b.name, a.name, pa.strategy),
            values,
            ..pa.clone()
        });
    }
    if strategies.is_empty() {
        return Err(Error::invalid(
            "compare",
            format!(
                "{} and {} share no power matrix of the same grid and strategy",
                a.name, b.name
            ),
        ));
    }
    Ok(Comparison {
        names: (a.name.clone(), b.name.clone()),
        strategies,
        ratios,
    })
}

impl Comparison {
    /// The comparison as a Markdown table.
    pub fn markdown(&self) -> String {
        let (a, b) = (&self.names.0, &self.names.1);
        let mut s = format!(
            "# {b} against {a}\n\n| grid | strategy | AEP {a} (MWh/yr) | AEP {b} (MWh/yr) | AEP ratio | sea states | moved > {:.0} % | power ratio {b}/{a} |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n",
            100.0 * MOVED
        );
        let mwh = |x: Option<f64>| x.map_or("—".to_string(), |v| format!("{:.1}", v / 1e6));
        for c in &self.strategies {
            let ratio = match c.aep_wh {
                (Some(x), Some(y)) if x > 0.0 => format!("{:.3}", y / x),
                _ => "—".into(),
            };
            s.push_str(&format!(
                "| {} | {} | {} | {} | {ratio} | {} | {} | {:.3} … {:.3} |\n",
                c.grid,
                c.strategy,
                mwh(c.aep_wh.0),
                mwh(c.aep_wh.1),
                c.cells,
                c.moved,
                c.ratio_range.0,
                c.ratio_range.1
            ));
        }
        s
    }
}
