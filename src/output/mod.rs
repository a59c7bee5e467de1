//! Output of a sweep, one file per concept: [`cells`] (the `cells.parquet` schema, writer
//! and reader), [`matrices`] (the matrix files and `aep.parquet`), [`bound_share`] (the
//! share of the bound per sea state and in the summary), [`summary`]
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

pub mod bound_share;
pub mod cells;
pub mod fit;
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
use crate::study::matrix::Matrices;
use crate::study::sweep::CellRecord;
use crate::study::{Study, shards};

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
    let bound = bound_share::bound_strategy(study);
    let shares = bound.map_or_else(Vec::new, |b| bound_share::share_matrices(&m.power, b));
    for mat in all.chain(&shares) {
        let p = dir.join(format!("{}.parquet", mat.stem()));
        let mut kv = meta.to_vec();
        kv.push(("wecstudy.quantity".into(), mat.quantity.clone()));
        if let (Some(b), bound_share::QUANTITY) = (bound, mat.quantity.as_str()) {
            kv.push((bound_share::BOUND_KEY.into(), b.to_string()));
        }
        write_parquet(&p, &mut matrix_frame(mat)?, &kv)?;
        written.push(p);
    }
    for mat in m.power.iter().chain(&shares) {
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
    let mut md = summary_markdown(study, records, &m);
    if let Some((_, note)) = meta.iter().find(|(k, _)| k == RADIATION_FIT_KEY) {
        md.push_str(&format!("\n## Radiation fit\n\n{note}\n"));
    }
    write_atomic(&p, md.as_bytes())?;
    written.push(p);
    Ok(written)
}

/// The metadata key of the radiation fit's power check (also the summary's last section).
pub const RADIATION_FIT_KEY: &str = "wecstudy.radiation_fit";

/// Reads every `shard-K-of-N/cells.parquet` of the study ([`crate::study::shards`] finds them
/// and checks that all N are there, each run on the same input files as `study` and holding
/// its cells) and joins them.
pub fn read_shards(study: &Study) -> Result<Vec<CellRecord>> {
    let mut parts = Vec::new();
    for (shard, p) in shards::find(study)? {
        let (recs, kv) = read_cells(&p)?;
        shards::check(
            study,
            shard,
            &p,
            &recs,
            metadata_value(&kv, "wecstudy.inputs"),
        )?;
        parts.push(recs);
    }
    crate::study::sweep::merge_records(study, parts)
}
