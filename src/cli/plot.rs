//! `wecstudy plot <results/study>`: heat maps of the matrices a sweep wrote.
//!
//! ```text
//! wecstudy plot results/north_sea            # writes results/north_sea/plots/*.png|svg|csv
//! wecstudy plot results/north_sea --out gallery
//! ```
//!
//! Reads the sweep's own files ([`crate::output::matrices`]): `cells.parquet` for the grids
//! and strategies, the `power_w_*`, `capture_width_m_*`, `share_of_bound_*`, `ratio_*` and
//! `occurrence_*` matrices, and `aep.parquet` for the hours per year; draws them with
//! [`crate::figures::matrix::plot_matrices`]. A heat map shows exactly the sweep's values.

use std::path::PathBuf;

use anyhow::Context;

use crate::figures::matrix::plot_matrices;
use crate::output::matrices::{read_aep, read_matrices};
use crate::output::{metadata_value, read_cells};

/// Arguments of `wecstudy plot`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A sweep's output folder (holding `cells.parquet` and the matrix files).
    pub results: PathBuf,
    /// Folder for the plots (default: `<results>/plots`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `wecstudy plot`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let dir = &args.results;
    let cells_path = dir.join("cells.parquet");
    let (records, meta) = read_cells(&cells_path)?;
    let matrices = read_matrices(dir, &records)?;
    if !matrices.iter().any(|m| m.quantity == "power_w") {
        anyhow::bail!(
            "{}: no power matrix (power_w_<grid>_<strategy>.parquet): is this a sweep's output folder, not a shard's?",
            dir.display()
        );
    }
    let aep = dir.join("aep.parquet");
    let hours = if aep.is_file() {
        read_aep(&aep)?.first().map_or(8766.0, |a| a.hours_per_year)
    } else {
        8766.0
    };
    let power = metadata_value(&meta, "wecstudy.objective").unwrap_or("mean");
    let out = args.out.clone().unwrap_or_else(|| dir.join("plots"));
    eprintln!(
        "{}: {} cells, {} matrices",
        dir.display(),
        records.len(),
        matrices.len()
    );
    let report = plot_matrices(&matrices, power, hours, &out)
        .with_context(|| format!("plotting {}", dir.display()))?;
    for line in &report.lines {
        println!("{line}");
    }
    println!("wrote {} files to {}", report.files.len(), out.display());
    Ok(())
}
