//! The sweep: every cell (sea state × strategy × seed) evaluated in parallel with rayon,
//! tuned where the study says so, failures recorded and the sweep carried on, finished
//! cells journalled so that `--resume` does not recompute them, results sorted by cell key
//! so that they are identical for any thread count and any order of completion.
//!
//! ```no_run
//! use wecstudy::study::{Study, sweep::{run_sweep, SweepOptions}};
//! # fn demo(study: &Study, evaluator: &impl wecstudy::study::CellEvaluator) -> wecstudy::Result<()> {
//! let opts = SweepOptions { progress: true, ..SweepOptions::default() };
//! let records = run_sweep(study, evaluator, &opts)?;
//! assert!(records.windows(2).all(|w| w[0].key < w[1].key));
//! # Ok(()) }
//! ```
//!
//! No warm start between neighbouring sea states: each tuning starts from its own bounds
//! and the evaluator's estimate for its sea state only, which is what keeps a cell's result
//! independent of which cells ran before it on the same thread. Within a sea state, a tuned
//! strategy is tuned on the first seed and its later seeds run at those parameters (a pure
//! function of the study, recomputed wherever a later seed needs it).

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use crate::control::Strategy;
use crate::study::grid::{Cell, CellKey, SeaStateSpec, Shard};
use crate::study::journal::Journal;
use crate::study::progress::Progress;
pub use crate::study::records::merge_records;
use crate::study::records::record;
use crate::study::schema::{BoundScale, GridKind, Objective, StrategyKind};
use crate::study::tuning::{JointSpec, TuneSpec, maximise, maximise_joint};
use crate::study::{ParamSpec, StrategySpec, Study};
use crate::{Error, Result};

/// The parameter values of one evaluation: the control strategy with its values set.
pub type Params = Strategy;

/// What one evaluation (one simulation) of a cell measured.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CellMetrics {
    /// Mean mechanical power into the PTO after the transient, W.
    pub mean_power_mech_w: f64,
    /// Mean electrical power, W (`None` where the strategy has no generator model).
    pub mean_power_elec_w: Option<f64>,
    /// Largest |heave| excursion (stroke) after the transient, m.
    pub max_stroke_m: f64,
    /// Largest wire tension, N (`None` for a PTO without a wire, e.g. the ideal one).
    pub max_wire_tension_n: Option<f64>,
    /// Fraction of the averaged time spent latched.
    pub latched_fraction: f64,
    /// Fraction of the averaged time with a slack wire (`None` without a wire).
    pub slack_fraction: Option<f64>,
    /// Retightening impacts of the slack wire in the averaged time (`None` without a wire).
    pub retightenings: Option<u64>,
    /// Energy the drivetrain's speed limit curtailed in the averaged time, J (the brake that
    /// holds a flywheel at its maximum speed; `None` without one).
    pub curtailed_energy: Option<f64>,
    /// Time in the averaged window with a flywheel held at its speed limit, s.
    pub time_at_speed_limit: Option<f64>,
    /// Whether the run settled ([`crate::simulation::run::settled`]): a run that did not has
    /// a transient's mean power, and its record's message says so.
    pub settled: Option<bool>,
    /// Fraction of the averaged time the buoy was outside the linear model's validity
    /// (fully submerged or out of the water with linear hydrostatics; 0 with nonlinear ones,
    /// which model those states).
    pub outside_validity_fraction: f64,
    /// Fraction of the averaged time the hull's top was under the local surface.
    pub submerged_fraction: f64,
    /// Fraction of the averaged time the hull's bottom was above the local surface.
    pub emerged_fraction: f64,
    /// The fastest re-entry of the keel into the water, m/s (`None`: it never left it).
    pub reentry_speed_m_per_s: Option<f64>,
    /// The threshold actually used, m (rules are resolved by the evaluator).
    pub threshold_used_m: Option<f64>,
    /// The run's energy-balance residual relative to the absorbed energy: its integration
    /// error. Above [`crate::simulation::response::ENERGY_RESIDUAL_LIMIT`] the record's
    /// message says so.
    pub energy_residual: f64,
    /// Falnes' radiation limit of the mean absorbed power in the cell's record, W (heave
    /// alone; `None` where not computed): Σ |F̂₃(ωⱼ)|² aⱼ² / (8 B₃₃(ωⱼ)) [model.md section 9].
    pub radiation_limit_w: Option<f64>,
    /// The stroke-limited (Budal) bound of the mean absorbed power for the largest heave
    /// excursion this run used, W (`None` where not computed) [model.md section 9].
    pub stroke_limit_w: Option<f64>,
    /// The radiation fit's worst error over the cell's band: P_fit/P_data − 1 of the optimal
    /// damper's frequency-domain power ([`crate::simulation::fit_check::check_sea`]), about
    /// the error of the cell's power that comes from the fit (`None`: not checked — direct
    /// convolution, or a band outside the data).
    pub fit_power_error: Option<f64>,
    /// Where in the cell's band that worst error is, rad/s.
    pub fit_error_omega_rad_s: Option<f64>,
    /// Whether |`fit_power_error`| exceeds `device.radiation.power_tolerance`: the cell's
    /// power carries about that error, and its record's message says so.
    pub fit_flagged: Option<bool>,
}

impl CellMetrics {
    /// The physical bounds the mechanical power exceeds, as a note for the record's message
    /// (`None` when within both): a model or integration error, never a result.
    pub fn bound_violation(&self) -> Option<String> {
        let p = self.mean_power_mech_w;
        let over: Vec<String> = [
            ("radiation (Falnes) limit", self.radiation_limit_w),
            ("stroke (Budal) bound", self.stroke_limit_w),
        ]
        .into_iter()
        .filter_map(|(what, b)| {
            b.filter(|b| p > *b)
                .map(|b| format!("{what} {:.4e} W by {:.2} %", b, 100.0 * (p / b - 1.0)))
        })
        .collect();
        (!over.is_empty()).then(|| {
            format!(
                "ABOVE A PHYSICAL BOUND: mean power {p:.4e} W exceeds the {} (a model error)",
                over.join(" and the ")
            )
        })
    }

    /// The objective's mean power, W.
    pub fn power(&self, objective: Objective) -> Result<f64> {
        match objective {
            Objective::Mechanical => Ok(self.mean_power_mech_w),
            Objective::Electrical => self.mean_power_elec_w.ok_or_else(|| {
                Error::invalid(
                    "study.objective",
                    "electrical power is not modelled for this strategy",
                )
            }),
        }
    }

    /// What a tuner maximises: the objective's power while the buoy stays within the linear
    /// model ([`OUTSIDE_VALIDITY_LIMIT`]), else minus the excess, so that every setting the
    /// model can answer for beats every setting it cannot, and the search is led back to
    /// them. Without it the tuner prefers motions that leave the model (the power it would
    /// report there is not a result of this model, and the cell then fails).
    pub fn tuning_score(&self, objective: Objective) -> Result<f64> {
        let p = self.power(objective)?;
        let excess = self.outside_validity_fraction - OUTSIDE_VALIDITY_LIMIT;
        Ok(if excess > 0.0 { -excess } else { p })
    }
}

/// Evaluates cells: the product wires the time-domain simulation; tests use analytic ones.
pub trait CellEvaluator: Sync {
    /// Per-cell precomputation shared by every evaluation of the cell's tuning (the wave
    /// record and its excitation force: common random numbers).
    type Prepared: Send + Sync;

    /// Prepares a cell (builds its sea).
    fn prepare(&self, study: &Study, cell: &Cell) -> Result<Self::Prepared>;

    /// One evaluation with the given parameter values.
    fn evaluate(
        &self,
        prepared: &Self::Prepared,
        cell: &Cell,
        params: &Params,
    ) -> Result<CellMetrics>;

    /// A note on a cell's preparation for its record's message (e.g. what its physical
    /// bounds left out), `None` when there is nothing to say.
    fn note(&self, _prepared: &Self::Prepared) -> Option<String> {
        None
    }

    /// A cheap estimate of the optimum of a strategy of kind `kind` in `sea`: its control
    /// parameter and its damping, each in its own unit (`None` where the evaluator has no
    /// model of it; the search then starts mid-span).
    fn optimum_estimate(&self, _kind: StrategyKind, _sea: &SeaStateSpec) -> [Option<f64>; 2] {
        [None, None]
    }

    /// Mean wave power flux per metre of crest of the sea state, W/m. The default is deep
    /// water with ρ = 1025 kg/m³, g = 9.81 m/s²: J = ρg²H²T/(32π) (regular),
    /// J = ρg²Hs²Te/(64π) (irregular, exact for any spectrum given Te = m₋₁/m₀).
    fn wave_power_flux(&self, sea: &SeaStateSpec) -> f64 {
        deep_water_flux(1025.0, 9.81, sea)
    }

    /// What the study's radiation model is worth where it is used (the power check of
    /// `simulation::fit_check` over the grid's band, and the cells whose own band it misses),
    /// for the summary; `None` without one.
    fn radiation_fit_note(&self, _study: &Study) -> Option<String> {
        None
    }
}

/// Deep-water wave power flux, W/m (see [`CellEvaluator::wave_power_flux`]).
pub fn deep_water_flux(rho: f64, g: f64, sea: &SeaStateSpec) -> f64 {
    match *sea {
        SeaStateSpec::Regular { height, period } => {
            rho * g * g * height * height * period / (32.0 * std::f64::consts::PI)
        }
        SeaStateSpec::Irregular { hs, te, .. } => {
            rho * g * g * hs * hs * te / (64.0 * std::f64::consts::PI)
        }
    }
}

/// A cell whose buoy is fully submerged or out of the water for more than this fraction of
/// the averaged time is failed: the linear model (model.md section 3, thesis chapter 5) holds
/// only while the waterline is on the hull, so its power is not a result of the model. Brief
/// excursions at the crests of the largest waves of a record are kept (and noted in the
/// cell's message).
pub const OUTSIDE_VALIDITY_LIMIT: f64 = 0.05;

/// Whether a cell's evaluation succeeded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Evaluated (and tuned where asked).
    Ok,
    /// Failed: the message says why; the sweep went on.
    Failed,
}

impl Status {
    /// `ok` or `failed`.
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Failed => "failed",
        }
    }
    /// From [`Status::name`].
    pub fn parse(s: &str) -> Option<Status> {
        match s {
            "ok" => Some(Status::Ok),
            "failed" => Some(Status::Failed),
            _ => None,
        }
    }
}

/// One row of `cells.parquet`: a cell, its tuned parameters and what was measured.
#[derive(Debug, Clone, PartialEq)]
pub struct CellRecord {
    /// The cell's position.
    pub key: CellKey,
    /// Grid name.
    pub grid: String,
    /// Regular or irregular.
    pub wave_kind: GridKind,
    /// Hs (irregular) or H (regular), m.
    pub hs_m: f64,
    /// Te (irregular) or T (regular), s.
    pub te_s: f64,
    /// Tp (irregular) or T (regular), s.
    pub tp_s: f64,
    /// Strategy name.
    pub strategy: String,
    /// Seed (`None` for regular waves).
    pub seed: Option<u64>,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Damping used, N·s/m (by a latching or declutching strategy: while engaged).
    pub damping_n_s_per_m: Option<f64>,
    /// Latching threshold used, m.
    pub latch_threshold_m: Option<f64>,
    /// Latching duration used, s.
    pub latch_duration_s: Option<f64>,
    /// Planning horizon used (tuned or fixed) by a planned kind, s.
    pub horizon_s: Option<f64>,
    /// What the (best) evaluation measured; `None` for a failed cell.
    pub metrics: Option<CellMetrics>,
    /// Wave power flux, W/m.
    pub wave_power_flux_w_per_m: f64,
    /// Evaluations (simulations) made.
    pub evaluations: usize,
    /// Whether a tuned optimum sits on a bound (`None` when not tuned).
    pub on_bound: Option<bool>,
    /// Whether the tuned damping sits on a bound of its search (`None` when not tuned).
    pub damping_on_bound: Option<bool>,
    /// Whether the tuned threshold or duration sits on a bound (`None` when not tuned).
    pub control_on_bound: Option<bool>,
    /// Ok or failed.
    pub status: Status,
    /// Why it failed, or notes (empty when none).
    pub message: String,
}

impl CellRecord {
    /// The cell for a person: `iec H=2 T=8 phase_control seed 1` (no seed for regular waves).
    pub fn describe(&self) -> String {
        let seed = self.seed.map(|s| format!(" seed {s}")).unwrap_or_default();
        format!(
            "{} H={} T={} {}{seed}",
            self.grid, self.hs_m, self.te_s, self.strategy
        )
    }

    /// Capture width P/J, m, of the study's objective power.
    pub fn capture_width_m(&self, objective: Objective) -> Option<f64> {
        let p = self.metrics?.power(objective).ok()?;
        (self.wave_power_flux_w_per_m > 0.0).then(|| p / self.wave_power_flux_w_per_m)
    }
}

/// How to run a sweep.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    /// Which part of the grid.
    pub shard: Shard,
    /// Journal file (finished cells, one a line); `None` for none.
    pub journal: Option<PathBuf>,
    /// Take finished cells from the journal instead of recomputing them.
    pub resume: bool,
    /// Show the progress: a bar on a terminal, else plain lines ([`Progress`]).
    pub progress: bool,
    /// Stop after this many newly evaluated cells (for interrupting on purpose, e.g. tests).
    pub max_new_cells: Option<usize>,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            shard: Shard::ALL,
            journal: None,
            resume: false,
            progress: false,
            max_new_cells: None,
        }
    }
}

/// Runs the cells of `opts.shard`, returns their records sorted by key (journalled ones
/// included). The work runs on the current rayon pool (use `ThreadPool::install` to choose).
pub fn run_sweep<E: CellEvaluator>(
    study: &Study,
    evaluator: &E,
    opts: &SweepOptions,
) -> Result<Vec<CellRecord>> {
    run_sweep_until(study, evaluator, opts, &AtomicBool::new(false))
}

/// [`run_sweep`] that starts no new sea state once `stop` is set (an interrupt from a caller
/// that cannot kill the process, e.g. the Python binding's Ctrl-C): the sea states already
/// running finish and are journalled, and the records returned are those finished, so a
/// caller that saw `stop` set must not take them for the whole shard.
pub fn run_sweep_until<E: CellEvaluator>(
    study: &Study,
    evaluator: &E,
    opts: &SweepOptions,
    stop: &AtomicBool,
) -> Result<Vec<CellRecord>> {
    let cells = opts.shard.select(study.cells());
    let (done, journal) = match &opts.journal {
        Some(path) => {
            let (done, j) = Journal::open(path, &study.inputs, opts.resume)?;
            (done, Some(Mutex::new(j)))
        }
        None => (BTreeMap::new(), None),
    };
    let mut todo: Vec<&Cell> = cells
        .iter()
        .filter(|c| !done.contains_key(&c.key))
        .collect();
    if let Some(n) = opts.max_new_cells {
        todo.truncate(n);
    }
    let bar = Progress::new(todo.len(), opts.progress);
    let journal_error: Mutex<Option<Error>> = Mutex::new(None);
    // One task per sea state: its preparations (the wave record and excitation of each seed)
    // are shared by its strategies, and a tuned strategy's parameters, tuned on the first
    // seed, by its later seeds. Each cell's result depends only on the cell, never on the
    // grouping, the order or the thread.
    let mut groups: BTreeMap<(usize, usize, usize), Vec<&Cell>> = BTreeMap::new();
    for c in &todo {
        groups
            .entry((c.key.grid, c.key.i_height, c.key.i_period))
            .or_default()
            .push(c);
    }
    // Longest first, so that no long task starts last while the other workers idle: a run
    // takes steps in proportion to the waves it meets, so the shortest periods go first.
    let mut groups: Vec<Vec<&Cell>> = groups.into_values().collect();
    groups.sort_by(|a, b| a[0].sea.period().total_cmp(&b[0].sea.period()));
    let fresh: Mutex<Vec<CellRecord>> = Mutex::new(Vec::with_capacity(todo.len()));
    let finished = |rec: CellRecord| {
        if let Some(j) = &journal {
            let res = j
                .lock()
                .map_err(|_| Error::numerical("journal lock poisoned"))
                .and_then(|mut j| j.append(&rec));
            if let Err(e) = res
                && let Ok(mut slot) = journal_error.lock()
            {
                slot.get_or_insert(e);
            }
        }
        bar.inc();
        if let Ok(mut v) = fresh.lock() {
            v.push(rec);
        }
    };
    groups.par_iter().for_each(|group| {
        if !stop.load(Ordering::Relaxed) {
            evaluate_sea_state(study, evaluator, group, &finished);
        }
    });
    bar.finish();
    if let Some(e) = journal_error.into_inner().ok().flatten() {
        return Err(e);
    }
    let wanted: std::collections::BTreeSet<CellKey> = cells.iter().map(|c| c.key).collect();
    let mut all: BTreeMap<CellKey, CellRecord> = done
        .into_iter()
        .filter(|(k, _)| wanted.contains(k))
        .collect();
    for r in fresh.into_inner().unwrap_or_else(|e| e.into_inner()) {
        all.insert(r.key, r);
    }
    Ok(all.into_values().collect())
}

/// The tuning search of a strategy in a cell, in the parameter's own unit.
fn tune_spec(strategy: &StrategySpec, sea: &SeaStateSpec) -> Option<TuneSpec> {
    let ParamSpec::Tuned {
        lower,
        upper,
        scale,
        max_evaluations,
        tolerance,
    } = strategy.param
    else {
        return None;
    };
    let s = match scale {
        BoundScale::Absolute => 1.0,
        BoundScale::HalfHeight => 0.5 * sea.height(),
        BoundScale::Period => sea.period(),
    };
    Some(TuneSpec {
        lower: lower * s,
        upper: upper * s,
        log: strategy.kind == StrategyKind::LinearDamping,
        max_evaluations,
        tolerance,
    })
}

/// The strategy with parameter `x` and, for a switching kind, the damping `b` while engaged
/// (`None`: the PTO's); a planned kind's parameter is its horizon, its other settings the
/// strategy's own ([`crate::study::plan_keys`]).
fn params_of(strategy: &StrategySpec, x: f64, b: Option<f64>) -> Params {
    match strategy.kind {
        StrategyKind::None => Strategy::None,
        StrategyKind::LinearDamping => Strategy::LinearDamping {
            damping_n_s_per_m: x,
        },
        StrategyKind::LatchThreshold => Strategy::LatchThreshold {
            threshold_m: Some(x),
            rule: Default::default(),
            damping_n_s_per_m: b,
        },
        StrategyKind::LatchDuration => Strategy::LatchDuration {
            duration_s: x,
            damping_n_s_per_m: b,
        },
        StrategyKind::DeclutchDuration => Strategy::DeclutchDuration {
            duration_s: x,
            damping_n_s_per_m: b,
        },
        StrategyKind::LatchPredictive => strategy.plan.predictive(x.is_finite().then_some(x), b),
        StrategyKind::LatchOptimal => strategy.plan.optimal(x.is_finite().then_some(x), b),
    }
}

/// Where a joint tuning starts, and the first simplex's step: the evaluator's estimate of
/// the optimum ([`CellEvaluator::optimum_estimate`]) where it has one, else the middle of
/// the control parameter's span and the ideal PTO's damping (the fixed-damping point;
/// clamped into the search), or the geometric middle of the damping's span; steps of
/// [`ESTIMATE_STEP`] from an estimated control parameter, else of a quarter span.
fn joint_start(
    study: &Study,
    control: &TuneSpec,
    damping: &TuneSpec,
    estimate: [Option<f64>; 2],
) -> ([f64; 2], f64) {
    let b = match &study.device.pto {
        crate::simulation::PtoConfig::Ideal(p) => p.damping_n_s_per_m,
        _ => (damping.lower * damping.upper).sqrt(),
    };
    let start = [
        estimate[0].unwrap_or(0.5 * (control.lower + control.upper)),
        estimate[1].unwrap_or(b),
    ];
    let step = if estimate[0].is_some() {
        ESTIMATE_STEP
    } else {
        0.25
    };
    (start, step)
}

/// The first simplex's step (a fraction of each span) from an estimated optimum: on the
/// north-sea grid's sea states, 0.15 from the estimates reaches 1 % of the best known power
/// in fewer simulations than a quarter span does, and 0.1 stops early on flat patches far
/// from the optimum (docs/study-file.md).
pub const ESTIMATE_STEP: f64 = 0.15;

/// What a cell's tuning (or its one evaluation) gave: its parameters, what was measured
/// there, the evaluations made, and whether the control parameter and the damping sit on a
/// bound of their search (`None` where not tuned). The error is the record's message.
pub(crate) type Outcome =
    std::result::Result<(Params, CellMetrics, usize, [Option<bool>; 2]), String>;

/// The cell of the study's first seed that `cell`'s tuned parameters come from: `None` when
/// its strategy is not tuned or `cell` is on the first seed. A strategy is tuned once per sea
/// state, on the first seed's record, and run with those parameters on the other seeds: the
/// setting is the sea state's (as a controller tuned on past records would use it), and the
/// later seeds measure it on records it was not tuned on.
fn tuning_cell(study: &Study, cell: &Cell) -> Option<Cell> {
    let tuned = tune_spec(&study.strategies[cell.key.strategy], &cell.sea).is_some();
    (tuned && cell.key.i_seed > 0).then(|| Cell {
        key: CellKey {
            i_seed: 0,
            ..cell.key
        },
        sea: cell.sea,
        seed: study.seeds.first().copied(),
    })
}

/// Evaluates (and tunes) one cell, as the sweep does (a later seed's tuned strategy is tuned
/// on the first seed's record); never fails: a failure is a record with its reason.
pub fn evaluate_cell<E: CellEvaluator>(study: &Study, evaluator: &E, cell: &Cell) -> CellRecord {
    let records = Mutex::new(Vec::new());
    evaluate_sea_state(study, evaluator, &[cell], &|r| {
        if let Ok(mut v) = records.lock() {
            v.push(r);
        }
    });
    let mut records = records.into_inner().unwrap_or_else(|e| e.into_inner());
    debug_assert_eq!(records.len(), 1);
    records.swap_remove(0)
}

/// Evaluates the cells of one sea state (any strategies and seeds), handing each record to
/// `done` as soon as it is made. Each tuned strategy is tuned once, on the first seed (see
/// [`tuning_cell`]), also where only its later seeds are asked for (a shard, a resumed run);
/// each seed's record is prepared when its cells run and dropped when they are done, so that
/// a sea state of many seeds holds a few records at a time, never all of them.
fn evaluate_sea_state<E: CellEvaluator>(
    study: &Study,
    evaluator: &E,
    group: &[&Cell],
    done: &(dyn Fn(CellRecord) + Sync),
) {
    let mut seeds: BTreeMap<usize, Vec<&Cell>> = BTreeMap::new();
    // Per tuned strategy with a later seed asked for: the first seed's cell it is tuned on.
    let mut firsts: BTreeMap<usize, Cell> = BTreeMap::new();
    for c in group {
        seeds.entry(c.key.i_seed).or_default().push(c);
        if let Some(first) = tuning_cell(study, c) {
            firsts.entry(c.key.strategy).or_insert(first);
        }
    }
    let finish = |c: &Cell, prepared: &Result<E::Prepared>, outcome: Outcome| {
        let mut rec = record(study, evaluator, c, outcome);
        if let Some(n) = prepared.as_ref().ok().and_then(|p| evaluator.note(p)) {
            if !rec.message.is_empty() {
                rec.message.push_str("; ");
            }
            rec.message.push_str(&n);
        }
        done(rec);
    };
    // The first seed: the tunings the later seeds use, and its own cells (a tuned strategy's
    // cell there is its tuning).
    let first_cells = seeds.remove(&0).unwrap_or_default();
    let tunings: BTreeMap<usize, Outcome> =
        match first_cells.first().copied().or(firsts.values().next()) {
            None => BTreeMap::new(),
            Some(c0) => {
                let prepared = evaluator.prepare(study, c0);
                let tunings: BTreeMap<usize, Outcome> = firsts
                    .par_iter()
                    .map(|(&s, first)| (s, outcome_of(study, evaluator, first, &prepared)))
                    .collect();
                first_cells.par_iter().for_each(|c| {
                    let outcome = match tunings.get(&c.key.strategy) {
                        Some(t) => t.clone(),
                        None => outcome_of(study, evaluator, c, &prepared),
                    };
                    finish(c, &prepared, outcome);
                });
                tunings
            }
        };
    seeds.into_par_iter().for_each(|(_, cells)| {
        let prepared = evaluator.prepare(study, cells[0]);
        cells.par_iter().for_each(|c| {
            let outcome = match tunings.get(&c.key.strategy) {
                Some(t) => at_tuned(study, evaluator, c, &prepared, t),
                None => outcome_of(study, evaluator, c, &prepared),
            };
            finish(c, &prepared, outcome);
        });
    });
}

/// A later seed's run at the parameters `tuning` found on the first seed (one evaluation).
fn at_tuned<E: CellEvaluator>(
    study: &Study,
    evaluator: &E,
    cell: &Cell,
    prepared: &Result<E::Prepared>,
    tuning: &Outcome,
) -> Outcome {
    let first = study.seeds.first().copied().unwrap_or_default();
    let (params, _, _, on_bound) = tuning
        .as_ref()
        .map_err(|e| format!("tuning on seed {first}: {e}"))?;
    let prepared = prepared
        .as_ref()
        .map_err(|e| format!("preparing the sea state: {e}"))?;
    let m = evaluator
        .evaluate(prepared, cell, params)
        .map_err(|e| e.to_string())?;
    m.power(study.objective).map_err(|e| e.to_string())?;
    if m.outside_validity_fraction > OUTSIDE_VALIDITY_LIMIT {
        // A tuned optimum in a large sea often sits at the limit of the linear model's
        // validity, which the later record may cross: that record is tuned on its own.
        return tune(study, evaluator, cell, prepared).map(|(p, m, n, b)| (p, m, n + 1, b));
    }
    Ok((*params, m, 1, *on_bound))
}

/// [`tune`] on a preparation that may have failed.
fn outcome_of<E: CellEvaluator>(
    study: &Study,
    evaluator: &E,
    cell: &Cell,
    prepared: &Result<E::Prepared>,
) -> Outcome {
    let prepared = prepared
        .as_ref()
        .map_err(|e| format!("preparing the sea state: {e}"))?;
    tune(study, evaluator, cell, prepared)
}

/// Tunes a cell's strategy on its own record where it is tuned, else evaluates it once.
fn tune<E: CellEvaluator>(
    study: &Study,
    evaluator: &E,
    cell: &Cell,
    prepared: &E::Prepared,
) -> Outcome {
    let strategy = &study.strategies[cell.key.strategy];
    let objective = study.objective;
    match (
        &strategy.param,
        tune_spec(strategy, &cell.sea),
        strategy.joint_damping,
    ) {
        (
            ParamSpec::Tuned {
                max_evaluations,
                tolerance,
                ..
            },
            Some(spec),
            Some((lo, hi)),
        ) => {
            let damping = TuneSpec {
                lower: lo,
                upper: hi,
                log: true,
                ..spec
            };
            let estimate = evaluator.optimum_estimate(strategy.kind, &cell.sea);
            let (start, step) = joint_start(study, &spec, &damping, estimate);
            let joint = JointSpec {
                axes: [spec, damping],
                start,
                step,
                max_evaluations: *max_evaluations,
                tolerance: *tolerance,
            };
            let mut eval = |x: f64, b: f64| {
                let m = evaluator.evaluate(prepared, cell, &params_of(strategy, x, Some(b)))?;
                Ok((m.tuning_score(objective)?, m))
            };
            maximise_joint(&joint, &mut eval).map(|o| {
                (
                    params_of(strategy, o.params[0], Some(o.params[1])),
                    o.best,
                    o.evaluations,
                    [Some(o.on_bound[0]), Some(o.on_bound[1])],
                )
            })
        }
        (_, Some(spec), _) => {
            let mut eval = |x: f64| {
                let m = evaluator.evaluate(prepared, cell, &params_of(strategy, x, None))?;
                Ok((m.tuning_score(objective)?, m))
            };
            maximise(&spec, &mut eval).map(|o| {
                let on = Some(o.on_bound);
                let on_bound = if strategy.kind == StrategyKind::LinearDamping {
                    [None, on]
                } else {
                    [on, None]
                };
                (
                    params_of(strategy, o.param, None),
                    o.best,
                    o.evaluations,
                    on_bound,
                )
            })
        }
        (param, None, _) => {
            let params = match *param {
                ParamSpec::Nothing => Strategy::None,
                ParamSpec::Fixed(v) => params_of(strategy, v, None),
                ParamSpec::Rule(rule) => Strategy::LatchThreshold {
                    threshold_m: None,
                    rule,
                    damping_n_s_per_m: None,
                },
                ParamSpec::Tuned { .. } => params_of(strategy, f64::NAN, None),
            };
            evaluator
                .evaluate(prepared, cell, &params)
                .and_then(|m| m.power(objective).map(|_| (params, m, 1, [None, None])))
        }
    }
    .map_err(|e| e.to_string())
}
