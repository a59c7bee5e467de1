//! The thesis's experiments (chapters 2 and 4) on the built-in buoy, as a library: each
//! `fig_*` runs what one figure of the thesis shows and returns its record (the numbers drawn,
//! [`records`]) with a headline; `figures::thesis` (a layer above) draws the records and `wecstudy
//! figures` writes and prints them. Nothing here writes a file or prints.
//!
//! ```no_run
//! use wecstudy::reproduce::{Context, Options, heave};
//! let r = heave::fig_4_1(&Options { quick: true }, &Context::default())?;
//! println!("{}", r.headline);
//! assert_eq!(r.record.len(), 2); // regular and irregular
//! # Ok::<(), wecstudy::Error>(())
//! ```
//!
//! [`waves`]: fig. 2.6; [`heave`]: figs. 4.1, 4.2, 4.3, 4.6; [`tolerance`]: fig. 4.4 (on the convergence study of [`tolerance_study`]);
//! [`radiation`]: fig. 4.5; [`power`]: fig. 4.7; [`large_motions`]: linear against nonlinear
//! hydrostatics; [`prediction`]: latching with wave prediction against its horizon, and fig. 4.6's
//! case with the predictive controller.

pub mod heave;
pub mod large_motions;
pub mod power;
pub mod prediction;
pub mod radiation;
pub mod records;
pub mod tolerance;
pub mod tolerance_study;
pub mod waves;

use crate::control::{Strategy, ThresholdRule};
use crate::simulation::config::{DeviceConfig, IdealPtoConfig, PtoConfig, SimulationConfig};
use crate::simulation::{Model, Response};
use crate::waves::{SeaState, SpectrumShape};
use crate::{Error, Result};

/// The figures this build can draw, by thesis number, with what each shows (`wecstudy
/// figures` draws them, `wecstudy serve` shows them).
pub const FIGURES: &[(&str, &str)] = &[
    (
        "2.6",
        "JONSWAP spectrum Hs = 2.26 m, Te = 8 s, and an elevation record",
    ),
    (
        "4.1",
        "heave of the buoy alone, regular and irregular, with η",
    ),
    (
        "4.2",
        "heave with phase control, regular and irregular, with η",
    ),
    (
        "4.3",
        "oscillator and scaled flywheel velocities, phase control, thesis PTO",
    ),
    (
        "4.3L",
        "fig. 4.3 in a large wave (H 8 m, T 9 s): the flywheels at the speed limit, and the power its brake curtails",
    ),
    (
        "4.4",
        "RMS error of the heave velocity and run time against tolerance",
    ),
    (
        "4.5",
        "heave radiation force: 2-state vs high-order state space vs direct convolution",
    ),
    (
        "4.6",
        "heave with and without phase control on the thesis PTO, mean electrical powers in the legend",
    ),
    (
        "4.7",
        "mean power against T (H = 2 m) and H (T = 8 s): optimal linear damping vs phase control",
    ),
    (
        "4.6P",
        "fig. 4.6's design wave with the predictive controller (ideal PTO): heave without control, by [2.60] and by AR prediction, with the bound",
    ),
    (
        "pred",
        "latching with wave prediction: the AR forecast's goodness of fit against lead time (γ 1, 3.3, 7), and the mean power against the planning horizon",
    ),
    (
        "nl",
        "linear against nonlinear hydrostatics: mean power against H at T = 8 s, and the heave of a 6 m wave",
    ),
];

/// How the experiments run.
#[derive(Debug, Clone, Copy, Default)]
pub struct Options {
    /// Short records and coarse sweeps, for tests and previews (the figures keep their
    /// layout; the numbers are then less converged).
    pub quick: bool,
}

/// One experiment's result: the record a figure draws and its headline number(s), one line.
#[derive(Debug, Clone)]
pub struct Reproduced<T> {
    /// The numbers the figure shows.
    pub record: T,
    /// The headline, e.g. the mean powers compared.
    pub headline: String,
}

/// What the figures share: the built-in buoy's model, built once on first use.
#[derive(Default)]
pub struct Context {
    model: std::sync::OnceLock<Model>,
}

impl Context {
    /// The default device (built-in buoy, ideal PTO, heave) ready to simulate.
    pub fn model(&self) -> Result<&Model> {
        if let Some(m) = self.model.get() {
            return Ok(m);
        }
        let m = Model::load(&DeviceConfig::default())?;
        Ok(self.model.get_or_init(|| m))
    }
}

/// The thesis's design sea state: H (or Hs) = 2.26 m, T (or Te) = 8 s.
pub(crate) const H_DESIGN: f64 = 2.26;
/// The design period, s.
pub(crate) const T_DESIGN: f64 = 8.0;

pub(crate) fn regular(h: f64, t: f64) -> SeaState {
    SeaState::Regular {
        height: h,
        period: t,
    }
}

pub(crate) fn irregular(hs: f64, te: f64) -> SeaState {
    SeaState::irregular(SpectrumShape::jonswap(3.3), hs, te)
}

pub(crate) fn latching() -> Strategy {
    Strategy::LatchThreshold {
        threshold_m: None,
        rule: ThresholdRule::Thesis,
        damping_n_s_per_m: None,
    }
}

/// A run of `duration` s with a 20 s ramp, averaged after `transient` s, series at 0.1 s.
pub(crate) fn run_config(duration: f64, transient: f64, keep_series: bool) -> SimulationConfig {
    SimulationConfig {
        duration_s: duration,
        ramp_s: 20.0,
        transient_s: transient,
        output_dt_s: 0.1,
        keep_series,
        ..SimulationConfig::default()
    }
}

/// The model with its PTO replaced (same hydrodynamics and radiation fit).
pub(crate) fn with_pto(model: &Model, pto: IdealPtoConfig) -> Model {
    let mut m = model.clone();
    m.device.pto = PtoConfig::Ideal(pto);
    m
}

pub(crate) fn column(r: &Response, name: &str) -> Result<Vec<f64>> {
    r.series
        .as_ref()
        .and_then(|s| s.column(name))
        .map(|c| c.to_vec())
        .ok_or_else(|| Error::numerical(format!("the run returned no `{name}` series")))
}

pub(crate) fn checked(r: Response, what: &str) -> Result<Response> {
    if r.outcome.status.is_success() {
        Ok(r)
    } else {
        Err(Error::numerical(format!(
            "{what}: {}",
            r.summary.status_detail
        )))
    }
}

/// The length of a heave record, s.
pub(crate) fn record_length(opts: &Options) -> f64 {
    if opts.quick { 60.0 } else { 160.0 }
}
