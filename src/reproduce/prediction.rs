//! Latching with wave prediction (docs/predictive-latching.md, issue 28), on the built-in
//! buoy with the ideal PTO (the planner's model; the thesis PTO has no planner yet):
//!
//! - [`horizon`]: how far ahead the heave excitation force is predicted for the site's
//!   spectra (JONSWAP γ = 1, 3.3, 7), by the AR model the controller uses (order 12 on samples
//!   Te/12, fitted on the past 30 Te), as the classic goodness of fit 1 − ‖F̂ − F‖²/‖F‖²
//!   against the horizon; and the mean power of predictive latching against its planning
//!   horizon in one sea state, beside the threshold rule [2.60] and the non-causal bound;
//! - [`fig_4_6_predictive`]: the thesis's figure 4.6 case (the design regular wave) with the
//!   predictive controller beside no control and the threshold rule.
//!
//! ```no_run
//! use wecstudy::reproduce::{Context, Options, prediction};
//! let r = prediction::horizon(&Options { quick: true }, &Context::default())?;
//! assert_eq!(r.record.accuracy.len(), 3); // γ = 1, 3.3, 7
//! # Ok::<(), wecstudy::Error>(())
//! ```

use super::records::{PredictionHorizon, PredictiveHeave};
use super::{
    Context, H_DESIGN, Options, Reproduced, T_DESIGN, checked, column, latching, regular,
    run_config,
};
use crate::Result;
use crate::control::Strategy;
use crate::control::predictor::{ArModel, PredictorKind, goodness_of_fit};
use crate::simulation::config::SimulationConfig;
use crate::waves::{Normalisation, SeaState, SpectrumShape};

/// The site's peak-enhancement factors drawn: a broad sea, the default, a narrow one.
pub const GAMMAS: [f64; 3] = [1.0, 3.3, 7.0];

/// The AR model's order and the sampling of the force, as the controller's defaults
/// (`PlannerSettings::for_period`): order 12 on samples Te/12, fitted on the past 30 Te.
const ORDER: usize = 12;
const SAMPLES_PER_PERIOD: f64 = 12.0;
const WINDOW_PERIODS: f64 = 30.0;
/// The forecast's reach drawn, in samples (1.5 Te).
const STEPS: usize = 18;

/// The predictive controller with `predictor`, horizon `horizon_s` (the strategy's default
/// when `None`), the PTO's damping.
pub fn predictive(predictor: PredictorKind, horizon_s: Option<f64>) -> Strategy {
    Strategy::LatchPredictive {
        predictor,
        horizon_s,
        order: None,
        window_s: None,
        damping_n_s_per_m: None,
    }
}

/// The non-causal bound at its defaults (2 T horizon, T/64 grid).
pub fn bound() -> Strategy {
    Strategy::LatchOptimal {
        horizon_s: None,
        steps_per_period: None,
        damping_n_s_per_m: None,
    }
}

/// The design irregular sea, JONSWAP γ: Hs 2.26 m, Te 8 s.
fn design_sea(gamma: f64) -> SeaState {
    SeaState::Irregular {
        spectrum: SpectrumShape::jonswap(gamma),
        hs: H_DESIGN,
        te: T_DESIGN,
        normalisation: Normalisation::Exact,
    }
}

/// Goodness of fit and mean power against the horizon (module docs).
pub fn horizon(opts: &Options, ctx: &Context) -> Result<Reproduced<PredictionHorizon>> {
    let model = ctx.model()?;
    let te = T_DESIGN;
    let dt = te / SAMPLES_PER_PERIOD;
    let record_s = if opts.quick { 500.0 } else { 1200.0 };
    let cfg = SimulationConfig {
        duration_s: record_s,
        keep_series: false,
        ..SimulationConfig::default()
    };
    let window = (WINDOW_PERIODS * te / dt) as usize;
    let mut accuracy = Vec::new();
    for &gamma in &GAMMAS {
        let comps = model.components(&design_sea(gamma), &cfg)?.components;
        let exc = model.excitation(&comps, &cfg)?;
        let force = |t: f64| {
            let mut f = [0.0];
            exc.eval(t, &mut f);
            f[0]
        };
        // Forecast origins every 7 s (not a multiple of the sampling, so the origins fall at
        // every phase of the waves), each with its own fit on the window before it.
        let (mut fc, mut tr) = (vec![Vec::new(); STEPS], vec![Vec::new(); STEPS]);
        let mut t0 = cfg.ramp_s + window as f64 * dt;
        while t0 + STEPS as f64 * dt < record_s {
            let past: Vec<f64> = (0..window)
                .map(|i| force(t0 - (window - 1 - i) as f64 * dt))
                .collect();
            if let Some(ar) = ArModel::fit(&past, ORDER) {
                let f = ar.forecast(&past, STEPS);
                for h in 0..STEPS {
                    fc[h].push(f[h]);
                    tr[h].push(force(t0 + (h + 1) as f64 * dt));
                }
            }
            t0 += 7.0;
        }
        let gof = (0..STEPS)
            .map(|h| goodness_of_fit(&fc[h], &tr[h]))
            .collect::<Vec<_>>();
        accuracy.push((gamma, gof));
    }
    let lead_periods = (1..=STEPS)
        .map(|h| h as f64 / SAMPLES_PER_PERIOD)
        .collect::<Vec<_>>();

    // Mean power against the planning horizon, the design sea with γ 3.3, one record.
    let sea = design_sea(3.3);
    let run = run_config(record_s, 100.0, false);
    let power = |s: &Strategy| -> Result<f64> {
        Ok(checked(model.simulate(&sea, s, &run)?, "prediction")?
            .summary
            .mean_power_mech_w)
    };
    let horizons: Vec<f64> = if opts.quick {
        vec![0.5, 1.0, 2.0]
    } else {
        vec![0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0]
    };
    let mut ar = Vec::new();
    let mut perfect = Vec::new();
    for &h in &horizons {
        ar.push(power(&predictive(PredictorKind::Ar, Some(h * te)))?);
        perfect.push(power(&predictive(PredictorKind::Perfect, Some(h * te)))?);
    }
    let threshold = power(&latching())?;
    let optimal = power(&bound())?;
    let best_ar = ar.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let reach = |g: &[f64]| g.iter().take_while(|&&v| v > 0.5).count() as f64 / SAMPLES_PER_PERIOD;
    let headline = format!(
        "AR forecast above 0.5 goodness of fit for {:.2} / {:.2} / {:.2} Te (γ 1 / 3.3 / 7); Hs {H_DESIGN} m, Te {te} s: threshold [2.60] {:.1} kW, predictive AR best {:.1} kW ({:.1} % of the bound), perfect at 2 Te {:.1} kW, bound {:.1} kW",
        reach(&accuracy[0].1),
        reach(&accuracy[1].1),
        reach(&accuracy[2].1),
        threshold / 1e3,
        best_ar / 1e3,
        100.0 * best_ar / optimal,
        perfect.last().copied().unwrap_or(f64::NAN) / 1e3,
        optimal / 1e3,
    );
    Ok(Reproduced {
        record: PredictionHorizon {
            hs: H_DESIGN,
            te,
            lead_periods,
            accuracy,
            horizon_periods: horizons,
            power_ar: ar,
            power_perfect: perfect,
            power_threshold: threshold,
            power_bound: optimal,
        },
        headline,
    })
}

/// The thesis's fig. 4.6 case with the predictive controller (module docs).
pub fn fig_4_6_predictive(opts: &Options, ctx: &Context) -> Result<Reproduced<PredictiveHeave>> {
    let model = ctx.model()?;
    // The AR model's window is 30 T: the record runs past it, averages the last 200 s, and
    // the figure shows six periods before the window's end (the planner's horizon is cut at
    // the end, so the last stroke is not the controller's steady state).
    let d = if opts.quick { 300.0 } else { 600.0 };
    let cfg = run_config(d, d - 200.0, true);
    let shown = |t: f64| t >= d - 7.0 * T_DESIGN && t <= d - T_DESIGN;
    let sea = regular(H_DESIGN, T_DESIGN);
    let runs = [
        ("no control", Strategy::None),
        ("threshold [2.60]", latching()),
        ("predictive, AR", predictive(PredictorKind::Ar, None)),
    ];
    let (mut t, mut eta) = (Vec::new(), Vec::new());
    let mut cases = Vec::new();
    for (label, s) in &runs {
        let r = checked(model.simulate(&sea, s, &cfg)?, label)?;
        let keep = column(&r, "t")?.into_iter().map(shown).collect::<Vec<_>>();
        let trim = |v: Vec<f64>| {
            v.into_iter()
                .zip(&keep)
                .filter_map(|(x, &k)| k.then_some(x))
                .collect::<Vec<_>>()
        };
        if t.is_empty() {
            t = trim(column(&r, "t")?);
            eta = trim(column(&r, "eta")?);
        }
        cases.push((
            label.to_string(),
            r.summary.mean_power_mech_w,
            trim(column(&r, "q_heave")?),
        ));
    }
    let bound = checked(model.simulate(&sea, &bound(), &cfg)?, "bound")?
        .summary
        .mean_power_mech_w;
    let headline = format!(
        "ideal PTO, regular H {H_DESIGN} m, T {T_DESIGN} s: mean power {:.1} kW without control, {:.1} kW threshold [2.60], {:.1} kW predictive AR; the bound {:.1} kW",
        cases[0].1 / 1e3,
        cases[1].1 / 1e3,
        cases[2].1 / 1e3,
        bound / 1e3
    );
    Ok(Reproduced {
        record: PredictiveHeave {
            sea: format!(
                "regular wave H = {H_DESIGN} m, T = {T_DESIGN} s (ideal PTO), mean powers over the last 200 s"
            ),
            t,
            eta,
            cases,
            power_bound: bound,
        },
        headline,
    })
}
