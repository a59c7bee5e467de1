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
//!
//! Where the whole study's time goes is printed by phase, in thread-seconds summed over the
//! workers: set-up (load + radiation fit), each cell's wave record and excitation
//! (`CellEvaluator::prepare`), the simulations (`evaluate`), the tuning and bookkeeping
//! around them (the rest of the workers' time), and writing the outputs (into the
//! temporary folder).

use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use crate::study::evaluator::SimulationEvaluator;
use crate::study::grid::{Cell, SeaStateSpec, Shard};
use crate::study::schema::StrategyKind;
use crate::study::sweep::{SweepOptions, run_sweep};
use crate::study::{CellEvaluator, CellMetrics, CellRecord, Params, Status, Study};
use crate::{Error, Result};

/// The study's evaluator with the thread time of its two phases counted.
struct Timed<'a> {
    inner: &'a SimulationEvaluator,
    prepare_ns: AtomicU64,
    evaluate_ns: AtomicU64,
}

impl<'a> Timed<'a> {
    fn new(inner: &'a SimulationEvaluator) -> Self {
        Timed {
            inner,
            prepare_ns: AtomicU64::new(0),
            evaluate_ns: AtomicU64::new(0),
        }
    }
    fn seconds(c: &AtomicU64) -> f64 {
        c.load(Ordering::Relaxed) as f64 * 1e-9
    }
}

fn add_since(c: &AtomicU64, t0: Instant) {
    c.fetch_add(t0.elapsed().as_nanos() as u64, Ordering::Relaxed);
}

impl CellEvaluator for Timed<'_> {
    type Prepared = <SimulationEvaluator as CellEvaluator>::Prepared;
    fn prepare(&self, study: &Study, cell: &Cell) -> Result<Self::Prepared> {
        let t0 = Instant::now();
        let r = self.inner.prepare(study, cell);
        add_since(&self.prepare_ns, t0);
        r
    }
    fn evaluate(&self, p: &Self::Prepared, cell: &Cell, params: &Params) -> Result<CellMetrics> {
        let t0 = Instant::now();
        let r = self.inner.evaluate(p, cell, params);
        add_since(&self.evaluate_ns, t0);
        r
    }
    fn optimum_estimate(&self, kind: StrategyKind, sea: &SeaStateSpec) -> [Option<f64>; 2] {
        self.inner.optimum_estimate(kind, sea)
    }
    fn wave_power_flux(&self, sea: &SeaStateSpec) -> f64 {
        self.inner.wave_power_flux(sea)
    }
}

fn study_path() -> PathBuf {
    let local = PathBuf::from("studies/north_sea.toml");
    if local.is_file() {
        local
    } else {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("studies/north_sea.toml")
    }
}

fn timed<E: CellEvaluator>(
    study: &Study,
    ev: &E,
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
    let setup = t0.elapsed().as_secs_f64();
    let phases = Timed::new(&ev);
    let (full, t_full) = timed(&study, &phases, Shard::ALL, 2)?;
    line("whole study, 2 threads", &full, t_full);
    let t_write = Instant::now();
    let meta = crate::output::study_metadata(&study, "bench", None);
    crate::output::write_outputs(&study.output_dir, &study, &full, &meta, true)?;
    let write = t_write.elapsed().as_secs_f64();
    let (prep, eval) = (
        Timed::seconds(&phases.prepare_ns),
        Timed::seconds(&phases.evaluate_ns),
    );
    // The workers' time: both threads busy from start to end (rayon keeps them so while
    // cells remain), less what prepare and evaluate took.
    let tuning = (2.0 * t_full - prep - eval).max(0.0);
    let total = setup + prep + eval + tuning + write;
    println!("where the time goes (thread-seconds, whole study on 2 threads):");
    for (what, secs) in [
        ("set-up: load + radiation fit", setup),
        ("wave records + excitation (prepare)", prep),
        ("simulations (integration, evaluate)", eval),
        ("tuning, bookkeeping, idle (the rest)", tuning),
        ("writing the outputs", write),
    ] {
        println!(
            "  {what:<38} {secs:>8.2} s  {:>5.1} %",
            100.0 * secs / total
        );
    }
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
