//! The predictive-latching figures (records of [`crate::reproduce::prediction`]): the AR
//! forecast's goodness of fit and the mean power against the horizon, and fig. 4.6's case with
//! the predictive controller.
//!
//! ```no_run
//! use wecstudy::reproduce::{Context, Options, prediction};
//! let r = prediction::horizon(&Options { quick: true }, &Context::default()).unwrap();
//! wecstudy::figures::prediction::horizon(&r.record, std::path::Path::new("gallery")).unwrap();
//! ```

use std::path::{Path, PathBuf};

use super::line::{Legend, LineFigure, Panel, Series};
use crate::Result;
use crate::reproduce::records::{PredictionHorizon, PredictiveHeave};

/// Draws `prediction_horizon.*`: goodness of fit against lead time, mean power (kW) against
/// the planning horizon with the threshold rule and the bound as flat lines.
pub fn horizon(d: &PredictionHorizon, dir: &Path) -> Result<Vec<PathBuf>> {
    let mut accuracy = Panel::new("lead time [Te]", "goodness of fit 1 − ‖F̂ − F‖²/‖F‖²")
        .title(format!(
            "AR(12) forecast of the heave excitation, JONSWAP Hs = {} m, Te = {} s",
            d.hs, d.te
        ))
        .legend(Legend::UpperRight)
        .y_range(-0.2, 1.05);
    for (k, (gamma, gof)) in d.accuracy.iter().enumerate() {
        accuracy = accuracy.series(
            Series::line_markers(format!("γ = {gamma}"), d.lead_periods.clone(), gof.clone())
                .colour(k),
        );
    }
    let kw = |v: &[f64]| v.iter().map(|p| p / 1e3).collect::<Vec<_>>();
    let h = &d.horizon_periods;
    let flat = |p: f64| vec![p / 1e3; h.len()];
    LineFigure::new("Latching with wave prediction against the horizon")
        .panel(accuracy)
        .panel(
            Panel::new("planning horizon [Te]", "mean power [kW]")
                .title(format!(
                    "JONSWAP γ = 3.3, Hs = {} m, Te = {} s, ideal PTO",
                    d.hs, d.te
                ))
                .legend(Legend::LowerRight)
                .series(
                    Series::line_markers("predictive, AR", h.clone(), kw(&d.power_ar)).colour(0),
                )
                .series(
                    Series::line_markers("predictive, perfect", h.clone(), kw(&d.power_perfect))
                        .colour(1),
                )
                .series(
                    Series::dashed("threshold [2.60]", h.clone(), flat(d.power_threshold))
                        .colour(2),
                )
                .series(
                    Series::dashed("bound (non-causal)", h.clone(), flat(d.power_bound)).colour(3),
                ),
        )
        .save(dir, "prediction_horizon")
}

/// Draws `fig4_6_predictive.*`: the heave records of each strategy, mean powers in the legend.
pub fn fig_4_6_predictive(d: &PredictiveHeave, dir: &Path) -> Result<Vec<PathBuf>> {
    let mut panel = Panel::new("time t [s]", "heave q₃ [m]")
        .title(format!("bound (non-causal): {:.1} kW", d.power_bound / 1e3))
        .series(Series::dashed("η", d.t.clone(), d.eta.clone()).colour(3));
    for (k, (label, p, q)) in d.cases.iter().enumerate() {
        let name = format!("{label}: mean power {:.1} kW", p / 1e3);
        let s = if k == 0 {
            Series::dashed(name, d.t.clone(), q.clone())
        } else {
            Series::line(name, d.t.clone(), q.clone())
        };
        panel = panel.series(s.colour(k));
    }
    LineFigure::new(format!("Heave with predictive latching, {}", d.sea))
        .panel(panel)
        .save(dir, "fig4_6_predictive")
}
