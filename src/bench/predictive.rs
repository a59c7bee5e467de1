//! The planned-latching benchmark (issue 28): on the core case (1200 s, JONSWAP γ = 3.3,
//! Hs = 2.26 m, Te = 8 s, seed 1, default tolerances, series off) the cost of the bound
//! `latch_optimal` against 20 ordinary (threshold-latching) runs, target ≤ 1, and of
//! predictive latching (AR, Kalman, perfect) against one threshold run, target ≤ 2×; then
//! the same sea on the thesis PTO (threshold, AR, perfect, the bound).
//!
//! ```no_run
//! wecstudy::bench::predictive::run().unwrap(); // prints the ratios and the load
//! ```

use std::sync::Arc;
use std::time::Instant;

use crate::control::Strategy;
use crate::control::predictor::PredictorKind;
use crate::simulation::Model;
use crate::simulation::config::{DeviceConfig, SimulationConfig};
use crate::waves::{SeaState, SpectrumShape, WaveExcitation};

/// Wall time (s) of one run of `s` on the prebuilt excitation (as a sweep runs its
/// strategies), and its mean power (W).
fn time(
    model: &Model,
    exc: &Arc<WaveExcitation>,
    s: &Strategy,
    cfg: &SimulationConfig,
) -> anyhow::Result<(f64, f64)> {
    let t = Instant::now();
    let r = model.simulate_excitation(exc, 2.26, 8.0, None, s, cfg)?;
    Ok((t.elapsed().as_secs_f64(), r.summary.mean_power_mech_w))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The 1-minute load average, for the printed figures (the machine is shared).
fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().map(str::to_owned))
        .unwrap_or_else(|| "?".into())
}

/// Runs the benchmark and prints its figures (medians; the load before and after): the
/// built-in buoy's ideal PTO with every predictor, then the thesis PTO (threshold, AR,
/// perfect and the bound, whose polish pass starts from two plans on this PTO).
pub fn run() -> anyhow::Result<()> {
    let ideal = Model::load(&DeviceConfig::default())?;
    case(
        "predictive",
        &ideal,
        &[
            PredictorKind::Ar,
            PredictorKind::Kalman,
            PredictorKind::Perfect,
        ],
    )?;
    let device: DeviceConfig = toml::from_str("dofs = [\"heave\"]\n[pto]\nkind = \"thesis\"\n")?;
    let thesis = Model::load(&device)?;
    case(
        "predictive, thesis PTO",
        &thesis,
        &[PredictorKind::Ar, PredictorKind::Perfect],
    )
}

/// One model's figures, each line prefixed with `label`.
fn case(label: &str, model: &Model, kinds: &[PredictorKind]) -> anyhow::Result<()> {
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.26, 8.0);
    let cfg = SimulationConfig {
        duration_s: 1200.0,
        keep_series: false,
        ..SimulationConfig::default()
    };
    let comps = model.components(&sea, &cfg)?.components;
    let exc = Arc::new(model.excitation(&comps, &cfg)?);
    println!("{label}: load before {}", load());
    let mut runs = vec![("threshold [2.60]", Strategy::default())];
    for &kind in kinds {
        let name = match kind {
            PredictorKind::Ar => "latch_predictive ar",
            PredictorKind::Kalman => "latch_predictive kalman",
            PredictorKind::Perfect => "latch_predictive perfect",
        };
        runs.push((
            name,
            Strategy::LatchPredictive {
                predictor: kind,
                horizon_s: None,
                order: None,
                window_s: None,
                damping_n_s_per_m: None,
            },
        ));
    }
    runs.push((
        "latch_optimal (the bound)",
        Strategy::LatchOptimal {
            horizon_s: None,
            steps_per_period: None,
            damping_n_s_per_m: None,
        },
    ));
    // Rounds of one run each, interleaved, and each run's ratio to its round's threshold
    // run: the load on a shared machine drifts less within a round than across the bench.
    const ROUNDS: usize = 7;
    let mut walls = vec![Vec::new(); runs.len()];
    let mut ratios = vec![Vec::new(); runs.len()];
    let mut power = vec![f64::NAN; runs.len()];
    for _ in 0..ROUNDS {
        let mut base = f64::NAN;
        for (i, (_, s)) in runs.iter().enumerate() {
            let (w, p) = time(model, &exc, s, &cfg)?;
            if i == 0 {
                base = w;
            }
            walls[i].push(w);
            ratios[i].push(w / base);
            power[i] = p;
        }
    }
    for (i, (name, _)) in runs.iter().enumerate() {
        let (w, r) = (median(walls[i].clone()), median(ratios[i].clone()));
        let target = match i {
            0 => String::new(),
            i if i + 1 == runs.len() => format!(" = {:.2} × 20 (target ≤ 1)", r / 20.0),
            _ => " (target ≤ 2×)".into(),
        };
        println!(
            "{label}: {name:<25} {:>7.1} ms, {:>5.2}× a threshold run{target}, {:.2} kW",
            w * 1e3,
            r,
            power[i] / 1e3
        );
    }
    println!(
        "{label}: medians of {ROUNDS} interleaved rounds (ratio: to the same round's threshold run)"
    );
    println!("{label}: load after {}", load());
    Ok(())
}
