//! The share of the bound (issue 28): when a study has a `latch_optimal` strategy (the
//! non-causal bound of latching), each other strategy's mean power per sea state divided by
//! the bound's in the same sea state ([`share_matrices`], quantity [`QUANTITY`], written as
//! `share_of_bound_<grid>_<strategy>.parquet` and `.csv`), and the figures of the summary's
//! "Share of the bound" section ([`share_summary`]): each strategy's AEP over the sea states
//! where every strategy has a value, with its share of the bound's, and the share per
//! sea-state class ([`SeaClass`]).
//!
//! ```
//! use wecstudy::output::bound_share::{share_matrices, share_summary};
//! use wecstudy::study::{matrix::Matrix, schema::GridKind};
//! let p = |s: &str, v: [f64; 2]| Matrix { quantity: "power_w".into(), grid: "g".into(),
//!     kind: GridKind::Irregular, strategy: s.into(), heights: vec![1.0, 4.0],
//!     periods: vec![8.0], values: vec![vec![Some(v[0])], vec![Some(v[1])]] };
//! let power = [p("threshold", [3.0, 30.0]), p("bound", [4.0, 40.0])];
//! let share = share_matrices(&power, "bound");
//! assert_eq!(share[0].values[1][0], Some(0.75));          // 30 / 40
//! let s = &share_summary(&power, None, "bound", 8766.0)[0];
//! assert_eq!(s.strategies[0].share, 33.0 / 44.0);          // equal weights: no site
//! ```
//!
//! Every number is a ratio of the power matrices (seed means, the study's objective), so
//! the shares are exactly what the power matrices give; a sea state where either strategy
//! has no value has no share.

use crate::study::Study;
use crate::study::matrix::Matrix;
use crate::study::schema::GridKind;
use crate::study::schema::StrategyKind;

/// The matrix quantity of the share of the bound (a fraction, 1 = the bound's power).
pub const QUANTITY: &str = "share_of_bound";

/// The metadata key naming the bound's strategy in each share file.
pub const BOUND_KEY: &str = "wecstudy.bound_strategy";

/// The bound's stated accuracy, relative: refining its planning grid or horizon moves it by
/// less than 0.2 %, and in regular waves it is within 0.2 % of the best fixed-duration latch
/// (docs/predictive-latching.md). A strategy whose share exceeds 1 + this in a sea state has
/// beaten the bound there: the summary counts such sea states (0 in a correct study).
pub const BOUND_TOLERANCE: f64 = 2e-3;

/// Small seas: Hs (H on a regular grid) at most this, m (the IEC bins 0.5–1.5 m).
pub const SMALL_MAX_HS_M: f64 = 1.5;

/// Large seas: Hs (H on a regular grid) at least this, m (the IEC bins from 3.5 m). The
/// design seas are between: above [`SMALL_MAX_HS_M`] and below this (the bins 2–3 m).
pub const LARGE_MIN_HS_M: f64 = 3.5;

/// A sea-state class by its height (Hs, or H on a regular grid).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeaClass {
    /// Hs ≤ [`SMALL_MAX_HS_M`].
    Small,
    /// [`SMALL_MAX_HS_M`] < Hs < [`LARGE_MIN_HS_M`].
    Design,
    /// Hs ≥ [`LARGE_MIN_HS_M`].
    Large,
}

impl SeaClass {
    /// The classes in table order.
    pub const ALL: [SeaClass; 3] = [SeaClass::Small, SeaClass::Design, SeaClass::Large];

    /// The class of a sea state of height `h`, m.
    pub fn of(h: f64) -> SeaClass {
        if h <= SMALL_MAX_HS_M {
            SeaClass::Small
        } else if h < LARGE_MIN_HS_M {
            SeaClass::Design
        } else {
            SeaClass::Large
        }
    }

    /// Its heading: `small (Hs ≤ 1.5 m)` (H on a regular grid).
    pub fn label(self, kind: GridKind) -> String {
        let h = match kind {
            GridKind::Irregular => "Hs",
            GridKind::Regular => "H",
        };
        match self {
            SeaClass::Small => format!("small ({h} ≤ {SMALL_MAX_HS_M} m)"),
            SeaClass::Design => format!("design ({SMALL_MAX_HS_M} < {h} < {LARGE_MIN_HS_M} m)"),
            SeaClass::Large => format!("large ({h} ≥ {LARGE_MIN_HS_M} m)"),
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// The study's bound: the first `latch_optimal` strategy in the study file's order (a later
/// one, e.g. the bound on a finer grid, gets its share of the first like any strategy).
pub fn bound_strategy(study: &Study) -> Option<&str> {
    study
        .strategies
        .iter()
        .find(|s| s.kind == StrategyKind::LatchOptimal)
        .map(|s| s.name.as_str())
}

/// Per grid with a power matrix of `bound`, every other strategy's power matrix on that grid
/// divided by the bound's, cell by cell (quantity [`QUANTITY`], the strategy's name): empty
/// where either is, or where the bound's power is not positive.
pub fn share_matrices(power: &[Matrix], bound: &str) -> Vec<Matrix> {
    let mut out = Vec::new();
    for b in power.iter().filter(|m| m.strategy == bound) {
        for p in power
            .iter()
            .filter(|m| m.grid == b.grid && m.strategy != bound)
        {
            let values = p.quotient(b);
            out.push(Matrix {
                quantity: QUANTITY.into(),
                values,
                ..p.clone()
            });
        }
    }
    out
}

/// One strategy's figures in a [`ShareSummary`].
#[derive(Debug, Clone, PartialEq)]
pub struct StrategyShare {
    /// The strategy.
    pub strategy: String,
    /// Its AEP over the common sea states, Wh/yr (`None` on a grid without occurrence).
    pub aep_wh: Option<f64>,
    /// Σ P·w over the common sea states divided by the bound's (w: occurrence, or 1 each).
    pub share: f64,
    /// The same per class ([`SeaClass::ALL`]), `None` where the class has no common sea state.
    pub classes: [Option<f64>; 3],
    /// Sea states where its share exceeds 1 + [`BOUND_TOLERANCE`].
    pub above_bound: usize,
}

/// The "Share of the bound" figures of one grid.
#[derive(Debug, Clone, PartialEq)]
pub struct ShareSummary {
    /// The grid.
    pub grid: String,
    /// Its kind (the classes go by Hs, or H on a regular grid).
    pub kind: GridKind,
    /// The bound's strategy.
    pub bound: String,
    /// Whether the sums are weighted by the site's occurrence (else each sea state counts 1).
    pub weighted: bool,
    /// Sea states where every strategy has a value.
    pub common: usize,
    /// Sea states of the grid.
    pub total: usize,
    /// Common sea states per class ([`SeaClass::ALL`]).
    pub class_counts: [usize; 3],
    /// Every strategy of the grid, the bound included (share 1), in the power matrices' order.
    pub strategies: Vec<StrategyShare>,
}

/// The summary's share figures, one per grid with a power matrix of `bound`: over the sea
/// states where every strategy of the grid has a value, Σ P·w of each strategy divided by the
/// bound's, with w the occurrence × `hours` on the grid of `occurrence` (then also each AEP)
/// and 1 elsewhere; the same per [`SeaClass`] of those sea states.
pub fn share_summary(
    power: &[Matrix],
    occurrence: Option<&Matrix>,
    bound: &str,
    hours: f64,
) -> Vec<ShareSummary> {
    let mut out = Vec::new();
    for b in power
        .iter()
        .filter(|m| m.quantity == "power_w" && m.strategy == bound)
    {
        let on_grid: Vec<&Matrix> = power
            .iter()
            .filter(|m| m.quantity == "power_w" && m.grid == b.grid)
            .collect();
        let occ = occurrence
            .filter(|o| o.grid == b.grid && o.heights == b.heights && o.periods == b.periods);
        let weight = |i: usize, j: usize| match occ {
            Some(o) => o.values[i][j].map(|v| v * hours),
            None => Some(1.0),
        };
        // The common sea states, with their weight.
        let mut cells: Vec<(usize, usize, f64)> = Vec::new();
        for i in 0..b.heights.len() {
            for j in 0..b.periods.len() {
                if let Some(w) = weight(i, j)
                    && on_grid.iter().all(|m| m.values[i][j].is_some())
                {
                    cells.push((i, j, w));
                }
            }
        }
        let class = |i: usize| SeaClass::of(b.heights[i]).index();
        let sums = |m: &Matrix| {
            let mut total = 0.0;
            let mut per = [0.0; 3];
            for &(i, j, w) in &cells {
                let e = m.values[i][j].unwrap_or(0.0) * w;
                total += e;
                per[class(i)] += e;
            }
            (total, per)
        };
        let mut class_counts = [0; 3];
        for &(i, _, _) in &cells {
            class_counts[class(i)] += 1;
        }
        let (bound_total, bound_per) = sums(b);
        let strategies = on_grid
            .iter()
            .map(|m| {
                let (total, per) = sums(m);
                let mut classes = [None; 3];
                for (k, c) in classes.iter_mut().enumerate() {
                    if class_counts[k] > 0 {
                        *c = Some(per[k] / bound_per[k]);
                    }
                }
                let above_bound = share_matrices(&[(*m).clone(), b.clone()], bound)
                    .iter()
                    .flat_map(|s| s.values.iter().flatten().flatten())
                    .filter(|v| **v > 1.0 + BOUND_TOLERANCE)
                    .count();
                StrategyShare {
                    strategy: m.strategy.clone(),
                    aep_wh: occ.map(|_| total),
                    share: total / bound_total,
                    classes,
                    above_bound,
                }
            })
            .collect();
        out.push(ShareSummary {
            grid: b.grid.clone(),
            kind: b.kind,
            bound: bound.to_string(),
            weighted: occ.is_some(),
            common: cells.len(),
            total: b.heights.len() * b.periods.len(),
            class_counts,
            strategies,
        });
    }
    out
}

/// The summary's "Share of the bound" section (Markdown; empty without a bound).
pub fn share_markdown(summaries: &[ShareSummary]) -> String {
    let mut s = String::new();
    for x in summaries {
        s.push_str(&format!(
            "## Share of the bound `{}` — grid `{}`\n\n",
            x.bound, x.grid
        ));
        s.push_str(&format!(
            "Over the {} of {} sea states where every strategy has a value (the common sea states; {}). \
             Per sea state: `share_of_bound_{}_<strategy>.parquet`.\n\n",
            x.common,
            x.total,
            if x.weighted {
                "weighted by the site's occurrence"
            } else {
                "no site: each sea state weighs the same"
            },
            x.grid
        ));
        if x.weighted {
            s.push_str("strategy | AEP, common sea states (MWh/yr) | share of the bound's AEP | sea states above the bound (> 1 + 0.2 %)\n---|---:|---:|---:\n");
        } else {
            s.push_str("strategy | share of the bound (Σ P) | sea states above the bound (> 1 + 0.2 %)\n---|---:|---:\n");
        }
        for st in &x.strategies {
            let aep = st
                .aep_wh
                .map(|e| format!(" {:.1} |", e / 1e6))
                .unwrap_or_default();
            s.push_str(&format!(
                "{} |{aep} {:.1} % | {}\n",
                st.strategy,
                100.0 * st.share,
                st.above_bound
            ));
        }
        s.push_str("\nBy class (common sea states");
        s.push_str(if x.weighted {
            ", occurrence-weighted share of the bound):\n\nstrategy"
        } else {
            ", share of the bound's Σ P):\n\nstrategy"
        });
        for (k, c) in SeaClass::ALL.iter().enumerate() {
            s.push_str(&format!(" | {} [{}]", c.label(x.kind), x.class_counts[k]));
        }
        s.push_str("\n---");
        s.push_str(&"|---:".repeat(3));
        s.push('\n');
        for st in &x.strategies {
            s.push_str(&st.strategy);
            for c in st.classes {
                match c {
                    Some(v) => s.push_str(&format!(" | {:.1} %", 100.0 * v)),
                    None => s.push_str(" | —"),
                }
            }
            s.push('\n');
        }
        s.push('\n');
    }
    s
}
