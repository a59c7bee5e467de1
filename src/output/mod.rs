//! Output of a sweep, one file per concept: [`cells`] (the `cells.parquet` schema, writer
//! and reader), [`matrices`] (the matrix files and `aep.parquet`), [`summary`]
//! (`summary.md`), [`metadata`] (the provenance in every Parquet file), [`parquet`] (polars
//! I/O) and [`mod@unit`] (a study's files written as a set into a staging folder swapped in
//! whole). Every file is written through [`crate::atomic`], so a reader never sees a
//! half-written file.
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

use std::path::{Path, PathBuf};

pub mod cells;
pub mod matrices;
pub mod metadata;
pub mod parquet;
pub mod summary;
pub mod unit;

pub use cells::{cells_frame, read_cells};
pub use matrices::{matrix_frame, read_matrix};
pub use metadata::{iso_utc, study_metadata};
pub use parquet::{Metadata, metadata_value, read_parquet, write_parquet, write_series};
pub use summary::{bounds_line, summary_markdown};

use crate::Error;
use crate::Result;
use crate::atomic::write_atomic;
use crate::study::Study;
use crate::study::matrix::Matrices;
use crate::study::sweep::CellRecord;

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
/// when `whole` (a shard writes only its cells).
pub fn write_outputs(
    dir: &Path,
    study: &Study,
    records: &[CellRecord],
    meta: &[(String, String)],
    whole: bool,
) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)
        .map_err(|e| Error::file(dir.display(), format!("cannot create: {e}")))?;
    let mut written = Vec::new();
    let p = dir.join("cells.parquet");
    write_parquet(&p, &mut cells_frame(records, study)?, meta)?;
    written.push(p);
    if !whole {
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
        write_atomic(&p, matrices::csv_matrix(mat).as_bytes())?;
        written.push(p);
    }
    if !m.aep.is_empty() {
        let mut df = matrices::aep_frame(&m.aep)?;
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
