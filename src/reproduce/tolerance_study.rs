//! The tolerance study of the thesis's figure 4.4: RMS error of the heave velocity
//! and run time against the absolute tolerance (rtol = atol/10), against a reference
//! run at atol 1e-10.
//!
//! ```no_run
//! use wecstudy::control::Strategy;
//! use wecstudy::reproduce::tolerance_study::tolerance_study;
//! use wecstudy::simulation::{Model, config::{DeviceConfig, SimulationConfig}};
//! use wecstudy::waves::SeaState;
//! # fn main() -> wecstudy::Result<()> {
//! let model = Model::load(&DeviceConfig::default())?;
//! let sea = SeaState::Regular { height: 2.26, period: 8.0 };
//! let base = SimulationConfig { duration_s: 200.0, transient_s: 50.0, output_dt_s: 0.05, ..Default::default() };
//! let points = tolerance_study(&base, &[1e-3, 1e-5, 1e-7], 1e-10, |c| model.simulate(&sea, &Strategy::default(), c))?;
//! for p in &points { println!("{:e} {:e} {}", p.atol, p.rms_velocity_error, p.wall_time_s); }
//! # Ok(()) }
//! ```

use serde::Serialize;

use crate::simulation::{Response, SimulationConfig};
use crate::{Error, Result};

/// One tolerance of the study.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TolerancePoint {
    /// Absolute tolerance.
    pub atol: f64,
    /// Relative tolerance (atol / 10).
    pub rtol: f64,
    /// RMS difference of q̇₃ from the reference on the output grid, m/s.
    pub rms_velocity_error: f64,
    /// RMS of the reference q̇₃ on the same grid, m/s (to read the error relatively).
    pub rms_velocity: f64,
    /// Wall time of the run, s.
    pub wall_time_s: f64,
    /// Accepted steps.
    pub steps: usize,
    /// Events.
    pub events: usize,
    /// Mean absorbed power, W.
    pub mean_power_w: f64,
}

/// Runs `run` at the reference tolerance and at each of `atols` (rtol = atol/10), all
/// with the series kept on `base`'s output grid, and compares the heave velocity.
pub fn tolerance_study(
    base: &SimulationConfig,
    atols: &[f64],
    reference_atol: f64,
    mut run: impl FnMut(&SimulationConfig) -> Result<Response>,
) -> Result<Vec<TolerancePoint>> {
    if base.output_dt_s <= 0.0 {
        return Err(Error::invalid(
            "simulation.output_dt_s",
            "the tolerance study needs a fixed output grid (> 0)",
        ));
    }
    let cfg = |atol: f64| SimulationConfig {
        atol,
        rtol: atol / 10.0,
        keep_series: true,
        ..base.clone()
    };
    let velocity = |r: &Response| -> Result<Vec<f64>> {
        r.series
            .as_ref()
            .and_then(|s| s.column("v_heave"))
            .map(|v| v.to_vec())
            .ok_or_else(|| Error::numerical("run returned no heave velocity series"))
    };
    let reference = run(&cfg(reference_atol))?;
    if !reference.outcome.status.is_success() {
        return Err(Error::numerical(format!(
            "reference run failed: {}",
            reference.outcome.status
        )));
    }
    let vr = velocity(&reference)?;
    let rms_ref = (vr.iter().map(|v| v * v).sum::<f64>() / vr.len() as f64).sqrt();
    let mut out = Vec::with_capacity(atols.len());
    for &atol in atols {
        let r = run(&cfg(atol))?;
        let v = velocity(&r)?;
        let m = v.len().min(vr.len());
        if m == 0 {
            return Err(Error::numerical("empty series"));
        }
        let e2: f64 = v[..m]
            .iter()
            .zip(&vr[..m])
            .map(|(a, b)| (a - b) * (a - b))
            .sum();
        out.push(TolerancePoint {
            atol,
            rtol: atol / 10.0,
            rms_velocity_error: (e2 / m as f64).sqrt(),
            rms_velocity: rms_ref,
            wall_time_s: r.summary.wall_time_s,
            steps: r.summary.steps,
            events: r.summary.events,
            mean_power_w: r.summary.mean_power_mech_w,
        });
    }
    Ok(out)
}
