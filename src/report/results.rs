//! A sweep's output folder read back: the cells, the matrices the sweep wrote, the AEP and
//! the metadata, plus what is derived from them for display (AEP contribution per sea
//! state, tuned-parameter maps). Shared by `wecstudy report` and `wecstudy serve`.
//!
//! ```no_run
//! use wecstudy::report::StudyResults;
//! let r = StudyResults::load("results/north_sea".as_ref())?;
//! for m in &r.matrices { println!("{} {} {}", m.quantity, m.grid, m.strategy); }
//! # Ok::<(), wecstudy::Error>(())
//! ```

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

use crate::Result;
use crate::output::matrices::{read_aep, read_bound, read_matrices};
use crate::output::{Metadata, metadata_value, read_cells};
use crate::study::matrix::{Aep, Matrix};
use crate::study::sweep::{CellRecord, Status};

/// The quantities of [`StudyResults::matrices`], in display order, with their unit.
pub const QUANTITIES: [(&str, &str); 9] = [
    ("power_w", "W"),
    ("share_of_bound", ""),
    ("capture_width_m", "m"),
    ("ratio", ""),
    ("occurrence", ""),
    ("aep_contribution_wh", "Wh/yr"),
    ("tuned_damping_n_s_per_m", "N·s/m"),
    ("tuned_latch_threshold_m", "m"),
    ("tuned_latch_duration_s", "s"),
];

/// A study's results as read from its output folder.
#[derive(Debug, Clone)]
pub struct StudyResults {
    /// The folder.
    pub dir: PathBuf,
    /// The study's name (from the metadata, else the folder's name).
    pub name: String,
    /// `cells.parquet`: one record per sea state, strategy and seed.
    pub records: Vec<CellRecord>,
    /// The Parquet key-value metadata of `cells.parquet` (version, commit, SHA-256, …).
    pub meta: Metadata,
    /// Every matrix: the ones the sweep wrote (power, share of the bound, capture width,
    /// ratio, occurrence),
    /// then the derived ones (AEP contribution, tuned parameters), ordered as [`QUANTITIES`].
    pub matrices: Vec<Matrix>,
    /// `aep.parquet`, when the study has a site.
    pub aep: Vec<Aep>,
    /// The bound's strategy (`latch_optimal`) named by the share-of-the-bound files, when the
    /// study had one.
    pub bound: Option<String>,
    /// The study file's text, when the file named in the metadata still has the SHA-256
    /// the sweep recorded.
    pub study_text: Option<String>,
}

impl StudyResults {
    /// Reads the results in `dir` (which must hold `cells.parquet`).
    pub fn load(dir: &Path) -> Result<StudyResults> {
        let (records, meta) = read_cells(&dir.join("cells.parquet"))?;
        let name = metadata_value(&meta, "wecstudy.study_name")
            .map(str::to_string)
            .or_else(|| dir.file_name().map(|n| n.to_string_lossy().into_owned()))
            .unwrap_or_default();
        let mut matrices = read_matrices(dir, &records)?;
        let bound = read_bound(dir, &records)?;
        let mut pairs: Vec<(String, String)> = Vec::new();
        for r in &records {
            let p = (r.grid.clone(), r.strategy.clone());
            if !pairs.contains(&p) {
                pairs.push(p);
            }
        }
        let aep_path = dir.join("aep.parquet");
        let aep = if aep_path.is_file() {
            read_aep(&aep_path)?
        } else {
            Vec::new()
        };
        let hours = aep.first().map_or(8766.0, |a| a.hours_per_year);
        let contributions: Vec<Matrix> = matrices
            .iter()
            .filter(|m| m.quantity == "occurrence")
            .flat_map(|occ| {
                matrices
                    .iter()
                    .filter(|p| p.quantity == "power_w" && p.grid == occ.grid)
                    .map(|p| p.aep_contribution(occ, hours))
                    .collect::<Vec<_>>()
            })
            .collect();
        matrices.extend(contributions);
        for (g, s) in &pairs {
            let maps = tuned_maps(&records, g, s, &matrices);
            matrices.extend(maps);
        }
        matrices.sort_by_key(|m| QUANTITIES.iter().position(|(q, _)| *q == m.quantity));
        let study_text = metadata_value(&meta, "wecstudy.study_file").and_then(|f| {
            let text = std::fs::read_to_string(f).ok()?;
            let hash = hex(&Sha256::digest(text.as_bytes()));
            (Some(hash.as_str()) == metadata_value(&meta, "wecstudy.study_sha256")).then_some(text)
        });
        Ok(StudyResults {
            dir: dir.to_path_buf(),
            name,
            records,
            meta,
            matrices,
            aep,
            bound,
            study_text,
        })
    }

    /// The records of one sea state of one strategy (its seeds).
    pub fn cell_records(&self, grid: &str, strategy: &str, i: usize, j: usize) -> Vec<&CellRecord> {
        self.records
            .iter()
            .filter(|r| {
                r.grid == grid
                    && r.strategy == strategy
                    && r.key.i_height == i
                    && r.key.i_period == j
            })
            .collect()
    }

    /// Records that failed, or whose message flags something (energy balance, bound, …).
    pub fn flagged(&self) -> Vec<&CellRecord> {
        self.records
            .iter()
            .filter(|r| r.status == Status::Failed || !r.message.is_empty())
            .collect()
    }

    /// The summary's share-of-the-bound figures ([`crate::output::bound_share::share_summary`]
    /// on the power and occurrence matrices read back), empty without a bound.
    pub fn share_summary(&self) -> Vec<crate::output::bound_share::ShareSummary> {
        let Some(bound) = &self.bound else {
            return Vec::new();
        };
        let power: Vec<Matrix> = self
            .matrices
            .iter()
            .filter(|m| m.quantity == "power_w")
            .cloned()
            .collect();
        let occurrence = self.matrices.iter().find(|m| m.quantity == "occurrence");
        let hours = self.aep.first().map_or(0.0, |a| a.hours_per_year);
        crate::output::bound_share::share_summary(&power, occurrence, bound, hours)
    }

    /// The share of the bound of `strategy` in sea state (`i`, `j`) of `grid`, when written.
    pub fn share_of_bound(&self, grid: &str, strategy: &str, i: usize, j: usize) -> Option<f64> {
        self.matrices
            .iter()
            .find(|m| {
                m.quantity == crate::output::bound_share::QUANTITY
                    && m.grid == grid
                    && m.strategy == strategy
            })
            .and_then(|m| *m.values.get(i)?.get(j)?)
    }

    /// A metadata value, or `unknown`.
    pub fn meta(&self, key: &str) -> &str {
        metadata_value(&self.meta, key).unwrap_or("unknown")
    }
}

/// Whether `dir` holds a sweep's results (`cells.parquet`).
pub fn is_results_dir(dir: &Path) -> bool {
    dir.join("cells.parquet").is_file()
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// A record's value of one tuned parameter.
type Param = fn(&CellRecord) -> Option<f64>;
/// Whether a record's parameter was searched (given whether the strategy switches).
type Tuned = fn(&CellRecord, bool) -> bool;

/// The seed mean of each tuned parameter of strategy `s` on grid `g` (none when untuned).
fn tuned_maps(records: &[CellRecord], g: &str, s: &str, matrices: &[Matrix]) -> Vec<Matrix> {
    let rs: Vec<&CellRecord> = records
        .iter()
        .filter(|r| r.grid == g && r.strategy == s)
        .collect();
    if !rs.iter().any(|r| r.on_bound.is_some()) {
        return Vec::new();
    }
    let Some(shape) = matrices
        .iter()
        .find(|m| m.quantity == "power_w" && m.grid == g && m.strategy == s)
    else {
        return Vec::new();
    };
    // A switching strategy records the damping it used even when that was the PTO's fixed
    // value: a map is drawn only for a parameter that was searched. A one-parameter search
    // reports its bound as the control's; for linear damping that parameter is the damping.
    let switching = |r: &CellRecord| r.latch_threshold_m.is_some() || r.latch_duration_s.is_some();
    let params: [(&str, Param, Tuned); 3] = [
        (
            "tuned_damping_n_s_per_m",
            |r| r.damping_n_s_per_m,
            |r, sw| r.damping_on_bound.is_some() || (!sw && r.on_bound.is_some()),
        ),
        (
            "tuned_latch_threshold_m",
            |r| r.latch_threshold_m,
            |r, _| r.control_on_bound.is_some(),
        ),
        (
            "tuned_latch_duration_s",
            |r| r.latch_duration_s,
            |r, _| r.control_on_bound.is_some(),
        ),
    ];
    let mut out = Vec::new();
    for (quantity, f, tuned) in params {
        if !rs
            .iter()
            .any(|r| r.status == Status::Ok && f(r).is_some() && tuned(r, switching(r)))
        {
            continue;
        }
        let mut values = vec![vec![None; shape.periods.len()]; shape.heights.len()];
        for (i, row) in values.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                let xs: Vec<f64> = rs
                    .iter()
                    .filter(|r| {
                        r.key.i_height == i && r.key.i_period == j && r.status == Status::Ok
                    })
                    .filter_map(|r| f(r))
                    .collect();
                if !xs.is_empty() {
                    *v = Some(xs.iter().sum::<f64>() / xs.len() as f64);
                }
            }
        }
        out.push(Matrix {
            quantity: quantity.into(),
            values,
            ..shape.clone()
        });
    }
    out
}
