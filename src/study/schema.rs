//! The study file's TOML schema (see `docs/study-file.md`): strict serde structs
//! (`deny_unknown_fields`), with spans kept on the values that are validated
//! afterwards so that every error names the key and the line.
//!
//! ```
//! use wecstudy::study::schema::StudyFile;
//! let text = "[study]\nname = \"x\"\n[study.unknown]\n";
//! let err = StudyFile::parse(text, "x.toml").unwrap_err().to_string();
//! assert!(err.starts_with("x.toml:3:"), "{err}");
//! ```

use serde::Deserialize;
use toml::Spanned;

use crate::simulation::config::{DeviceConfig, SimulationConfig};
use crate::{Error, Result};

/// The whole study file, as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// `[study]`: name, output folder, objective.
    pub study: StudySection,
    /// `[device]`: the device (hydrodynamic source, buoy, PTO, drag); absent: the built-in buoy.
    #[serde(default)]
    pub device: Option<Spanned<DeviceConfig>>,
    /// `[simulation]`: record duration, ramp, transient, tolerances, wave components
    /// (`seed` and `keep_series` are set by the study: seeds come from `[waves] seeds`).
    #[serde(default)]
    pub simulation: Option<Spanned<SimulationConfig>>,
    /// `[waves]`: spectrum and seeds.
    pub waves: WavesSection,
    /// `[[grid]]`: the sea-state grids (irregular Hs × Te, or regular H × T).
    #[serde(default)]
    pub grid: Vec<Spanned<GridSection>>,
    /// `[[strategy]]`: the control strategies to compare, each tuned or fixed.
    #[serde(default)]
    pub strategy: Vec<Spanned<StrategySection>>,
    /// `[site]`: the scatter diagram used for the AEP.
    #[serde(default)]
    pub site: Option<Spanned<SiteSection>>,
}

/// `[study]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySection {
    /// The study's name: results go to `<output_dir>/<name>/`.
    pub name: Spanned<String>,
    /// A sentence for people reading the results.
    #[serde(default)]
    pub description: String,
    /// Output folder (relative to the current directory), default `results`.
    #[serde(default = "default_output_dir")]
    pub output_dir: String,
    /// What tuning maximises and what the matrices report: `mechanical` or `electrical` mean power.
    #[serde(default)]
    pub objective: Objective,
    /// Width the capture width is divided by for the capture-width ratio, m (the buoy's diameter).
    pub characteristic_width_m: Spanned<f64>,
    /// The ratio matrix: `[numerator, denominator]` strategy names (default: the first latching
    /// strategy over the first linear-damping strategy, when both exist).
    #[serde(default)]
    pub ratio: Option<Spanned<Vec<String>>>,
}

fn default_output_dir() -> String {
    "results".to_string()
}

/// What the tuning maximises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// Mean mechanical power absorbed by the PTO, P = F ẋ [3.13, 3.14].
    #[default]
    Mechanical,
    /// Mean electrical power out of the generators.
    Electrical,
}

impl Objective {
    /// The name used in files and metadata.
    pub fn name(self) -> &'static str {
        match self {
            Objective::Mechanical => "mechanical",
            Objective::Electrical => "electrical",
        }
    }
}

/// `[waves]`: how each sea state is turned into a record.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WavesSection {
    /// Spectral shape of irregular grids: `jonswap` (γ below) or `pierson_moskowitz` (γ = 1).
    #[serde(default = "default_spectrum")]
    pub spectrum: Spanned<String>,
    /// JONSWAP peak enhancement γ (≥ 1), default 3.3.
    #[serde(default = "default_gamma")]
    pub gamma: Spanned<f64>,
    /// Seeds of the random phases, one run per seed per irregular sea state.
    #[serde(default = "default_seeds")]
    pub seeds: Spanned<Vec<u64>>,
}

fn default_spectrum() -> Spanned<String> {
    Spanned::new(0..0, "jonswap".to_string())
}
fn default_gamma() -> Spanned<f64> {
    Spanned::new(0..0, 3.3)
}
fn default_seeds() -> Spanned<Vec<u64>> {
    Spanned::new(0..0, vec![1])
}

/// Whether a grid holds regular waves (H, T) or irregular sea states (Hs, Te).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GridKind {
    /// Irregular sea states from the `[waves]` spectrum: `hs_m` × `te_s`.
    Irregular,
    /// Regular waves: `height_m` × `period_s`.
    Regular,
}

/// `[[grid]]`: one sea-state grid.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSection {
    /// The grid's name (file names and the `grid` column).
    pub name: String,
    /// `irregular` or `regular`.
    pub kind: GridKind,
    /// Significant wave heights, m (irregular grids).
    #[serde(default)]
    pub hs_m: Option<Spanned<Axis>>,
    /// Energy periods Te = m₋₁/m₀, s (irregular grids).
    #[serde(default)]
    pub te_s: Option<Spanned<Axis>>,
    /// Wave heights, m (regular grids).
    #[serde(default)]
    pub height_m: Option<Spanned<Axis>>,
    /// Wave periods, s (regular grids).
    #[serde(default)]
    pub period_s: Option<Spanned<Axis>>,
}

/// A list of values, or an evenly spaced range `{ start, stop, step }` (both ends included).
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum Axis {
    /// Explicit values.
    List(Vec<f64>),
    /// `start, start + step, …, stop`.
    Range(RangeAxis),
}

/// An evenly spaced range with both ends included.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RangeAxis {
    /// First value.
    pub start: f64,
    /// Last value (included when it falls on the step, to 1e-9 relative).
    pub stop: f64,
    /// Spacing, > 0.
    pub step: f64,
}

pub use crate::control::StrategyKind;
use crate::control::predictor::PredictorKind;

/// `[[strategy]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StrategySection {
    /// Name in the results (`strategy` column, file names).
    pub name: String,
    /// `none`, `linear_damping`, `latch_threshold`, `latch_duration`, `declutch_duration`,
    /// `latch_predictive` or `latch_optimal`.
    pub kind: StrategyKind,
    /// Threshold rule of `latch_threshold` when not tuned: `thesis` [2.60] or `timing`.
    #[serde(default)]
    pub rule: Option<Spanned<String>>,
    /// A fixed damping, N·s/m (`linear_damping` without `tune`).
    #[serde(default)]
    pub damping_n_s_per_m: Option<Spanned<f64>>,
    /// A fixed threshold, m (`latch_threshold` without `tune` and without `rule`).
    #[serde(default)]
    pub threshold_m: Option<Spanned<f64>>,
    /// A fixed latching or declutching duration, s (`latch_duration`, `declutch_duration`
    /// without `tune`).
    #[serde(default)]
    pub duration_s: Option<Spanned<f64>>,
    /// A fixed planning horizon, s (`latch_predictive`, `latch_optimal` without `tune`).
    #[serde(default)]
    pub horizon_s: Option<Spanned<f64>>,
    /// Where `latch_predictive`'s forecast comes from: `ar` (default), `kalman`, `perfect`.
    #[serde(default)]
    pub predictor: Option<Spanned<PredictorKind>>,
    /// `latch_predictive`'s AR order (default 12, on samples T/12 apart).
    #[serde(default)]
    pub order: Option<Spanned<usize>>,
    /// `latch_predictive`'s past window the AR model is fitted on, s (default 30 T).
    #[serde(default)]
    pub window_s: Option<Spanned<f64>>,
    /// `latch_optimal`'s planning grid steps per wave period (default 64).
    #[serde(default)]
    pub steps_per_period: Option<Spanned<f64>>,
    /// Tune the strategy's parameter per sea state within bounds.
    #[serde(default)]
    pub tune: Option<Spanned<TuneSection>>,
}

/// What the tuning bounds are relative to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundScale {
    /// Bounds in the parameter's own unit.
    #[default]
    Absolute,
    /// Bounds multiply H/2 (Hs/2 in irregular seas): natural for a threshold, [2.60].
    HalfHeight,
    /// Bounds multiply T (Te in irregular seas): natural for a latching duration.
    Period,
}

/// `tune = { … }`: bounded 1-D tuning with Brent's method (argmin), or with
/// `damping_n_s_per_m` a joint 2-D tuning of a switching strategy's parameter and its
/// damping with Nelder–Mead (argmin).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TuneSection {
    /// Lower bound (> 0 for a damping searched on its logarithm).
    pub lower: f64,
    /// Upper bound (> lower).
    pub upper: f64,
    /// What the bounds are relative to (default `absolute`).
    #[serde(default)]
    pub scale: BoundScale,
    /// Most objective evaluations (simulations) per tuning, ≥ 3.
    #[serde(default = "default_max_evaluations")]
    pub max_evaluations: usize,
    /// Relative tolerance on the tuned variable (on log(damping) for a damping); for a
    /// joint tuning, on the spread of mean power over the simplex.
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// `[lower, upper]`, N·s/m: tune the damping of a latching or declutching strategy
    /// jointly with its parameter (searched on its logarithm); absent: the PTO's damping.
    #[serde(default)]
    pub damping_n_s_per_m: Option<[f64; 2]>,
}

fn default_max_evaluations() -> usize {
    12
}
fn default_tolerance() -> f64 {
    1e-3
}

/// `[site]`: the occurrence of sea states for the AEP.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SiteSection {
    /// A name for the summary.
    pub name: String,
    /// The joint model: `haver_nyhus` (northern North Sea, Haver & Nyhus 1986).
    pub model: Spanned<String>,
    /// Which grid the scatter is binned on (default: the first irregular grid).
    #[serde(default)]
    pub grid: Option<Spanned<String>>,
    /// Hours in a year, default 8766 (365.25 d).
    #[serde(default = "default_hours")]
    pub hours_per_year: f64,
}

fn default_hours() -> f64 {
    8766.0
}

/// 1-based line of byte offset `at` in `text`.
pub fn line_of(text: &str, at: usize) -> usize {
    let at = at.min(text.len());
    text.as_bytes()[..at]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

impl StudyFile {
    /// Parses a study file's text; `file` names it in errors (`file:line: message`).
    pub fn parse(text: &str, file: &str) -> Result<StudyFile> {
        toml::from_str::<StudyFile>(text).map_err(|e| {
            let line = e.span().map(|s| line_of(text, s.start)).unwrap_or(1);
            let source_line = text
                .lines()
                .nth(line.saturating_sub(1))
                .unwrap_or("")
                .trim();
            let mut msg = e.message().trim().to_string();
            if !source_line.is_empty() {
                msg.push_str(&format!(" (at `{source_line}`)"));
            }
            Error::parse(file, line, msg)
        })
    }
}
