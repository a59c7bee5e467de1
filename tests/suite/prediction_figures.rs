//! The predictive-latching figures draw what the strategies give: the AR forecast predicts a
//! narrow sea further ahead than a broad one, with planning horizons of a period or more the
//! strategies keep their order (threshold ≤ AR ≤ perfect ≤ bound), and the files carry the
//! numbers the record holds (the CSV's powers, the legend's kW).

use crate::common;

use wecstudy::reproduce::{Context, Options, prediction};

/// The bound's own convergence (docs/predictive-latching.md: grid and horizon move it by
/// < 0.1 %), the tolerance of "≤ bound".
const BOUND_TOL: f64 = 2e-3;

#[test]
fn prediction_horizon_figure_orders_the_strategies_and_holds_the_records_numbers() {
    let opts = Options { quick: true };
    let r = prediction::horizon(&opts, &Context::default()).unwrap();
    let d = &r.record;
    println!("{}", r.headline);
    assert_eq!(d.accuracy.len(), 3);
    for (gamma, gof) in &d.accuracy {
        assert_eq!(gof.len(), d.lead_periods.len());
        // One sample (Te/12) ahead an AR(12) model of a smooth force is nearly exact.
        assert!(gof[0] > 0.95, "γ {gamma}: one step ahead {}", gof[0]);
    }
    // The narrow sea (γ 7) is predicted better than the broad one (γ 1) beyond the first
    // samples, where both are still near 1.
    let (broad, narrow) = (&d.accuracy[0].1, &d.accuracy[2].1);
    for k in 3..broad.len() {
        assert!(
            narrow[k] > broad[k],
            "lead {:.2} Te: γ 7 {} vs γ 1 {}",
            d.lead_periods[k],
            narrow[k],
            broad[k]
        );
    }
    for (k, &h) in d.horizon_periods.iter().enumerate() {
        let (ar, perfect) = (d.power_ar[k], d.power_perfect[k]);
        assert!(
            perfect <= d.power_bound * (1.0 + BOUND_TOL) && ar <= d.power_bound * (1.0 + BOUND_TOL),
            "horizon {h} Te: AR {ar}, perfect {perfect}, bound {}",
            d.power_bound
        );
        // Planning over a period or more: prediction pays over the causal rule, and the true
        // future over its forecast (shorter horizons are myopic for either).
        if h >= 1.0 {
            assert!(
                ar > d.power_threshold,
                "horizon {h} Te: AR {ar} vs threshold {}",
                d.power_threshold
            );
            assert!(
                ar <= perfect * (1.0 + BOUND_TOL),
                "horizon {h} Te: AR {ar} vs perfect {perfect}"
            );
        }
    }
    // The CSV has the record's powers in kW, each (horizon, power) of the AR series.
    let dir = common::temp_dir("prediction-figure");
    wecstudy::figures::prediction::horizon(d, &dir).unwrap();
    let csv = std::fs::read_to_string(dir.join("prediction_horizon.csv")).unwrap();
    let rows: Vec<(f64, f64)> = csv
        .lines()
        .filter(|l| l.contains(",predictive, AR,") || l.contains(",\"predictive, AR\","))
        .map(|l| {
            let f: Vec<&str> = l.rsplitn(3, ',').collect();
            (f[1].parse().unwrap(), f[0].parse().unwrap())
        })
        .collect();
    assert_eq!(rows.len(), d.horizon_periods.len(), "{csv}");
    for ((h, kw), (&hh, &w)) in rows.iter().zip(d.horizon_periods.iter().zip(&d.power_ar)) {
        assert!(
            (h - hh).abs() < 1e-9 && (kw - w / 1e3).abs() < 1e-6 * kw.abs().max(1.0),
            "{h} {kw} vs {hh} {w}"
        );
    }
}

#[test]
fn fig_4_6_with_the_predictive_controller_lies_between_the_threshold_rule_and_the_bound() {
    let opts = Options { quick: true };
    let r = prediction::fig_4_6_predictive(&opts, &Context::default()).unwrap();
    let d = &r.record;
    println!("{}", r.headline);
    let power = |name: &str| d.cases.iter().find(|c| c.0.starts_with(name)).unwrap().1;
    let (none, threshold, ar) = (power("no control"), power("threshold"), power("predictive"));
    // Latching multiplies the power of this buoy in its design wave (thesis fig. 4.6), and a
    // release planned on a good forecast gains on the causal rule without passing the bound.
    assert!(threshold > 2.0 * none, "{threshold} vs {none}");
    assert!(ar > threshold, "{ar} vs {threshold}");
    assert!(
        ar <= d.power_bound * (1.0 + BOUND_TOL),
        "{ar} vs {}",
        d.power_bound
    );
    // Six periods of the records are drawn, one time axis for all.
    let span = d.t.last().unwrap() - d.t.first().unwrap();
    assert!((span - 48.0).abs() < 0.2, "{span}");
    assert!(d.cases.iter().all(|c| c.2.len() == d.t.len()) && d.eta.len() == d.t.len());
    // The legend the user reads carries each run's mean power.
    let dir = common::temp_dir("prediction-fig46");
    wecstudy::figures::prediction::fig_4_6_predictive(d, &dir).unwrap();
    let svg = std::fs::read_to_string(dir.join("fig4_6_predictive.svg")).unwrap();
    for (label, p, _) in &d.cases {
        let text = format!("{label}: mean power {:.1} kW", p / 1e3);
        assert!(svg.contains(&text), "the SVG lacks `{text}`");
    }
}
