//! `wecstudy bench sweep`: the north-sea study's wall time on this machine, and the parallel
//! speed-up from 1 to 2 threads on the same part of it.
//!
//! ```no_run
//! wecstudy::bench::sweep::run().unwrap(); // prints wall times, simulations/s, speed-up
//! ```
//!
//! It runs the full study (`studies/north_sea.toml`) on 2 threads into a temporary folder,
//! then one shard (1/4) of it on 1 and on 2 threads; the outputs are checked identical
//! between the two thread counts. Nothing is written to `results/`.

use std::path::PathBuf;
use std::time::Instant;

use crate::study::evaluator::SimulationEvaluator;
use crate::study::grid::Shard;
use crate::study::sweep::{SweepOptions, run_sweep};
use crate::study::{CellRecord, Status, Study};
use crate::{Error, Result};

fn study_path() -> PathBuf {
    let local = PathBuf::from("studies/north_sea.toml");
    if local.is_file() {
        local
    } else {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("studies/north_sea.toml")
    }
}

fn timed(
    study: &Study,
    ev: &SimulationEvaluator,
    shard: Shard,
    threads: usize,
) -> Result<(Vec<CellRecord>, f64)> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::numerical(format!("thread pool: {e}")))?;
    let opts = SweepOptions {
        shard,
        ..SweepOptions::default()
    };
    let t0 = Instant::now();
    let recs = pool.install(|| run_sweep(study, ev, &opts))?;
    Ok((recs, t0.elapsed().as_secs_f64()))
}

fn line(what: &str, recs: &[CellRecord], secs: f64) {
    let sims: usize = recs.iter().map(|r| r.evaluations).sum();
    let failed = recs.iter().filter(|r| r.status == Status::Failed).count();
    println!(
        "{what:<34} {:>4} cells {:>5} simulations {:>8.2} s  {:>7.1} sim/s  ({failed} failed)",
        recs.len(),
        sims,
        secs,
        sims as f64 / secs
    );
}

/// Runs the benchmark and prints its figures.
pub fn run() -> anyhow::Result<()> {
    let path = study_path();
    let mut study = Study::load(&path)?;
    study.output_dir =
        std::env::temp_dir().join(format!("wecstudy-bench-sweep-{}", std::process::id()));
    let t0 = Instant::now();
    let ev = SimulationEvaluator::new(&study)?;
    println!(
        "study {} ({}), model built in {:.2} s",
        study.name,
        path.display(),
        t0.elapsed().as_secs_f64()
    );
    let (full, t_full) = timed(&study, &ev, Shard::ALL, 2)?;
    line("whole study, 2 threads", &full, t_full);
    let part = Shard { k: 1, n: 4 };
    let (r1, t1) = timed(&study, &ev, part, 1)?;
    line("shard 1/4, 1 thread", &r1, t1);
    let (r2, t2) = timed(&study, &ev, part, 2)?;
    line("shard 1/4, 2 threads", &r2, t2);
    println!(
        "speed-up 1 → 2 threads: {:.2}×; 1- and 2-thread results identical: {}",
        t1 / t2,
        r1 == r2
    );
    let m = crate::study::matrix::Matrices::build(&study, &full);
    for a in &m.aep {
        println!("AEP {:<16} {:>9.1} MWh/yr", a.strategy, a.aep_wh / 1e6);
    }
    let _ = std::fs::remove_dir_all(&study.output_dir);
    Ok(())
}
