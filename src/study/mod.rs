//! Studies: a TOML study file (`docs/study-file.md`) → a validated [`Study`] → a parallel
//! sweep over sea state × strategy × seed with per-cell tuning → power matrices and AEP.
//!
//! ```no_run
//! use wecstudy::study::{Study, sweep::{run_sweep, SweepOptions}};
//! # fn demo(evaluator: &impl wecstudy::study::CellEvaluator) -> wecstudy::Result<()> {
//! let study = Study::load("studies/north_sea.toml".as_ref())?; // fails before any simulation
//! let records = run_sweep(&study, evaluator, &SweepOptions::default())?;
//! # Ok(()) }
//! ```
//!
//! The pieces: [`schema`] (the file as written), `validate` (its sections checked), [`grid`] (sea states and cells),
//! [`occurrence`] (Haver–Nyhus scatter), [`plan_keys`] (the planned kinds' own keys), [`tuning`] (argmin Brent, Nelder–Mead), [`bounds`]
//! (Falnes and Budal limits of each cell), [`sweep`] (rayon,
//! journal, shards), [`matrix`] (power matrices, ratios, AEP).

pub mod bounds;
pub mod evaluator;
pub mod grid;
pub mod journal;
pub mod matrix;
pub mod occurrence;
pub mod plan_keys;
pub mod progress;
pub mod provenance;
pub mod records;
pub mod schema;
pub mod shards;
pub mod sweep;
pub mod tuning;
mod validate;

use std::path::{Path, PathBuf};

use crate::simulation::config::{DeviceConfig, SimulationConfig};
use crate::waves::SpectrumShape;
use crate::{Error, Result};
use grid::{Cell, Grid};
use schema::{BoundScale, GridKind, Objective, StrategyKind, StudyFile};
use validate::Ctx;

pub use sweep::{CellEvaluator, CellMetrics, CellRecord, Params, Status};

pub use crate::control::ThresholdRule;

/// How a strategy's parameter is set in each cell.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamSpec {
    /// The strategy has no parameter (`none`).
    Nothing,
    /// A fixed value (N·s/m, m or s).
    Fixed(f64),
    /// A threshold from a rule, computed by the evaluator from the device's T_N.
    Rule(ThresholdRule),
    /// Tuned in each cell.
    Tuned {
        /// Lower bound, in the strategy's unit times `scale`.
        lower: f64,
        /// Upper bound.
        upper: f64,
        /// What the bounds multiply.
        scale: BoundScale,
        /// Evaluations budget.
        max_evaluations: usize,
        /// Tolerance (see [`tuning::TuneSpec`]).
        tolerance: f64,
    },
}

/// A validated strategy.
#[derive(Debug, Clone, PartialEq)]
pub struct StrategySpec {
    /// Its name in the results.
    pub name: String,
    /// What it is.
    pub kind: StrategyKind,
    /// How its parameter is chosen.
    pub param: ParamSpec,
    /// Bounds (N·s/m) of a switching strategy's damping tuned jointly with `param`
    /// (`tune.damping_n_s_per_m`); `None`: it uses the PTO's damping.
    pub joint_damping: Option<(f64, f64)>,
    /// A planned kind's own settings (predictor, AR order and window, planning steps), the
    /// same in every cell; the defaults for every other kind.
    pub plan: plan_keys::PlanKeys,
}

/// A validated `[site]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Site {
    /// Name for the summary.
    pub name: String,
    /// The joint model.
    pub model: occurrence::HaverNyhus,
    /// Index of the grid the occurrence is binned on.
    pub grid: usize,
    /// Hours per year.
    pub hours_per_year: f64,
}

/// A study, validated: everything a sweep needs, checked before any simulation.
#[derive(Debug, Clone)]
pub struct Study {
    /// The study file's path as given.
    pub file: String,
    /// The file's text (kept for metadata).
    pub text: String,
    /// SHA-256 of the text, hex.
    pub hash: String,
    /// Every file the study reads with its SHA-256: the study file first, then the BEM
    /// data's files ([`provenance`]).
    pub inputs: Vec<provenance::Input>,
    /// Name (results go to `output_dir/name`).
    pub name: String,
    /// Description.
    pub description: String,
    /// The study's own output folder, `<output_dir>/<name>`.
    pub output_dir: PathBuf,
    /// Mechanical or electrical power.
    pub objective: Objective,
    /// Width for the capture-width ratio, m.
    pub characteristic_width_m: f64,
    /// The device (`[device]`, or the built-in buoy).
    pub device: DeviceConfig,
    /// 1-based line of `[device]` in the file (for errors about it; 1 when absent).
    pub device_line: usize,
    /// The numerics of each run (`[simulation]`); `seed` is set per cell, series are not kept.
    pub simulation: SimulationConfig,
    /// Spectral shape.
    pub spectrum: SpectrumShape,
    /// Te/Tp of the spectrum.
    pub te_over_tp: f64,
    /// Seeds.
    pub seeds: Vec<u64>,
    /// Grids.
    pub grids: Vec<Grid>,
    /// Strategies.
    pub strategies: Vec<StrategySpec>,
    /// Site for the AEP.
    pub site: Option<Site>,
    /// Ratio matrix: (numerator, denominator) strategy indices.
    pub ratio: Option<(usize, usize)>,
}

impl Study {
    /// Reads and validates a study file (the spectrum's Te/Tp from [`crate::waves::te_over_tp`]).
    /// Errors name the file, line and key.
    pub fn load(path: &Path) -> Result<Study> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::file(&file, format!("cannot read: {e}")))?;
        Study::parse(&text, &file)
    }

    /// Validates a study file's text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Study> {
        let raw = StudyFile::parse(text, file)?;
        let cx = Ctx { text, file };
        let name = raw.study.name.get_ref().trim().to_string();
        if !is_file_name(&name) {
            return cx.err(
                raw.study.name.span(),
                "study.name",
                format!(
                    "must be 1 to {MAX_NAME_LEN} letters, digits, `_` or `-` (it names a folder)"
                ),
            );
        }
        let characteristic_width_m = cx.positive(
            &raw.study.characteristic_width_m,
            "study.characteristic_width_m",
        )?;

        let w = &raw.waves;
        let spectrum = match w.spectrum.get_ref().as_str() {
            "jonswap" => {
                let g = *w.gamma.get_ref();
                if !(g.is_finite() && (1.0..=20.0).contains(&g)) {
                    return cx.err(
                        w.gamma.span(),
                        "waves.gamma",
                        format!("must be in [1, 20], got {g}"),
                    );
                }
                SpectrumShape::jonswap(g)
            }
            "pierson_moskowitz" => SpectrumShape::PiersonMoskowitz,
            other => {
                return cx.err(
                    w.spectrum.span(),
                    "waves.spectrum",
                    format!("`{other}`: expected `jonswap` or `pierson_moskowitz`"),
                );
            }
        };
        if w.seeds.get_ref().is_empty() {
            return cx.err(
                w.seeds.span(),
                "waves.seeds",
                "is empty: give at least one seed",
            );
        }
        let mut seen = std::collections::BTreeSet::new();
        if let Some(s) = w.seeds.get_ref().iter().find(|s| !seen.insert(**s)) {
            return cx.err(
                w.seeds.span(),
                "waves.seeds",
                format!("seed {s} appears twice"),
            );
        }
        let (simulation, simulation_line) = match &raw.simulation {
            Some(sim) => (
                sim.get_ref().clone(),
                schema::line_of(text, sim.span().start),
            ),
            None => (SimulationConfig::default(), 1),
        };
        if let Some(sim) = &raw.simulation {
            // `seed` and `keep_series` belong to the study, not to one run.
            let doc: toml::Table = toml::from_str(text).unwrap_or_default();
            if let Some(t) = doc.get("simulation").and_then(|v| v.as_table()) {
                for k in ["seed", "keep_series"] {
                    if t.contains_key(k) {
                        let why = if k == "seed" {
                            "seeds are listed in `[waves] seeds`"
                        } else {
                            "a sweep keeps no time series"
                        };
                        return cx.err(
                            sim.span(),
                            &format!("simulation.{k}"),
                            format!("is set by the study: {why}"),
                        );
                    }
                }
            }
        }
        simulation
            .validate()
            .map_err(|e| Error::parse(file, simulation_line, e))?;
        let (device, device_line) = match &raw.device {
            Some(d) => (d.get_ref().clone(), schema::line_of(text, d.span().start)),
            None => (DeviceConfig::default(), 1),
        };
        device
            .validate()
            .map_err(|e| Error::parse(file, device_line, e))?;
        let device = resolve_hydro(device, text, file, device_line)?;
        let grids = cx.grids(&raw)?;
        let strategies = cx.strategies(&raw, &device)?;

        let site = cx.site(&raw, &grids)?;

        let ratio = cx.ratio(&raw, &strategies)?;

        let has_irregular = grids.iter().any(|g| g.kind == GridKind::Irregular);
        let te_over_tp = if has_irregular {
            crate::waves::te_over_tp(&spectrum)?
        } else {
            1.0
        };
        if !(te_over_tp.is_finite() && te_over_tp > 0.0 && te_over_tp <= 1.0) {
            return Err(Error::numerical(format!(
                "Te/Tp of the spectrum came out as {te_over_tp}"
            )));
        }

        let hash = provenance::sha256_hex(text.as_bytes());
        let mut inputs = vec![provenance::Input {
            path: file.to_string(),
            sha256: hash.clone(),
        }];
        for f in provenance::hydro_files(&device.hydro) {
            inputs.push(provenance::Input::of_file(&f)?);
        }
        if let Some(m) = &device.hull.mesh {
            inputs.push(provenance::Input::of_file(Path::new(m))?);
        }
        Ok(Study {
            file: file.to_string(),
            text: text.to_string(),
            hash,
            inputs,
            output_dir: PathBuf::from(&raw.study.output_dir).join(&name),
            name,
            description: raw.study.description.clone(),
            objective: raw.study.objective,
            characteristic_width_m,
            device,
            device_line,
            simulation,
            spectrum,
            te_over_tp,
            seeds: w.seeds.get_ref().clone(),
            grids,
            strategies,
            site,
            ratio,
        })
    }

    /// All cells of the study, sorted by key.
    pub fn cells(&self) -> Vec<Cell> {
        grid::cells(
            &self.grids,
            self.strategies.len(),
            &self.seeds,
            self.te_over_tp,
        )
    }
}

/// The longest study, grid or strategy name: a results file is named by a grid and a
/// strategy together (`capture_width_<grid>_<strategy>.parquet`, and its temporary name
/// `.<that>.tmp-<pid>`), which must stay under the 255 bytes a file name may have.
pub const MAX_NAME_LEN: usize = 64;

/// Whether `name` can name a file of the results: 1 to [`MAX_NAME_LEN`] letters, digits, `_`
/// or `-` (no separator, no `..`).
fn is_file_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= MAX_NAME_LEN
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

/// Checks that a file hydrodynamic source can be read, before any simulation, and makes a
/// relative path relative to the study file's folder. Built-in sources pass unchanged.
fn resolve_hydro(
    mut device: DeviceConfig,
    text: &str,
    file: &str,
    device_line: usize,
) -> Result<DeviceConfig> {
    // The line of `hydro = …` inside [device].
    let line = text
        .lines()
        .enumerate()
        .skip(device_line.saturating_sub(1))
        .find(|(_, l)| l.trim_start().starts_with("hydro") && l.contains('='))
        .map(|(i, _)| i + 1)
        .unwrap_or(device_line);
    device.hydro = resolve_hydro_source(&device.hydro, file)
        .map_err(|e| Error::parse(file, line, format!("`device.hydro`: {e}")))?;
    if let Some(m) = &device.hull.mesh {
        let line = text
            .lines()
            .enumerate()
            .skip(device_line.saturating_sub(1))
            .find(|(_, l)| l.trim_start().starts_with("mesh") && l.contains('='))
            .map(|(i, _)| i + 1)
            .unwrap_or(device_line);
        device.hull.mesh = Some(
            crate::simulation::hull::resolve_mesh_path(m, file)
                .map_err(|e| Error::parse(file, line, format!("`device.hull.mesh`: {e}")))?,
        );
    }
    Ok(device)
}

/// Where `device.hydro = src` of the study file `study_file` points: a relative path is
/// relative to the study file's folder (`docs/study-file.md`); built-in sources pass
/// unchanged. Checks the file can be opened; the error says what is wrong with it. The one
/// resolution of `sweep`, `merge` and `simulate`.
pub fn resolve_hydro_source(src: &str, study_file: &str) -> std::result::Result<String, String> {
    const EXPECTED: &str = "use \"builtin\", a WAMIT .out, .1/.3/.hst (or their stem), a \
                            Capytaine .nc, an AQWA .AH1, or a NEMOH run folder (with Nemoh.cal)";
    let src = src.trim();
    if src == "builtin" || src.starts_with("builtin:") {
        return Ok(src.to_string());
    }
    let base = Path::new(study_file).parent().unwrap_or(Path::new(""));
    let p = Path::new(src);
    let p = if p.is_relative() {
        base.join(p)
    } else {
        p.to_path_buf()
    };
    if p.is_dir() {
        if p.join("Nemoh.cal").is_file() {
            return Ok(p.display().to_string());
        }
        return Err(format!(
            "{} is a directory, not a hydrodynamic data file; {EXPECTED}",
            p.display()
        ));
    }
    // A FIFO would block the read, a device never end it (see crate::input_file).
    if std::fs::metadata(&p).is_ok_and(|m| !m.is_file()) {
        return Err(format!(
            "{} is not a regular file (a device, a FIFO or a socket): give the data file itself",
            p.display()
        ));
    }
    // A WAMIT stem names `<stem>.1` / `<stem>.out` beside it.
    let candidates = [
        p.clone(),
        PathBuf::from(format!("{}.1", p.display())),
        PathBuf::from(format!("{}.out", p.display())),
    ];
    match candidates.iter().find(|c| c.is_file()) {
        Some(c) => match std::fs::File::open(c) {
            Ok(_) => Ok(p.display().to_string()),
            Err(e) => Err(format!("cannot read {}: {e}", c.display())),
        },
        None => Err(format!(
            "{} does not exist (nor .1/.out beside it); {EXPECTED}",
            p.display()
        )),
    }
}
