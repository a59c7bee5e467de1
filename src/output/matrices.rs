//! The matrix files of a sweep, one schema for all: `<quantity>_<grid>[_<strategy>].parquet`
//! with the row labels (`hs_m`, or `height_m` for a regular grid) then one column per period
//! (`te_s=<Te>`, or `period_s=<T>`); the power and share-of-the-bound matrices also as CSV;
//! `aep.parquet`.
//! Written by the sweep, read back by `plot`, `report` and `serve`.
//!
//! ```no_run
//! use wecstudy::output::{cells::read_cells, matrices::read_matrices};
//! let dir = std::path::Path::new("results/north_sea");
//! let (records, _) = read_cells(&dir.join("cells.parquet"))?;
//! for m in read_matrices(dir, &records)? { println!("{}", m.stem()); }
//! # Ok::<(), wecstudy::Error>(())
//! ```

use std::path::{Path, PathBuf};

use polars::prelude::*;

use super::parquet::{col, f64_column, read_parquet, str_column};
use crate::study::matrix::{Aep, Matrix};
use crate::study::schema::GridKind;
use crate::study::sweep::CellRecord;
use crate::{Error, Result};

/// Matrix values `[row][column]`, `None` where not available.
pub type MatrixValues = Vec<Vec<Option<f64>>>;

/// The quantities the sweep writes as matrix files (the power and share ones also as CSV;
/// `share_of_bound` only in a study with a bound, [`super::bound_share`]).
pub const WRITTEN: [&str; 5] = [
    "power_w",
    "capture_width_m",
    "share_of_bound",
    "ratio",
    "occurrence",
];

fn row_name(kind: GridKind) -> &'static str {
    match kind {
        GridKind::Regular => "height_m",
        GridKind::Irregular => "hs_m",
    }
}

fn period_label(kind: GridKind, t: f64) -> String {
    match kind {
        GridKind::Irregular => format!("te_s={t}"),
        GridKind::Regular => format!("period_s={t}"),
    }
}

/// A matrix as a frame: the row-label column (`hs_m` or `height_m`), then one column per period.
pub fn matrix_frame(m: &Matrix) -> Result<DataFrame> {
    let mut cols = vec![col(row_name(m.kind), m.heights.clone())];
    for (j, &t) in m.periods.iter().enumerate() {
        cols.push(col(
            &period_label(m.kind, t),
            m.values.iter().map(|r| r[j]).collect::<Vec<_>>(),
        ));
    }
    DataFrame::new_infer_height(cols)
        .map_err(|e| Error::numerical(format!("building matrix frame: {e}")))
}

/// A matrix as CSV, the same layout as its Parquet file (an empty field where null).
pub fn csv_matrix(m: &Matrix) -> String {
    let mut s = row_name(m.kind).to_string();
    for t in &m.periods {
        s.push_str(&format!(",{}", period_label(m.kind, *t)));
    }
    s.push('\n');
    for (i, h) in m.heights.iter().enumerate() {
        s.push_str(&h.to_string());
        for v in &m.values[i] {
            s.push(',');
            if let Some(v) = v {
                s.push_str(&v.to_string());
            }
        }
        s.push('\n');
    }
    s
}

/// Reads a matrix file as [`matrix_frame`] writes it, naming it `quantity`, `grid`, `strategy`.
pub fn read_matrix(path: &Path, quantity: &str, grid: &str, strategy: &str) -> Result<Matrix> {
    let (df, _) = read_parquet(path)?;
    let bad = |m: String| Error::file(path.display(), m);
    let names: Vec<String> = df
        .get_column_names()
        .iter()
        .map(|n| n.to_string())
        .collect();
    let Some(first) = names.first() else {
        return Err(bad("no columns".into()));
    };
    let kind = match first.as_str() {
        "hs_m" => GridKind::Irregular,
        "height_m" => GridKind::Regular,
        other => {
            return Err(bad(format!(
                "first column `{other}` is not hs_m or height_m"
            )));
        }
    };
    let heights: Vec<f64> = f64_column(&df, first, path)?
        .into_iter()
        .map(|v| v.unwrap_or(f64::NAN))
        .collect();
    let mut periods = Vec::new();
    let mut values = vec![Vec::new(); heights.len()];
    for label in &names[1..] {
        let t = label
            .split_once('=')
            .and_then(|(_, t)| t.parse::<f64>().ok())
            .ok_or_else(|| bad(format!("column `{label}` is not `te_s=<Te>`")))?;
        periods.push(t);
        for (row, v) in values.iter_mut().zip(f64_column(&df, label, path)?) {
            row.push(v);
        }
    }
    Ok(Matrix {
        quantity: quantity.into(),
        grid: grid.into(),
        kind,
        strategy: strategy.into(),
        heights,
        periods,
        values,
    })
}

fn files_with(dir: &Path, prefix: &str) -> Result<Vec<PathBuf>> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| Error::file(dir.display(), format!("cannot list: {e}")))?;
    let mut out: Vec<PathBuf> = entries
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.extension().is_some_and(|e| e == "parquet")
                && p.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with(prefix))
        })
        .collect();
    out.sort();
    Ok(out)
}

/// Every matrix file the sweep wrote in `dir` for the grids and strategies of `records`,
/// in the order of [`WRITTEN`] (power, capture width and share of the bound per grid and
/// strategy, the ratio and the occurrence per grid).
pub fn read_matrices(dir: &Path, records: &[CellRecord]) -> Result<Vec<Matrix>> {
    let mut pairs: Vec<(String, String)> = Vec::new();
    let mut grids: Vec<String> = Vec::new();
    for r in records {
        let p = (r.grid.clone(), r.strategy.clone());
        if !pairs.contains(&p) {
            pairs.push(p);
        }
        if !grids.contains(&r.grid) {
            grids.push(r.grid.clone());
        }
    }
    let mut matrices = Vec::new();
    for q in ["power_w", "capture_width_m", super::bound_share::QUANTITY] {
        for (g, s) in &pairs {
            let p = dir.join(format!("{q}_{g}_{s}.parquet"));
            if p.is_file() {
                matrices.push(read_matrix(&p, q, g, s)?);
            }
        }
    }
    for g in &grids {
        let prefix = format!("ratio_{g}_");
        for p in files_with(dir, &prefix)? {
            let stem = p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            let s = stem.trim_start_matches(&prefix).to_string();
            matrices.push(read_matrix(&p, "ratio", g, &s)?);
        }
    }
    for g in &grids {
        let p = dir.join(format!("occurrence_{g}.parquet"));
        if p.is_file() {
            matrices.push(read_matrix(&p, "occurrence", g, "")?);
        }
    }
    Ok(matrices)
}

/// The bound's strategy named in the share-of-the-bound files of `dir` (the first found for
/// the grids and strategies of `records`), `None` when the study had no bound.
pub fn read_bound(dir: &Path, records: &[CellRecord]) -> Result<Option<String>> {
    let mut seen: Vec<(&str, &str)> = Vec::new();
    for r in records {
        let pair = (r.grid.as_str(), r.strategy.as_str());
        if seen.contains(&pair) {
            continue;
        }
        seen.push(pair);
        let p = dir.join(format!(
            "{}_{}_{}.parquet",
            super::bound_share::QUANTITY,
            pair.0,
            pair.1
        ));
        if p.is_file() {
            let (_, kv) = read_parquet(&p)?;
            return Ok(
                super::parquet::metadata_value(&kv, super::bound_share::BOUND_KEY)
                    .map(str::to_string),
            );
        }
    }
    Ok(None)
}

/// The `aep.parquet` frame: one row per strategy.
pub fn aep_frame(aep: &[Aep]) -> Result<DataFrame> {
    let f = |g: fn(&Aep) -> f64| aep.iter().map(g).collect::<Vec<_>>();
    let cols = vec![
        col(
            "strategy",
            aep.iter().map(|a| a.strategy.as_str()).collect::<Vec<_>>(),
        ),
        col("aep_wh", f(|a| a.aep_wh)),
        col("occurrence_covered", f(|a| a.occurrence_covered)),
        col("occurrence_missing", f(|a| a.occurrence_missing)),
        col("hours_per_year", f(|a| a.hours_per_year)),
    ];
    DataFrame::new_infer_height(cols)
        .map_err(|e| Error::numerical(format!("building AEP frame: {e}")))
}

/// Reads `aep.parquet` as [`aep_frame`] writes it.
pub fn read_aep(path: &Path) -> Result<Vec<Aep>> {
    let (df, _) = read_parquet(path)?;
    let num = |name: &str| -> Result<Vec<f64>> {
        Ok(f64_column(&df, name, path)?
            .into_iter()
            .map(|v| v.unwrap_or(f64::NAN))
            .collect())
    };
    let strategy = str_column(&df, "strategy", path)?;
    let (e, cov, miss, hours) = (
        num("aep_wh")?,
        num("occurrence_covered")?,
        num("occurrence_missing")?,
        num("hours_per_year")?,
    );
    Ok((0..strategy.len())
        .map(|i| Aep {
            strategy: strategy[i].clone().unwrap_or_default(),
            aep_wh: e[i],
            occurrence_covered: cov[i],
            occurrence_missing: miss[i],
            hours_per_year: hours[i],
        })
        .collect())
}
