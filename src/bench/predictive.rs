//! The planned-latching benchmark (issue 28): on the core case (1200 s, JONSWAP γ = 3.3,
//! Hs = 2.26 m, Te = 8 s, seed 1, default tolerances, series off) the cost of the bound
//! `latch_optimal` against 20 ordinary (threshold-latching) runs, target ≤ 1, and of
//! predictive latching (AR, Kalman, perfect) against one threshold run, target ≤ 2×.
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

/// Median wall time (s) of `reps` runs of `s` on the prebuilt excitation (as a sweep runs
/// its strategies), and the last run's mean power (W).
fn time(
    model: &Model,
    exc: &Arc<WaveExcitation>,
    s: &Strategy,
    cfg: &SimulationConfig,
    reps: usize,
) -> anyhow::Result<(f64, f64)> {
    let mut walls = Vec::with_capacity(reps);
    let mut power = f64::NAN;
    for _ in 0..reps {
        let t = Instant::now();
        let r = model.simulate_excitation(exc, 2.26, 8.0, None, s, cfg)?;
        walls.push(t.elapsed().as_secs_f64());
        power = r.summary.mean_power_mech_w;
    }
    walls.sort_by(f64::total_cmp);
    Ok((walls[walls.len() / 2], power))
}

/// The 1-minute load average, for the printed figures (the machine is shared).
fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().map(str::to_owned))
        .unwrap_or_else(|| "?".into())
}

/// Runs the benchmark and prints its figures (medians; the load before and after).
pub fn run() -> anyhow::Result<()> {
    let model = Model::load(&DeviceConfig::default())?;
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.26, 8.0);
    let cfg = SimulationConfig {
        duration_s: 1200.0,
        keep_series: false,
        ..SimulationConfig::default()
    };
    let comps = model.components(&sea, &cfg)?.components;
    let exc = Arc::new(model.excitation(&comps, &cfg)?);
    println!("predictive: load before {}", load());
    let (base, p0) = time(&model, &exc, &Strategy::default(), &cfg, 9)?;
    println!(
        "predictive: threshold [2.60] run {:.1} ms (median of 9), {:.2} kW",
        base * 1e3,
        p0 / 1e3
    );
    for kind in [
        PredictorKind::Ar,
        PredictorKind::Kalman,
        PredictorKind::Perfect,
    ] {
        let s = Strategy::LatchPredictive {
            predictor: kind,
            horizon_s: None,
            order: None,
            window_s: None,
            damping_n_s_per_m: None,
        };
        let (w, p) = time(&model, &exc, &s, &cfg, 5)?;
        println!(
            "predictive: latch_predictive {:<7} {:.1} ms = {:.2}× a threshold run (target ≤ 2×), {:.2} kW",
            kind.name(),
            w * 1e3,
            w / base,
            p / 1e3
        );
    }
    let s = Strategy::LatchOptimal {
        horizon_s: None,
        steps_per_period: None,
        damping_n_s_per_m: None,
    };
    let (w, p) = time(&model, &exc, &s, &cfg, 3)?;
    println!(
        "predictive: latch_optimal (the bound) {:.1} ms = {:.1} threshold runs = {:.2} × 20 (target ≤ 1), {:.2} kW",
        w * 1e3,
        w / base,
        w / (20.0 * base),
        p / 1e3
    );
    println!("predictive: load after {}", load());
    Ok(())
}
