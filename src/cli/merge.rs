//! `wecstudy merge <study.toml>`: join the `shard-K-of-N/` outputs of `wecstudy sweep
//! --shard K/N` runs into the study's full results (power matrices, AEP, summary).
//!
//! ```text
//! wecstudy sweep studies/north_sea.toml --shard 1/2 & wecstudy sweep studies/north_sea.toml --shard 2/2
//! wecstudy merge studies/north_sea.toml
//! ```
//!
//! Every shard must be present, complete and run on the same input files (the SHA-256 of
//! the study file and of its BEM data); otherwise nothing is written. The exit status is the
//! sweep's: 3 when some cells failed, 4 when some were flagged (docs/study-file.md).

use std::path::PathBuf;

use crate::output;
use crate::study::Study;

/// Arguments of `wecstudy merge`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The study file the shards were run from.
    pub study: PathBuf,
}

/// Runs `wecstudy merge`; the exit status is the sweep's ([`crate::cli::outcome::exit_status`]).
pub fn run(args: &Args) -> anyhow::Result<std::process::ExitCode> {
    let study = Study::load(&args.study)?;
    // The study folder's lock, taken before the shards are read: no shard can still be
    // writing, and no other merge or sweep writes the folder meanwhile.
    let unit = output::unit::Unit::begin(&study.output_dir, None, false)?;
    let records = output::read_shards(&study)?;
    let mut meta = output::study_metadata(
        &study,
        &output::metadata::now_utc(),
        output::metadata::git_commit().as_deref(),
    );
    meta.push(("wecstudy.merged_shards".into(), "yes".into()));
    output::write_outputs(unit.staging(), &study, &records, &meta, true)?;
    let files = unit.commit()?;
    crate::cli::outcome::report(&study, &records, &files, 0.0, 0, true);
    crate::cli::outcome::exit_status(&records).map(std::process::ExitCode::from)
}
