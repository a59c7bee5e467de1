//! The product's cell evaluator: each evaluation is a time-domain simulation of the study's
//! device (`simulation::Model`). A cell's wave components *and* its precomputed excitation
//! force τexc(t), η(t) [3.5] are built once, from the cell's seed, and shared by every
//! evaluation of its tuning (common random numbers; it also saves the precomputation, ~95 %
//! of a 600 s run's cost when redone per evaluation). The record's physical bounds
//! ([`crate::study::bounds`]) are computed with it, and each run's stroke bound from the
//! excursion it used.
//!
//! ```no_run
//! use wecstudy::study::{Study, evaluator::SimulationEvaluator, sweep::{run_sweep, SweepOptions}};
//! # fn main() -> wecstudy::Result<()> {
//! let study = Study::load("studies/north_sea.toml".as_ref())?;
//! let ev = SimulationEvaluator::new(&study)?;          // loads the BEM data, fits the radiation
//! let records = run_sweep(&study, &ev, &SweepOptions::default())?;
//! # Ok(()) }
//! ```

use std::sync::Arc;

use crate::control::{self, Strategy};
use crate::simulation::config::SimulationConfig;
use crate::simulation::fit_check;
use crate::simulation::frequency_domain::FrequencyDomain;
use crate::simulation::{Model, Response};
use crate::study::bounds::PowerBounds;
use crate::study::grid::{Cell, SeaStateSpec};
use crate::study::schema::StrategyKind;
use crate::study::{CellEvaluator, CellMetrics, Study};
use crate::waves::{self, SeaState, WaveComponents, WaveExcitation};
use crate::{Error, Result};

/// Evaluates cells with the time-domain simulation of the study's device.
#[derive(Debug)]
pub struct SimulationEvaluator {
    model: Model,
    config: SimulationConfig,
    shape: waves::SpectrumShape,
    /// The frequency-domain model of the same body and data (the tunings' starting
    /// estimates); `None` where it cannot be built.
    fd: Option<FrequencyDomain>,
}

/// A cell made ready: its wave components, their excitation, and the H and T its
/// controller resolves thresholds with.
pub struct PreparedCell {
    /// The cell's seeded components.
    pub components: WaveComponents,
    excitation: Arc<WaveExcitation>,
    height: f64,
    period: f64,
    regular_period: Option<f64>,
    config: SimulationConfig,
    /// The record's Falnes limit and stroke-bound rate (`None` for a device with DOFs
    /// besides heave).
    pub bounds: Option<PowerBounds>,
    /// The radiation fit's error over the cell's band (`None`: not checked, see
    /// [`CellMetrics::fit_power_error`]).
    pub fit: Option<fit_check::FitCheck>,
}

impl SimulationEvaluator {
    /// Loads the device's hydrodynamics and fits its radiation model — before any cell, so a
    /// bad `[device]` fails the study at once, naming `[device]`'s line.
    pub fn new(study: &Study) -> Result<SimulationEvaluator> {
        let mut device = study.device.clone();
        // The radiation fit is checked (and refitted if need be) on the band the grid spans.
        if device.radiation.check_band_rad_s.is_none() {
            let mut band = None;
            for cell in study.cells() {
                let sea = sea_of(&study.spectrum, &cell.sea);
                band = fit_check::band_union(band, fit_check::sea_band(&sea)?);
            }
            device.radiation.check_band_rad_s = band.map(|(lo, hi)| [lo, hi]);
        }
        let model = Model::load(&device)
            .map_err(|e| Error::parse(&study.file, study.device_line, format!("`device`: {e}")))?;
        let config = SimulationConfig {
            keep_series: false,
            ..study.simulation.clone()
        };
        let shape = study.spectrum.clone();
        let fd = FrequencyDomain::from_parts(model.body.clone(), model.hydro.clone()).ok();
        Ok(SimulationEvaluator {
            fd,
            model,
            config,
            shape,
        })
    }

    /// The device model (hydrodynamics, body, radiation fit, natural period).
    pub fn model(&self) -> &Model {
        &self.model
    }

    fn sea(&self, sea: &SeaStateSpec) -> SeaState {
        sea_of(&self.shape, sea)
    }

    /// The ideal PTO's spring on heave, N/m (0 for the thesis PTO): the impedance the fit's
    /// check and the tunings' estimates use.
    fn k_pto(&self) -> f64 {
        match &self.model.device.pto {
            crate::simulation::PtoConfig::Ideal(p) => p.stiffness_n_per_m,
            crate::simulation::PtoConfig::Thesis(_) => 0.0,
        }
    }

    /// The radiation fit's error over the band of `sea` ([`fit_check::check_sea`]); `None`
    /// where the runs do not use the fit (direct convolution) or there is no band to check.
    pub fn fit_check_of(&self, sea: &SeaStateSpec) -> Result<Option<fit_check::FitCheck>> {
        let m = &self.model;
        if m.convolution.is_some() {
            return Ok(None);
        }
        let tol = m.fit_check.tolerance;
        fit_check::check_sea(&m.body, &m.hydro, &m.fit, &self.sea(sea), self.k_pto(), tol)
    }

    /// One run of `strategy` on the cell's shared excitation (built once per sea state and
    /// seed in [`CellEvaluator::prepare`]): `Model::simulate_excitation`, for any PTO.
    pub fn simulate(&self, p: &PreparedCell, strategy: &Strategy) -> Result<Response> {
        self.model.simulate_excitation(
            &p.excitation,
            p.height,
            p.period,
            p.regular_period,
            strategy,
            &p.config,
        )
    }
}

/// The sea state of a grid point, irregular ones of spectrum `shape`.
fn sea_of(shape: &waves::SpectrumShape, sea: &SeaStateSpec) -> SeaState {
    match *sea {
        SeaStateSpec::Regular { height, period } => SeaState::Regular { height, period },
        SeaStateSpec::Irregular { hs, te, .. } => SeaState::irregular(shape.clone(), hs, te),
    }
}

impl CellEvaluator for SimulationEvaluator {
    type Prepared = PreparedCell;

    fn radiation_fit_note(&self, study: &Study) -> Option<String> {
        let m = &self.model;
        let c = &m.fit_check;
        let mut s = match c.warning() {
            Some(w) if m.convolution.is_none() => format!("**warning**: {w}"),
            _ => c.describe(),
        };
        // Each sea state's own band (they differ by period only): the cells it flags.
        let mut seen: Vec<(usize, u64)> = Vec::new();
        let mut flagged = Vec::new();
        for cell in study.cells() {
            let key = (cell.key.grid, cell.sea.period().to_bits());
            if seen.contains(&key) {
                continue;
            }
            seen.push(key);
            let Ok(Some(cc)) = self.fit_check_of(&cell.sea) else {
                continue;
            };
            if !cc.passed() {
                flagged.push(format!(
                    "- grid `{}`, T = {} s (every height): {:+.2} % at ω = {:.4} rad/s",
                    study
                        .grids
                        .get(cell.key.grid)
                        .map_or("?", |g| g.name.as_str()),
                    cell.sea.period(),
                    100.0 * cc.worst.power_error,
                    cc.worst.omega
                ));
            }
        }
        if !flagged.is_empty() {
            s.push_str(&format!(
                "\n\nCells whose band the fit misses by more than {:.2} % in the optimal damper's power:\n\n{}",
                100.0 * c.tolerance,
                flagged.join("\n")
            ));
        }
        Some(s)
    }

    fn prepare(&self, _study: &Study, cell: &Cell) -> Result<PreparedCell> {
        let config = SimulationConfig {
            seed: cell.seed.unwrap_or(self.config.seed),
            ..self.config.clone()
        };
        config.validate()?;
        let sea = self.sea(&cell.sea);
        let d = self.model.components(&sea, &config)?;
        let excitation = self.model.excitation(&d.components, &config)?;
        let regular_period =
            matches!(cell.sea, SeaStateSpec::Regular { .. }).then_some(cell.sea.period());
        let bounds =
            PowerBounds::of_record(&self.model.hydro, &d.components, regular_period.is_some())?;
        let fit = self.fit_check_of(&cell.sea)?;
        Ok(PreparedCell {
            fit,
            components: d.components,
            excitation: Arc::new(excitation),
            height: cell.sea.height(),
            period: cell.sea.period(),
            regular_period,
            config,
            bounds,
        })
    }

    fn evaluate(&self, p: &PreparedCell, _cell: &Cell, strategy: &Strategy) -> Result<CellMetrics> {
        let r = self.simulate(p, strategy)?;
        let s = &r.summary;
        if s.status != "finished" {
            return Err(Error::numerical(format!(
                "the integration stopped: {}",
                s.status_detail
            )));
        }
        if !s.mean_power_mech_w.is_finite() {
            return Err(Error::numerical(format!(
                "mean power is {}",
                s.mean_power_mech_w
            )));
        }
        let window = (s.window_end_s - s.window_start_s).max(f64::MIN_POSITIVE);
        Ok(CellMetrics {
            mean_power_mech_w: s.mean_power_mech_w,
            mean_power_elec_w: s.mean_power_elec_w,
            max_stroke_m: s.max_stroke_m,
            max_wire_tension_n: s.max_wire_tension_n,
            latched_fraction: s.latched_fraction,
            slack_fraction: s.slack_fraction,
            retightenings: s.retightenings.map(|n| n as u64),
            curtailed_energy: s.curtailed_energy_j,
            time_at_speed_limit: s.time_at_speed_limit_s,
            settled: s.settled,
            // Nonlinear hydrostatics answer for a hull under or out of the water.
            outside_validity_fraction: if s.hydrostatics == "nonlinear" {
                0.0
            } else {
                ((s.submerged_time_s + s.emerged_time_s) / window).min(1.0)
            },
            submerged_fraction: (s.submerged_time_s / window).min(1.0),
            emerged_fraction: (s.emerged_time_s / window).min(1.0),
            reentry_speed_m_per_s: s.reentry_speed_m_per_s,
            threshold_used_m: s.threshold_m,
            energy_residual: s.energy_residual,
            radiation_limit_w: p.bounds.as_ref().and_then(|b| b.radiation_limit_w),
            stroke_limit_w: p.bounds.as_ref().map(|b| b.stroke_limit_w(s.max_stroke_m)),
            fit_power_error: p.fit.as_ref().map(|c| c.worst.power_error),
            fit_error_omega_rad_s: p.fit.as_ref().map(|c| c.worst.omega),
            fit_flagged: p.fit.as_ref().map(|c| !c.passed()),
        })
    }

    /// What the record's radiation limit left out, or why it has none (B₃₃ ≤ 0 in the BEM
    /// data at some of its components: [`crate::study::bounds`]); the radiation fit's error
    /// when it exceeds the tolerance in the cell's band.
    fn note(&self, p: &PreparedCell) -> Option<String> {
        let notes: Vec<String> = [
            p.bounds.as_ref().and_then(|b| b.note.clone()),
            p.fit.as_ref().and_then(|c| c.cell_note()),
        ]
        .into_iter()
        .flatten()
        .collect();
        (!notes.is_empty()).then(|| notes.join("; "))
    }

    /// At the peak period Tp: latching's threshold by the thesis's [2.60] and its duration
    /// (Tp − T_N)/2, with no damping estimate (the radiation resistance B₃₃(ωp), the
    /// phase-controlled optimum in linear theory, is too light in large seas: the buoy
    /// leaves the linear model's validity there and the search may not find its way back);
    /// declutching's duration 0 (its body's natural period T_N is below the wave's, where
    /// declutching cannot help) with the linear damper's optimum |Z(ωp)| of the
    /// frequency-domain model; a linear damper's |Z(ωp)|.
    fn optimum_estimate(&self, kind: StrategyKind, sea: &SeaStateSpec) -> [Option<f64>; 2] {
        let tp = sea.peak_period();
        let tn = self.model.natural_period;
        let k_pto = self.k_pto();
        let z = self
            .fd
            .as_ref()
            .and_then(|fd| fd.heave_impedance(std::f64::consts::TAU / tp, k_pto).ok())
            .map(|(z, _)| z);
        let magnitude = z.map(|z| z.norm());
        match kind {
            StrategyKind::LatchThreshold => {
                [Some(control::threshold_thesis(sea.height(), tp, tn)), None]
            }
            StrategyKind::LatchDuration => [Some(control::classical_latch_duration(tp, tn)), None],
            StrategyKind::DeclutchDuration => [(tn <= tp).then_some(0.0), magnitude],
            StrategyKind::LinearDamping => [magnitude, None],
            StrategyKind::None | StrategyKind::LatchPredictive | StrategyKind::LatchOptimal => {
                [None, None]
            }
        }
    }

    fn wave_power_flux(&self, sea: &SeaStateSpec) -> f64 {
        let h = &self.model.hydro;
        let flux = match *sea {
            SeaStateSpec::Regular { height, period } => {
                waves::power_flux_regular(h.rho, h.g, height, period, h.depth)
            }
            SeaStateSpec::Irregular { hs, te, .. } => {
                waves::Spectrum::from_te(self.shape.clone(), hs, te, waves::Normalisation::Exact)
                    .and_then(|s| waves::power_flux_irregular(h.rho, h.g, &s, h.depth))
            }
        };
        flux.unwrap_or(f64::NAN)
    }
}
