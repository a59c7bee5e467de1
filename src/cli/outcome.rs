//! What `sweep` and `merge` tell a person when the results are written: the summary lines
//! (cells, simulations, AEP, energy balance, failed cells) and the exit status.
//!
//! ```text
//! north_sea: 1080 cells (0 failed), 6571 simulations in 14.1 s on 2 threads
//!   AEP phase_control             894.7 MWh/yr  (grid covers 93.8 % of the year)
//! ```

use std::path::PathBuf;

use crate::simulation::response::{ENERGY_RESIDUAL_LIMIT, energy_balance_closes};
use crate::study::{Status, Study};

/// Exit status when the results were written but some cells failed (their `status` is
/// `failed`, `message` says why): the other cells are usable. See docs/study-file.md.
pub const EXIT_FAILED_CELLS: u8 = 3;
/// Exit status when every cell succeeded but a physics check flagged some (an energy balance
/// that does not close to [`ENERGY_RESIDUAL_LIMIT`]): the results are written, to be checked.
pub const EXIT_FLAGGED_CELLS: u8 = 4;

/// The exit status of a sweep or merge that wrote `records`: 0 when every cell is ok and
/// unflagged, [`EXIT_FAILED_CELLS`] when some failed, [`EXIT_FLAGGED_CELLS`] when some were
/// flagged; an error (exit 1) when every cell failed (nothing to use).
pub fn exit_status(records: &[crate::study::CellRecord]) -> anyhow::Result<u8> {
    let failed: Vec<_> = records
        .iter()
        .filter(|r| r.status == Status::Failed)
        .collect();
    if !records.is_empty() && failed.len() == records.len() {
        anyhow::bail!(
            "every cell failed ({}), e.g. {}: {}",
            records.len(),
            failed[0].describe(),
            failed[0].message
        );
    }
    let flagged = records
        .iter()
        .filter(|r| {
            r.metrics.is_some_and(|m| {
                !energy_balance_closes(m.energy_residual) || m.bound_violation().is_some()
            })
        })
        .count();
    Ok(if !failed.is_empty() {
        eprintln!(
            "wecstudy: {} of {} cells failed (exit status {EXIT_FAILED_CELLS}: the other cells' results are written)",
            failed.len(),
            records.len()
        );
        EXIT_FAILED_CELLS
    } else if flagged > 0 {
        eprintln!(
            "wecstudy: {flagged} cells flagged by a physics check: energy balance or a physical bound (exit status {EXIT_FLAGGED_CELLS})"
        );
        EXIT_FLAGGED_CELLS
    } else {
        0
    })
}

/// Prints what a person wants to see after a sweep; `whole`: the records are the whole study
/// (print the AEP), not one shard; `threads` 0 for a merge (which runs nothing).
pub fn report(
    study: &Study,
    records: &[crate::study::CellRecord],
    files: &[PathBuf],
    secs: f64,
    threads: usize,
    whole: bool,
) {
    let failed = records
        .iter()
        .filter(|r| r.status == Status::Failed)
        .count();
    let sims: usize = records.iter().map(|r| r.evaluations).sum();
    // A merge computes nothing: no time or threads to tell.
    let how = if threads == 0 {
        "merged".to_string()
    } else {
        format!("in {secs:.1} s on {threads} threads")
    };
    println!(
        "{}: {} cells ({} failed), {} simulations {how}",
        study.name,
        records.len(),
        failed,
        sims,
    );
    let m = crate::study::matrix::Matrices::build(study, records);
    for a in m.aep.iter().filter(|_| whole) {
        println!(
            "  AEP {:<20} {:>10.1} MWh/yr  (grid covers {:.1} % of the year{})",
            a.strategy,
            a.aep_wh / 1e6,
            100.0 * a.occurrence_covered,
            if a.occurrence_missing > 0.0 {
                format!(", {:.2} % in failed cells", 100.0 * a.occurrence_missing)
            } else {
                String::new()
            }
        );
    }
    let residuals: Vec<f64> = records
        .iter()
        .filter_map(|r| r.metrics.map(|m| m.energy_residual))
        .collect();
    if !residuals.is_empty() {
        let worst = residuals.iter().cloned().fold(0.0, f64::max);
        let flagged = residuals
            .iter()
            .filter(|&&e| !energy_balance_closes(e))
            .count();
        println!(
            "  energy balance: worst residual {worst:.1e} of the absorbed energy{}",
            if flagged > 0 {
                format!(
                    "; {flagged} cells above {:.0e} (see their message: tighten simulation.rtol)",
                    ENERGY_RESIDUAL_LIMIT
                )
            } else {
                String::new()
            }
        );
    }
    if let Some(dir) = files.first().and_then(|f| f.parent()) {
        println!("  wrote {} files to {}", files.len(), dir.display());
    }
    for r in records
        .iter()
        .filter(|r| r.status == Status::Failed)
        .take(5)
    {
        println!("  failed: {}: {}", r.describe(), r.message);
    }
}
