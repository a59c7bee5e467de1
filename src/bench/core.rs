//! The core benchmark: one 1200 s irregular sea state (JONSWAP γ = 3.3, Hs = 2.26 m,
//! Te = 8 s, seed 1) on the built-in buoy with threshold latching at the default
//! tolerances (rtol 1e-5, atol 1e-7), series off as in a sweep. Target: < 20 ms of
//! integration on one core (release build).
//!
//! ```no_run
//! wecstudy::bench::core::run().unwrap(); // prints wall time, steps and events
//! ```

use std::time::Instant;

use crate::control::Strategy;
use crate::simulation::Model;
use crate::simulation::config::{DeviceConfig, SimulationConfig};
use crate::waves::{SeaState, SpectrumShape};

/// Runs the benchmark and prints its figures (best of 10 runs, and the median).
pub fn run() -> anyhow::Result<()> {
    let t0 = Instant::now();
    let model = Model::load(&DeviceConfig::default())?;
    let setup = t0.elapsed().as_secs_f64();
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.26, 8.0);
    let cfg = SimulationConfig {
        duration_s: 1200.0,
        keep_series: false,
        ..SimulationConfig::default()
    };
    let comps = model.components(&sea, &cfg)?;
    println!(
        "core: built-in buoy, {} radiation states, {} wave components; model set-up (load + fit) {:.1} ms",
        model.radiation.n_states(),
        comps.components.len(),
        setup * 1e3
    );
    let mut walls = Vec::new();
    let mut totals = Vec::new();
    let mut last = None;
    for _ in 0..10 {
        let t = Instant::now();
        let r = model.simulate(&sea, &Strategy::default(), &cfg)?;
        totals.push(t.elapsed().as_secs_f64());
        walls.push(r.summary.wall_time_s);
        last = Some(r);
    }
    let r = last.ok_or_else(|| anyhow::anyhow!("no run"))?;
    walls.sort_by(f64::total_cmp);
    totals.sort_by(f64::total_cmp);
    let s = &r.summary;
    println!(
        "core: 1200 s irregular, latch-threshold (η_thr = {:.3} m), rtol {:e}, atol {:e}: {} ({})",
        s.threshold_m.unwrap_or(f64::NAN),
        cfg.rtol,
        cfg.atol,
        s.status,
        s.status_detail
    );
    println!(
        "core: integration wall time best {:.2} ms, median {:.2} ms (target < 20 ms); with excitation set-up best {:.2} ms",
        walls[0] * 1e3,
        walls[walls.len() / 2] * 1e3,
        totals[0] * 1e3
    );
    println!(
        "core: {} steps ({} rejected), {} events, {} latches, mean power {:.1} kW, energy residual {:.1e}",
        s.steps,
        s.rejected_steps,
        s.events,
        r.latches.len(),
        s.mean_power_mech_w / 1e3,
        s.energy_residual
    );
    let tried = (s.steps + s.rejected_steps) as f64;
    println!(
        "core: best run {:.0} ns per step tried, {:.1} ns per right-hand-side evaluation ({} of them), integrator and recording included",
        walls[0] / tried * 1e9,
        walls[0] / r.outcome.stats.rhs_evals as f64 * 1e9,
        r.outcome.stats.rhs_evals
    );
    Ok(())
}
