//! The planned strategies' own study keys: `predictor`, `order` and `window_s` of
//! `latch_predictive`, `steps_per_period` of `latch_optimal`. They are settings of the
//! strategy, the same in every cell, with the meaning of the single run's `[control]` keys;
//! the horizon (fixed `horizon_s` or tuned) and the damping are the cell's. They are checked
//! by the single run's check ([`crate::control::plan_settings::validate`]), each error naming
//! `strategy[i].<key>` and its line, and a cell's [`Strategy`] is built from them
//! ([`PlanKeys::strategy`]).
//!
//! ```
//! use wecstudy::control::{Strategy, StrategyKind, predictor::PredictorKind};
//! let text = "[study]\nname = \"k\"\ncharacteristic_width_m = 8.0\n[waves]\nseeds = [1]\n\
//!             [[grid]]\nname = \"g\"\nkind = \"irregular\"\nhs_m = [2.0]\nte_s = [8.0]\n\
//!             [[strategy]]\nname = \"kalman\"\nkind = \"latch_predictive\"\n\
//!             predictor = \"kalman\"\norder = 8\nhorizon_s = 9.0\n";
//! let study = wecstudy::study::Study::parse(text, "k.toml").unwrap();
//! let plan = study.strategies[0].plan;
//! assert_eq!(plan.predictor, PredictorKind::Kalman);
//! assert_eq!(
//!     plan.strategy(StrategyKind::LatchPredictive, Some(9.0), None),
//!     Some(Strategy::LatchPredictive { predictor: PredictorKind::Kalman, horizon_s: Some(9.0),
//!                                      order: Some(8), window_s: None, damping_n_s_per_m: None })
//! );
//! ```

use std::ops::Range;

use super::schema::{StrategyKind, StrategySection};
use super::validate::Ctx;
use crate::control::Strategy;
use crate::control::plan_settings;
use crate::control::predictor::PredictorKind;
use crate::{Error, Result};

/// A planned strategy's settings other than its horizon and damping (defaults: `None`, as
/// in `[control]`, filled in per cell by [`plan_settings::resolve`]). Other kinds have none.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlanKeys {
    /// `latch_predictive`'s forecast: AR (default), Kalman or perfect.
    pub predictor: PredictorKind,
    /// `latch_predictive`'s AR order.
    pub order: Option<usize>,
    /// `latch_predictive`'s AR fitting window, s.
    pub window_s: Option<f64>,
    /// `latch_optimal`'s planning grid steps per wave period.
    pub steps_per_period: Option<f64>,
}

impl PlanKeys {
    /// The `latch_predictive` strategy of these settings with horizon `horizon_s` (`None`: the
    /// default, one period) and damping while unlatched `damping_n_s_per_m` (`None`: the PTO's).
    pub fn predictive(&self, horizon_s: Option<f64>, damping_n_s_per_m: Option<f64>) -> Strategy {
        Strategy::LatchPredictive {
            predictor: self.predictor,
            horizon_s,
            order: self.order,
            window_s: self.window_s,
            damping_n_s_per_m,
        }
    }

    /// The `latch_optimal` strategy (the bound) of these settings, as [`PlanKeys::predictive`].
    pub fn optimal(&self, horizon_s: Option<f64>, damping_n_s_per_m: Option<f64>) -> Strategy {
        Strategy::LatchOptimal {
            horizon_s,
            steps_per_period: self.steps_per_period,
            damping_n_s_per_m,
        }
    }

    /// The strategy of the planned `kind` (see [`PlanKeys::predictive`]); `None` for a kind
    /// that does not plan.
    pub fn strategy(
        &self,
        kind: StrategyKind,
        horizon_s: Option<f64>,
        damping_n_s_per_m: Option<f64>,
    ) -> Option<Strategy> {
        match kind {
            StrategyKind::LatchPredictive => Some(self.predictive(horizon_s, damping_n_s_per_m)),
            StrategyKind::LatchOptimal => Some(self.optimal(horizon_s, damping_n_s_per_m)),
            _ => None,
        }
    }
}

impl Ctx<'_> {
    /// The `i`-th strategy's planned keys: each refused on a kind it does not belong to, and
    /// the values checked as a `[control]` table's (with the fixed `horizon_s`, if any).
    pub(super) fn plan_keys(
        &self,
        i: usize,
        s: &StrategySection,
        span: Range<usize>,
    ) -> Result<PlanKeys> {
        let key = |k: &str| format!("strategy[{i}].{k}");
        let predictive: &[StrategyKind] = &[StrategyKind::LatchPredictive];
        let optimal: &[StrategyKind] = &[StrategyKind::LatchOptimal];
        // Each key, where it is written, and the kinds it belongs to.
        type Key<'a> = (&'a str, Option<Range<usize>>, &'a [StrategyKind]);
        let keys: [Key; 5] = [
            (
                "predictor",
                s.predictor.as_ref().map(|v| v.span()),
                predictive,
            ),
            ("order", s.order.as_ref().map(|v| v.span()), predictive),
            (
                "window_s",
                s.window_s.as_ref().map(|v| v.span()),
                predictive,
            ),
            (
                "steps_per_period",
                s.steps_per_period.as_ref().map(|v| v.span()),
                optimal,
            ),
            // Its kind is checked with the other fixed values; here only its span.
            (
                "horizon_s",
                s.horizon_s.as_ref().map(|v| v.span()),
                &[StrategyKind::LatchPredictive, StrategyKind::LatchOptimal],
            ),
        ];
        for (k, at, kinds) in &keys {
            if let Some(at) = at
                && !kinds.contains(&s.kind)
            {
                let which = if kinds.len() == 1 {
                    format!("`{}` only", kinds[0].name())
                } else {
                    "`latch_predictive` and `latch_optimal` only".to_string()
                };
                return self.err(
                    at.clone(),
                    &key(k),
                    format!(
                        "does not apply to kind `{}` (a key of {which})",
                        s.kind.name()
                    ),
                );
            }
        }
        let plan = PlanKeys {
            predictor: s
                .predictor
                .as_ref()
                .map(|p| *p.get_ref())
                .unwrap_or_default(),
            order: s.order.as_ref().map(|v| *v.get_ref()),
            window_s: s.window_s.as_ref().map(|v| *v.get_ref()),
            steps_per_period: s.steps_per_period.as_ref().map(|v| *v.get_ref()),
        };
        let horizon = s.horizon_s.as_ref().map(|v| *v.get_ref());
        if let Some(strategy) = plan.strategy(s.kind, horizon, None) {
            match plan_settings::validate(&strategy, &format!("strategy[{i}]")) {
                Ok(()) => {}
                Err(Error::Invalid { field, message }) => {
                    let at = keys
                        .iter()
                        .find(|(k, ..)| key(k) == field)
                        .and_then(|(_, at, _)| at.clone())
                        .unwrap_or(span);
                    return self.err(at, &field, message);
                }
                Err(e) => return Err(e),
            }
        }
        Ok(plan)
    }
}
