//! Fig. 4.7: mean mechanical power in regular waves against T and H: optimal linear damping,
//! latching by the thesis's rule [2.60], and latching tuned jointly with its damping.
//!
//! ```no_run
//! use wecstudy::reproduce::{Context, Options, power};
//! let r = power::fig_4_7(&Options { quick: true }, &Context::default())?;
//! assert_eq!(r.record.periods.len(), r.record.damping_vs_period.len());
//! # Ok::<(), wecstudy::Error>(())
//! ```

use super::{Context, Options, Reproduced, checked, latching, regular, run_config};
use crate::Result;
use crate::control::{Strategy, ThresholdRule};
use crate::reproduce::records::PowerCurves;
use crate::simulation::Model;
use crate::simulation::config::{PtoConfig, SimulationConfig};
use crate::waves::SeaState;

fn damping_of(model: &Model) -> f64 {
    match &model.device.pto {
        PtoConfig::Ideal(p) => p.damping_n_s_per_m,
        PtoConfig::Thesis(_) => 0.0,
    }
}

/// The best mean power over the linear damping coefficient, tuned as a study tunes it
/// (`study::tuning::maximise`: Brent's method on ln B) in [1 kN·s/m, 10 MN·s/m].
/// Returns (power, damping).
pub(crate) fn optimal_damping(
    model: &Model,
    sea: &SeaState,
    cfg: &SimulationConfig,
    evaluations: usize,
) -> Result<(f64, f64)> {
    let spec = crate::study::tuning::TuneSpec {
        lower: 1e3,
        upper: 1e7,
        log: true,
        max_evaluations: evaluations.max(3),
        tolerance: 1e-3,
    };
    let best = crate::study::tuning::maximise(&spec, |damping_n_s_per_m| {
        let s = Strategy::LinearDamping { damping_n_s_per_m };
        let r = checked(model.simulate(sea, &s, cfg)?, "linear damping")?;
        Ok((r.summary.mean_power_mech_w, ()))
    })?;
    Ok((best.power, best.param))
}

/// Latching with its threshold (0 … 1.2 H/2) and damping (10⁴ … 10⁷ N·s/m) tuned jointly
/// for the highest mean power (the study's Nelder–Mead); returns that power, W.
pub(crate) fn tuned_latching(
    model: &Model,
    sea: &SeaState,
    cfg: &SimulationConfig,
    evaluations: usize,
) -> Result<f64> {
    use crate::study::tuning::{JointSpec, TuneSpec, maximise_joint};
    let SeaState::Regular { height, .. } = *sea else {
        return Err(crate::Error::invalid("sea", "fig. 4.7 runs regular waves"));
    };
    let axis = |lower, upper, log| TuneSpec {
        lower,
        upper,
        log,
        max_evaluations: evaluations,
        tolerance: 1e-3,
    };
    let spec = JointSpec {
        axes: [axis(0.0, 0.6 * height, false), axis(1e4, 1e7, true)],
        start: [0.3 * height, damping_of(model)],
        step: 0.25,
        max_evaluations: evaluations.max(4),
        tolerance: 1e-3,
    };
    let best = maximise_joint(&spec, |threshold, damping| {
        let s = Strategy::LatchThreshold {
            threshold_m: Some(threshold),
            rule: ThresholdRule::Thesis,
            damping_n_s_per_m: Some(damping),
        };
        let r = checked(model.simulate(sea, &s, cfg)?, "tuned phase control")?;
        Ok((r.summary.mean_power_mech_w, ()))
    })?;
    Ok(best.power)
}

/// Fig. 4.7: mean mechanical power in regular waves against T (H = 2 m) and H (T = 8 s):
/// optimal linear damping, latching by the thesis's rule [2.60], and latching tuned.
pub fn fig_4_7(opts: &Options, ctx: &Context) -> Result<Reproduced<PowerCurves>> {
    let model = ctx.model()?;
    let (periods, heights, evals, d): (Vec<f64>, Vec<f64>, usize, f64) = if opts.quick {
        (vec![6.0, 10.0], vec![1.0, 3.0], 4, 60.0)
    } else {
        (
            (5..=12).map(|t| t as f64).collect(),
            vec![0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5],
            12,
            100.0,
        )
    };
    let (h_fixed, t_fixed) = (2.0, 8.0);
    let cfg = run_config(d, d / 2.0, false);
    let run = |sea: SeaState| -> Result<(f64, f64, f64)> {
        let (pd, _) = optimal_damping(model, &sea, &cfg, evals)?;
        let pl = checked(model.simulate(&sea, &latching(), &cfg)?, "phase control")?
            .summary
            .mean_power_mech_w;
        let pj = tuned_latching(model, &sea, &cfg, 3 * evals)?;
        Ok((pd, pl, pj))
    };
    let by_t: Vec<(f64, f64, f64)> = periods
        .iter()
        .map(|t| run(regular(h_fixed, *t)))
        .collect::<Result<_>>()?;
    let by_h: Vec<(f64, f64, f64)> = heights
        .iter()
        .map(|h| run(regular(*h, t_fixed)))
        .collect::<Result<_>>()?;
    let record = PowerCurves {
        height: h_fixed,
        periods: periods.clone(),
        damping_vs_period: by_t.iter().map(|p| p.0).collect(),
        phase_vs_period: by_t.iter().map(|p| p.1).collect(),
        tuned_vs_period: by_t.iter().map(|p| p.2).collect(),
        period: t_fixed,
        heights: heights.clone(),
        damping_vs_height: by_h.iter().map(|p| p.0).collect(),
        phase_vs_height: by_h.iter().map(|p| p.1).collect(),
        tuned_vs_height: by_h.iter().map(|p| p.2).collect(),
        waves: format!(
            "regular waves; [2.60] latching at {:.0} kN·s/m",
            damping_of(model) / 1e3
        ),
    };
    let range = |f: fn(&(f64, f64, f64)) -> f64| {
        let r: Vec<f64> = by_t.iter().chain(&by_h).map(f).collect();
        let max = r.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (r.iter().copied().fold(f64::INFINITY, f64::min), max)
    };
    let (min, max) = range(|p| p.1 / p.0);
    let (tmin, tmax) = range(|p| p.2 / p.0);
    let (k, _) = periods
        .iter()
        .enumerate()
        .fold((0, f64::INFINITY), |acc, (i, t)| {
            if (t - t_fixed).abs() < acc.1 {
                (i, (t - t_fixed).abs())
            } else {
                acc
            }
        });
    Ok(Reproduced {
        record,
        headline: format!(
            "phase control / optimal linear damping: [2.60] {min:.2} … {max:.2}, tuned {tmin:.2} … {tmax:.2}; at H = {h_fixed} m, T = {} s: {:.1} ([2.60]), {:.1} (tuned) vs {:.1} kW",
            periods[k],
            by_t[k].1 / 1e3,
            by_t[k].2 / 1e3,
            by_t[k].0 / 1e3
        ),
    })
}
