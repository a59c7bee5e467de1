//! Output of a sweep: `cells.parquet`, the matrices and AEP as Parquet (polars), a CSV per
//! power matrix and a Markdown summary. Every file is written to a temporary name beside
//! the target and renamed, so a reader never sees a half-written file; and a study's files
//! are written as a set into a staging folder swapped in whole ([`mod@unit`]).
//!
//! ```no_run
//! use wecstudy::output;
//! # fn demo(study: &wecstudy::study::Study, recs: &[wecstudy::study::CellRecord]) -> wecstudy::Result<()> {
//! let meta = output::study_metadata(study, "2026-12-14T05:00:00Z", None);
//! let written = output::write_study(study, recs, &meta)?;        // results/<name>/…
//! let (back, kv) = output::read_cells(&study.output_dir.join("cells.parquet"))?;
//! assert_eq!(back.len(), recs.len());
//! # Ok(()) }
//! ```
//!
//! Parquet key-value metadata (polars' `ParquetWriter::with_key_value_metadata`): tool
//! version, git commit when known, the study file's SHA-256, tolerances, seeds, spectrum,
//! duration, objective and start time. `metadata_value` reads a key back.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use polars::prelude::*;

pub mod unit;

use crate::study::Study;
use crate::study::grid::CellKey;
use crate::study::matrix::{Matrices, Matrix};
use crate::study::schema::GridKind;
use crate::study::sweep::{CellMetrics, CellRecord, Status};
use crate::{Error, Result};

/// Parquet key-value metadata as (key, value) pairs.
pub type Metadata = Vec<(String, String)>;

/// Matrix values `[row][column]`, `None` where not available.
pub type MatrixValues = Vec<Vec<Option<f64>>>;

fn tmp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// Writes `bytes` to `path` through a temporary file and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = tmp_path(path);
    let res = File::create(&tmp).and_then(|mut f| f.write_all(bytes).and_then(|_| f.sync_all()));
    if let Err(e) = res {
        let _ = std::fs::remove_file(&tmp);
        return Err(Error::file(path.display(), format!("cannot write: {e}")));
    }
    std::fs::rename(&tmp, path)
        .map_err(|e| Error::file(path.display(), format!("cannot rename into place: {e}")))
}

fn pl(path: &Path, e: PolarsError) -> Error {
    Error::file(path.display(), format!("parquet: {e}"))
}

/// Writes `df` as Parquet with key-value metadata `meta`, atomically.
pub fn write_parquet(path: &Path, df: &mut DataFrame, meta: &[(String, String)]) -> Result<()> {
    let tmp = tmp_path(path);
    let res = (|| -> Result<()> {
        let f = File::create(&tmp)
            .map_err(|e| Error::file(tmp.display(), format!("cannot create: {e}")))?;
        ParquetWriter::new(f)
            .with_key_value_metadata(Some(KeyValueMetadata::from_static(meta.to_vec())))
            .finish(df)
            .map_err(|e| pl(path, e))?;
        Ok(())
    })();
    if let Err(e) = res {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, path)
        .map_err(|e| Error::file(path.display(), format!("cannot rename into place: {e}")))
}

/// Writes a run's time series to `path` as Parquet (one column per series), atomically.
pub fn write_series(series: &crate::simulation::Series, path: &Path) -> Result<()> {
    let cols: Vec<Column> = series
        .columns
        .iter()
        .map(|(n, v)| Column::new(n.as_str().into(), v.as_slice()))
        .collect();
    let mut df = DataFrame::new(series.len(), cols)
        .map_err(|e| Error::numerical(format!("building the series frame: {e}")))?;
    write_parquet(path, &mut df, &[])
}

/// Reads a Parquet file into a DataFrame, with its key-value metadata.
pub fn read_parquet(path: &Path) -> Result<(DataFrame, Vec<(String, String)>)> {
    let f =
        File::open(path).map_err(|e| Error::file(path.display(), format!("cannot open: {e}")))?;
    let mut reader = ParquetReader::new(f);
    let kv = reader
        .get_metadata()
        .map_err(|e| pl(path, e))?
        .key_value_metadata()
        .clone()
        .unwrap_or_default()
        .into_iter()
        .filter_map(|kv| kv.value.map(|v| (kv.key, v)))
        .collect();
    let df = reader.finish().map_err(|e| pl(path, e))?;
    Ok((df, kv))
}

/// The value of `key` in key-value metadata.
pub fn metadata_value<'a>(meta: &'a [(String, String)], key: &str) -> Option<&'a str> {
    meta.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
}

/// UTC time `secs` after the Unix epoch as `YYYY-MM-DDThh:mm:ssZ`.
pub fn iso_utc(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    // Civil from days (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

/// The run's metadata: written into every Parquet file of the study.
pub fn study_metadata(
    study: &Study,
    started: &str,
    git_commit: Option<&str>,
) -> Vec<(String, String)> {
    let seeds: Vec<String> = study.seeds.iter().map(|s| s.to_string()).collect();
    vec![
        ("wecstudy.version".into(), env!("CARGO_PKG_VERSION").into()),
        (
            "wecstudy.git_commit".into(),
            git_commit.unwrap_or("unknown").into(),
        ),
        ("wecstudy.study_name".into(), study.name.clone()),
        ("wecstudy.study_file".into(), study.file.clone()),
        ("wecstudy.study_sha256".into(), study.hash.clone()),
        (
            "wecstudy.inputs".into(),
            crate::study::provenance::Input::format_list(&study.inputs),
        ),
        ("wecstudy.started_utc".into(), started.into()),
        ("wecstudy.objective".into(), study.objective.name().into()),
        ("wecstudy.rtol".into(), study.simulation.rtol.to_string()),
        ("wecstudy.atol".into(), study.simulation.atol.to_string()),
        ("wecstudy.seeds".into(), seeds.join(",")),
        ("wecstudy.spectrum".into(), study.spectrum.describe()),
        ("wecstudy.te_over_tp".into(), study.te_over_tp.to_string()),
        (
            "wecstudy.duration_s".into(),
            study.simulation.duration_s.to_string(),
        ),
        (
            "wecstudy.ramp_s".into(),
            study.simulation.ramp_s.to_string(),
        ),
        (
            "wecstudy.transient_s".into(),
            study.simulation.transient_s.to_string(),
        ),
        (
            "wecstudy.wave_components".into(),
            study
                .simulation
                .wave_components
                .map_or("auto (record does not repeat)".to_string(), |n| {
                    n.to_string()
                }),
        ),
    ]
}

fn col<T, P>(name: &str, v: T) -> Column
where
    Series: NamedFrom<T, P>,
    P: ?Sized,
{
    Column::new(name.into(), v)
}

/// The `cells.parquet` frame: one row per record, in the records' order.
pub fn cells_frame(records: &[CellRecord], study: &Study) -> Result<DataFrame> {
    let obj = study.objective;
    let m = |f: fn(&CellMetrics) -> f64| -> Vec<Option<f64>> {
        records.iter().map(|r| r.metrics.as_ref().map(f)).collect()
    };
    let cw: Vec<Option<f64>> = records.iter().map(|r| r.capture_width_m(obj)).collect();
    let cwr: Vec<Option<f64>> = cw
        .iter()
        .map(|c| c.map(|c| c / study.characteristic_width_m))
        .collect();
    let u = |f: fn(&CellKey) -> usize| -> Vec<u32> {
        records.iter().map(|r| f(&r.key) as u32).collect()
    };
    let cols = vec![
        col(
            "grid",
            records.iter().map(|r| r.grid.as_str()).collect::<Vec<_>>(),
        ),
        col(
            "wave_kind",
            records
                .iter()
                .map(|r| {
                    if r.wave_kind == GridKind::Regular {
                        "regular"
                    } else {
                        "irregular"
                    }
                })
                .collect::<Vec<_>>(),
        ),
        col("hs_m", records.iter().map(|r| r.hs_m).collect::<Vec<_>>()),
        col("te_s", records.iter().map(|r| r.te_s).collect::<Vec<_>>()),
        col("tp_s", records.iter().map(|r| r.tp_s).collect::<Vec<_>>()),
        col(
            "strategy",
            records
                .iter()
                .map(|r| r.strategy.as_str())
                .collect::<Vec<_>>(),
        ),
        col("seed", records.iter().map(|r| r.seed).collect::<Vec<_>>()),
        col(
            "duration_s",
            records.iter().map(|r| r.duration_s).collect::<Vec<_>>(),
        ),
        col(
            "damping_n_s_per_m",
            records
                .iter()
                .map(|r| r.damping_n_s_per_m)
                .collect::<Vec<_>>(),
        ),
        col(
            "latch_threshold_m",
            records
                .iter()
                .map(|r| r.latch_threshold_m)
                .collect::<Vec<_>>(),
        ),
        col(
            "latch_duration_s",
            records
                .iter()
                .map(|r| r.latch_duration_s)
                .collect::<Vec<_>>(),
        ),
        col("mean_power_mech_w", m(|m| m.mean_power_mech_w)),
        col(
            "mean_power_elec_w",
            records
                .iter()
                .map(|r| r.metrics.and_then(|m| m.mean_power_elec_w))
                .collect::<Vec<_>>(),
        ),
        col(
            "wave_power_flux_w_per_m",
            records
                .iter()
                .map(|r| r.wave_power_flux_w_per_m)
                .collect::<Vec<_>>(),
        ),
        col("capture_width_m", cw),
        col("capture_width_ratio", cwr),
        col("max_stroke_m", m(|m| m.max_stroke_m)),
        col(
            "max_wire_tension_n",
            records
                .iter()
                .map(|r| r.metrics.and_then(|m| m.max_wire_tension_n))
                .collect::<Vec<_>>(),
        ),
        col("latched_fraction", m(|m| m.latched_fraction)),
        col(
            "slack_fraction",
            records
                .iter()
                .map(|r| r.metrics.and_then(|m| m.slack_fraction))
                .collect::<Vec<_>>(),
        ),
        col(
            "outside_validity_fraction",
            m(|m| m.outside_validity_fraction),
        ),
        col(
            "threshold_used_m",
            records
                .iter()
                .map(|r| r.metrics.and_then(|m| m.threshold_used_m))
                .collect::<Vec<_>>(),
        ),
        col("energy_residual", m(|m| m.energy_residual)),
        col(
            "radiation_limit_w",
            records
                .iter()
                .map(|r| r.metrics.and_then(|m| m.radiation_limit_w))
                .collect::<Vec<_>>(),
        ),
        col(
            "stroke_limit_w",
            records
                .iter()
                .map(|r| r.metrics.and_then(|m| m.stroke_limit_w))
                .collect::<Vec<_>>(),
        ),
        col(
            "evaluations",
            records
                .iter()
                .map(|r| r.evaluations as u32)
                .collect::<Vec<_>>(),
        ),
        col(
            "on_bound",
            records.iter().map(|r| r.on_bound).collect::<Vec<_>>(),
        ),
        col(
            "damping_on_bound",
            records
                .iter()
                .map(|r| r.damping_on_bound)
                .collect::<Vec<_>>(),
        ),
        col(
            "control_on_bound",
            records
                .iter()
                .map(|r| r.control_on_bound)
                .collect::<Vec<_>>(),
        ),
        col(
            "status",
            records.iter().map(|r| r.status.name()).collect::<Vec<_>>(),
        ),
        col(
            "message",
            records
                .iter()
                .map(|r| r.message.as_str())
                .collect::<Vec<_>>(),
        ),
        col("grid_index", u(|k| k.grid)),
        col("height_index", u(|k| k.i_height)),
        col("period_index", u(|k| k.i_period)),
        col("strategy_index", u(|k| k.strategy)),
        col("seed_index", u(|k| k.i_seed)),
    ];
    DataFrame::new_infer_height(cols)
        .map_err(|e| Error::numerical(format!("building cells frame: {e}")))
}

fn f64s(df: &DataFrame, name: &str, path: &Path) -> Result<Vec<Option<f64>>> {
    let c = df.column(name).map_err(|e| pl(path, e))?;
    Ok(c.f64().map_err(|e| pl(path, e))?.iter().collect())
}
fn u32s(df: &DataFrame, name: &str, path: &Path) -> Result<Vec<Option<u32>>> {
    let c = df.column(name).map_err(|e| pl(path, e))?;
    Ok(c.u32().map_err(|e| pl(path, e))?.iter().collect())
}
fn strs(df: &DataFrame, name: &str, path: &Path) -> Result<Vec<Option<String>>> {
    let c = df.column(name).map_err(|e| pl(path, e))?;
    Ok(c.str()
        .map_err(|e| pl(path, e))?
        .iter()
        .map(|s| s.map(str::to_string))
        .collect())
}

/// Reads `cells.parquet` back into records (for `merge`), with the file's metadata.
pub fn read_cells(path: &Path) -> Result<(Vec<CellRecord>, Metadata)> {
    let (df, kv) = read_parquet(path)?;
    let bad = |row: usize, what: &str| {
        Error::file(
            path.display(),
            format!("row {row}: {what} missing or invalid"),
        )
    };
    let (grid, kind, strategy, status, message) = (
        strs(&df, "grid", path)?,
        strs(&df, "wave_kind", path)?,
        strs(&df, "strategy", path)?,
        strs(&df, "status", path)?,
        strs(&df, "message", path)?,
    );
    let names = [
        "hs_m",
        "te_s",
        "tp_s",
        "duration_s",
        "damping_n_s_per_m",
        "latch_threshold_m",
        "latch_duration_s",
        "mean_power_mech_w",
        "mean_power_elec_w",
        "wave_power_flux_w_per_m",
        "max_stroke_m",
        "max_wire_tension_n",
        "latched_fraction",
        "slack_fraction",
        "outside_validity_fraction",
        "threshold_used_m",
        "energy_residual",
        "radiation_limit_w",
        "stroke_limit_w",
    ];
    let mut fl = Vec::new();
    for n in names {
        fl.push(f64s(&df, n, path)?);
    }
    let keys = [
        "grid_index",
        "height_index",
        "period_index",
        "strategy_index",
        "seed_index",
        "evaluations",
    ];
    let mut ix = Vec::new();
    for n in keys {
        ix.push(u32s(&df, n, path)?);
    }
    let seed: Vec<Option<u64>> = df
        .column("seed")
        .map_err(|e| pl(path, e))?
        .u64()
        .map_err(|e| pl(path, e))?
        .iter()
        .collect();
    let bools = |name: &str| -> Result<Vec<Option<bool>>> {
        Ok(df
            .column(name)
            .map_err(|e| pl(path, e))?
            .bool()
            .map_err(|e| pl(path, e))?
            .iter()
            .collect())
    };
    let on_bound = bools("on_bound")?;
    let damping_on_bound = bools("damping_on_bound")?;
    let control_on_bound = bools("control_on_bound")?;
    let mut out = Vec::with_capacity(df.height());
    for i in 0..df.height() {
        let k = |j: usize| ix[j][i].map(|v| v as usize).ok_or_else(|| bad(i, keys[j]));
        let x = |j: usize| fl[j][i].ok_or_else(|| bad(i, names[j]));
        let st = status[i]
            .as_deref()
            .and_then(Status::parse)
            .ok_or_else(|| bad(i, "status"))?;
        let metrics = match fl[7][i] {
            Some(mech) => Some(CellMetrics {
                mean_power_mech_w: mech,
                mean_power_elec_w: fl[8][i],
                max_stroke_m: x(10)?,
                max_wire_tension_n: fl[11][i],
                latched_fraction: x(12)?,
                slack_fraction: fl[13][i],
                outside_validity_fraction: x(14)?,
                threshold_used_m: fl[15][i],
                energy_residual: x(16)?,
                radiation_limit_w: fl[17][i],
                stroke_limit_w: fl[18][i],
            }),
            None => None,
        };
        out.push(CellRecord {
            key: CellKey {
                grid: k(0)?,
                i_height: k(1)?,
                i_period: k(2)?,
                strategy: k(3)?,
                i_seed: k(4)?,
            },
            grid: grid[i].clone().ok_or_else(|| bad(i, "grid"))?,
            wave_kind: match kind[i].as_deref() {
                Some("regular") => GridKind::Regular,
                Some("irregular") => GridKind::Irregular,
                _ => return Err(bad(i, "wave_kind")),
            },
            hs_m: x(0)?,
            te_s: x(1)?,
            tp_s: x(2)?,
            strategy: strategy[i].clone().ok_or_else(|| bad(i, "strategy"))?,
            seed: seed[i],
            duration_s: x(3)?,
            damping_n_s_per_m: fl[4][i],
            latch_threshold_m: fl[5][i],
            latch_duration_s: fl[6][i],
            metrics,
            wave_power_flux_w_per_m: x(9)?,
            evaluations: k(5)?,
            on_bound: on_bound[i],
            damping_on_bound: damping_on_bound[i],
            control_on_bound: control_on_bound[i],
            status: st,
            message: message[i].clone().unwrap_or_default(),
        });
    }
    Ok((out, kv))
}

fn period_label(kind: GridKind, t: f64) -> String {
    match kind {
        GridKind::Irregular => format!("te_s={t}"),
        GridKind::Regular => format!("period_s={t}"),
    }
}

/// A matrix as a frame: the row-label column (`hs_m` or `height_m`), then one column per period.
pub fn matrix_frame(m: &Matrix) -> Result<DataFrame> {
    let row_name = if m.kind == GridKind::Regular {
        "height_m"
    } else {
        "hs_m"
    };
    let mut cols = vec![col(row_name, m.heights.clone())];
    for (j, &t) in m.periods.iter().enumerate() {
        cols.push(col(
            &period_label(m.kind, t),
            m.values.iter().map(|r| r[j]).collect::<Vec<_>>(),
        ));
    }
    DataFrame::new_infer_height(cols)
        .map_err(|e| Error::numerical(format!("building matrix frame: {e}")))
}

/// Reads a matrix file back: (row labels, values\[i\]\[j\]).
pub fn read_matrix(path: &Path) -> Result<(Vec<f64>, MatrixValues)> {
    let (df, _) = read_parquet(path)?;
    let cols = df.columns();
    let Some(first) = cols.first() else {
        return Err(Error::file(path.display(), "no columns"));
    };
    let rows: Vec<f64> = first
        .f64()
        .map_err(|e| pl(path, e))?
        .iter()
        .map(|v| v.unwrap_or(f64::NAN))
        .collect();
    let mut values = vec![Vec::new(); rows.len()];
    for c in &cols[1..] {
        for (i, v) in c.f64().map_err(|e| pl(path, e))?.iter().enumerate() {
            values[i].push(v);
        }
    }
    Ok((rows, values))
}

fn fmt_cell(v: Option<f64>, scale: f64, prec: usize) -> String {
    v.map(|x| format!("{:.*}", prec, x * scale))
        .unwrap_or_else(|| "—".into())
}

fn markdown_matrix(m: &Matrix, scale: f64, prec: usize, unit: &str) -> String {
    let (rl, cl) = if m.kind == GridKind::Regular {
        ("H (m)", "T (s)")
    } else {
        ("Hs (m)", "Te (s)")
    };
    let mut s = format!("{rl} \\ {cl} [{unit}] |");
    for t in &m.periods {
        s.push_str(&format!(" {t} |"));
    }
    s.push_str("\n---|");
    s.push_str(&"---:|".repeat(m.periods.len()));
    s.push('\n');
    for (i, h) in m.heights.iter().enumerate() {
        s.push_str(&format!("{h} |"));
        for v in &m.values[i] {
            s.push_str(&format!(" {} |", fmt_cell(*v, scale, prec)));
        }
        s.push('\n');
    }
    s
}

fn csv_matrix(m: &Matrix) -> String {
    let row_name = if m.kind == GridKind::Regular {
        "height_m"
    } else {
        "hs_m"
    };
    let mut s = row_name.to_string();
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

/// The Markdown summary a person reads in a terminal.
pub fn summary_markdown(study: &Study, records: &[CellRecord], m: &Matrices) -> String {
    let failed = records
        .iter()
        .filter(|r| r.status == Status::Failed)
        .count();
    let on_bound = records.iter().filter(|r| r.on_bound == Some(true)).count();
    let evals: usize = records.iter().map(|r| r.evaluations).sum();
    let mut s = format!("# {}\n\n{}\n\n", study.name, study.description);
    s.push_str(&format!(
        "{} cells ({} failed, {} tuned on a bound), {} simulations; {} mean power; {} (Te/Tp = {:.4}), {} s records, seeds {:?}; integrator rtol {:e}, atol {:e}; worst energy-balance residual {:.1e}.\n\n",
        records.len(),
        failed,
        on_bound,
        evals,
        study.objective.name(),
        study.spectrum.describe(),
        study.te_over_tp,
        study.simulation.duration_s,
        study.seeds,
        study.simulation.rtol,
        study.simulation.atol,
        records
            .iter()
            .filter_map(|r| r.metrics.map(|m| m.energy_residual))
            .fold(0.0, f64::max)
    ));
    s.push_str(&bounds_line(records));
    for p in &m.power {
        s.push_str(&format!(
            "## Power matrix `{}` — grid `{}` (kW)\n\n",
            p.strategy, p.grid
        ));
        s.push_str(&markdown_matrix(p, 1e-3, 1, "kW"));
        s.push('\n');
    }
    for r in &m.ratio {
        s.push_str(&format!(
            "## Ratio `{}` — grid `{}`\n\n",
            r.strategy, r.grid
        ));
        s.push_str(&markdown_matrix(r, 1.0, 2, "-"));
        s.push('\n');
    }
    if let Some(o) = &m.occurrence {
        s.push_str(&format!(
            "## Occurrence (% of the year) — grid `{}`\n\n",
            o.grid
        ));
        s.push_str(&markdown_matrix(o, 100.0, 2, "%"));
        s.push('\n');
    }
    if !m.aep.is_empty() {
        s.push_str("## AEP\n\nstrategy | AEP (MWh/yr) | occurrence covered | occurrence missing (failed cells)\n---|---:|---:|---:\n");
        for a in &m.aep {
            s.push_str(&format!(
                "{} | {:.1} | {:.4} | {:.4}\n",
                a.strategy,
                a.aep_wh / 1e6,
                a.occurrence_covered,
                a.occurrence_missing
            ));
        }
        s.push('\n');
    }
    if failed > 0 {
        s.push_str("## Failed cells\n\n");
        for r in records
            .iter()
            .filter(|r| r.status == Status::Failed)
            .take(50)
        {
            s.push_str(&format!(
                "- {} H={} T={} {} seed {:?}: {}\n",
                r.grid, r.hs_m, r.te_s, r.strategy, r.seed, r.message
            ));
        }
    }
    s
}

/// The summary's line on the physical bounds: how many cells exceed the Falnes or the
/// stroke bound (a model error: 0 in a correct run) and how close the closest comes.
pub fn bounds_line(records: &[CellRecord]) -> String {
    let with: Vec<&CellMetrics> = records.iter().filter_map(|r| r.metrics.as_ref()).collect();
    let above = with
        .iter()
        .filter(|m| m.bound_violation().is_some())
        .count();
    let closest = |f: fn(&CellMetrics) -> Option<f64>| {
        with.iter()
            .filter_map(|m| f(m).map(|b| m.mean_power_mech_w / b))
            .fold(f64::NAN, f64::max)
    };
    let checked = with
        .iter()
        .filter(|m| m.radiation_limit_w.is_some() || m.stroke_limit_w.is_some())
        .count();
    format!(
        "Physical bounds: {above} of {checked} checked cells above the radiation (Falnes) or \
         stroke (Budal) bound (must be 0); highest mean power / Falnes limit {:.3}, / stroke \
         bound {:.3}.\n\n",
        closest(|m| m.radiation_limit_w),
        closest(|m| m.stroke_limit_w)
    )
}

/// Writes everything of a study as the new set of `study.output_dir` (staged, swapped in
/// whole under the folder's lock, [`mod@unit`]); returns the files written.
pub fn write_study(
    study: &Study,
    records: &[CellRecord],
    meta: &[(String, String)],
) -> Result<Vec<PathBuf>> {
    let unit = unit::Unit::begin(&study.output_dir, None, false)?;
    write_outputs(unit.staging(), study, records, meta, true)?;
    unit.commit()
}

/// Writes the outputs into `dir`: `cells.parquet` always; the matrices, AEP, CSV and summary
/// when `matrices` (a shard writes only its cells).
pub fn write_outputs(
    dir: &Path,
    study: &Study,
    records: &[CellRecord],
    meta: &[(String, String)],
    matrices: bool,
) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)
        .map_err(|e| Error::file(dir.display(), format!("cannot create: {e}")))?;
    let mut written = Vec::new();
    let p = dir.join("cells.parquet");
    write_parquet(&p, &mut cells_frame(records, study)?, meta)?;
    written.push(p);
    if !matrices {
        return Ok(written);
    }
    let m = Matrices::build(study, records);
    let all = m
        .power
        .iter()
        .chain(&m.capture_width)
        .chain(&m.ratio)
        .chain(m.occurrence.iter());
    for mat in all {
        let p = dir.join(format!("{}.parquet", mat.stem()));
        let mut kv = meta.to_vec();
        kv.push(("wecstudy.quantity".into(), mat.quantity.clone()));
        write_parquet(&p, &mut matrix_frame(mat)?, &kv)?;
        written.push(p);
    }
    for mat in &m.power {
        let p = dir.join(format!("{}.csv", mat.stem()));
        write_atomic(&p, csv_matrix(mat).as_bytes())?;
        written.push(p);
    }
    if !m.aep.is_empty() {
        let cols = vec![
            col(
                "strategy",
                m.aep
                    .iter()
                    .map(|a| a.strategy.as_str())
                    .collect::<Vec<_>>(),
            ),
            col("aep_wh", m.aep.iter().map(|a| a.aep_wh).collect::<Vec<_>>()),
            col(
                "occurrence_covered",
                m.aep
                    .iter()
                    .map(|a| a.occurrence_covered)
                    .collect::<Vec<_>>(),
            ),
            col(
                "occurrence_missing",
                m.aep
                    .iter()
                    .map(|a| a.occurrence_missing)
                    .collect::<Vec<_>>(),
            ),
            col(
                "hours_per_year",
                m.aep.iter().map(|a| a.hours_per_year).collect::<Vec<_>>(),
            ),
        ];
        let mut df = DataFrame::new_infer_height(cols)
            .map_err(|e| Error::numerical(format!("building AEP frame: {e}")))?;
        let p = dir.join("aep.parquet");
        write_parquet(&p, &mut df, meta)?;
        written.push(p);
    }
    let p = dir.join("summary.md");
    write_atomic(&p, summary_markdown(study, records, &m).as_bytes())?;
    written.push(p);
    Ok(written)
}

/// Where shard `k` of `n` writes: `<output_dir>/shard-K-of-N/`.
pub fn shard_dir(study: &Study, shard: crate::study::grid::Shard) -> PathBuf {
    study
        .output_dir
        .join(format!("shard-{}-of-{}", shard.k, shard.n))
}

/// Reads every `shard-K-of-N/cells.parquet` of the study, checks that all N shards are there,
/// each run on the same input files as `study` (the SHA-256 of the study file and of its BEM
/// data: an error names a file that differs), and joins them.
pub fn read_shards(study: &Study) -> Result<Vec<CellRecord>> {
    let dir = &study.output_dir;
    let entries = std::fs::read_dir(dir)
        .map_err(|e| Error::file(dir.display(), format!("cannot list shards: {e}")))?;
    let mut found: Vec<(usize, usize, PathBuf)> = Vec::new();
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(rest) = name.strip_prefix("shard-") else {
            continue;
        };
        let Some((k, n)) = rest.split_once("-of-") else {
            continue;
        };
        if let (Ok(k), Ok(n)) = (k.parse::<usize>(), n.parse::<usize>()) {
            found.push((k, n, e.path()));
        }
    }
    let Some(n) = found.iter().map(|f| f.1).max() else {
        return Err(Error::file(
            dir.display(),
            "no shard-K-of-N folders: run `wecstudy sweep --shard K/N` first",
        ));
    };
    if let Some(f) = found.iter().find(|f| f.1 != n) {
        return Err(Error::file(
            f.2.display(),
            format!(
                "shards of {} and of {n} are mixed: remove the stale ones",
                f.1
            ),
        ));
    }
    found.sort();
    let mut parts = Vec::new();
    for k in 1..=n {
        let Some(f) = found.iter().find(|f| f.0 == k) else {
            return Err(Error::file(
                dir.display(),
                format!("shard {k} of {n} is missing"),
            ));
        };
        let p = f.2.join("cells.parquet");
        if !p.exists() {
            return Err(Error::file(
                p.display(),
                format!("shard {k} of {n} has not finished (no cells.parquet)"),
            ));
        }
        let (recs, kv) = read_cells(&p)?;
        let Some(inputs) = metadata_value(&kv, "wecstudy.inputs") else {
            return Err(Error::file(
                p.display(),
                "has no `wecstudy.inputs` metadata (the SHA-256 of its input files): rerun the shard",
            ));
        };
        crate::study::provenance::check_same(
            &crate::study::provenance::Input::parse_list(inputs),
            &study.inputs,
            &format!("shard {k} of {n} ({})", p.display()),
        )?;
        let expected = crate::study::grid::Shard { k, n }
            .select(study.cells())
            .len();
        if recs.len() != expected {
            return Err(Error::file(
                p.display(),
                format!(
                    "holds {} cells, shard {k} of {n} has {expected}",
                    recs.len()
                ),
            ));
        }
        parts.push(recs);
    }
    crate::study::sweep::merge_records(study, parts)
}
