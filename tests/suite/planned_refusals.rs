//! What the thesis PTO still refuses of the latching strategies (issue 28): declutching,
//! refused when the study is read (naming the strategy's `kind` and its line) and by the
//! simulation before any run, and a latching strategy's damping (the generators load the
//! thesis PTO) in the simulation. The planned strategies (`latch_predictive`,
//! `latch_optimal`) run with it (tests/suite/thesis_planned.rs) and their studies read.

use std::sync::Arc;

use wecstudy::control::Strategy;
use wecstudy::control::predictor::PredictorKind;
use wecstudy::simulation::Model;
use wecstudy::simulation::config::{DeviceConfig, SimulationConfig};
use wecstudy::study::Study;
use wecstudy::waves::SeaState;

fn study(kind: &str, pto: &str, tune: &str) -> String {
    format!(
        r#"
[study]
name = "refusals"
output_dir = "/tmp/never-written"
characteristic_width_m = 8.0

[device.pto]
kind = "{pto}"

[simulation]
duration_s = 300.0

[waves]
spectrum = "jonswap"
gamma = 3.3
seeds = [1]

[[grid]]
name = "scatter"
kind = "irregular"
hs_m = [2.0]
te_s = [8.0]

[[strategy]]
name = "planned"
kind = "{kind}"
tune = {{ {tune} }}
"#
    )
}

const HORIZON: &str = "lower = 4.0, upper = 16.0, max_evaluations = 5";

#[test]
fn a_declutching_strategy_with_the_thesis_pto_is_refused_naming_its_kind_and_line() {
    let tune = "lower = 0.5, upper = 3.0, max_evaluations = 5";
    let text = study("declutch_duration", "thesis", tune);
    let err = Study::parse(&text, "bad.toml").unwrap_err().to_string();
    let line = text
        .lines()
        .position(|l| l == "name = \"planned\"")
        .map(|i| i + 1)
        .unwrap_or(0);
    // The strategy's table starts on the line before its name.
    assert!(
        (err.starts_with(&format!("bad.toml:{line}:"))
            || err.starts_with(&format!("bad.toml:{}:", line - 1)))
            && err.contains("strategy[0].kind")
            && err.contains("device.pto.kind = \"ideal\""),
        "{err}"
    );
    // The same study with the ideal PTO reads.
    assert!(Study::parse(&study("declutch_duration", "ideal", tune), "ok.toml").is_ok());
}

#[test]
fn a_planned_strategy_with_the_thesis_pto_reads_as_with_the_ideal_pto() {
    for kind in ["latch_predictive", "latch_optimal"] {
        for pto in ["thesis", "ideal"] {
            let r = Study::parse(&study(kind, pto, HORIZON), "ok.toml");
            assert!(r.is_ok(), "{kind} with the {pto} PTO: {:?}", r.err());
        }
    }
}

#[test]
fn the_simulation_refuses_declutching_and_a_planned_strategys_damping_on_the_thesis_pto() {
    let device: DeviceConfig = toml::from_str("dofs = [\"heave\"]\n[pto]\nkind = \"thesis\"\n")
        .expect("a thesis-PTO device");
    let Ok(model) = Model::load(&device) else {
        panic!("the thesis device loads");
    };
    let cfg = SimulationConfig {
        duration_s: 300.0,
        ..SimulationConfig::default()
    };
    let sea = SeaState::Regular {
        height: 2.0,
        period: 8.0,
    };
    let comps = model.components(&sea, &cfg).unwrap().components;
    let exc = Arc::new(model.excitation(&comps, &cfg).unwrap());
    for s in [
        Strategy::LatchPredictive {
            predictor: PredictorKind::Perfect,
            horizon_s: None,
            order: None,
            window_s: None,
            damping_n_s_per_m: Some(2e5),
        },
        Strategy::LatchOptimal {
            horizon_s: None,
            steps_per_period: None,
            damping_n_s_per_m: Some(2e5),
        },
        Strategy::DeclutchDuration {
            duration_s: 1.0,
            damping_n_s_per_m: None,
        },
    ] {
        let err = model
            .simulate_excitation(&exc, 2.0, 8.0, Some(8.0), &s, &cfg)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("strategy") && err.contains("device.pto.kind = \"ideal\""),
            "{err}"
        );
    }
}
