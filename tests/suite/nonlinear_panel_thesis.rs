//! The thesis PTO on the panel evaluation of nonlinear hydrostatics (`device.pto.kind =
//! "thesis"`, `device.hull.evaluation = "panel"`): its wire, flywheels and clutches take the
//! buoy's loads from the same right-hand side as the ideal PTO does, so the panel path must
//! give the fast path's run — mean power, the water's force along the trajectory and a closed
//! energy balance — in the design wave with phase control.
//!
//! Cost: the panel path integrates the pressure at 6 points of every wet triangle of the
//! 48-sector mesh (1440 panels) at every right-hand side, so the run is a short regular-wave
//! record: 100 s from rest, averaged over the last 5 periods.

use std::time::Instant;

use wecstudy::control::{Strategy, ThresholdRule};
use wecstudy::pto::thesis::ThesisPtoConfig;
use wecstudy::simulation::Model;
use wecstudy::simulation::config::{DeviceConfig, PtoConfig, SimulationConfig};
use wecstudy::simulation::hull::{Evaluation, HullConfig, Hydrostatics};
use wecstudy::waves::SeaState;

use super::nonlinear_panel::hydro_force;

fn thesis_device(hull: HullConfig) -> DeviceConfig {
    DeviceConfig {
        hydrostatics: Hydrostatics::Nonlinear,
        hull,
        pto: PtoConfig::Thesis(ThesisPtoConfig::default()),
        ..Default::default()
    }
}

/// 100 s from rest (a 20 s ramp), averaged over the last 5 periods of 8 s.
fn config() -> SimulationConfig {
    SimulationConfig {
        duration_s: 100.0,
        transient_s: 60.0,
        ..SimulationConfig::default()
    }
}

#[test]
fn the_thesis_pto_on_the_panel_evaluation_gives_the_fast_paths_run_in_the_design_wave() {
    // The fast and panel evaluations of the built-in hull differ by the 48-gon's O((2π/n)²)
    // shortfall and the fast path's surface taken on the axis (tests/suite/nonlinear_panel.rs
    // measures 0.09 % of the force range and +0.2 % of power with the ideal PTO); the thesis
    // PTO adds nothing that depends on the evaluation, so the 1 % of the force range
    // and 0.5 % of mean power hold it.
    let fast = Model::load(&thesis_device(HullConfig::default())).unwrap();
    let panel = Model::load(&thesis_device(HullConfig {
        evaluation: Some(Evaluation::Panel),
        sectors: Some(48),
        ..Default::default()
    }))
    .unwrap();
    let sea = SeaState::Regular {
        height: 2.26,
        period: 8.0,
    };
    let latch = Strategy::LatchThreshold {
        threshold_m: None,
        rule: ThresholdRule::default(),
        damping_n_s_per_m: None,
    };
    let rf = fast.simulate(&sea, &latch, &config()).unwrap();
    let t0 = Instant::now();
    let rp = panel.simulate(&sea, &latch, &config()).unwrap();
    let wall = t0.elapsed().as_secs_f64();
    for r in [&rf, &rp] {
        assert_eq!(r.summary.status, "finished");
        assert_eq!(r.summary.hydrostatics, "nonlinear");
    }
    assert_eq!(rf.summary.hydrostatics_evaluation, Some("fast"));
    assert_eq!(rp.summary.hydrostatics_evaluation, Some("panel"));
    let s = rf.series.as_ref().unwrap();
    let (t, q) = (s.column("t").unwrap(), s.column("q_heave").unwrap());
    let i0 = t.iter().position(|&x| x >= 60.0).unwrap();
    let (ff, fp) = (
        hydro_force(&fast, &sea, &config(), t, q),
        hydro_force(&panel, &sea, &config(), t, q),
    );
    let (lo, hi) = ff[i0..]
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
            (l.min(x), h.max(x))
        });
    let ms: f64 = ff[i0..]
        .iter()
        .zip(&fp[i0..])
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        / (ff.len() - i0) as f64;
    let d_force = ms.sqrt() / (hi - lo);
    let (pf, pp) = (rf.summary.mean_power_mech_w, rp.summary.mean_power_mech_w);
    let dp = pp / pf - 1.0;
    let steps = rp.outcome.stats.accepted;
    println!(
        "thesis PTO, H 2.26 m T 8 s, phase control: mean power fast {:.2} kW, panel (48 sectors) \
         {:.2} kW ({:+.3} %); electrical {:.2} / {:.2} kW; heave amplitude {:.3} / {:.3} m; \
         force RMS difference {:.3} % of the range; energy residual fast {:.1e}, panel {:.1e}; \
         panel run {wall:.1} s for {steps} steps",
        pf / 1e3,
        pp / 1e3,
        100.0 * dp,
        rf.summary.mean_power_elec_w.unwrap_or(f64::NAN) / 1e3,
        rp.summary.mean_power_elec_w.unwrap_or(f64::NAN) / 1e3,
        rf.summary.heave_amplitude_m,
        rp.summary.heave_amplitude_m,
        100.0 * d_force,
        rf.summary.energy_residual,
        rp.summary.energy_residual,
    );
    assert!(pf > 50e3, "the design wave's phase control absorbs {pf} W");
    assert!(d_force <= 0.01, "force difference {d_force} of the range");
    assert!(dp.abs() <= 0.005, "mean power {pp} vs {pf} W");
    assert!(
        rp.summary.energy_residual < 1e-4,
        "{}",
        rp.summary.energy_residual
    );
    assert!(rf.summary.energy_residual < 1e-4);
}
