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
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use anyhow::Context;

use super::outcome::{exit_status, report};
use crate::output;
use crate::study::grid::Shard;
use crate::study::sweep::{SweepOptions, run_sweep_until};
use crate::study::{CellEvaluator, Study};

/// Arguments of `wecstudy sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The study file (TOML, see docs/study-file.md).
    pub study: PathBuf,
    /// Worker threads (default, and at most: the cores this process may use).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Run only part K of N of the cells (1-based), into `<output>/shard-K-of-N/`.
    #[arg(long, value_parser = parse_shard)]
    pub shard: Option<Shard>,
    /// Take the cells already finished from the journal instead of recomputing them.
    #[arg(long)]
    pub resume: bool,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

/// `--shard K/N`, parsed by clap so that a bad one is a usage error (exit status 2, as
/// documented), not a failed run.
fn parse_shard(s: &str) -> Result<Shard, String> {
    Shard::parse(s).map_err(|e| e.to_string())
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
    let shard = args.shard.unwrap_or(Shard::ALL);
    // Everything that can be wrong in the file is found here, before any simulation.
    let study = Study::load(&args.study)?;
    let evaluator = prepare(&study, shard)?;
    let model = evaluator.model();
    println!("drag: {}", model.device.drag.describe(&model.hydro)?);
    println!("radiation fit: {}", model.fit_check.describe());
    for w in model.warnings() {
        println!("warning: {w}");
    }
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

/// The evaluator of `shard` of `study`, after the checks made before any cell: the size
/// warnings, the device's model (its radiation fit checked over the grid's band), a record
/// the excitation grid can hold. The one preparation of `wecstudy sweep` and the Python
/// binding's `sweep`.
pub fn prepare(
    study: &Study,
    shard: Shard,
) -> anyhow::Result<crate::study::evaluator::SimulationEvaluator> {
    // Before the model (whose radiation fit is checked over the grid's band, seconds): a
    // study too large to run by mistake is announced at once.
    warn_size(study, shard);
    let evaluator = crate::study::evaluator::SimulationEvaluator::new(study)?;
    let w_max = evaluator.model().hydro.omega_range().1;
    crate::waves::excitation::grid(study.simulation.duration_s, w_max).map_err(|e| {
        crate::Error::invalid(
            "simulation.duration_s",
            format!("{} (in {}): use a shorter record", e, study.file),
        )
    })?;
    Ok(evaluator)
}

/// A study of more cells than this is announced with a warning before it starts.
pub const LARGE_STUDY_CELLS: usize = 100_000;

/// Warns of a study too large to be run by mistake, and of sea states steeper than waves can
/// be (kept: the matrix's grid is the user's, but each such cell's message says so).
fn warn_size(study: &Study, shard: Shard) {
    let cells = shard.select(study.cells());
    if cells.len() > LARGE_STUDY_CELLS {
        eprintln!(
            "wecstudy: warning: {} cells to run ({} strategies, {} seeds): a long run; split it \
             with --shard K/N (and `merge`), or run fewer seeds or sea states",
            cells.len(),
            study.strategies.len(),
            study.seeds.len()
        );
    }
    let mut steep: Vec<_> = cells
        .iter()
        .filter(|c| c.sea.breaking_note().is_some())
        .map(|c| (c.key.grid, c.key.i_height, c.key.i_period))
        .collect();
    steep.sort_unstable();
    steep.dedup();
    if let Some(c) = cells.iter().find(|c| c.sea.breaking_note().is_some()) {
        eprintln!(
            "wecstudy: warning: {} sea states are steeper than waves can be (e.g. H = {} m, \
             T = {} s); their cells are noted BEYOND BREAKING",
            steep.len(),
            c.sea.height(),
            c.sea.period()
        );
    }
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
    sweep_until(
        study,
        evaluator,
        shard,
        resume,
        progress,
        &AtomicBool::new(false),
    )
}

/// [`sweep`] that stops starting sea states once `stop` is set
/// ([`crate::study::sweep::run_sweep_until`]) and then writes no output: the error says how
/// many cells the journal in the staging folder holds for a resume.
pub fn sweep_until<E: CellEvaluator>(
    study: &Study,
    evaluator: &E,
    shard: Shard,
    resume: bool,
    progress: bool,
    stop: &AtomicBool,
) -> anyhow::Result<(Vec<crate::study::CellRecord>, Vec<PathBuf>)> {
    let started = output::metadata::now_utc();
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
    let records = run_sweep_until(study, evaluator, &opts, stop)?;
    if stop.load(Ordering::Relaxed) {
        anyhow::bail!(
            "interrupted: {} of {} cells finished and journalled in {}; run again with resume \
             to keep them",
            records.len(),
            shard.select(study.cells()).len(),
            unit.staging().join("journal.tsv").display()
        );
    }
    let mut meta =
        output::study_metadata(study, &started, output::metadata::git_commit().as_deref());
    meta.push(("wecstudy.shard".into(), format!("{}/{}", shard.k, shard.n)));
    if let Some(note) = evaluator.radiation_fit_note(study) {
        meta.push((output::RADIATION_FIT_KEY.into(), note));
    }
    output::write_outputs(unit.staging(), study, &records, &meta, whole)?;
    let files = unit.commit()?;
    Ok((records, files))
}
