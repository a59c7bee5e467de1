//! `wecstudy plot <results/study>`: heat maps of a sweep's power matrices.
//!
//! ```text
//! wecstudy plot results/north_sea            # writes results/north_sea/plots/*.png|svg|csv
//! wecstudy plot results/north_sea --power elec --out gallery
//! ```
//!
//! Reads only `cells.parquet` (one row per sea state, strategy and seed; columns `hs_m`,
//! `te_s`, `strategy`, `mean_power_mech_w`, `status`, and when present `grid`, `kind`,
//! `mean_power_elec_w`, `capture_width_m`, `occurrence` or `probability`) and computes the
//! matrices itself — see [`crate::figures::matrix`]. The occurrence of each sea state comes
//! from an `occurrence`/`probability` column of the cells, or else from the sweep's
//! `occurrence_<grid>.parquet` matrix (column `hs_m`, then one `te_s=<Te>` column per period),
//! or else from `occurrence.csv` / `occurrence.parquet` beside them (columns `hs_m`, `te_s`,
//! and `probability` or `occurrence`).

use std::fs::File;
use std::path::{Path, PathBuf};

use anyhow::Context;
use polars::prelude::*;

use crate::Error;
use crate::figures::matrix::{Cell, Occurrence, PowerKind, plot_cells};

/// Arguments of `wecstudy plot`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A sweep's output folder (holding `cells.parquet`), or a `cells.parquet` file.
    pub results: PathBuf,
    /// Folder for the plots (default: `<results>/plots`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Which mean power the matrices show.
    #[arg(long, value_enum, default_value = "mech")]
    pub power: PowerKind,
    /// Hours in a year for the energy contribution.
    #[arg(long, default_value_t = 8766.0)]
    pub hours_per_year: f64,
}

/// Runs `wecstudy plot`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let (dir, cells_path) = if args.results.is_dir() {
        (args.results.clone(), args.results.join("cells.parquet"))
    } else {
        (
            args.results
                .parent()
                .map(Path::to_path_buf)
                .unwrap_or_default(),
            args.results.clone(),
        )
    };
    if !(args.hours_per_year > 0.0 && args.hours_per_year.is_finite()) {
        return Err(Error::invalid(
            "--hours-per-year",
            format!("{} is not a positive number", args.hours_per_year),
        )
        .into());
    }
    let df = read_parquet(&cells_path)?;
    let cells = cells_from_frame(&df, &cells_path)?;
    let occurrence = match occurrence_from_frame(&df, &cells_path, args.hours_per_year)? {
        Some(o) => Some(o),
        None => occurrence_beside(&dir, args.hours_per_year)?,
    };
    let out = args.out.clone().unwrap_or_else(|| dir.join("plots"));
    let n_ok = cells.iter().filter(|c| c.ok).count();
    eprintln!(
        "{}: {} cells, {} with status ok",
        cells_path.display(),
        cells.len(),
        n_ok
    );
    let report = plot_cells(&cells, occurrence.as_ref(), args.power, &out)
        .with_context(|| format!("plotting {}", cells_path.display()))?;
    for line in &report.lines {
        println!("{line}");
    }
    println!("wrote {} files to {}", report.files.len(), out.display());
    Ok(())
}

/// Reads a Parquet file into a data frame.
pub fn read_parquet(path: &Path) -> crate::Result<DataFrame> {
    let f =
        File::open(path).map_err(|e| Error::file(path.display(), format!("cannot open: {e}")))?;
    ParquetReader::new(f)
        .finish()
        .map_err(|e| Error::file(path.display(), format!("not a readable Parquet file: {e}")))
}

fn column_names(df: &DataFrame) -> String {
    df.get_column_names()
        .iter()
        .map(|s| s.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

/// A numeric column as f64 (nulls as NaN); `None` if absent.
fn f64_column(df: &DataFrame, name: &str, file: &Path) -> crate::Result<Option<Vec<f64>>> {
    let Ok(col) = df.column(name) else {
        return Ok(None);
    };
    let cast = col.cast(&DataType::Float64).map_err(|e| {
        Error::file(
            file.display(),
            format!("column `{name}` is not numeric: {e}"),
        )
    })?;
    let ca = cast
        .f64()
        .map_err(|e| Error::file(file.display(), format!("column `{name}`: {e}")))?;
    Ok(Some(ca.iter().map(|v| v.unwrap_or(f64::NAN)).collect()))
}

/// A column as strings (nulls as empty); `None` if absent.
fn str_column(df: &DataFrame, name: &str, file: &Path) -> crate::Result<Option<Vec<String>>> {
    let Ok(col) = df.column(name) else {
        return Ok(None);
    };
    let cast = col
        .cast(&DataType::String)
        .map_err(|e| Error::file(file.display(), format!("column `{name}` is not text: {e}")))?;
    let ca = cast
        .str()
        .map_err(|e| Error::file(file.display(), format!("column `{name}`: {e}")))?;
    Ok(Some(
        ca.iter().map(|v| v.unwrap_or("").to_string()).collect(),
    ))
}

fn required<T>(v: Option<T>, name: &str, df: &DataFrame, file: &Path) -> crate::Result<T> {
    v.ok_or_else(|| {
        Error::file(
            file.display(),
            format!("no column `{name}` (columns: {})", column_names(df)),
        )
    })
}

/// The cells of a `cells.parquet` frame.
pub fn cells_from_frame(df: &DataFrame, file: &Path) -> crate::Result<Vec<Cell>> {
    let hs = required(f64_column(df, "hs_m", file)?, "hs_m", df, file)?;
    let te = required(f64_column(df, "te_s", file)?, "te_s", df, file)?;
    let strategy = required(str_column(df, "strategy", file)?, "strategy", df, file)?;
    let p_mech = required(
        f64_column(df, "mean_power_mech_w", file)?,
        "mean_power_mech_w",
        df,
        file,
    )?;
    let status = required(str_column(df, "status", file)?, "status", df, file)?;
    let n = df.height();
    let p_elec = f64_column(df, "mean_power_elec_w", file)?.unwrap_or_else(|| vec![f64::NAN; n]);
    let cw = f64_column(df, "capture_width_m", file)?.unwrap_or_else(|| vec![f64::NAN; n]);
    let grid = str_column(df, "grid", file)?;
    let kind = str_column(df, "kind", file)?;
    Ok((0..n)
        .map(|i| Cell {
            grid: grid.as_ref().map(|g| g[i].clone()).unwrap_or_default(),
            strategy: strategy[i].clone(),
            kind: kind
                .as_ref()
                .map(|k| k[i].clone())
                .filter(|k| !k.is_empty()),
            hs_m: hs[i],
            te_s: te[i],
            power_mech_w: p_mech[i],
            power_elec_w: p_elec[i],
            capture_width_m: cw[i],
            ok: status[i].eq_ignore_ascii_case("ok"),
        })
        .collect())
}

/// The occurrence from a frame holding `hs_m`, `te_s` and `probability` (or `occurrence`).
fn occurrence_from_frame(
    df: &DataFrame,
    file: &Path,
    hours_per_year: f64,
) -> crate::Result<Option<Occurrence>> {
    let p = match f64_column(df, "probability", file)? {
        Some(p) => p,
        None => match f64_column(df, "occurrence", file)? {
            Some(p) => p,
            None => return Ok(None),
        },
    };
    let hs = required(f64_column(df, "hs_m", file)?, "hs_m", df, file)?;
    let te = required(f64_column(df, "te_s", file)?, "te_s", df, file)?;
    let mut entries = Vec::new();
    for (i, ((h, t), p)) in hs.iter().zip(&te).zip(&p).enumerate() {
        if p.is_nan() {
            continue;
        }
        if !(0.0..=1.0).contains(p) {
            return Err(Error::file(
                file.display(),
                format!("row {}: probability {p} is outside [0, 1]", i + 1),
            ));
        }
        entries.push((*h, *t, *p));
    }
    Ok(Some(Occurrence {
        entries,
        hours_per_year,
        grid: None,
    }))
}

/// `occurrence.parquet` or `occurrence.csv` in `dir`, if there.
fn occurrence_beside(dir: &Path, hours_per_year: f64) -> crate::Result<Option<Occurrence>> {
    // the sweep's matrix: occurrence_<grid>.parquet
    let mut sweep_tables: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.extension().is_some_and(|e| e == "parquet")
                        && p.file_stem()
                            .and_then(|s| s.to_str())
                            .is_some_and(|s| s.starts_with("occurrence_"))
                })
                .collect()
        })
        .unwrap_or_default();
    sweep_tables.sort();
    if let Some(p) = sweep_tables.first() {
        return read_occurrence_matrix(p, hours_per_year).map(Some);
    }
    let pq = dir.join("occurrence.parquet");
    if pq.is_file() {
        let df = read_parquet(&pq)?;
        return occurrence_from_frame(&df, &pq, hours_per_year);
    }
    let csv = dir.join("occurrence.csv");
    if csv.is_file() {
        return read_occurrence_csv(&csv, hours_per_year).map(Some);
    }
    Ok(None)
}

/// Reads a sweep's `occurrence_<grid>.parquet`: a column `hs_m`, then one column per energy
/// period named `te_s=<Te>`, holding probabilities.
pub fn read_occurrence_matrix(path: &Path, hours_per_year: f64) -> crate::Result<Occurrence> {
    let df = read_parquet(path)?;
    let hs = required(f64_column(&df, "hs_m", path)?, "hs_m", &df, path)?;
    let grid = path
        .file_stem()
        .and_then(|s| s.to_str())
        .and_then(|s| s.strip_prefix("occurrence_"))
        .map(str::to_string);
    let mut entries = Vec::new();
    for name in df.get_column_names() {
        let Some(te) = name.as_str().strip_prefix("te_s=") else {
            continue;
        };
        let te: f64 = te.parse().map_err(|e| {
            Error::file(
                path.display(),
                format!("column `{name}`: period not a number: {e}"),
            )
        })?;
        let p = required(
            f64_column(&df, name.as_str(), path)?,
            name.as_str(),
            &df,
            path,
        )?;
        for (h, p) in hs.iter().zip(p) {
            if p.is_finite() {
                if !(0.0..=1.0).contains(&p) {
                    return Err(Error::file(
                        path.display(),
                        format!("column `{name}`: probability {p} at Hs {h} m is outside [0, 1]"),
                    ));
                }
                entries.push((*h, te, p));
            }
        }
    }
    Ok(Occurrence {
        entries,
        hours_per_year,
        grid,
    })
}

/// Reads an occurrence CSV: a header naming `hs_m`, `te_s` and `probability` (or
/// `occurrence`), then one sea state per line. Errors name the file and line.
pub fn read_occurrence_csv(path: &Path, hours_per_year: f64) -> crate::Result<Occurrence> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::file(path.display(), format!("cannot read: {e}")))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
    let Some((_, header)) = lines.next() else {
        return Err(Error::file(path.display(), "empty occurrence table"));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let find = |n: &str| names.iter().position(|h| *h == n);
    let (Some(ih), Some(it)) = (find("hs_m"), find("te_s")) else {
        return Err(Error::parse(
            path.display(),
            1,
            format!("the header needs `hs_m` and `te_s` (found `{header}`)"),
        ));
    };
    let Some(ip) = find("probability").or_else(|| find("occurrence")) else {
        return Err(Error::parse(
            path.display(),
            1,
            format!("the header needs `probability` or `occurrence` (found `{header}`)"),
        ));
    };
    let mut entries = Vec::new();
    for (k, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let get = |i: usize, what: &str| -> crate::Result<f64> {
            fields
                .get(i)
                .ok_or_else(|| Error::parse(path.display(), k + 1, format!("missing `{what}`")))?
                .parse::<f64>()
                .map_err(|e| Error::parse(path.display(), k + 1, format!("`{what}`: {e}")))
        };
        let (h, t, p) = (get(ih, "hs_m")?, get(it, "te_s")?, get(ip, "probability")?);
        if !(0.0..=1.0).contains(&p) {
            return Err(Error::parse(
                path.display(),
                k + 1,
                format!("probability {p} is outside [0, 1]"),
            ));
        }
        entries.push((h, t, p));
    }
    Ok(Occurrence {
        entries,
        hours_per_year,
        grid: None,
    })
}
