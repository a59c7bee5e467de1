//! `wecstudy sweep <study.toml>`: validate the study file (before any simulation), sweep
//! its cells in parallel with tuning, write `results/<name>/` (cells, power matrices, AEP).
//!
//! ```text
//! wecstudy sweep studies/north_sea.toml                 # all cells, all cores
//! wecstudy sweep studies/north_sea.toml --threads 2     # a chosen number of threads
//! wecstudy sweep studies/north_sea.toml --resume        # skip cells finished before a kill
//! wecstudy sweep studies/north_sea.toml --shard 3/8     # one part, then `wecstudy merge`
//! ```

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;

use crate::output;
use crate::simulation::response::{ENERGY_RESIDUAL_LIMIT, energy_balance_closes};
use crate::study::grid::Shard;
use crate::study::sweep::{SweepOptions, run_sweep};
use crate::study::{CellEvaluator, Status, Study};

/// Arguments of `wecstudy sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The study file (TOML, see docs/study-file.md).
    pub study: PathBuf,
    /// Worker threads (default, and at most: the cores this process may use).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Run only part K of N of the cells (1-based), into `<output>/shard-K-of-N/`.
    #[arg(long)]
    pub shard: Option<String>,
    /// Take the cells already finished from the journal instead of recomputing them.
    #[arg(long)]
    pub resume: bool,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

/// The commit of the source tree this binary was built from, when it is a git checkout.
pub fn git_commit() -> Option<String> {
    let out = std::process::Command::new("git")
        .args(["-C", env!("CARGO_MANIFEST_DIR"), "rev-parse", "HEAD"])
        .stderr(std::process::Stdio::null())
        .output()
        .ok()?;
    let s = String::from_utf8(out.stdout).ok()?.trim().to_string();
    (out.status.success() && !s.is_empty()).then_some(s)
}

/// The current UTC time, ISO 8601.
pub fn now_utc() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    output::iso_utc(secs)
}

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
            "every cell failed ({}), e.g. {} H={} T={} {}: {}",
            records.len(),
            failed[0].grid,
            failed[0].hs_m,
            failed[0].te_s,
            failed[0].strategy,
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

/// The worker count for `--threads`: at most the cores this process may use (more only
/// slow a CPU-bound sweep down), with a message when capped; all of them by default.
pub fn worker_threads(asked: Option<usize>) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    match asked {
        None | Some(0) => cores,
        Some(n) if n > cores => {
            eprintln!(
                "wecstudy: --threads {n} is more than the {cores} cores this process may use; using {cores}"
            );
            cores
        }
        Some(n) => n,
    }
}

/// Runs `wecstudy sweep`.
pub fn run(args: &Args) -> anyhow::Result<std::process::ExitCode> {
    let shard = match &args.shard {
        Some(s) => Shard::parse(s)?,
        None => Shard::ALL,
    };
    // Everything that can be wrong in the file is found here, before any simulation.
    let study = Study::load(&args.study)?;
    let evaluator = crate::study::evaluator::SimulationEvaluator::new(&study)?;
    let model = evaluator.model();
    println!("drag: {}", model.device.drag.describe(&model.hydro)?);
    let w_max = evaluator.model().hydro.omega_range().1;
    crate::waves::excitation::grid(study.simulation.duration_s, w_max).map_err(|e| {
        crate::Error::invalid(
            "simulation.duration_s",
            format!("{} (in {}): use a shorter record", e, study.file),
        )
    })?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(worker_threads(args.threads))
        .build()
        .context("building the thread pool")?;
    let threads = pool.current_num_threads();
    let t0 = Instant::now();
    let (records, files) =
        pool.install(|| sweep(&study, &evaluator, shard, args.resume, !args.quiet))?;
    let secs = t0.elapsed().as_secs_f64();
    report(&study, &records, &files, secs, threads, shard == Shard::ALL);
    exit_status(&records).map(std::process::ExitCode::from)
}

/// Sweeps `shard` of `study` with `evaluator` on the current rayon pool and writes the outputs
/// as one set ([`output::unit`]: staged, swapped in whole, under the folder's lock); returns
/// the records and the files written.
pub fn sweep<E: CellEvaluator>(
    study: &Study,
    evaluator: &E,
    shard: Shard,
    resume: bool,
    progress: bool,
) -> anyhow::Result<(Vec<crate::study::CellRecord>, Vec<PathBuf>)> {
    let started = now_utc();
    let whole = shard == Shard::ALL;
    let unit = if whole {
        output::unit::Unit::begin(&study.output_dir, None, resume)?
    } else {
        output::unit::Unit::begin(
            &crate::study::shards::dir(study, shard),
            Some(&study.output_dir),
            resume,
        )?
    };
    let opts = SweepOptions {
        shard,
        journal: Some(unit.staging().join("journal.tsv")),
        resume,
        progress,
        max_new_cells: None,
    };
    let records = run_sweep(study, evaluator, &opts)?;
    let mut meta = output::study_metadata(study, &started, git_commit().as_deref());
    meta.push(("wecstudy.shard".into(), format!("{}/{}", shard.k, shard.n)));
    output::write_outputs(unit.staging(), study, &records, &meta, whole)?;
    let files = unit.commit()?;
    Ok((records, files))
}

/// Prints what a person wants to see after a sweep; `whole`: the records are the whole study
/// (print the AEP), not one shard.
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
    println!(
        "{}: {} cells ({} failed), {} simulations in {:.1} s on {} threads",
        study.name,
        records.len(),
        failed,
        sims,
        secs,
        threads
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
        println!(
            "  failed: {} H={} T={} {} seed {:?}: {}",
            r.grid, r.hs_m, r.te_s, r.strategy, r.seed, r.message
        );
    }
}
