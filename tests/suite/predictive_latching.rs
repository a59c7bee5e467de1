//! Latching with wave prediction and the non-causal bound (issue 28): the bound equals the
//! best fixed-duration latch in regular waves and perfect prediction reaches it; on irregular
//! records threshold ≤ predictive(perfect) ≤ bound, AR and Kalman ≤ perfect, no strategy
//! beats the bound, and the bound is converged in its grid and horizon; the AR predictor's
//! spectrum and reach follow the record's own spectrum; every run closes its energy balance.

use std::sync::Arc;

use wecstudy::control::Strategy;
use wecstudy::control::predictive::{LinearHeave, Planner, PlannerSettings};
use wecstudy::control::predictor::{ArModel, PredictorKind, goodness_of_fit};
use wecstudy::simulation::Model;
use wecstudy::simulation::config::{DeviceConfig, SimulationConfig};
use wecstudy::waves::{Normalisation, SeaState, Spectrum, SpectrumShape, WaveExcitation};

pub(crate) fn model() -> Model {
    Model::load(&DeviceConfig::default()).unwrap()
}

/// Mean mechanical power of a run, W, after checking its energy balance closes below 1e-4.
pub(crate) fn power(
    model: &Model,
    exc: &Arc<WaveExcitation>,
    sea: (f64, f64, Option<f64>),
    s: &Strategy,
    cfg: &SimulationConfig,
) -> f64 {
    let r = model
        .simulate_excitation(exc, sea.0, sea.1, sea.2, s, cfg)
        .unwrap();
    assert_eq!(r.summary.status, "finished", "{s:?}");
    assert!(
        r.summary.energy_residual.abs() < 1e-4,
        "{s:?}: energy residual {:.2e}",
        r.summary.energy_residual
    );
    r.summary.mean_power_mech_w
}

pub(crate) fn predictive(p: PredictorKind) -> Strategy {
    Strategy::LatchPredictive {
        predictor: p,
        horizon_s: None,
        order: None,
        window_s: None,
        damping_n_s_per_m: None,
    }
}

pub(crate) fn optimal(horizon_s: Option<f64>, steps: Option<f64>) -> Strategy {
    Strategy::LatchOptimal {
        horizon_s,
        steps_per_period: steps,
        damping_n_s_per_m: None,
    }
}

pub(crate) fn duration(d: f64) -> Strategy {
    Strategy::LatchDuration {
        duration_s: d,
        damping_n_s_per_m: None,
    }
}

/// The best fixed-duration latch: a scan of `n` durations over [0, 0.6 T], then golden
/// section around the best to 1e-3 s. Returns (duration, power).
pub(crate) fn best_duration(f: &mut dyn FnMut(f64) -> f64, t: f64, n: usize) -> (f64, f64) {
    let xs: Vec<f64> = (0..n)
        .map(|i| 0.6 * t * i as f64 / (n - 1) as f64)
        .collect();
    let ys: Vec<f64> = xs.iter().map(|&x| f(x)).collect();
    let i = (0..n).max_by(|&a, &b| ys[a].total_cmp(&ys[b])).unwrap();
    let (mut a, mut b) = (xs[i.saturating_sub(1)], xs[(i + 1).min(n - 1)]);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    while b - a > 1e-3 {
        if fc > fd {
            (b, d, fd) = (d, c, fc);
            c = b - g * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    let (x, y) = if fc > fd { (c, fc) } else { (d, fd) };
    if y >= ys[i] { (x, y) } else { (xs[i], ys[i]) }
}

/// Mean PTO power of a run over [a, b], W, from its `p_pto` series (trapezoids).
fn mean_series_power(r: &wecstudy::simulation::Response, a: f64, b: f64) -> f64 {
    let s = r.series.as_ref().unwrap();
    let (t, p) = (s.column("t").unwrap(), s.column("p_pto").unwrap());
    let mut e = 0.0;
    for k in 1..t.len() {
        if t[k - 1] >= a - 1e-9 && t[k] <= b + 1e-9 {
            e += 0.5 * (p[k - 1] + p[k]) * (t[k] - t[k - 1]);
        }
    }
    e / (b - a)
}

/// In regular waves (several H and T), over the whole averaging window the bound is no more
/// than 0.2 % below the best fixed-duration latch (it may be above: it knows the window
/// ends and uses its last strokes); in the periodic steady state (whole periods from the end
/// of the transient to two horizons before the end) the two are equal within 0.2 %; perfect
/// prediction is within 1 % of the bound.
fn regular_cases(cases: &[(f64, f64)]) {
    let m = model();
    let cfg = SimulationConfig {
        duration_s: 400.0,
        rtol: 1e-6,
        atol: 1e-8,
        ..SimulationConfig::default()
    };
    let series = SimulationConfig {
        keep_series: true,
        output_dt_s: 0.005,
        ..cfg.clone()
    };
    for &(h, t) in cases {
        let sea = SeaState::Regular {
            height: h,
            period: t,
        };
        let comps = m.components(&sea, &cfg).unwrap().components;
        let exc = Arc::new(m.excitation(&comps, &cfg).unwrap());
        let at = (h, t, Some(t));
        let (d, best) = best_duration(&mut |d| power(&m, &exc, at, &duration(d), &cfg), t, 13);
        let bound = power(&m, &exc, at, &optimal(None, None), &cfg);
        let perfect = power(&m, &exc, at, &predictive(PredictorKind::Perfect), &cfg);
        let run = |s: &Strategy| {
            m.simulate_excitation(&exc, h, t, Some(t), s, &series)
                .unwrap()
        };
        let a = cfg.transient_s;
        let b = a + ((cfg.duration_s - 4.0 * t - a) / t).floor() * t;
        let steady_best = mean_series_power(&run(&duration(d)), a, b);
        let steady_bound = mean_series_power(&run(&optimal(None, None)), a, b);
        println!(
            "H {h} T {t}: best duration {d:.3} s {:.3} kW, bound {:.3} kW ({:+.3} %), perfect {:.3} kW ({:+.3} %); steady state [{a}, {b}] s: bound {:+.3} % of the best duration",
            best / 1e3,
            bound / 1e3,
            100.0 * (bound / best - 1.0),
            perfect / 1e3,
            100.0 * (perfect / best - 1.0),
            100.0 * (steady_bound / steady_best - 1.0)
        );
        assert!(
            bound >= best * (1.0 - 2e-3),
            "H {h} T {t}: bound {bound} below the best duration {best}"
        );
        assert!(
            (steady_bound / steady_best - 1.0).abs() < 2e-3,
            "H {h} T {t}: steady state bound {steady_bound} vs {steady_best}"
        );
        assert!(
            (perfect / bound - 1.0).abs() < 1e-2,
            "H {h} T {t}: perfect {perfect} vs {bound}"
        );
    }
}

#[test]
fn in_regular_waves_the_bound_is_the_best_fixed_duration_latch_and_perfect_prediction_reaches_it() {
    regular_cases(&[(1.0, 6.0), (2.26, 8.0)]);
}

#[test]
fn in_long_regular_waves_the_bound_is_the_best_fixed_duration_latch() {
    regular_cases(&[(2.0, 10.0), (3.0, 12.0), (1.5, 11.0)]);
}

pub(crate) fn jonswap(gamma: f64) -> SpectrumShape {
    SpectrumShape::Jonswap {
        gamma,
        sigma_low: 0.07,
        sigma_high: 0.09,
    }
}

pub(crate) fn irregular(
    m: &Model,
    hs: f64,
    te: f64,
    gamma: f64,
    cfg: &SimulationConfig,
) -> Arc<WaveExcitation> {
    let sea = SeaState::Irregular {
        spectrum: jonswap(gamma),
        hs,
        te,
        normalisation: Normalisation::Exact,
    };
    let comps = m.components(&sea, cfg).unwrap().components;
    Arc::new(m.excitation(&comps, cfg).unwrap())
}

pub(crate) fn irregular_config(seed: u64) -> SimulationConfig {
    SimulationConfig {
        duration_s: 900.0,
        rtol: 5e-6,
        atol: 5e-7,
        seed,
        keep_series: false,
        ..SimulationConfig::default()
    }
}

#[test]
fn on_every_irregular_record_threshold_and_predictors_stay_below_the_bound_which_no_strategy_beats()
{
    let m = model();
    for (hs, te, seed) in [(1.0, 6.0, 1), (2.0, 8.0, 2), (3.5, 10.0, 3)] {
        let cfg = irregular_config(seed);
        let exc = irregular(&m, hs, te, 3.3, &cfg);
        let at = (hs, te, None);
        let p = |s: &Strategy| power(&m, &exc, at, s, &cfg);
        let bound = p(&optimal(None, None));
        let threshold = p(&Strategy::default());
        let perfect = p(&predictive(PredictorKind::Perfect));
        let ar = p(&predictive(PredictorKind::Ar));
        let kalman = p(&predictive(PredictorKind::Kalman));
        // The causal strategies at their best on this very record: thresholds and durations scanned.
        let mut causal: Vec<(String, f64)> = vec![
            ("threshold [2.60]".into(), threshold),
            ("predictive ar".into(), ar),
            ("predictive kalman".into(), kalman),
        ];
        for k in 0..9 {
            let thr = 0.5 * hs * 0.15 * k as f64;
            let s = Strategy::LatchThreshold {
                threshold_m: Some(thr),
                rule: Default::default(),
                damping_n_s_per_m: None,
            };
            causal.push((format!("threshold {thr:.3} m"), p(&s)));
            let d = 0.06 * te * k as f64;
            causal.push((format!("duration {d:.2} s"), p(&duration(d))));
        }
        let (best_name, best) = causal
            .iter()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .cloned()
            .unwrap();
        println!(
            "Hs {hs} Te {te} seed {seed}: bound {:.2} kW; threshold {:.1} %, perfect {:.1} %, AR {:.1} %, Kalman {:.1} %, best causal ({best_name}) {:.1} % of the bound",
            bound / 1e3,
            100.0 * threshold / bound,
            100.0 * perfect / bound,
            100.0 * ar / bound,
            100.0 * kalman / bound,
            100.0 * best / bound
        );
        assert!(
            threshold <= perfect,
            "Hs {hs}: threshold {threshold} > perfect {perfect}"
        );
        // Both are receding-horizon plans of the same linear model: 0.5 % stated tolerance.
        assert!(
            perfect <= 1.005 * bound,
            "Hs {hs}: perfect {perfect} > bound {bound}"
        );
        assert!(
            ar <= 1.005 * perfect,
            "Hs {hs}: AR {ar} > perfect {perfect}"
        );
        assert!(
            kalman <= 1.005 * perfect,
            "Hs {hs}: Kalman {kalman} > perfect {perfect}"
        );
        // No causal strategy, at any of its parameters scanned, beats the bound.
        for (name, v) in &causal {
            assert!(
                *v <= bound,
                "Hs {hs} Te {te}: {name} {v} W beats the bound {bound} W"
            );
        }
    }
}

#[test]
fn the_bound_is_converged_in_its_grid_and_horizon() {
    let m = model();
    let cfg = irregular_config(2);
    let (hs, te) = (2.0, 8.0);
    let exc = irregular(&m, hs, te, 3.3, &cfg);
    let at = (hs, te, None);
    let base = power(&m, &exc, at, &optimal(None, None), &cfg);
    let finer = power(&m, &exc, at, &optimal(None, Some(128.0)), &cfg);
    let longer = power(&m, &exc, at, &optimal(Some(3.0 * te), None), &cfg);
    println!(
        "bound {:.3} kW, grid T/128 {:+.3} %, horizon 3 T {:+.3} %",
        base / 1e3,
        100.0 * (finer / base - 1.0),
        100.0 * (longer / base - 1.0)
    );
    assert!((finer / base - 1.0).abs() < 2e-3, "grid: {finer} vs {base}");
    assert!(
        (longer / base - 1.0).abs() < 2e-3,
        "horizon: {longer} vs {base}"
    );
}

/// Heave excitation force of a record at t, N.
pub(crate) fn heave_force(exc: &WaveExcitation, t: f64) -> f64 {
    let mut f = [0.0];
    exc.eval(t, &mut f);
    f[0]
}

#[test]
fn the_ar_model_follows_the_records_spectrum_and_predicts_a_narrow_sea_further_ahead() {
    let m = model();
    let cfg = irregular_config(4);
    let te = 8.0;
    let dt = te / 12.0;
    let mut reach = Vec::new();
    for gamma in [1.0, 7.0] {
        let exc = irregular(&m, 2.0, te, gamma, &cfg);
        // The AR model fitted on the whole averaged record: its spectrum's peak where the
        // force spectrum |F̂₃(ω)|² S(ω) of the sea has its own.
        let x: Vec<f64> = (0..((800.0 / dt) as usize))
            .map(|k| heave_force(&exc, 100.0 + k as f64 * dt))
            .collect();
        let ar = ArModel::fit(&x, 12).unwrap();
        let spectrum = Spectrum::from_te(jonswap(gamma), 2.0, te, Normalisation::Exact).unwrap();
        let ws: Vec<f64> = (0..400).map(|i| 0.3 + 1.7 * i as f64 / 400.0).collect();
        // Spectral centroids ∫ω S dω / ∫S dω over the band: the peak of a broad (γ = 1)
        // spectrum is too flat to locate, its centroid is not.
        let centroid = |f: &dyn Fn(f64) -> f64| {
            let (m0, m1) = ws
                .iter()
                .fold((0.0, 0.0), |(a, b), &w| (a + f(w), b + w * f(w)));
            m1 / m0
        };
        let sea_mean =
            centroid(&|w| m.hydro.excitation_at(w).unwrap()[0].norm_sqr() * spectrum.density(w));
        let ar_mean = centroid(&|w| {
            let (mut re, mut im) = (1.0, 0.0);
            for (k, a) in ar.coefficients.iter().enumerate() {
                let ph = w * dt * (k + 1) as f64;
                re -= a * ph.cos();
                im += a * ph.sin();
            }
            1.0 / (re * re + im * im)
        });
        println!(
            "γ {gamma}: force spectrum centroid {sea_mean:.3} rad/s, AR(12) spectrum centroid {ar_mean:.3} rad/s"
        );
        assert!(
            (ar_mean / sea_mean - 1.0).abs() < 0.05,
            "γ {gamma}: {ar_mean} vs {sea_mean}"
        );
        // Goodness of fit against horizon, from origins every 7 s with a 30 Te window.
        let steps = 12;
        let (mut fc, mut tr) = (vec![Vec::new(); steps], vec![Vec::new(); steps]);
        let mut t0 = 300.0;
        while t0 + te < 890.0 {
            let n = (30.0 * te / dt) as usize;
            let past: Vec<f64> = (0..n)
                .map(|i| heave_force(&exc, t0 - (n - 1 - i) as f64 * dt))
                .collect();
            let ar = ArModel::fit(&past, 12).unwrap();
            let f = ar.forecast(&past, steps);
            for (h, (fc, tr)) in fc.iter_mut().zip(tr.iter_mut()).enumerate() {
                fc.push(f[h]);
                tr.push(heave_force(&exc, t0 + (h + 1) as f64 * dt));
            }
            t0 += 7.0;
        }
        let gof: Vec<f64> = (0..steps)
            .map(|h| goodness_of_fit(&fc[h], &tr[h]))
            .collect();
        println!(
            "γ {gamma}: goodness of fit at 1..12 × Te/12: {:?}",
            gof.iter().map(|g| format!("{g:.3}")).collect::<Vec<_>>()
        );
        assert!(gof[0] > 0.95, "γ {gamma}: one step ahead {}", gof[0]);
        reach.push(gof);
    }
    // The narrow sea is predicted better at every horizon beyond the first steps, and stays
    // above a goodness of fit of 0.5 further ahead.
    for (h, (narrow, broad)) in reach[1].iter().zip(&reach[0]).enumerate().skip(2) {
        assert!(narrow > broad, "horizon {h}: γ 7 {narrow} vs γ 1 {broad}");
    }
    let until = |g: &Vec<f64>| g.iter().take_while(|&&v| v > 0.5).count();
    assert!(until(&reach[1]) > until(&reach[0]), "{reach:?}");
}

#[test]
fn the_ar_and_kalman_planners_never_read_the_future_and_perfect_does() {
    let m = model();
    let cfg = irregular_config(5);
    let exc = irregular(&m, 2.0, 8.0, 3.3, &cfg);
    let lin: LinearHeave =
        wecstudy::simulation::planned::linear_heave(&m.body, &m.radiation, 0.0, 2e5, false)
            .unwrap();
    let t0 = 400.0;
    let truth = |t: f64| heave_force(&exc, t);
    let altered = |t: f64| heave_force(&exc, t) + if t > t0 { 3e5 * (0.9 * t).sin() } else { 0.0 };
    let mut x0 = vec![0.0; 2 + m.radiation.n_states()];
    x0[0] = -0.6;
    for (kind, same) in [
        (PredictorKind::Ar, true),
        (PredictorKind::Kalman, true),
        (PredictorKind::Perfect, false),
    ] {
        let s = PlannerSettings::for_period(kind, 8.0, 1.0, 32.0);
        let mut p = Planner::new(&lin, s).unwrap();
        let a = p.plan(t0, &x0, &truth);
        let b = p.plan(t0, &x0, &altered);
        assert_eq!(a == b, same, "{kind:?}: holds {a} and {b}");
    }
}

#[test]
fn refitting_the_ar_model_once_a_period_forecasts_as_well_as_refitting_at_every_latch() {
    let m = model();
    let cfg = irregular_config(6);
    let te = 8.0;
    let lin = wecstudy::simulation::planned::linear_heave(&m.body, &m.radiation, 0.0, 2e5, false)
        .unwrap();
    for gamma in [1.0, 3.3] {
        let exc = irregular(&m, 2.0, te, gamma, &cfg);
        let truth = |t: f64| heave_force(&exc, t);
        let mut gof = Vec::new();
        for (kind, refit_s) in [(PredictorKind::Ar, 0.0), (PredictorKind::Ar, te)] {
            let s = PlannerSettings {
                refit_s,
                ..PlannerSettings::for_period(kind, te, 1.0, 32.0)
            };
            assert_eq!(PlannerSettings::for_period(kind, te, 1.0, 32.0).refit_s, te);
            assert_eq!(
                PlannerSettings::for_period(PredictorKind::Kalman, te, 1.0, 32.0).refit_s,
                0.0
            );
            let mut p = Planner::new(&lin, s).unwrap();
            let (mut fc, mut tr) = (Vec::new(), Vec::new());
            // Origins 3.7 s apart, as latches come in this sea.
            let mut t0 = 300.0;
            while t0 + te < 890.0 {
                let f = p.forecast_at(t0, &truth).to_vec();
                for (k, v) in f.iter().enumerate() {
                    fc.push(*v);
                    tr.push(truth(t0 + (k as f64 + 0.5) * s.dt_s));
                }
                t0 += 3.7;
            }
            gof.push(goodness_of_fit(&fc, &tr));
        }
        println!(
            "γ {gamma}: goodness of fit over one Te, AR refitted at every latch {:.4}, once a Te {:.4}",
            gof[0], gof[1]
        );
        assert!(gof[0] > 0.3, "{gof:?}");
        assert!((gof[1] - gof[0]).abs() < 5e-3, "AR: {gof:?}");
    }
}
