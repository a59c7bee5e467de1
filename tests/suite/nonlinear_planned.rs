//! Planned releases (`latch_predictive`, `latch_optimal`) with nonlinear hydrostatics: the
//! planner predicts with the linear heave model, so it must forecast the excitation that model
//! sees — the BEM data's whole F̂exc,3 — although the record's heave τexc is then the
//! diffraction force alone (the Froude–Krylov force is integrated on the wetted surface).
//! Held true by the record's linear-model excitation against the linear record's, by the small
//! waves where the two hydrostatics agree, and by the bound above the causal rule in a large sea.

use std::sync::Arc;

use wecstudy::control::predictor::PredictorKind;
use wecstudy::control::{Strategy, ThresholdRule};
use wecstudy::simulation::Model;
use wecstudy::simulation::buoy::Excitation;
use wecstudy::simulation::config::{DeviceConfig, SimulationConfig};
use wecstudy::simulation::hull::{Evaluation, HullConfig, Hydrostatics};
use wecstudy::waves::{Normalisation, SeaState, SpectrumShape};

fn device(hydrostatics: Hydrostatics, hull: HullConfig) -> DeviceConfig {
    DeviceConfig {
        hydrostatics,
        hull,
        ..Default::default()
    }
}

/// A JONSWAP sea (γ 3.3); the seed is the config's.
fn jonswap(hs: f64, te: f64) -> SeaState {
    SeaState::Irregular {
        spectrum: SpectrumShape::Jonswap {
            gamma: 3.3,
            sigma_low: 0.07,
            sigma_high: 0.09,
        },
        hs,
        te,
        normalisation: Normalisation::Exact,
    }
}

fn bound() -> Strategy {
    Strategy::LatchOptimal {
        horizon_s: None,
        steps_per_period: None,
        damping_n_s_per_m: None,
    }
}

fn perfect() -> Strategy {
    Strategy::LatchPredictive {
        predictor: PredictorKind::Perfect,
        horizon_s: None,
        order: None,
        window_s: None,
        damping_n_s_per_m: None,
    }
}

fn threshold() -> Strategy {
    Strategy::LatchThreshold {
        threshold_m: None,
        rule: ThresholdRule::default(),
        damping_n_s_per_m: None,
    }
}

/// Mean mechanical power, W, of a run whose energy balance closes below 1e-4.
fn power(m: &Model, sea: &SeaState, s: &Strategy, cfg: &SimulationConfig) -> f64 {
    let r = m.simulate(sea, s, cfg).expect("a run");
    assert_eq!(r.summary.status, "finished", "{s:?}");
    assert!(
        r.summary.energy_residual.abs() < 1e-4,
        "{s:?}: energy residual {:.2e}",
        r.summary.energy_residual
    );
    r.summary.mean_power_mech_w
}

/// The heave excitation a planner reads from a record for nonlinear hydrostatics, fast and
/// panel evaluations, is the linear record's τexc,3: the diffraction force it carries plus
/// the linear Froude–Krylov force on the mean wetted surface it leaves out. The two are
/// built from different data (the hull's G(ω, 0) or the panel mesh's diffraction data), so
/// they agree to the FK transfer's accuracy on the built-in hull: 0.5 % of the force range.
#[test]
fn a_record_for_nonlinear_hydrostatics_gives_the_planner_the_linear_models_whole_excitation() {
    let cfg = SimulationConfig {
        duration_s: 200.0,
        ..SimulationConfig::default()
    };
    let sea = jonswap(2.0, 8.0);
    let linear = Model::load(&DeviceConfig::default()).expect("the built-in buoy");
    let d = linear.components(&sea, &cfg).expect("components");
    let reference = linear.excitation(&d.components, &cfg).expect("a record");
    let h = linear.body.heave;
    let panel = HullConfig {
        evaluation: Some(Evaluation::Panel),
        sectors: Some(48),
        ..Default::default()
    };
    for hull in [HullConfig::default(), panel] {
        let m = Model::load(&device(Hydrostatics::Nonlinear, hull)).expect("nonlinear");
        let rec = m.excitation(&d.components, &cfg).expect("a record");
        let (mut range, mut worst, mut missing) = (0.0f64, 0.0f64, 0.0f64);
        let mut f = vec![0.0; m.body.n_dofs()];
        for i in 0..4000 {
            let t = 0.05 * i as f64;
            let want = Excitation::linear_heave_excitation(&reference, t, h);
            range = range.max(want.abs());
            worst = worst.max((rec.linear_heave_excitation(t, h) - want).abs());
            rec.eval(t, &mut f);
            missing = missing.max((f[h] - want).abs());
        }
        assert!(worst < 5e-3 * range, "{worst:.3e} N of {range:.3e} N");
        // Without the FK force the planner would see a fraction of the force (the old defect).
        assert!(missing > 0.3 * range, "{missing:.3e} N of {range:.3e} N");
    }
}

/// In small waves the nonlinear hydrostatics are the linear ones, so the planned strategies
/// must absorb what they do with linear hydrostatics: within 0.1 % (the tolerance of the
/// other strategies' small-wave test) in a regular wave of 0.2 m, where the plan on the
/// diffraction force alone lost most of the power.
#[test]
fn planned_releases_absorb_the_linear_power_in_small_waves_with_nonlinear_hydrostatics() {
    let cfg = SimulationConfig {
        duration_s: 240.0,
        transient_s: 80.0,
        ..SimulationConfig::default()
    };
    let linear = Model::load(&DeviceConfig::default()).expect("linear");
    let nonlinear =
        Model::load(&device(Hydrostatics::Nonlinear, HullConfig::default())).expect("nonlinear");
    for period in [6.0, 8.0, 10.0] {
        let sea = SeaState::Regular {
            height: 0.2,
            period,
        };
        for s in [bound(), perfect()] {
            let (pl, pn) = (
                power(&linear, &sea, &s, &cfg),
                power(&nonlinear, &sea, &s, &cfg),
            );
            assert!(
                (pn / pl - 1.0).abs() < 1e-3,
                "T {period} s {s:?}: linear {pl:.2} W, nonlinear {pn:.2} W"
            );
        }
    }
}

/// The bound is a schedule the nonlinear buoy achieves, planned on the linear model: in a
/// large sea (Hs 4 m, where the top goes under) it must still beat the causal threshold rule
/// on the same record, as it does by ~20 % in the linear model; with the plan on the
/// diffraction force alone it fell to a fifth of the threshold's power.
#[test]
fn the_bound_beats_the_threshold_rule_with_nonlinear_hydrostatics_in_a_large_sea() {
    let cfg = SimulationConfig {
        duration_s: 400.0,
        seed: 2,
        ..SimulationConfig::default()
    };
    let sea = jonswap(4.0, 9.0);
    let m = Arc::new(
        Model::load(&device(Hydrostatics::Nonlinear, HullConfig::default())).expect("nonlinear"),
    );
    let (pt, pb) = (
        power(&m, &sea, &threshold(), &cfg),
        power(&m, &sea, &bound(), &cfg),
    );
    assert!(pb > pt, "bound {pb:.0} W, threshold {pt:.0} W");
}
