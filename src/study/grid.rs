//! Sea-state grids and the cells of a sweep (sea state × strategy × seed), with a total
//! order on cells so that results are written in the same order whatever the threads did.
//!
//! ```
//! use wecstudy::study::grid::expand_range;
//! assert_eq!(expand_range(0.5, 2.0, 0.5).unwrap(), vec![0.5, 1.0, 1.5, 2.0]);
//! assert!(expand_range(4.0, 13.0e30, 1.0).is_err()); // too many values, not an overflow
//! ```

use crate::study::schema::GridKind;
use crate::{Error, Result};

/// Expands `start, start + step, …` up to `stop` (included to 1e-9 relative), computing each
/// value as `start + i·step` so that no round-off accumulates.
pub fn expand_range(start: f64, stop: f64, step: f64) -> Result<Vec<f64>> {
    if !(start.is_finite() && stop.is_finite() && step.is_finite()) || step <= 0.0 || stop < start {
        return Err(Error::invalid(
            "range",
            format!("start {start}, stop {stop}, step {step}: need step > 0 and stop ≥ start"),
        ));
    }
    // Counted in f64 first: a huge span would saturate the cast.
    let steps = ((stop - start) / step * (1.0 + 1e-9) + 1e-9).floor();
    if steps >= 100_000.0 {
        return Err(Error::invalid(
            "range",
            format!("{} values is too many (at most 100 000)", steps + 1.0),
        ));
    }
    let n = steps as usize + 1;
    // Round to 12 significant digits so 0.1-type steps give the values people wrote.
    Ok((0..n).map(|i| round_sig(start + i as f64 * step)).collect())
}

fn round_sig(x: f64) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    let scale = 10f64.powi(11 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}

/// One sea-state grid, validated: heights (H or Hs) × periods (T or Te).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// The grid's name.
    pub name: String,
    /// Regular or irregular.
    pub kind: GridKind,
    /// H (regular) or Hs (irregular), m, strictly increasing.
    pub heights: Vec<f64>,
    /// T (regular) or Te (irregular), s, strictly increasing.
    pub periods: Vec<f64>,
}

/// A sea state of a grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SeaStateSpec {
    /// A regular wave of height H and period T.
    Regular {
        /// Height H (crest to trough), m.
        height: f64,
        /// Period T, s.
        period: f64,
    },
    /// An irregular sea state of the study's spectrum.
    Irregular {
        /// Significant wave height Hs = 4√m₀, m.
        hs: f64,
        /// Energy period Te = m₋₁/m₀, s.
        te: f64,
        /// Peak period Tp = Te / (Te/Tp of the spectrum), s.
        tp: f64,
    },
}

/// The steepest regular wave, H/λ: Michell's deep-water breaking limit, 0.142 ≈ 1/7.
pub const BREAKING_STEEPNESS_REGULAR: f64 = 0.142;

impl SeaStateSpec {
    /// The sea state's steepness against the limit of waves that can exist, both as H/λ with
    /// the deep-water wavelength λ = gT²/2π of T (regular) or Tp (irregular): Michell's
    /// breaking limit [`BREAKING_STEEPNESS_REGULAR`] for a regular wave; for an irregular sea
    /// the limiting significant steepness S_p = 2πHs/(gTp²) of DNV-RP-C205 (2010) sec. 3.5.5.4,
    /// 1/15 for Tp ≤ 8 s, 1/25 for Tp ≥ 15 s, linear between (its largest waves break well
    /// before Hs/λp reaches 1/7). `(steepness, limit)`.
    pub fn steepness(&self) -> (f64, f64) {
        let t = self.peak_period();
        let lambda = 9.81 * t * t / std::f64::consts::TAU;
        let limit = match self {
            SeaStateSpec::Regular { .. } => BREAKING_STEEPNESS_REGULAR,
            SeaStateSpec::Irregular { .. } => {
                let f = ((t - 8.0) / 7.0).clamp(0.0, 1.0);
                1.0 / 15.0 + f * (1.0 / 25.0 - 1.0 / 15.0)
            }
        };
        (self.height() / lambda, limit)
    }

    /// A note for a sea state steeper than waves can be ([`SeaStateSpec::steepness`]): the
    /// linear model answers there, but no such sea exists; `None` within the limit.
    pub fn breaking_note(&self) -> Option<String> {
        let (s, limit) = self.steepness();
        let what = match self {
            SeaStateSpec::Regular { .. } => "H/λ",
            SeaStateSpec::Irregular { .. } => "Hs/λp",
        };
        (s > limit).then(|| {
            format!(
                "BEYOND BREAKING: steepness {what} = {s:.3} above the limit {limit:.3} of \
                 waves that can exist (deep water): no such sea, the power is the linear \
                 model's extrapolation"
            )
        })
    }

    /// H or Hs, m.
    pub fn height(&self) -> f64 {
        match *self {
            SeaStateSpec::Regular { height, .. } => height,
            SeaStateSpec::Irregular { hs, .. } => hs,
        }
    }
    /// T or Te, s.
    pub fn period(&self) -> f64 {
        match *self {
            SeaStateSpec::Regular { period, .. } => period,
            SeaStateSpec::Irregular { te, .. } => te,
        }
    }
    /// Tp for irregular sea states, T for regular waves, s.
    pub fn peak_period(&self) -> f64 {
        match *self {
            SeaStateSpec::Regular { period, .. } => period,
            SeaStateSpec::Irregular { tp, .. } => tp,
        }
    }
}

/// The position of a cell in the study: sorts grids, then heights, periods, strategies, seeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct CellKey {
    /// Index of the grid in the study.
    pub grid: usize,
    /// Index of the height (row of the power matrix).
    pub i_height: usize,
    /// Index of the period (column of the power matrix).
    pub i_period: usize,
    /// Index of the strategy in the study.
    pub strategy: usize,
    /// Index of the seed in `[waves] seeds` (0 for regular waves).
    pub i_seed: usize,
}

/// For messages: `grid 1, height 3, period 2, strategy 1, seed 1` (1-based positions in the
/// study's lists), not the struct's Debug text.
impl std::fmt::Display for CellKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "grid {}, height {}, period {}, strategy {}, seed {}",
            self.grid + 1,
            self.i_height + 1,
            self.i_period + 1,
            self.strategy + 1,
            self.i_seed + 1
        )
    }
}

impl CellKey {
    /// The sea state and seed of the cell (grid, height, period, seed): what its wave record
    /// depends on, shared by the strategies.
    pub fn sea_state(&self) -> (usize, usize, usize, usize) {
        (self.grid, self.i_height, self.i_period, self.i_seed)
    }
}

/// One unit of work of a sweep: a sea state, a strategy and a seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// Where it sits in the study.
    pub key: CellKey,
    /// The sea state.
    pub sea: SeaStateSpec,
    /// Random-phase seed (`None` for regular waves).
    pub seed: Option<u64>,
}

/// All cells of the grids × `n_strategies` × seeds, sorted by [`CellKey`].
/// Regular grids get one cell per strategy (no seed); `te_over_tp` turns Te into Tp.
pub fn cells(grids: &[Grid], n_strategies: usize, seeds: &[u64], te_over_tp: f64) -> Vec<Cell> {
    let mut out = Vec::new();
    for (g, grid) in grids.iter().enumerate() {
        for (ih, &h) in grid.heights.iter().enumerate() {
            for (it, &t) in grid.periods.iter().enumerate() {
                for s in 0..n_strategies {
                    let key = |i_seed| CellKey {
                        grid: g,
                        i_height: ih,
                        i_period: it,
                        strategy: s,
                        i_seed,
                    };
                    match grid.kind {
                        GridKind::Regular => out.push(Cell {
                            key: key(0),
                            sea: SeaStateSpec::Regular {
                                height: h,
                                period: t,
                            },
                            seed: None,
                        }),
                        GridKind::Irregular => {
                            for (i, &seed) in seeds.iter().enumerate() {
                                out.push(Cell {
                                    key: key(i),
                                    sea: SeaStateSpec::Irregular {
                                        hs: h,
                                        te: t,
                                        tp: t / te_over_tp,
                                    },
                                    seed: Some(seed),
                                });
                            }
                        }
                    }
                }
            }
        }
    }
    out.sort_by_key(|c| c.key);
    out
}

/// A deterministic part `k` (1-based) of `n` of the cells: the sorted (sea state, seed) pairs
/// are dealt out in turn, every n-th starting at the k-th, so each shard gets a similar mix of
/// cheap and expensive sea states and keeps all strategies of a sea state together (they
/// share its wave record).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 1 ≤ k ≤ n.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

impl Shard {
    /// The whole study.
    pub const ALL: Shard = Shard { k: 1, n: 1 };

    /// Parses `K/N` as given to `--shard`.
    pub fn parse(s: &str) -> Result<Shard> {
        let bad = || {
            Error::invalid(
                "--shard",
                format!("`{s}`: expected K/N with 1 ≤ K ≤ N, e.g. 2/8"),
            )
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if k == 0 || n == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }

    /// Whether the `index`-th sea state (in sorted order) belongs to this shard.
    pub fn owns(&self, index: usize) -> bool {
        index % self.n == self.k - 1
    }

    /// The cells of this shard, in order: every N-th sea state from the K-th, each with all
    /// its strategies and seeds (they share its wave records and its tunings). `cells` are
    /// sorted by key, as [`cells`] returns them.
    pub fn select(&self, cells: Vec<Cell>) -> Vec<Cell> {
        let mut index = 0;
        let mut last = None;
        let mut out = Vec::new();
        for c in cells {
            let sea = (c.key.grid, c.key.i_height, c.key.i_period);
            if last.is_some_and(|l| l != sea) {
                index += 1;
            }
            last = Some(sea);
            if self.owns(index) {
                out.push(c);
            }
        }
        out
    }
}
