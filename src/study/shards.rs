//! The shards of a study: `sweep --shard K/N` writes part K of N of the cells into
//! `<output_dir>/shard-K-of-N/`; before `merge` joins them, every shard must be there,
//! finished, run on the same input files and hold its cells.
//!
//! ```no_run
//! use wecstudy::study::{Study, grid::Shard, shards};
//! let study = Study::load("studies/north_sea.toml".as_ref())?;
//! println!("{}", shards::dir(&study, Shard { k: 3, n: 8 }).display());
//! for (shard, cells) in shards::find(&study)? { println!("{}/{}: {}", shard.k, shard.n, cells.display()); }
//! # Ok::<(), wecstudy::Error>(())
//! ```

use std::path::{Path, PathBuf};

use crate::study::grid::Shard;
use crate::study::provenance::{Input, check_same};
use crate::study::{CellRecord, Study};
use crate::{Error, Result};

/// Where shard `k` of `n` writes: `<output_dir>/shard-K-of-N/`.
pub fn dir(study: &Study, shard: Shard) -> PathBuf {
    study
        .output_dir
        .join(format!("shard-{}-of-{}", shard.k, shard.n))
}

/// The `cells.parquet` of every shard of the study, in order; an error when none is there,
/// when shards of two different N are mixed, or when one is missing or has not finished.
pub fn find(study: &Study) -> Result<Vec<(Shard, PathBuf)>> {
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
    let mut out = Vec::new();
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
        out.push((Shard { k, n }, p));
    }
    Ok(out)
}

/// Checks that the records `recs` read from shard `shard`'s file `path` (with its
/// `wecstudy.inputs` metadata `inputs`) were run on the study's input files and are all of
/// the shard's cells.
pub fn check(
    study: &Study,
    shard: Shard,
    path: &Path,
    recs: &[CellRecord],
    inputs: Option<&str>,
) -> Result<()> {
    let (k, n, p) = (shard.k, shard.n, path);
    let Some(inputs) = inputs else {
        return Err(Error::file(
            p.display(),
            "has no `wecstudy.inputs` metadata (the SHA-256 of its input files): rerun the shard",
        ));
    };
    check_same(
        &Input::parse_list(inputs),
        &study.inputs,
        &format!("shard {k} of {n} ({})", p.display()),
    )?;
    let expected = shard.select(study.cells()).len();
    if recs.len() != expected {
        return Err(Error::file(
            p.display(),
            format!(
                "holds {} cells, shard {k} of {n} has {expected}",
                recs.len()
            ),
        ));
    }
    Ok(())
}
