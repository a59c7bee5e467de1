//! `wecstudy bench pto`: 1200 s of the whole WEC with the thesis's PTO (wire, oscillator, gas
//! spring, clutched flywheels, latching) on one core — regular and irregular seas, phase
//! control, no control and linear damping — with the one-off costs (radiation fit, excitation
//! synthesis) timed apart from the integration, and each run's energy-balance residual (the
//! one rule: below 1e-4 of the absorbed energy at the default tolerances).
//!
//! ```no_run
//! wecstudy::bench::pto::run().unwrap();
//! ```
//!
//! It runs on the built-in buoy when its data are in the build, else on [`synthetic_buoy`].

use std::time::Instant;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use crate::control::{Strategy, ThresholdRule};
use crate::hydro::{Dof, HydroData};
use crate::pto::thesis::ThesisPtoConfig;
use crate::simulation::Model;
use crate::simulation::config::{DeviceConfig, PtoConfig, SimulationConfig};
use crate::simulation::model::sea_height_period;
use crate::waves::{SeaState, SpectrumShape};

/// K̂(iω) = α iω / (ω0² − ω² + 2iζω0ω) split into (B(ω), A(ω) − A∞).
fn two_state(alpha: f64, w0: f64, zeta: f64, w: f64) -> (f64, f64) {
    let d = (w0 * w0 - w * w).powi(2) + (2.0 * zeta * w0 * w).powi(2);
    (
        2.0 * alpha * zeta * w0 * w * w / d,
        alpha * (w0 * w0 - w * w) / d,
    )
}

/// A hemisphere-like buoy (r = 4 m, V = 134 m³, C33 = ρgπr², A∞ = ½ρV) in surge and heave, deep
/// water, whose radiation is exactly a 2-state system per DOF (B peaks at 60 t/s near 1.3 rad/s
/// in heave) and whose excitation follows from B by the Haskind relation
/// (|X₃|² = 2ρg³B₃₃/ω³, |X₁|² = 4ρg³B₁₁/ω³, surge a quarter period ahead). Not WAMIT data: a
/// stand-in with the right orders of magnitude for tests and benchmarks.
pub fn synthetic_buoy() -> HydroData {
    let (rho, g): (f64, f64) = (1025.0, 9.81);
    let vol = 2.0 / 3.0 * std::f64::consts::PI * 64.0;
    let a_inf = 0.5 * rho * vol;
    let omega: Vec<f64> = (0..400).map(|i| 0.05 + 0.015 * i as f64).collect();
    let mut am = Vec::with_capacity(omega.len());
    let mut bm = Vec::with_capacity(omega.len());
    let mut ex = Vec::with_capacity(omega.len());
    for &w in &omega {
        let (b3, a3) = two_state(93.6e3, 1.3, 0.6, w);
        let (b1, a1) = two_state(60.0e3, 1.1, 0.5, w);
        am.push(DMatrix::from_row_slice(
            2,
            2,
            &[a_inf + a1, 0.0, 0.0, a_inf + a3],
        ));
        bm.push(DMatrix::from_row_slice(2, 2, &[b1, 0.0, 0.0, b3]));
        let x3 = (2.0 * rho * g.powi(3) * b3 / w.powi(3)).sqrt();
        let x1 = (4.0 * rho * g.powi(3) * b1 / w.powi(3)).sqrt();
        ex.push(DVector::from_vec(vec![
            Complex64::new(0.0, x1),
            Complex64::new(x3, 0.0),
        ]));
    }
    HydroData {
        name: "synthetic".into(),
        source: "synthetic:two-state-hemisphere".into(),
        rho,
        g,
        depth: None,
        dofs: vec![Dof::Surge, Dof::Heave],
        omega,
        added_mass: am,
        damping: bm,
        excitation: ex,
        heading_deg: 0.0,
        added_mass_zero: None,
        added_mass_inf: DMatrix::from_row_slice(2, 2, &[a_inf, 0.0, 0.0, a_inf]),
        added_mass_inf_estimated: false,
        hydrostatic: DMatrix::from_row_slice(
            2,
            2,
            &[0.0, 0.0, 0.0, rho * g * std::f64::consts::PI * 16.0],
        ),
        displaced_volume: Some(vol),
        froude_krylov: None,
        mass_matrix: None,
        checks: Vec::new(),
    }
}

/// Runs per case; each prints its best and median time.
const REPEATS: usize = 10;

/// The least and the median of `x` (sorted in place; NaN-free timings).
fn best_and_median(x: &mut [f64]) -> (f64, f64) {
    x.sort_by(f64::total_cmp);
    match x.len() {
        0 => (f64::NAN, f64::NAN),
        n => (x[0], x[n / 2]),
    }
}

/// Runs the benchmark and prints its timings (best and median of ten runs per case).
pub fn run() -> anyhow::Result<()> {
    let (hydro, which) = match HydroData::builtin() {
        Ok(h) => (h, "built-in buoy"),
        Err(_) => (
            synthetic_buoy(),
            "synthetic buoy (built-in data not in this build)",
        ),
    };
    let sim = SimulationConfig {
        duration_s: 1200.0,
        transient_s: 100.0,
        keep_series: false,
        ..Default::default()
    };
    println!(
        "thesis PTO, 1200 s, rtol {} atol {}, {which}",
        sim.rtol, sim.atol
    );
    println!(
        "{:<11} {:<10} {:<15} {:>7} {:>8} {:>8} {:>10} {:>10} {:>7} {:>7} {:>9} {:>9}",
        "dofs",
        "sea",
        "control",
        "fit (s)",
        "exc (ms)",
        "run (ms)",
        "integ (ms)",
        "(median)",
        "steps",
        "events",
        "P_el (kW)",
        "balance"
    );
    let latch = Strategy::LatchThreshold {
        threshold_m: None,
        rule: ThresholdRule::Thesis,
        damping_n_s_per_m: None,
    };
    let damp = Strategy::LinearDamping {
        damping_n_s_per_m: 2.0e5,
    };
    let regular = SeaState::Regular {
        height: 2.26,
        period: 8.0,
    };
    let irregular = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.26, 8.0);
    for dofs in [vec!["heave"], vec!["surge", "heave"]] {
        let dev_cfg = DeviceConfig {
            dofs: dofs.iter().map(|s| s.to_string()).collect(),
            pto: PtoConfig::Thesis(ThesisPtoConfig::default()),
            ..Default::default()
        };
        let t0 = Instant::now();
        let model = Model::new(&dev_cfg, &hydro)?;
        let fit_s = t0.elapsed().as_secs_f64();
        for (sea_name, sea) in [("regular", &regular), ("irregular", &irregular)] {
            let t0 = Instant::now();
            let comps = model.components(sea, &sim)?.components;
            let exc = std::sync::Arc::new(model.excitation(&comps, &sim)?);
            let exc_ms = t0.elapsed().as_secs_f64() * 1e3;
            let (h, t) = sea_height_period(sea, &comps);
            let period = matches!(sea, SeaState::Regular { .. }).then_some(t);
            for (name, strategy) in [
                ("phase control", &latch),
                ("none", &Strategy::None),
                ("damping 200k", &damp),
            ] {
                // Best and median of REPEATS runs: the best is the code's speed, the median
                // says how much the machine's load moved it.
                let mut runs = Vec::with_capacity(REPEATS);
                let mut integrations = Vec::with_capacity(REPEATS);
                let mut last = None;
                for _ in 0..REPEATS {
                    let t0 = Instant::now();
                    let r = model.simulate_excitation(&exc, h, t, period, strategy, &sim)?;
                    runs.push(t0.elapsed().as_secs_f64() * 1e3);
                    integrations.push(r.summary.wall_time_s * 1e3);
                    last = Some(r);
                }
                let (best, _) = best_and_median(&mut runs);
                let (best_integration, median_integration) = best_and_median(&mut integrations);
                let Some(r) = last else { continue };
                // the linear-damping baseline has no generator: its power is the damper's [3.13]
                let p = match (r.summary.mean_power_elec_w, &r.thesis) {
                    (Some(p), _) => p,
                    (None, Some(d)) => d.mean_power_damping_w,
                    (None, None) => r.summary.mean_power_mech_w,
                };
                println!(
                    "{:<11} {:<10} {:<15} {:>7.2} {:>8.1} {:>8.1} {:>10.1} {:>10.1} {:>7} {:>7} {:>9.1} {:>9.1e}",
                    dofs.join("+"),
                    sea_name,
                    name,
                    fit_s,
                    exc_ms,
                    best,
                    best_integration,
                    median_integration,
                    r.summary.steps,
                    r.summary.events,
                    p / 1e3,
                    r.summary.energy_residual
                );
            }
        }
    }
    Ok(())
}
