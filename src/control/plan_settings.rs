//! The planned strategies' settings: a `latch_predictive` or `latch_optimal` strategy, with its
//! defaults scaled to the wave period, as the [`super::predictive::Planner`]'s
//! [`PlannerSettings`], and the checks that name each field.
//!
//! ```
//! use wecstudy::control::plan_settings::PlannerSettings;
//! use wecstudy::control::predictor::PredictorKind;
//! let s = PlannerSettings::for_period(PredictorKind::Ar, 8.0, 1.0, 32.0);
//! assert_eq!((s.horizon_s, s.dt_s, s.order), (8.0, 0.25, 12));
//! ```

use super::Strategy;
use super::predictor::PredictorKind;
use crate::{Error, Result};

/// Planning grid steps per wave period of predictive latching.
pub const PREDICTIVE_STEPS_PER_PERIOD: f64 = 32.0;
/// Horizon of predictive latching by default, in wave periods.
pub const PREDICTIVE_HORIZON_PERIODS: f64 = 1.0;
/// Planning grid steps per wave period of the bound by default.
pub const OPTIMAL_STEPS_PER_PERIOD: f64 = 64.0;
/// Horizon of the bound by default, in wave periods.
pub const OPTIMAL_HORIZON_PERIODS: f64 = 2.0;

/// The planner settings of a `latch_predictive` or `latch_optimal` strategy in a sea of
/// (energy) period `t` (defaults filled in; other strategies get the predictive defaults).
pub fn resolve(strategy: &Strategy, t: f64) -> PlannerSettings {
    match *strategy {
        Strategy::LatchPredictive {
            predictor,
            horizon_s,
            order,
            window_s,
            ..
        } => {
            let mut s = PlannerSettings::for_period(
                predictor,
                t,
                PREDICTIVE_HORIZON_PERIODS,
                PREDICTIVE_STEPS_PER_PERIOD,
            );
            if let Some(h) = horizon_s {
                s.horizon_s = h;
            }
            if let Some(p) = order {
                s.order = p;
            }
            if let Some(w) = window_s {
                s.window_s = w;
            }
            s
        }
        Strategy::LatchOptimal {
            horizon_s,
            steps_per_period,
            ..
        } => {
            let mut s = PlannerSettings::for_period(
                PredictorKind::Perfect,
                t,
                OPTIMAL_HORIZON_PERIODS,
                steps_per_period.unwrap_or(OPTIMAL_STEPS_PER_PERIOD),
            );
            if let Some(h) = horizon_s {
                s.horizon_s = h;
            }
            s
        }
        _ => PlannerSettings::for_period(
            PredictorKind::Ar,
            t,
            PREDICTIVE_HORIZON_PERIODS,
            PREDICTIVE_STEPS_PER_PERIOD,
        ),
    }
}

/// Checks a planned strategy's own fields (`prefix.horizon_s`, …) and its damping.
pub fn validate(strategy: &Strategy, prefix: &str) -> Result<()> {
    let bad = |f: &str, v: f64, what: &str| {
        Err(Error::invalid(
            format!("{prefix}.{f}"),
            format!("{v} {what}"),
        ))
    };
    let pos = |f: &str, v: Option<f64>| match v {
        Some(v) if !(v.is_finite() && v > 0.0) => bad(f, v, "must be finite and > 0"),
        _ => Ok(()),
    };
    match *strategy {
        Strategy::LatchPredictive {
            horizon_s,
            order,
            window_s,
            ..
        } => {
            pos("horizon_s", horizon_s)?;
            pos("window_s", window_s)?;
            if order == Some(0) || order.is_some_and(|p| p > 200) {
                return Err(Error::invalid(
                    format!("{prefix}.order"),
                    format!("{} must be between 1 and 200", order.unwrap_or(0)),
                ));
            }
        }
        Strategy::LatchOptimal {
            horizon_s,
            steps_per_period,
            ..
        } => {
            pos("horizon_s", horizon_s)?;
            if let Some(s) = steps_per_period
                && !(s.is_finite() && (4.0..=4096.0).contains(&s))
            {
                return bad("steps_per_period", s, "must be between 4 and 4096");
            }
        }
        _ => {}
    }
    match strategy.engaged_damping() {
        Some(b) if !(b.is_finite() && b >= 0.0) => {
            bad("damping_n_s_per_m", b, "must be finite and ≥ 0")
        }
        _ => Ok(()),
    }
}

/// How the planner forecasts and searches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerSettings {
    /// Where the forecast comes from.
    pub predictor: PredictorKind,
    /// The planning horizon, s.
    pub horizon_s: f64,
    /// The planning grid step Δ, s.
    pub dt_s: f64,
    /// The predictor's sample interval, s.
    pub sample_s: f64,
    /// The AR order p.
    pub order: usize,
    /// The past window the AR model is fitted on, s.
    pub window_s: f64,
    /// The Kalman filter's measurement-noise variance, relative to the signal's variance.
    pub noise: f64,
    /// The AR model is refitted on the past window when it is this old, s (0: at every
    /// latch); between refits each forecast runs the last fit on the newest samples.
    pub refit_s: f64,
}

impl PlannerSettings {
    /// Settings scaled to a wave period `t`: horizon `horizon_periods` t, grid t /
    /// `steps_per_period`, AR samples t/12, order 12, a 30 t window refitted once a period
    /// for AR (about every other latch; tested: the forecast's goodness of fit moves < 0.005)
    /// and at every latch for Kalman (once a period costs it 0.007 of goodness of fit), noise 1e-3.
    pub fn for_period(
        predictor: PredictorKind,
        t: f64,
        horizon_periods: f64,
        steps_per_period: f64,
    ) -> PlannerSettings {
        PlannerSettings {
            predictor,
            horizon_s: horizon_periods * t,
            dt_s: t / steps_per_period,
            sample_s: t / 12.0,
            order: 12,
            window_s: 30.0 * t,
            noise: 1e-3,
            refit_s: if predictor == PredictorKind::Kalman {
                0.0
            } else {
                t
            },
        }
    }
}
