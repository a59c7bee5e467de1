//! The planned strategies with the thesis PTO (issue 28): in regular waves the bound
//! (`latch_optimal`) equals the best fixed-duration latch of the thesis system within 0.2 % and
//! perfect prediction reaches the bound within 1 %; on an irregular record the [2.60]
//! threshold ≤ predictive(perfect) ≤ the bound and AR ≤ perfect; every run closes the thesis
//! system's energy balance.

use std::sync::Arc;

use crate::predictive_latching::{best_duration, duration, optimal, power, predictive};

use wecstudy::control::Strategy;
use wecstudy::control::predictor::PredictorKind;
use wecstudy::simulation::Model;
use wecstudy::simulation::config::{DeviceConfig, SimulationConfig};
use wecstudy::waves::{Normalisation, SeaState, SpectrumShape};

fn model() -> Model {
    let device: DeviceConfig = toml::from_str("dofs = [\"heave\"]\n[pto]\nkind = \"thesis\"\n")
        .expect("a thesis-PTO device");
    Model::load(&device).unwrap()
}

const REGULAR: [(f64, f64); 4] = [(1.0, 6.0), (2.26, 8.0), (3.0, 10.0), (2.0, 7.0)];

/// A long regular record (900 s averaged after 100 s): the bound also shapes the holds near
/// the window's end, which a fixed duration cannot, by more than 0.2 % on a short one (at
/// 400 s, (2.26 m, 8 s): +0.237 %, where 1000 s gives +0.079 %).
fn regular_config() -> SimulationConfig {
    SimulationConfig {
        duration_s: 1000.0,
        rtol: 1e-6,
        atol: 1e-8,
        ..SimulationConfig::default()
    }
}

/// (best duration, its power, the bound, perfect prediction) at (h, t), W.
fn regular_case(m: &Model, h: f64, t: f64) -> (f64, f64, f64, f64) {
    let cfg = regular_config();
    let sea = SeaState::Regular {
        height: h,
        period: t,
    };
    let comps = m.components(&sea, &cfg).unwrap().components;
    let exc = Arc::new(m.excitation(&comps, &cfg).unwrap());
    let at = (h, t, Some(t));
    // 25 points: the thesis system's fixed-duration power is peaked about 0.1 s wide.
    let (d, best) = best_duration(&mut |d| power(m, &exc, at, &duration(d), &cfg), t, 25);
    let bound = power(m, &exc, at, &optimal(None, None), &cfg);
    let perfect = power(m, &exc, at, &predictive(PredictorKind::Perfect), &cfg);
    println!(
        "thesis PTO, H {h} T {t}: best duration {d:.3} s {:.3} kW, bound {:.3} kW ({:+.3} %), perfect {:.3} kW ({:+.3} % of the bound)",
        best / 1e3,
        bound / 1e3,
        100.0 * (bound / best - 1.0),
        perfect / 1e3,
        100.0 * (perfect / bound - 1.0)
    );
    (d, best, bound, perfect)
}

/// The must-show "in regular waves the bound equals the best fixed-duration latch within
/// 0.2 %" with the thesis PTO, in four regular waves (the best duration by scan + golden
/// section): the polish pass on the true system removes the linear model's hold bias.
/// Measured 25 Dec 2026: +0.015, +0.079, −0.040 and +0.036 %.
#[test]
fn with_the_thesis_pto_the_bound_equals_the_best_fixed_duration_latch() {
    let m = model();
    for (h, t) in REGULAR {
        let (_, best, bound, _) = regular_case(&m, h, t);
        assert!(
            (bound / best - 1.0).abs() <= 2e-3,
            "H {h} T {t}: bound {bound} W against the best duration {best} W"
        );
    }
}

/// The must-show "perfect prediction within 1 % of the bound" with the thesis PTO, in four
/// regular waves. It fails on the planner's old T/32 grid (−1.49 % at (1 m, 6 s), −1.69 % at
/// (2.26 m, 8 s), −3.62 % at (2 m, 7 s): releases 15–30 ms off a peak about 0.1 s wide); on
/// the thesis PTO's T/128 grid (`simulation::thesis_planned::STEPS_PER_PERIOD`) it measured
/// −0.163, −0.016, −0.052 and −0.002 % (25 Dec 2026, 1000 s records).
#[test]
fn with_the_thesis_pto_perfect_prediction_reaches_the_bound_within_one_percent() {
    let m = model();
    for (h, t) in REGULAR {
        let (_, _, bound, perfect) = regular_case(&m, h, t);
        assert!(
            (perfect / bound - 1.0).abs() < 1e-2,
            "H {h} T {t}: perfect {perfect} W vs the bound {bound} W"
        );
    }
}

/// On irregular records (Hs 2 m Te 8 s, Hs 3.5 m Te 10 s): the [2.60] threshold ≤ predictive(perfect) ≤ the bound (+0.5 %,
/// the ideal PTO's stated tolerance: both are receding-horizon plans of one linear model) and
/// AR ≤ perfect (+0.5 %); no scanned threshold beats the bound.
#[test]
fn with_the_thesis_pto_on_an_irregular_record_threshold_perfect_and_ar_stay_below_the_bound() {
    let m = model();
    for (hs, te, seed) in [(2.0, 8.0, 2), (3.5, 10.0, 3)] {
        irregular_record(&m, hs, te, seed);
    }
}

fn irregular_record(m: &Model, hs: f64, te: f64, seed: u64) {
    let cfg = SimulationConfig {
        duration_s: 600.0,
        rtol: 3e-6,
        atol: 3e-7,
        seed,
        ..SimulationConfig::default()
    };
    let sea = SeaState::Irregular {
        spectrum: SpectrumShape::Jonswap {
            gamma: 3.3,
            sigma_low: 0.07,
            sigma_high: 0.09,
        },
        hs,
        te,
        normalisation: Normalisation::Exact,
    };
    let comps = m.components(&sea, &cfg).unwrap().components;
    let exc = Arc::new(m.excitation(&comps, &cfg).unwrap());
    let at = (hs, te, None);
    let p = |s: &Strategy| power(m, &exc, at, s, &cfg);
    let bound = p(&optimal(None, None));
    let threshold = p(&Strategy::default());
    let perfect = p(&predictive(PredictorKind::Perfect));
    let ar = p(&predictive(PredictorKind::Ar));
    let scanned: Vec<(f64, f64)> = (0..7)
        .map(|k| {
            let thr = 0.5 * hs * 0.15 * k as f64;
            let s = Strategy::LatchThreshold {
                threshold_m: Some(thr),
                rule: Default::default(),
                damping_n_s_per_m: None,
            };
            (thr, p(&s))
        })
        .collect();
    let best = scanned
        .iter()
        .map(|v| v.1)
        .fold(f64::NEG_INFINITY, f64::max);
    println!(
        "thesis PTO, Hs {hs} Te {te} seed {seed}: bound {:.2} kW; threshold [2.60] {:.1} %, perfect {:.1} %, AR {:.1} %, best scanned threshold {:.1} % of the bound",
        bound / 1e3,
        100.0 * threshold / bound,
        100.0 * perfect / bound,
        100.0 * ar / bound,
        100.0 * best / bound
    );
    assert!(
        threshold <= perfect,
        "Hs {hs}: threshold {threshold} W > perfect {perfect} W"
    );
    assert!(
        perfect <= 1.005 * bound,
        "Hs {hs}: perfect {perfect} W > the bound {bound} W"
    );
    assert!(
        ar <= 1.005 * perfect,
        "Hs {hs}: AR {ar} W > perfect {perfect} W"
    );
    for (thr, v) in scanned {
        assert!(
            v <= bound,
            "Hs {hs}: threshold {thr} m: {v} W beats the bound {bound} W"
        );
    }
}

/// The planner's linear model of the thesis PTO is built from the device (module docs of
/// `simulation::thesis_planned`): the buoy's M + A∞ and C33 plus the oscillator, half the
/// reflected flywheel inertia, the gas spring's stiffness at its mean and the friction and
/// generator damping m_fw/τ of the default controller.
#[test]
fn the_thesis_planners_linear_model_adds_the_ptos_mass_stiffness_and_generator_damping() {
    use wecstudy::hydro::HydroData;
    use wecstudy::pto::thesis::ThesisPtoConfig;
    use wecstudy::simulation::thesis_planned::{ENGAGED_SHARE, generator_damping, linear_heave};
    use wecstudy::simulation::thesis_pto::ThesisDevice;
    let cfg = ThesisPtoConfig::default();
    let dev = ThesisDevice::new(
        &HydroData::builtin().unwrap(),
        &DeviceConfig::default(),
        &cfg,
    )
    .unwrap();
    let lin = linear_heave(&dev, false).unwrap();
    let h = dev.heave;
    let m_fw = cfg.j_fw_kgm2 * (cfg.gear_ratio / cfg.r_pin_m).powi(2);
    let mass = dev.body.inertia[(h, h)] + cfg.m_osc_kg + ENGAGED_SHARE * m_fw;
    assert!(
        (lin.mass / mass - 1.0).abs() < 1e-12,
        "{} vs {mass}",
        lin.mass
    );
    let k = dev.body.stiffness[(h, h)] + dev.pto.gas.stiffness(0.0);
    assert!((lin.stiffness / k - 1.0).abs() < 1e-12);
    // The default controller's torque J ξ̇/τ at the rated speed: c_gen = m_fw / τ.
    let c_gen = m_fw / cfg.free_decay_s.unwrap();
    assert!((generator_damping(&dev.pto) / c_gen - 1.0).abs() < 1e-12);
    assert!((lin.damping - (cfg.friction_n_s_per_m + c_gen)).abs() < 1e-6);
    assert_eq!(lin.drag, 0.0);
    assert!(linear_heave(&dev, true).unwrap().drag > 0.0);
}
