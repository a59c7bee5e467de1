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
    /// Worker threads (default: all cores).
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

/// Te/Tp of a JONSWAP spectrum of peak enhancement `gamma`, from the waves module.
pub fn te_over_tp(gamma: f64) -> crate::Result<f64> {
    crate::waves::te_over_tp(&crate::waves::SpectrumShape::jonswap(gamma))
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

/// Runs `wecstudy sweep`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let shard = match &args.shard {
        Some(s) => Shard::parse(s)?,
        None => Shard::ALL,
    };
    // Everything that can be wrong in the file is found here, before any simulation.
    let study = Study::load(&args.study, &te_over_tp)?;
    let evaluator = crate::study::evaluator::SimulationEvaluator::new(&study)?;
    let model = evaluator.model();
    println!("drag: {}", model.device.drag.describe(&model.hydro)?);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .context("building the thread pool")?;
    let threads = pool.current_num_threads();
    let t0 = Instant::now();
    let (records, files) =
        pool.install(|| sweep(&study, &evaluator, shard, args.resume, !args.quiet))?;
    let secs = t0.elapsed().as_secs_f64();
    report(&study, &records, &files, secs, threads, shard == Shard::ALL);
    Ok(())
}

/// Sweeps `shard` of `study` with `evaluator` on the current rayon pool and writes the outputs;
/// returns the records and the files written.
pub fn sweep<E: CellEvaluator>(
    study: &Study,
    evaluator: &E,
    shard: Shard,
    resume: bool,
    progress: bool,
) -> anyhow::Result<(Vec<crate::study::CellRecord>, Vec<PathBuf>)> {
    let started = now_utc();
    let whole = shard == Shard::ALL;
    let dir = if whole {
        study.output_dir.clone()
    } else {
        output::shard_dir(study, shard)
    };
    let opts = SweepOptions {
        shard,
        journal: Some(dir.join("journal.tsv")),
        resume,
        progress,
        max_new_cells: None,
    };
    let records = run_sweep(study, evaluator, &opts)?;
    let mut meta = output::study_metadata(study, &started, git_commit().as_deref());
    meta.push(("wecstudy.shard".into(), format!("{}/{}", shard.k, shard.n)));
    let files = output::write_outputs(&dir, study, &records, &meta, whole)?;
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
