//! Controls (model.md section 5, thesis sections 2.6 and 3.4): a [`Strategy`] names
//! what the controller does; a [`Controller`] holds it resolved for one run and
//! answers the simulation's questions at each event — latch now? when to release?
//! which damping? It is pure: state and elevation in, decisions out.
//!
//! ```
//! use wecstudy::control::{Controller, ControlContext, Strategy, ThresholdRule, LatchSide};
//! let s: Strategy = toml::from_str("kind = \"latch_threshold\"").unwrap();
//! assert_eq!(s, Strategy::LatchThreshold { threshold_m: None, rule: ThresholdRule::Thesis, damping_n_s_per_m: None });
//! let ctx = ControlContext { wave_height_m: 2.26, wave_period_s: 8.0, natural_period_s: 2.7, pto_damping_n_s_per_m: 2e5 };
//! let c = Controller::new(&s, &ctx).unwrap();
//! // Heave velocity crosses zero upwards at the trough: latch at the bottom (η is low there).
//! let latch = c.on_velocity_zero(10.0, -1.0, true).unwrap();
//! assert_eq!(latch.side, LatchSide::Bottom);
//! // Release once η rises through +η_thres [2.60].
//! assert!(c.release_switch(&latch, 11.0, 0.0) < 0.0);
//! ```

use serde::{Deserialize, Serialize};

use crate::{Error, Result};

pub mod kalman;
pub mod plan_settings;
pub mod predictive;
pub mod predictor;

use predictive::PlannerSettings;
use predictor::PredictorKind;

/// The control strategies a study can compare (model.md section 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StrategyKind {
    /// PTO engaged, no latching (the thesis's figure 4.6 baseline).
    None,
    /// Linear damper µ_damp on the oscillator [3.12].
    LinearDamping,
    /// Latch at zero heave velocity, release on an elevation threshold [2.60].
    LatchThreshold,
    /// Latch at zero heave velocity, release after a fixed duration.
    LatchDuration,
    /// Switch the PTO damping off at zero heave velocity for a fixed duration (declutching).
    DeclutchDuration,
    /// Latch at zero heave velocity, release when a forecast of the excitation says best.
    LatchPredictive,
    /// The non-causal bound of latching on one record: an upper bound, not a controller.
    LatchOptimal,
}

impl StrategyKind {
    /// The name used in study and case files (`kind = "latch_threshold"`) and results.
    pub fn name(self) -> &'static str {
        match self {
            StrategyKind::None => "none",
            StrategyKind::LinearDamping => "linear_damping",
            StrategyKind::LatchThreshold => "latch_threshold",
            StrategyKind::LatchDuration => "latch_duration",
            StrategyKind::DeclutchDuration => "declutch_duration",
            StrategyKind::LatchPredictive => "latch_predictive",
            StrategyKind::LatchOptimal => "latch_optimal",
        }
    }

    /// True for the kinds that switch at velocity zeros (latching, declutching): their
    /// damping while engaged can be tuned jointly with their own parameter.
    pub fn switches(self) -> bool {
        matches!(
            self,
            StrategyKind::LatchThreshold
                | StrategyKind::LatchDuration
                | StrategyKind::DeclutchDuration
                | StrategyKind::LatchPredictive
                | StrategyKind::LatchOptimal
        )
    }
}

impl StrategyKind {
    /// Every kind, in the order of the documentation.
    pub const ALL: [StrategyKind; 7] = [
        StrategyKind::None,
        StrategyKind::LinearDamping,
        StrategyKind::LatchThreshold,
        StrategyKind::LatchDuration,
        StrategyKind::DeclutchDuration,
        StrategyKind::LatchPredictive,
        StrategyKind::LatchOptimal,
    ];

    /// The kind named `s`; the old kebab-case spelling (`latch-threshold`) is refused with a
    /// message naming the new one, anything else with the list of kinds.
    pub fn parse(s: &str) -> std::result::Result<StrategyKind, String> {
        if let Some(k) = Self::ALL.iter().find(|k| k.name() == s) {
            return Ok(*k);
        }
        if let Some(k) = Self::ALL.iter().find(|k| k.name() == s.replace('-', "_")) {
            return Err(format!(
                "strategy kind `{s}` is spelled `{}` now (snake_case, as every value in a study file)",
                k.name()
            ));
        }
        let names: Vec<&str> = Self::ALL.iter().map(|k| k.name()).collect();
        Err(format!(
            "unknown strategy kind `{s}`, expected one of {}",
            names.join(", ")
        ))
    }
}

impl<'de> Deserialize<'de> for StrategyKind {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        StrategyKind::parse(&s).map_err(serde::de::Error::custom)
    }
}

impl Serialize for StrategyKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// Which closed form of the release threshold to use when none is given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ThresholdRule {
    /// The thesis's [2.60]: η_thres = (H/2)(1 − sin(π T_N / 2T)) (the default).
    #[default]
    Thesis,
    /// Timing: release T_N/4 before the elevation peak, η_thres = (H/2) cos(π T_N / 2T).
    Timing,
}

/// What the controller does, tagged by `kind` in a study or case file (`kind =
/// "latch_threshold"`; its fields beside it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Strategy {
    /// No control: the PTO engaged with its own configured damping, never latched.
    None,
    /// The baseline: a linear damper of this coefficient, N·s/m (overrides the PTO's) [3.12].
    LinearDamping {
        /// B_pto, N·s/m.
        damping_n_s_per_m: f64,
    },
    /// Latch at each heave velocity zero; release when η passes the threshold with the
    /// sign that drives the buoy away from where it is held (model.md section 5).
    LatchThreshold {
        /// η_thres, m; `None` computes it from `rule` with H, T (Hs, Te in irregular seas).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        threshold_m: Option<f64>,
        /// Closed form used when `threshold_m` is `None` (default: the thesis's).
        #[serde(default)]
        rule: ThresholdRule,
        /// The damping while unlatched, N·s/m; `None`: the PTO's own.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        damping_n_s_per_m: Option<f64>,
    },
    /// Latch at each heave velocity zero for a fixed time; regular-wave optimum (T − T_N)/2.
    LatchDuration {
        /// Hold time, s.
        duration_s: f64,
        /// The damping while unlatched, N·s/m; `None`: the PTO's own.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        damping_n_s_per_m: Option<f64>,
    },
    /// Declutching (WEC-Sim's Controls/Declutching): at each heave velocity zero the PTO's
    /// damping force is switched off for a fixed time, then the damper acts again until the
    /// next velocity zero. The buoy moves freely meanwhile (it is not held).
    DeclutchDuration {
        /// Time without PTO damping after each velocity zero, s.
        duration_s: f64,
        /// The damping while engaged, N·s/m; `None`: the PTO's own.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        damping_n_s_per_m: Option<f64>,
    },
    /// Latch at each heave velocity zero; release at the time that maximises the linear
    /// model's absorbed energy over a horizon of forecast excitation ([`predictive`]).
    LatchPredictive {
        /// Where the forecast comes from (`ar`, `kalman`, `perfect`).
        predictor: PredictorKind,
        /// The horizon, s (`None`: one wave period T or Te).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        horizon_s: Option<f64>,
        /// The AR order (`None`: 12, on samples T/12 apart).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        order: Option<usize>,
        /// The past window the AR model is fitted on, s (`None`: 30 T).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        window_s: Option<f64>,
        /// The damping while unlatched, N·s/m; `None`: the PTO's own.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        damping_n_s_per_m: Option<f64>,
    },
    /// The bound: every release chosen with the record's whole future known (the planner of
    /// [`predictive`] on the true excitation, horizon 2 T, grid T/64 by default). An upper
    /// bound for latching to compare controllers with, not a controller.
    LatchOptimal {
        /// The horizon, s (`None`: two wave periods).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        horizon_s: Option<f64>,
        /// Planning grid steps per wave period (`None`: 64).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        steps_per_period: Option<f64>,
        /// The damping while unlatched, N·s/m; `None`: the PTO's own.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        damping_n_s_per_m: Option<f64>,
    },
}

/// A `[control]` table as written: `kind` and whichever fields it has.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StrategyTable {
    kind: StrategyKind,
    threshold_m: Option<f64>,
    rule: Option<ThresholdRule>,
    damping_n_s_per_m: Option<f64>,
    duration_s: Option<f64>,
    predictor: Option<PredictorKind>,
    horizon_s: Option<f64>,
    order: Option<usize>,
    window_s: Option<f64>,
    steps_per_period: Option<f64>,
}

impl StrategyTable {
    fn strategy(self) -> std::result::Result<Strategy, String> {
        let kind = self.kind.name();
        let not_for = |field: &str, given: bool| {
            if given {
                Err(format!("`{field}` does not apply to kind `{kind}`"))
            } else {
                Ok(())
            }
        };
        let need = |field: &str, v: Option<f64>| {
            v.ok_or_else(|| format!("missing field `{field}` (kind `{kind}`)"))
        };
        let planned = matches!(
            self.kind,
            StrategyKind::LatchPredictive | StrategyKind::LatchOptimal
        );
        if !planned {
            not_for("horizon_s", self.horizon_s.is_some())?;
        }
        if self.kind != StrategyKind::LatchOptimal {
            not_for("steps_per_period", self.steps_per_period.is_some())?;
        }
        if self.kind != StrategyKind::LatchPredictive {
            not_for("predictor", self.predictor.is_some())?;
            not_for("order", self.order.is_some())?;
            not_for("window_s", self.window_s.is_some())?;
        }
        if planned {
            not_for("threshold_m", self.threshold_m.is_some())?;
            not_for("rule", self.rule.is_some())?;
            not_for("duration_s", self.duration_s.is_some())?;
        }
        Ok(match self.kind {
            StrategyKind::LatchPredictive => Strategy::LatchPredictive {
                predictor: self.predictor.unwrap_or_default(),
                horizon_s: self.horizon_s,
                order: self.order,
                window_s: self.window_s,
                damping_n_s_per_m: self.damping_n_s_per_m,
            },
            StrategyKind::LatchOptimal => Strategy::LatchOptimal {
                horizon_s: self.horizon_s,
                steps_per_period: self.steps_per_period,
                damping_n_s_per_m: self.damping_n_s_per_m,
            },
            StrategyKind::None => {
                not_for("threshold_m", self.threshold_m.is_some())?;
                not_for("rule", self.rule.is_some())?;
                not_for("damping_n_s_per_m", self.damping_n_s_per_m.is_some())?;
                not_for("duration_s", self.duration_s.is_some())?;
                Strategy::None
            }
            StrategyKind::LinearDamping => {
                not_for("threshold_m", self.threshold_m.is_some())?;
                not_for("rule", self.rule.is_some())?;
                not_for("duration_s", self.duration_s.is_some())?;
                Strategy::LinearDamping {
                    damping_n_s_per_m: need("damping_n_s_per_m", self.damping_n_s_per_m)?,
                }
            }
            StrategyKind::LatchThreshold => {
                not_for("duration_s", self.duration_s.is_some())?;
                Strategy::LatchThreshold {
                    threshold_m: self.threshold_m,
                    rule: self.rule.unwrap_or_default(),
                    damping_n_s_per_m: self.damping_n_s_per_m,
                }
            }
            StrategyKind::LatchDuration | StrategyKind::DeclutchDuration => {
                not_for("threshold_m", self.threshold_m.is_some())?;
                not_for("rule", self.rule.is_some())?;
                let duration_s = need("duration_s", self.duration_s)?;
                let damping_n_s_per_m = self.damping_n_s_per_m;
                if self.kind == StrategyKind::LatchDuration {
                    Strategy::LatchDuration {
                        duration_s,
                        damping_n_s_per_m,
                    }
                } else {
                    Strategy::DeclutchDuration {
                        duration_s,
                        damping_n_s_per_m,
                    }
                }
            }
        })
    }
}

impl<'de> Deserialize<'de> for Strategy {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        StrategyTable::deserialize(d)?
            .strategy()
            .map_err(serde::de::Error::custom)
    }
}

impl Default for Strategy {
    fn default() -> Self {
        Strategy::LatchThreshold {
            threshold_m: None,
            rule: ThresholdRule::Thesis,
            damping_n_s_per_m: None,
        }
    }
}

impl Strategy {
    /// The strategy's kind.
    pub fn kind(&self) -> StrategyKind {
        match self {
            Strategy::None => StrategyKind::None,
            Strategy::LinearDamping { .. } => StrategyKind::LinearDamping,
            Strategy::LatchThreshold { .. } => StrategyKind::LatchThreshold,
            Strategy::LatchDuration { .. } => StrategyKind::LatchDuration,
            Strategy::DeclutchDuration { .. } => StrategyKind::DeclutchDuration,
            Strategy::LatchPredictive { .. } => StrategyKind::LatchPredictive,
            Strategy::LatchOptimal { .. } => StrategyKind::LatchOptimal,
        }
    }

    /// Its kind's name, as in files and summaries (`none`, `linear_damping`, …).
    pub fn name(&self) -> &'static str {
        self.kind().name()
    }

    /// True for the latching strategies.
    pub fn latches(&self) -> bool {
        matches!(
            self,
            Strategy::LatchThreshold { .. }
                | Strategy::LatchDuration { .. }
                | Strategy::LatchPredictive { .. }
                | Strategy::LatchOptimal { .. }
        )
    }

    /// The damping a switching strategy (latching, declutching) sets for the time it is
    /// engaged, overriding the PTO's (`None`: the PTO's own, or not a switching strategy).
    pub fn engaged_damping(&self) -> Option<f64> {
        match *self {
            Strategy::LatchThreshold {
                damping_n_s_per_m, ..
            }
            | Strategy::LatchDuration {
                damping_n_s_per_m, ..
            }
            | Strategy::DeclutchDuration {
                damping_n_s_per_m, ..
            }
            | Strategy::LatchPredictive {
                damping_n_s_per_m, ..
            }
            | Strategy::LatchOptimal {
                damping_n_s_per_m, ..
            } => damping_n_s_per_m,
            Strategy::None | Strategy::LinearDamping { .. } => None,
        }
    }

    /// Checks the parameters; `prefix` is how the table is named (e.g. `"control"`).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        let bad = |f: &str, v: f64, what: &str| {
            Error::invalid(format!("{prefix}.{f}"), format!("{v} {what}"))
        };
        match *self {
            Strategy::None => Ok(()),
            Strategy::LinearDamping {
                damping_n_s_per_m: b,
            } if !(b.is_finite() && b >= 0.0) => {
                Err(bad("damping_n_s_per_m", b, "must be finite and ≥ 0"))
            }
            Strategy::LatchThreshold {
                threshold_m: Some(h),
                ..
            } if !(h.is_finite() && h >= 0.0) => {
                Err(bad("threshold_m", h, "must be finite and ≥ 0"))
            }
            Strategy::LatchDuration { duration_s: d, .. }
            | Strategy::DeclutchDuration { duration_s: d, .. }
                if !(d.is_finite() && d >= 0.0) =>
            {
                Err(bad("duration_s", d, "must be finite and ≥ 0"))
            }
            Strategy::LatchPredictive { .. } | Strategy::LatchOptimal { .. } => {
                predictive::validate(self, prefix)
            }
            _ => match self.engaged_damping() {
                Some(b) if !(b.is_finite() && b >= 0.0) => {
                    Err(bad("damping_n_s_per_m", b, "must be finite and ≥ 0"))
                }
                _ => Ok(()),
            },
        }
    }
}

/// The thesis's release threshold [2.60]: η_thres = (H/2)(1 − sin(π T_N / (2T))), m.
pub fn threshold_thesis(height_m: f64, period_s: f64, natural_period_s: f64) -> f64 {
    0.5 * height_m * (1.0 - (std::f64::consts::PI * natural_period_s / (2.0 * period_s)).sin())
}

/// The timing rule's threshold: release T_N/4 before the elevation crest, so that the
/// half-natural-period stroke is centred on it: η_thres = (H/2) cos(π T_N / (2T)), m.
pub fn threshold_timing(height_m: f64, period_s: f64, natural_period_s: f64) -> f64 {
    0.5 * height_m * (std::f64::consts::PI * natural_period_s / (2.0 * period_s)).cos()
}

/// The classical optimum latch duration in regular waves, (T − T_N)/2, s (0 when T ≤ T_N).
pub fn classical_latch_duration(period_s: f64, natural_period_s: f64) -> f64 {
    (0.5 * (period_s - natural_period_s)).max(0.0)
}

/// What the controller needs to know of the run to resolve its strategy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlContext {
    /// Wave height H (regular) or Hs (irregular), m.
    pub wave_height_m: f64,
    /// Wave period T (regular) or Te (irregular), s.
    pub wave_period_s: f64,
    /// Heave natural period T_N of the buoy [2.59], s.
    pub natural_period_s: f64,
    /// The PTO's own damping (used by `None` and while a latching strategy is unlatched), N·s/m.
    pub pto_damping_n_s_per_m: f64,
}

/// Where the buoy is held: at the bottom (latched as its velocity turned upward)
/// or at the top (as it turned downward).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum LatchSide {
    /// Held at a trough of its motion; released upward.
    Bottom,
    /// Held at a crest of its motion; released downward.
    Top,
}

/// The crossing direction that fires an event, as the controller wants it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Crossing {
    /// g goes from negative to positive.
    Rising,
    /// g goes from positive to negative.
    Falling,
    /// Either way.
    Either,
}

/// One latch in progress.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Latch {
    /// Where the buoy is held.
    pub side: LatchSide,
    /// When it was latched, s.
    pub since: f64,
    /// When a planned release is to happen, s (set by the simulation from its planner).
    pub until: Option<f64>,
}

/// A strategy resolved for one run (threshold or duration fixed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controller {
    strategy: Strategy,
    damping: f64,
    kind: LatchKind,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum LatchKind {
    Never,
    Threshold(f64),
    Duration(f64),
    Declutch(f64),
    Planned(PlannerSettings),
}

impl Controller {
    /// Resolves `strategy` for a run described by `ctx` (threshold from [2.60] or the
    /// timing rule when not given). Errors name the parameter at fault.
    pub fn new(strategy: &Strategy, ctx: &ControlContext) -> Result<Controller> {
        strategy.validate("control")?;
        let need = |v: f64, f: &str| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::invalid(f, format!("{v} must be finite and > 0")))
            }
        };
        let (damping, kind) = match *strategy {
            Strategy::None => (ctx.pto_damping_n_s_per_m, LatchKind::Never),
            Strategy::LinearDamping { damping_n_s_per_m } => (damping_n_s_per_m, LatchKind::Never),
            Strategy::LatchThreshold {
                threshold_m, rule, ..
            } => {
                let thr = match threshold_m {
                    Some(h) => h,
                    None => {
                        need(ctx.wave_height_m, "sea.height")?;
                        need(ctx.wave_period_s, "sea.period")?;
                        need(ctx.natural_period_s, "device natural period")?;
                        match rule {
                            ThresholdRule::Thesis => threshold_thesis(
                                ctx.wave_height_m,
                                ctx.wave_period_s,
                                ctx.natural_period_s,
                            ),
                            ThresholdRule::Timing => threshold_timing(
                                ctx.wave_height_m,
                                ctx.wave_period_s,
                                ctx.natural_period_s,
                            ),
                        }
                    }
                };
                (ctx.pto_damping_n_s_per_m, LatchKind::Threshold(thr))
            }
            Strategy::LatchDuration { duration_s, .. } => {
                (ctx.pto_damping_n_s_per_m, LatchKind::Duration(duration_s))
            }
            Strategy::DeclutchDuration { duration_s, .. } => {
                (ctx.pto_damping_n_s_per_m, LatchKind::Declutch(duration_s))
            }
            Strategy::LatchPredictive { .. } | Strategy::LatchOptimal { .. } => {
                need(ctx.wave_period_s, "sea.period")?;
                let s = predictive::resolve(strategy, ctx.wave_period_s);
                (ctx.pto_damping_n_s_per_m, LatchKind::Planned(s))
            }
        };
        let damping = strategy.engaged_damping().unwrap_or(damping);
        if !(damping.is_finite() && damping >= 0.0) {
            return Err(Error::invalid(
                "device.pto.damping_n_s_per_m",
                format!("{damping} must be finite and ≥ 0"),
            ));
        }
        Ok(Controller {
            strategy: *strategy,
            damping,
            kind,
        })
    }

    /// The strategy this controller was made from.
    pub fn strategy(&self) -> &Strategy {
        &self.strategy
    }

    /// The PTO damping while free (unlatched, or engaged when declutching), N·s/m.
    pub fn damping(&self) -> f64 {
        self.damping
    }

    /// Whether this controller ever switches at velocity zeros (latching or declutching):
    /// its [`Latch`] is then a hold of the buoy or, when [`Controller::declutches`], a
    /// time without PTO damping.
    pub fn latches(&self) -> bool {
        !matches!(self.kind, LatchKind::Never)
    }

    /// Whether its switched state is declutched (PTO damping off, the buoy free) rather
    /// than latched (the buoy held).
    pub fn declutches(&self) -> bool {
        matches!(self.kind, LatchKind::Declutch(_))
    }

    /// The release threshold η_thres in m, for the threshold strategy.
    pub fn threshold(&self) -> Option<f64> {
        match self.kind {
            LatchKind::Threshold(h) => Some(h),
            _ => None,
        }
    }

    /// How a planned release is forecast and searched (predictive latching, the bound).
    pub fn planner_settings(&self) -> Option<PlannerSettings> {
        match self.kind {
            LatchKind::Planned(s) => Some(s),
            _ => None,
        }
    }

    /// The hold (latch) or free (declutch) time in s, for the duration strategies.
    pub fn duration(&self) -> Option<f64> {
        match self.kind {
            LatchKind::Duration(d) | LatchKind::Declutch(d) => Some(d),
            _ => None,
        }
    }

    /// The crossing of the heave velocity to watch while free, given the side of the
    /// previous latch (`None` before the first): after a bottom latch the buoy moves up,
    /// so its next zero is a falling one, and vice versa.
    pub fn velocity_crossing(&self, previous: Option<LatchSide>) -> Crossing {
        match previous {
            None => Crossing::Either,
            Some(LatchSide::Bottom) => Crossing::Falling,
            Some(LatchSide::Top) => Crossing::Rising,
        }
    }

    /// Decision at a heave velocity zero at time `t` with elevation `eta`: `rising` is
    /// true when q̇₃ goes from negative to positive (the buoy at the bottom of its motion).
    /// Returns the latch to apply, or `None` to stay free — also when the release
    /// condition already holds (a latch that would end at once; holding it instead would
    /// wait a whole wave for the next crossing).
    pub fn on_velocity_zero(&self, t: f64, eta: f64, rising: bool) -> Option<Latch> {
        let side = if rising {
            LatchSide::Bottom
        } else {
            LatchSide::Top
        };
        let latch = Latch {
            side,
            since: t,
            until: None,
        };
        match self.kind {
            LatchKind::Never => None,
            LatchKind::Planned(_) => Some(latch),
            LatchKind::Duration(d) | LatchKind::Declutch(d) => (d > 0.0).then_some(latch),
            LatchKind::Threshold(_) => (self.release_switch(&latch, t, eta) < 0.0).then_some(latch),
        }
    }

    /// The release switching function while `latch` holds: it crosses zero in the
    /// direction [`Controller::release_crossing`] gives when the buoy is to be released.
    /// Threshold: η − η_thres at the bottom, η + η_thres at the top; duration: t − (since + d).
    /// Never latching: a constant −1 (never fires).
    pub fn release_switch(&self, latch: &Latch, t: f64, eta: f64) -> f64 {
        match (self.kind, latch.side) {
            (LatchKind::Never, _) => -1.0,
            (LatchKind::Planned(_), _) => t - latch.until.unwrap_or(latch.since),
            (LatchKind::Duration(d) | LatchKind::Declutch(d), _) => t - (latch.since + d),
            (LatchKind::Threshold(h), LatchSide::Bottom) => eta - h,
            (LatchKind::Threshold(h), LatchSide::Top) => -(eta + h),
        }
    }

    /// d/dt of [`Controller::release_switch`] given dη/dt, 1/s or m/s (for event location
    /// to find a release the elevation only grazes).
    pub fn release_switch_rate(&self, latch: &Latch, eta_rate: f64) -> f64 {
        match (self.kind, latch.side) {
            (LatchKind::Never, _) => 0.0,
            (LatchKind::Duration(_) | LatchKind::Declutch(_) | LatchKind::Planned(_), _) => 1.0,
            (LatchKind::Threshold(_), LatchSide::Bottom) => eta_rate,
            (LatchKind::Threshold(_), LatchSide::Top) => -eta_rate,
        }
    }

    /// The direction of the release crossing: always rising, as
    /// [`Controller::release_switch`] is signed to be negative while held.
    pub fn release_crossing(&self, _latch: &Latch) -> Crossing {
        Crossing::Rising
    }
}

#[cfg(test)]
mod tests;
