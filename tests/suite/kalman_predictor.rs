//! The Kalman predictor of predictive latching (issue 28): its forecast of the record's heave
//! excitation, goodness of fit against lead time from origins 3.7 s apart (as latches come),
//! and the mean power it gives on the suite's irregular records (printed beside AR's).

use wecstudy::control::predictive::{Planner, PlannerSettings};
use wecstudy::control::predictor::{PredictorKind, goodness_of_fit};

use crate::predictive_latching::{
    heave_force, irregular, irregular_config, model, power, predictive,
};

/// Goodness of fit of the planner's forecast over one Te (its 32 midpoints) and at the ends
/// of its four quarters, from origins every 3.7 s over [300, 890 − Te] s.
fn accuracy(kind: PredictorKind, gamma: f64) -> (f64, [f64; 4]) {
    let m = model();
    let cfg = irregular_config(6);
    let te = 8.0;
    let lin = wecstudy::simulation::planned::linear_heave(&m.body, &m.radiation, 0.0, 2e5, false)
        .unwrap();
    let exc = irregular(&m, 2.0, te, gamma, &cfg);
    let truth = |t: f64| heave_force(&exc, t);
    let s = PlannerSettings::for_period(kind, te, 1.0, 32.0);
    let mut p = Planner::new(&lin, s).unwrap();
    let (mut fc, mut tr) = (Vec::new(), Vec::new());
    let mut at: [(Vec<f64>, Vec<f64>); 4] = Default::default();
    let mut t0 = 300.0;
    while t0 + te < 890.0 {
        let f = p.forecast_at(t0, &truth).to_vec();
        for (k, v) in f.iter().enumerate() {
            let x = truth(t0 + (k as f64 + 0.5) * s.dt_s);
            fc.push(*v);
            tr.push(x);
            if k % 8 == 7 {
                at[k / 8].0.push(*v);
                at[k / 8].1.push(x);
            }
        }
        t0 += 3.7;
    }
    let q = at.map(|(f, x)| goodness_of_fit(&f, &x));
    (goodness_of_fit(&fc, &tr), q)
}

/// The goodness of fit over one Te of the filter this one replaced (a time-varying filter
/// from a broad prior through the 48 samples before each latch, commit 2ed0857), measured by
/// [`accuracy`] on the same records: γ 1, 3.3, 7.
const TIME_VARYING: [f64; 3] = [0.7532, 0.8021, 0.8478];

/// The steady-state filter (its gain carried along the record) forecasts as well as the
/// time-varying filter it replaced, at least to 0.001 over one Te, and keeps the order of the
/// seas (a narrow sea predicted better); on these noise-free records it stays below the AR
/// model it filters on (its measurement noise is a model of sensors, not of the record).
#[test]
fn the_kalman_forecast_predicts_the_record_as_well_as_the_filter_it_replaced() {
    let mut last = 0.0;
    for (gamma, before) in [1.0, 3.3, 7.0].into_iter().zip(TIME_VARYING) {
        let (ar, ar_q) = accuracy(PredictorKind::Ar, gamma);
        let (k, k_q) = accuracy(PredictorKind::Kalman, gamma);
        println!(
            "γ {gamma}: goodness of fit over one Te: AR {ar:.4} (at ¼…1 Te {ar_q:.4?}), Kalman {k:.4} ({k_q:.4?}), the time-varying filter {before:.4}"
        );
        assert!(k >= before - 1e-3, "γ {gamma}: Kalman {k} vs {before}");
        assert!(k <= ar, "γ {gamma}: Kalman {k} vs AR {ar}");
        assert!(
            k > last,
            "γ {gamma}: {k} not above the broader sea's {last}"
        );
        last = k;
    }
}

/// The carried-covariance filter absorbs what the per-latch filter it replaced did (its mean
/// powers on these records, measured on that filter: 8.367, 49.041, 160.758 kW; the change
/// moves them by 0.08 % at most), and no more than perfect prediction (+0.5 %, the suite's
/// tolerance between planned strategies).
#[test]
fn kalman_prediction_absorbs_what_the_per_latch_filter_did_and_no_more_than_perfect() {
    let m = model();
    let before = [8.367e3, 49.041e3, 160.758e3];
    for ((hs, te, seed), old) in [(1.0, 6.0, 1), (2.0, 8.0, 2), (3.5, 10.0, 3)]
        .into_iter()
        .zip(before)
    {
        let cfg = irregular_config(seed);
        let exc = irregular(&m, hs, te, 3.3, &cfg);
        let at = (hs, te, None);
        let k = power(&m, &exc, at, &predictive(PredictorKind::Kalman), &cfg);
        let p = power(&m, &exc, at, &predictive(PredictorKind::Perfect), &cfg);
        eprintln!(
            "Hs {hs} Te {te} seed {seed}: Kalman {:.3} kW (per-latch filter {:.3}), perfect {:.3} kW",
            k / 1e3,
            old / 1e3,
            p / 1e3
        );
        assert!(
            (k / old - 1.0).abs() < 2e-3,
            "Hs {hs} Te {te}: Kalman {k} W against the per-latch filter's {old} W"
        );
        assert!(
            k <= 1.005 * p,
            "Hs {hs} Te {te}: Kalman {k} W above perfect {p} W"
        );
    }
}
