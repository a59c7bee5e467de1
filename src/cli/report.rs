//! `wecstudy report <results/study>`: one self-contained `report.html` of a sweep's results
//! (see [`crate::report`]); it opens with no network access.
//!
//! ```text
//! wecstudy report results/north_sea                # writes results/north_sea/report.html
//! wecstudy report results/north_sea --out north_sea.html
//! ```

use std::path::PathBuf;

use crate::report::{StudyResults, render};

/// Arguments of `wecstudy report`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A sweep's output folder (holding `cells.parquet`).
    pub results: PathBuf,
    /// The HTML file to write (default: `<results>/report.html`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `wecstudy report`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let r = StudyResults::load(&args.results)?;
    let html = render(&r);
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| args.results.join("report.html"));
    crate::atomic::write_atomic(&out, html.as_bytes())?;
    println!(
        "{}: {} cells, {} matrices, {} flagged → {} ({} kB)",
        r.name,
        r.records.len(),
        r.matrices.len(),
        r.flagged().len(),
        out.display(),
        html.len() / 1024
    );
    Ok(())
}
