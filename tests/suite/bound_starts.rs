//! The bound is never below perfect prediction in a study (issue 28), on both PTOs: on the
//! records where perfect prediction beat the bound before, the bound at every horizon its
//! `tune` tries is at least perfect prediction at its best horizon over the range its `tune`
//! covers (1 s apart, and where the tuner looks first), less the bound's stated 0.2 %.
//! - `studies/north_sea_predictive.toml` (ideal PTO), Hs 3.5 and 4 m at Te 11 s, seeds 2 and
//!   3: before the bound started from perfect prediction's plans, its own plan was below
//!   perfect prediction at every horizon either is tuned over.
//! - `studies/north_sea_thesis_pto_predictive.toml` (thesis PTO), Hs 1.5 and 0.5 m at Te 11 s,
//!   seeds 1–3: perfect prediction was above the bound polished by one common offset only, by
//!   up to 1.5 %, before the bound crossed its starts piece by piece.

use std::path::Path;
use std::sync::Arc;

use crate::predictive_latching::{optimal, power};
use wecstudy::control::Strategy;
use wecstudy::control::predictor::PredictorKind;
use wecstudy::simulation::Model;
use wecstudy::simulation::config::SimulationConfig;
use wecstudy::study::{ParamSpec, Study};
use wecstudy::waves::{Normalisation, SeaState};

/// The bound's stated tolerance (its convergence check: the bound moves by < 0.2 %).
const TOLERANCE: f64 = 2e-3;

/// The `[lower, upper]` horizon range, s, the study's strategy `name` is tuned over.
fn tuned_range(study: &Study, name: &str) -> (f64, f64) {
    let s = study.strategies.iter().find(|s| s.name == name).unwrap();
    match s.param {
        ParamSpec::Tuned { lower, upper, .. } => (lower, upper),
        ref p => panic!("{name} is not tuned: {p:?}"),
    }
}

/// Brent's first two points on [a, b] (the golden section), where a tuned cell always looks.
fn golden(a: f64, b: f64) -> [f64; 2] {
    let g = 0.5 * (3.0 - 5f64.sqrt());
    [a + g * (b - a), b - g * (b - a)]
}

#[test]
fn in_the_north_sea_study_the_bound_is_at_least_perfect_prediction_at_every_tuned_horizon() {
    bound_at_least_perfect(
        "studies/north_sea_predictive.toml",
        &[
            (3.5, 11.0, 2),
            (3.5, 11.0, 3),
            (4.0, 11.0, 2),
            (4.0, 11.0, 3),
        ],
    );
}

#[test]
fn with_the_thesis_pto_the_bound_is_at_least_perfect_prediction_at_its_best_horizon() {
    bound_at_least_perfect(
        "studies/north_sea_thesis_pto_predictive.toml",
        &[
            (1.5, 11.0, 1),
            (1.5, 11.0, 2),
            (1.5, 11.0, 3),
            (0.5, 11.0, 1),
            (0.5, 11.0, 2),
            (0.5, 11.0, 3),
        ],
    );
}

/// The check of the module docs on the study `file`'s device, records and tuning ranges, at
/// the sea states `records` (Hs, Te, seed).
fn bound_at_least_perfect(file: &str, records: &[(f64, f64, u64)]) {
    let study = Study::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(file)).unwrap();
    let m = Model::load(&study.device).unwrap();
    let (pa, pb) = tuned_range(&study, "predictive_perfect");
    let (ba, bb) = tuned_range(&study, "bound");
    // Perfect prediction over its whole range, 1 s apart, and where its tuning looks first.
    let mut perfect_h: Vec<f64> = (0..)
        .map(|k| pa + k as f64)
        .take_while(|h| *h <= pb + 1e-9)
        .collect();
    perfect_h.extend(golden(pa, pb));
    let bound_h: Vec<f64> = [ba, bb].into_iter().chain(golden(ba, bb)).collect();
    let mut failures = Vec::new();
    for &(hs, te, seed) in records {
        let cfg = SimulationConfig {
            seed,
            ..study.simulation.clone()
        };
        let sea = SeaState::Irregular {
            spectrum: study.spectrum.clone(),
            hs,
            te,
            normalisation: Normalisation::Exact,
        };
        let comps = m.components(&sea, &cfg).unwrap().components;
        let exc = Arc::new(m.excitation(&comps, &cfg).unwrap());
        let p = |s: &Strategy| power(&m, &exc, (hs, te, None), s, &cfg);
        let (h_best, perfect) = perfect_h
            .iter()
            .map(|&h| {
                let s = Strategy::LatchPredictive {
                    predictor: PredictorKind::Perfect,
                    horizon_s: Some(h),
                    order: None,
                    window_s: None,
                    damping_n_s_per_m: None,
                };
                (h, p(&s))
            })
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        for &h in &bound_h {
            let bound = p(&optimal(Some(h), None));
            let excess = perfect / bound - 1.0;
            println!(
                "Hs {hs} Te {te} seed {seed}: bound at {h:.2} s {:.3} kW, best perfect \
                 prediction (at {h_best:.2} s) {:.3} kW, {:+.3} % of the bound",
                bound / 1e3,
                perfect / 1e3,
                100.0 * excess
            );
            if excess > TOLERANCE {
                failures.push(format!(
                    "Hs {hs} Te {te} seed {seed}: perfect prediction at {h_best:.2} s is \
                     {:+.3} % above the bound at {h:.2} s",
                    100.0 * excess
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
