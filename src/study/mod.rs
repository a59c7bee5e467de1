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
//! The pieces: [`schema`] (the file as written), [`grid`] (sea states and cells),
//! [`occurrence`] (Haver–Nyhus scatter), [`tuning`] (argmin Brent, Nelder–Mead), [`bounds`]
//! (Falnes and Budal limits of each cell), [`sweep`] (rayon,
//! journal, shards), [`matrix`] (power matrices, ratios, AEP).

pub mod bounds;
pub mod evaluator;
pub mod grid;
pub mod journal;
pub mod matrix;
pub mod occurrence;
pub mod progress;
pub mod provenance;
pub mod records;
pub mod schema;
pub mod shards;
pub mod sweep;
pub mod tuning;

use std::path::{Path, PathBuf};

use toml::Spanned;

use crate::simulation::config::{DeviceConfig, SimulationConfig};
use crate::waves::SpectrumShape;
use crate::{Error, Result};
use grid::{Cell, Grid};
use schema::{Axis, BoundScale, GridKind, Objective, StrategyKind, StudyFile};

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

struct Ctx<'a> {
    text: &'a str,
    file: &'a str,
}

/// The engaged-damping range `[lower, upper]` of a joint tuning, N·s/m.
type DampingBounds = (f64, f64);

impl Ctx<'_> {
    /// `[[grid]]`: each grid's heights and periods, checked.
    fn grids(&self, raw: &StudyFile) -> Result<Vec<Grid>> {
        let (cx, file) = (self, self.file);
        if raw.grid.is_empty() {
            return Err(Error::parse(
                file,
                1,
                "`grid`: no [[grid]] given: a study needs at least one sea-state grid",
            ));
        }
        let mut grids: Vec<Grid> = Vec::new();
        for (i, g) in raw.grid.iter().enumerate() {
            let span = g.span();
            let g = g.get_ref();
            let key = |k: &str| format!("grid[{i}].{k}");
            if !is_file_name(&g.name) {
                return cx.err(
                    span,
                    &key("name"),
                    format!(
                        "`{}`: must be 1 to {MAX_NAME_LEN} letters, digits, `_` or `-` (it names \
                         files)",
                        g.name
                    ),
                );
            }
            if grids.iter().any(|o| o.name == g.name) {
                return cx.err(
                    span,
                    &key("name"),
                    format!("`{}` is used by two grids", g.name),
                );
            }
            let (hk, tk, other) = match g.kind {
                GridKind::Irregular => (
                    ("hs_m", &g.hs_m),
                    ("te_s", &g.te_s),
                    [("height_m", &g.height_m), ("period_s", &g.period_s)],
                ),
                GridKind::Regular => (
                    ("height_m", &g.height_m),
                    ("period_s", &g.period_s),
                    [("hs_m", &g.hs_m), ("te_s", &g.te_s)],
                ),
            };
            for (k, v) in other {
                if let Some(v) = v {
                    return cx.err(
                        v.span(),
                        &key(k),
                        format!(
                            "does not belong in a `{}` grid",
                            if g.kind == GridKind::Regular {
                                "regular"
                            } else {
                                "irregular"
                            }
                        ),
                    );
                }
            }
            let heights = cx.axis(hk.1, &key(hk.0), span.clone())?;
            let periods = cx.axis(tk.1, &key(tk.0), span.clone())?;
            grids.push(Grid {
                name: g.name.clone(),
                kind: g.kind,
                heights,
                periods,
            });
        }
        Ok(grids)
    }

    /// `[[strategy]]`: each strategy's kind, parameter (fixed, rule or tuned) and joint damping, checked against the device.
    fn strategies(&self, raw: &StudyFile, device: &DeviceConfig) -> Result<Vec<StrategySpec>> {
        let (cx, file) = (self, self.file);
        if raw.strategy.is_empty() {
            return Err(Error::parse(
                file,
                1,
                "`strategy`: no [[strategy]] given: a study compares at least one",
            ));
        }
        let mut strategies: Vec<StrategySpec> = Vec::new();
        for (i, s) in raw.strategy.iter().enumerate() {
            let spec = cx.strategy(raw, device, i, s, &strategies)?;
            strategies.push(spec);
        }
        Ok(strategies)
    }

    /// One `[[strategy]]` (the `i`-th; `earlier` are the ones before it, for unique names).
    fn strategy(
        &self,
        raw: &StudyFile,
        device: &DeviceConfig,
        i: usize,
        s: &Spanned<schema::StrategySection>,
        earlier: &[StrategySpec],
    ) -> Result<StrategySpec> {
        let cx = self;
        let span = s.span();
        let s = s.get_ref();
        let key = |k: &str| format!("strategy[{i}].{k}");
        cx.strategy_name(i, span.clone(), s, earlier)?;
        let value = cx.fixed_value(i, s)?;
        let rule = cx.threshold_rule(i, s)?;
        let (tuned, joint_damping) = cx.tuning(i, s, device)?;
        if s.kind == StrategyKind::DeclutchDuration
            && matches!(device.pto, crate::simulation::PtoConfig::Thesis(_))
        {
            return cx.err(
                span,
                &key("kind"),
                "declutch_duration is modelled with the ideal PTO only \
                     (`device.pto.kind = \"ideal\"`)",
            );
        }
        let given = value.is_some() as u8 + rule.is_some() as u8 + tuned.is_some() as u8;
        if given > 1 {
            return cx.err(
                span,
                &key("tune"),
                "give one of a fixed value, `rule` or `tune`",
            );
        }
        let param = match (s.kind, value, rule, tuned) {
            (StrategyKind::None, ..) => ParamSpec::Nothing,
            (_, Some(v), _, _) => ParamSpec::Fixed(v),
            (_, _, Some(r), _) => ParamSpec::Rule(r),
            (_, _, _, Some(t)) => t,
            (StrategyKind::LatchThreshold, None, None, None) => {
                ParamSpec::Rule(ThresholdRule::Thesis)
            }
            (k @ (StrategyKind::LatchPredictive | StrategyKind::LatchOptimal), ..) => {
                return cx.err(
                    span,
                    &key("tune"),
                    format!(
                        "kind `{}` needs `tune` (over its horizon, s); a fixed horizon is not \
                         a study key yet",
                        k.name()
                    ),
                );
            }
            (k, ..) => {
                let which = if k == StrategyKind::LinearDamping {
                    "damping_n_s_per_m"
                } else {
                    "duration_s"
                };
                return cx.err(
                    span,
                    &key("tune"),
                    format!("kind `{}` needs `{which}` or `tune`", k.name()),
                );
            }
        };
        if raw.study.objective == Objective::Electrical
            && s.kind == StrategyKind::LinearDamping
            && matches!(device.pto, crate::simulation::PtoConfig::Thesis(_))
        {
            return cx.err(
                span,
                &key("kind"),
                "linear_damping runs the thesis PTO with its flywheels off (mechanical \
                     power [3.13]), so it has no electrical power to tune on \
                     `study.objective = \"electrical\"`: use \"mechanical\"",
            );
        }
        Ok(StrategySpec {
            name: s.name.clone(),
            kind: s.kind,
            param,
            joint_damping,
        })
    }

    /// A strategy's `name`: file-safe and not used by an earlier one.
    fn strategy_name(
        &self,
        i: usize,
        span: std::ops::Range<usize>,
        s: &schema::StrategySection,
        earlier: &[StrategySpec],
    ) -> Result<()> {
        let cx = self;
        let key = |k: &str| format!("strategy[{i}].{k}");
        if !is_file_name(&s.name) {
            return cx.err(
                span,
                &key("name"),
                format!("must be 1 to {MAX_NAME_LEN} letters, digits, `_` or `-` (it names files)"),
            );
        }
        if earlier.iter().any(|o| o.name == s.name) {
            return cx.err(
                span,
                &key("name"),
                format!("`{}` is used by two strategies", s.name),
            );
        }
        Ok(())
    }

    /// The fixed value of a strategy's parameter (`damping_n_s_per_m`, `threshold_m` or
    /// `duration_s`), refused on a kind it does not apply to.
    fn fixed_value(&self, i: usize, s: &schema::StrategySection) -> Result<Option<f64>> {
        let cx = self;
        let key = |k: &str| format!("strategy[{i}].{k}");
        // Which fixed-value key each kind takes, and which ones it must not have.
        type Fixed<'a> = (&'a str, &'a Option<Spanned<f64>>, &'a [StrategyKind]);
        let fixed: [Fixed; 3] = [
            (
                "damping_n_s_per_m",
                &s.damping_n_s_per_m,
                &[StrategyKind::LinearDamping],
            ),
            (
                "threshold_m",
                &s.threshold_m,
                &[StrategyKind::LatchThreshold],
            ),
            (
                "duration_s",
                &s.duration_s,
                &[StrategyKind::LatchDuration, StrategyKind::DeclutchDuration],
            ),
        ];
        let mut value = None;
        for (k, v, kinds) in fixed {
            if let Some(v) = v {
                let kind = s.kind;
                if !kinds.contains(&kind) {
                    return cx.err(
                        v.span(),
                        &key(k),
                        format!("does not apply to kind `{}`", s.kind.name()),
                    );
                }
                value = Some(if kind == StrategyKind::LatchThreshold {
                    let x = *v.get_ref();
                    if !(x.is_finite() && x >= 0.0) {
                        return cx.err(
                            v.span(),
                            &key(k),
                            format!("must be ≥ 0, got {}", crate::num(x)),
                        );
                    }
                    x
                } else {
                    cx.positive(v, &key(k))?
                });
            }
        }
        Ok(value)
    }

    /// The latching threshold's `rule` (`thesis` or `timing`), for `latch_threshold` only.
    fn threshold_rule(
        &self,
        i: usize,
        s: &schema::StrategySection,
    ) -> Result<Option<ThresholdRule>> {
        let cx = self;
        let key = |k: &str| format!("strategy[{i}].{k}");
        Ok(match &s.rule {
            None => None,
            Some(r) => {
                if s.kind != StrategyKind::LatchThreshold {
                    return cx.err(
                        r.span(),
                        &key("rule"),
                        format!("does not apply to kind `{}`", s.kind.name()),
                    );
                }
                match r.get_ref().as_str() {
                    "thesis" => Some(ThresholdRule::Thesis),
                    "timing" => Some(ThresholdRule::Timing),
                    o => {
                        return cx.err(
                            r.span(),
                            &key("rule"),
                            format!("`{o}`: expected `thesis` or `timing`"),
                        );
                    }
                }
            }
        })
    }

    /// A strategy's `[strategy.tune]`: the searched parameter's bounds and budget, and the
    /// engaged damping searched jointly with it (`tune.damping_n_s_per_m`).
    fn tuning(
        &self,
        i: usize,
        s: &schema::StrategySection,
        device: &DeviceConfig,
    ) -> Result<(Option<ParamSpec>, Option<DampingBounds>)> {
        let cx = self;
        let key = |k: &str| format!("strategy[{i}].{k}");
        let mut joint_damping = None;
        let tuned = match &s.tune {
            None => None,
            Some(t) => {
                let tspan = t.span();
                let t = t.get_ref();
                if s.kind == StrategyKind::None {
                    return cx.err(tspan, &key("tune"), "kind `none` has nothing to tune");
                }
                if !(t.lower.is_finite() && t.upper.is_finite()) || t.lower >= t.upper {
                    return cx.err(
                        tspan,
                        &key("tune"),
                        format!(
                            "lower bound {} must be below upper bound {}",
                            t.lower, t.upper
                        ),
                    );
                }
                let min = if s.kind == StrategyKind::LinearDamping {
                    f64::MIN_POSITIVE
                } else {
                    0.0
                };
                if t.lower < min {
                    let why = if s.kind == StrategyKind::LinearDamping {
                        "> 0 (the damping is searched on its logarithm)"
                    } else {
                        "≥ 0"
                    };
                    return cx.err(
                        tspan,
                        &key("tune.lower"),
                        format!("must be {why}, got {}", t.lower),
                    );
                }
                if t.max_evaluations < 3 || t.max_evaluations > 1000 {
                    return cx.err(
                        tspan,
                        &key("tune.max_evaluations"),
                        format!("must be in 3 … 1000, got {}", t.max_evaluations),
                    );
                }
                if !(t.tolerance > 0.0 && t.tolerance < 1.0) {
                    return cx.err(
                        tspan,
                        &key("tune.tolerance"),
                        format!("must be in (0, 1), got {}", t.tolerance),
                    );
                }
                if let Some([lo, hi]) = t.damping_n_s_per_m {
                    let k = key("tune.damping_n_s_per_m");
                    if !s.kind.switches() {
                        return cx.err(
                            tspan,
                            &k,
                            format!(
                                "applies to latching and declutching kinds, not `{}`",
                                s.kind.name()
                            ),
                        );
                    }
                    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo < hi) {
                        return cx.err(
                            tspan,
                            &k,
                            format!(
                                "needs 0 < lower < upper (searched on its logarithm), \
                                     got [{lo}, {hi}]"
                            ),
                        );
                    }
                    if matches!(device.pto, crate::simulation::PtoConfig::Thesis(_)) {
                        return cx.err(
                            tspan,
                            &k,
                            "the thesis PTO's latching runs have no damper to tune \
                                 (its generators load it): use `device.pto.kind = \"ideal\"`",
                        );
                    }
                    if t.max_evaluations < 4 {
                        return cx.err(
                            tspan,
                            &key("tune.max_evaluations"),
                            "a joint tuning needs at least 4 (the first simplex is 3)",
                        );
                    }
                    joint_damping = Some((lo, hi));
                }
                Some(ParamSpec::Tuned {
                    lower: t.lower,
                    upper: t.upper,
                    scale: t.scale,
                    max_evaluations: t.max_evaluations,
                    tolerance: t.tolerance,
                })
            }
        };
        Ok((tuned, joint_damping))
    }

    /// `[site]`: the occurrence model on one irregular grid, or none.
    fn site(&self, raw: &StudyFile, grids: &[Grid]) -> Result<Option<Site>> {
        let cx = self;
        Ok(match &raw.site {
            None => None,
            Some(site) => {
                let sspan = site.span();
                let site = site.get_ref();
                let model = match site.model.get_ref().as_str() {
                    "haver_nyhus" => occurrence::HaverNyhus::NORTHERN_NORTH_SEA,
                    o => {
                        return cx.err(
                            site.model.span(),
                            "site.model",
                            format!("`{o}`: expected `haver_nyhus`"),
                        );
                    }
                };
                let grid = match &site.grid {
                    Some(g) => match grids.iter().position(|x| &x.name == g.get_ref()) {
                        Some(i) if grids[i].kind == GridKind::Irregular => i,
                        Some(_) => {
                            return cx.err(
                                g.span(),
                                "site.grid",
                                format!(
                                    "`{}` is a regular grid; the scatter needs Hs × Te",
                                    g.get_ref()
                                ),
                            );
                        }
                        None => {
                            return cx.err(
                                g.span(),
                                "site.grid",
                                format!("no grid is named `{}`", g.get_ref()),
                            );
                        }
                    },
                    None => match grids.iter().position(|x| x.kind == GridKind::Irregular) {
                        Some(i) => i,
                        None => {
                            return cx.err(
                                sspan,
                                "site",
                                "needs an irregular grid to bin the scatter on",
                            );
                        }
                    },
                };
                if !(site.hours_per_year > 0.0 && site.hours_per_year <= 8784.0) {
                    return cx.err(
                        sspan,
                        "site.hours_per_year",
                        format!("must be in (0, 8784], got {}", site.hours_per_year),
                    );
                }
                Some(Site {
                    name: site.name.clone(),
                    model,
                    grid,
                    hours_per_year: site.hours_per_year,
                })
            }
        })
    }

    /// `study.ratio`: the two strategies of the ratio matrix (given, or the first latching
    /// over the first linear-damping one), or none.
    fn ratio(
        &self,
        raw: &StudyFile,
        strategies: &[StrategySpec],
    ) -> Result<Option<(usize, usize)>> {
        let cx = self;
        Ok(match &raw.study.ratio {
            Some(r) => {
                let names = r.get_ref();
                if names.len() != 2 {
                    return cx.err(
                        r.span(),
                        "study.ratio",
                        "give two strategy names: [numerator, denominator]",
                    );
                }
                let find = |n: &str| strategies.iter().position(|s| s.name == n);
                match (find(&names[0]), find(&names[1])) {
                    (Some(a), Some(b)) if a != b => Some((a, b)),
                    (Some(_), Some(_)) => {
                        return cx.err(
                            r.span(),
                            "study.ratio",
                            "numerator and denominator are the same strategy",
                        );
                    }
                    _ => {
                        return cx.err(
                            r.span(),
                            "study.ratio",
                            format!("{names:?}: both must name a [[strategy]]"),
                        );
                    }
                }
            }
            None => {
                let latch = strategies.iter().position(|s| {
                    matches!(
                        s.kind,
                        StrategyKind::LatchThreshold | StrategyKind::LatchDuration
                    )
                });
                let lin = strategies
                    .iter()
                    .position(|s| s.kind == StrategyKind::LinearDamping);
                latch.zip(lin)
            }
        })
    }

    fn err<T>(
        &self,
        span: std::ops::Range<usize>,
        key: &str,
        msg: impl std::fmt::Display,
    ) -> Result<T> {
        let line = schema::line_of(self.text, span.start);
        Err(Error::parse(self.file, line, format!("`{key}`: {msg}")))
    }
    fn positive(&self, v: &Spanned<f64>, key: &str) -> Result<f64> {
        let x = *v.get_ref();
        if !(x.is_finite() && x > 0.0) {
            return self.err(
                v.span(),
                key,
                format!("must be a finite number > 0, got {}", crate::num(x)),
            );
        }
        Ok(x)
    }
    fn axis(
        &self,
        a: &Option<Spanned<Axis>>,
        key: &str,
        grid_span: std::ops::Range<usize>,
    ) -> Result<Vec<f64>> {
        let Some(a) = a else {
            return self.err(grid_span, key, "missing (a list, or { start, stop, step })");
        };
        let values = match a.get_ref() {
            Axis::List(v) => v.clone(),
            Axis::Range(r) => {
                if !(r.step > 0.0 && r.step.is_finite()) {
                    return self.err(
                        a.span(),
                        key,
                        format!("step must be > 0, got {}", crate::num(r.step)),
                    );
                }
                if r.start > r.stop || r.start.is_nan() || r.stop.is_nan() {
                    return self.err(
                        a.span(),
                        key,
                        format!(
                            "start {} is above stop {}",
                            crate::num(r.start),
                            crate::num(r.stop)
                        ),
                    );
                }
                match grid::expand_range(r.start, r.stop, r.step) {
                    Ok(v) => v,
                    Err(e) => return self.err(a.span(), key, e),
                }
            }
        };
        if values.is_empty() {
            return self.err(a.span(), key, "is empty: give at least one value");
        }
        for w in values.windows(2) {
            if w[1] <= w[0] || w[1].is_nan() || w[0].is_nan() {
                return self.err(
                    a.span(),
                    key,
                    format!(
                        "values must increase strictly ({} then {})",
                        crate::num(w[0]),
                        crate::num(w[1])
                    ),
                );
            }
        }
        if let Some(x) = values.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
            return self.err(
                a.span(),
                key,
                format!("values must be finite and > 0, got {}", crate::num(*x)),
            );
        }
        Ok(values)
    }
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
