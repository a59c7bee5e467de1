//! The study file's sections checked one by one, each error naming the file, line and key:
//! the grids, the strategies and their tuning, the site, the ratio. [`super::Study::parse`]
//! drives these; the raw file is [`super::schema::StudyFile`].
//!
//! ```
//! let err = wecstudy::study::Study::parse("[study]\nname = \"x\"\n", "bad.toml").unwrap_err();
//! assert!(err.to_string().contains("bad.toml"));
//! ```

use toml::Spanned;

use super::grid::{self, Grid};
use super::schema::{self, Axis, GridKind, Objective, StrategyKind, StudyFile};
use super::{MAX_NAME_LEN, ParamSpec, Site, StrategySpec, ThresholdRule, is_file_name, occurrence};
use crate::simulation::config::DeviceConfig;
use crate::{Error, Result};

pub(super) struct Ctx<'a> {
    pub(super) text: &'a str,
    pub(super) file: &'a str,
}

/// The engaged-damping range `[lower, upper]` of a joint tuning, N·s/m.
type DampingBounds = (f64, f64);

impl Ctx<'_> {
    /// `[[grid]]`: each grid's heights and periods, checked.
    pub(super) fn grids(&self, raw: &StudyFile) -> Result<Vec<Grid>> {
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
    pub(super) fn strategies(
        &self,
        raw: &StudyFile,
        device: &DeviceConfig,
    ) -> Result<Vec<StrategySpec>> {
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
    pub(super) fn strategy(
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
        let plan = cx.plan_keys(i, s, span.clone())?;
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
            (k, ..) => {
                let which = match k {
                    StrategyKind::LinearDamping => "damping_n_s_per_m",
                    StrategyKind::LatchPredictive | StrategyKind::LatchOptimal => "horizon_s",
                    _ => "duration_s",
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
            plan,
        })
    }

    /// A strategy's `name`: file-safe and not used by an earlier one.
    pub(super) fn strategy_name(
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

    /// The fixed value of a strategy's parameter (`damping_n_s_per_m`, `threshold_m`,
    /// `duration_s` or `horizon_s`), refused on a kind it does not apply to.
    pub(super) fn fixed_value(&self, i: usize, s: &schema::StrategySection) -> Result<Option<f64>> {
        let cx = self;
        let key = |k: &str| format!("strategy[{i}].{k}");
        // Which fixed-value key each kind takes, and which ones it must not have.
        type Fixed<'a> = (&'a str, &'a Option<Spanned<f64>>, &'a [StrategyKind]);
        let fixed: [Fixed; 4] = [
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
            (
                "horizon_s",
                &s.horizon_s,
                &[StrategyKind::LatchPredictive, StrategyKind::LatchOptimal],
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
    pub(super) fn threshold_rule(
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
    pub(super) fn tuning(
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
    pub(super) fn site(&self, raw: &StudyFile, grids: &[Grid]) -> Result<Option<Site>> {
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
    pub(super) fn ratio(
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

    pub(super) fn err<T>(
        &self,
        span: std::ops::Range<usize>,
        key: &str,
        msg: impl std::fmt::Display,
    ) -> Result<T> {
        let line = schema::line_of(self.text, span.start);
        Err(Error::parse(self.file, line, format!("`{key}`: {msg}")))
    }
    pub(super) fn positive(&self, v: &Spanned<f64>, key: &str) -> Result<f64> {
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
    pub(super) fn axis(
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
