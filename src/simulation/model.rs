//! A device made ready to simulate: the database reduced to its DOFs, the body, the
//! radiation state-space fit and the natural period, built once and then run for any
//! number of sea states and strategies (in parallel: a [`Model`] is `Sync`).
//!
//! ```no_run
//! use wecstudy::control::Strategy;
//! use wecstudy::simulation::{Model, config::{DeviceConfig, SimulationConfig}};
//! use wecstudy::waves::SeaState;
//! # fn main() -> wecstudy::Result<()> {
//! let model = Model::load(&DeviceConfig::default())?;
//! let sea = SeaState::Regular { height: 2.26, period: 8.0 };
//! let r = model.simulate(&sea, &Strategy::default(), &SimulationConfig::default())?;
//! println!("{:.1} kW", r.summary.mean_power_mech_w / 1e3);
//! # Ok(()) }
//! ```

use std::sync::Arc;

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::buoy::{Buoy, ConvolutionMemory, Excitation, RadiationForce};
use super::config::{DeviceConfig, PtoConfig, RadiationMethod, SimulationConfig};
use super::fit_check::{FitCheck, check, fit_checked};
use super::frequency_domain::FrequencyDomain;
use super::{Calm, Response, RunInfo, prepare_hydro, run_ideal_planned};
use crate::body::Body;
use crate::control::predictive::Planner;
use crate::control::{ControlContext, Controller, Strategy};
use crate::geometry::fast_transfer::FastTransfer;
use crate::hydro::{HydroData, LoadOptions};
use crate::radiation::{Convolution, FitOptions, KernelOptions, RadiationFit, RadiationModel, fit};
use crate::waves::{Discretisation, Discretised, Ramp, SeaState, WaveComponents, WaveExcitation};
use crate::{Error, Result};

/// With threshold latching, steps are at most (wave period)/this (see
/// [`super::run::PtoSystem::latched_step_bound`]).
pub const MAX_STEP_PER_PERIOD: f64 = 32.0;

impl RadiationForce for RadiationModel {
    fn n_states(&self) -> usize {
        RadiationModel::n_states(self)
    }
    fn derivatives(&self, z: &[f64], qdot: &[f64], dz: &mut [f64]) {
        RadiationModel::derivatives(self, z, qdot, dz)
    }
    fn force(&self, z: &[f64], qdot: &[f64], f: &mut [f64]) {
        RadiationModel::force(self, z, qdot, f)
    }
}

impl Excitation for WaveExcitation {
    fn eval(&self, t: f64, force: &mut [f64]) -> f64 {
        WaveExcitation::eval(self, t, force)
    }
    fn elevation(&self, t: f64) -> f64 {
        WaveExcitation::elevation(self, t)
    }
    fn elevation_rate(&self, t: f64) -> f64 {
        WaveExcitation::elevation_rate(self, t)
    }
    fn linear_heave_excitation(&self, t: f64, heave: usize) -> f64 {
        WaveExcitation::linear_heave_excitation(self, t, heave)
    }
}

/// The wave height and period a controller resolves its threshold with: H and T of a
/// regular wave, Hs and Te of an irregular sea (of the components, for a measured one).
pub fn sea_height_period(sea: &SeaState, components: &WaveComponents) -> (f64, f64) {
    match sea {
        SeaState::Regular { height, period } => (*height, *period),
        SeaState::Irregular { hs, te, .. } => (*hs, *te),
        _ => (components.hm0(), components.te()),
    }
}

/// The radiation fit of `device` on `hydro` (reduced) and its check ([`fit_checked`]) on
/// `device.radiation.check_band_rad_s`, else on 0.5–2 ω_N (ω_N of the body with the ideal
/// PTO's spring) within the data; with direct convolution the fit is only checked.
pub(crate) fn fit_for_device(
    device: &DeviceConfig,
    body: &Body,
    hydro: &HydroData,
    opts: &FitOptions,
) -> Result<(RadiationFit, FitCheck)> {
    let k_pto = match &device.pto {
        PtoConfig::Ideal(p) => p.stiffness_n_per_m,
        PtoConfig::Thesis(_) => 0.0,
    };
    let h = body.heave;
    let (lo, hi) = hydro.omega_range();
    let band = match device.radiation.check_band_rad_s {
        Some([a, b]) => (a, b),
        None => {
            let wn = ((body.stiffness[(h, h)] + k_pto) / body.inertia[(h, h)]).sqrt();
            let (a, b) = (0.5 * wn, 2.0 * wn);
            // A body without restoring, or resonant outside the data: the whole data band.
            if wn.is_finite() && b >= lo && a <= hi {
                (a.max(lo), b.min(hi))
            } else {
                (lo, hi)
            }
        }
    };
    let tol = device.radiation.power_tolerance;
    match device.radiation.method {
        RadiationMethod::StateSpace => fit_checked(body, hydro, opts, band, k_pto, tol),
        RadiationMethod::Convolution => {
            let rf = fit(hydro, opts)?;
            let c = check(body, hydro, &rf, band, k_pto, tol)?;
            Ok((rf, c))
        }
    }
}

/// A device ready to run.
#[derive(Debug, Clone)]
pub struct Model {
    /// The device as configured.
    pub device: DeviceConfig,
    /// Its hydrodynamic data, reduced to its DOFs, ρ and g applied.
    pub hydro: HydroData,
    /// The rigid body.
    pub body: Body,
    /// The radiation fit (orders, poles, R², passivity per pair).
    pub fit: RadiationFit,
    /// The fit's error where it is used: the optimal damper's frequency-domain power, fit
    /// against data, over `device.radiation.check_band_rad_s` (see [`super::fit_check`]).
    pub fit_check: FitCheck,
    /// The stacked state-space model the simulation integrates (always fitted: also used for
    /// the linear eigenvalues).
    pub radiation: Arc<RadiationModel>,
    /// The sampled kernels when `device.radiation.method = "convolution"`: the simulation then
    /// uses direct convolution instead of the state-space model.
    pub convolution: Option<Convolution>,
    /// Heave natural period T_N = 2π √((m + A∞,33)/(C33 + K_pto)) [2.59], s: the ideal
    /// PTO's spring is included (it has no inertia).
    pub natural_period: f64,
    /// The thesis's PTO assembled on the same data and radiation fit, when
    /// `device.pto.kind = "thesis"` (see [`super::thesis_pto`]).
    pub thesis: Option<Arc<super::thesis_pto::ThesisDevice>>,
    /// The hull's Froude–Krylov tables when `device.hydrostatics = "nonlinear"` (heave's, and
    /// surge's for a device that surges): every record of the device is built with them
    /// ([`Model::excitation`]).
    pub froude_krylov: Option<Arc<FastTransfer>>,
    /// With the panel evaluation (`device.hull.evaluation = "panel"`), the data whose
    /// excitation is the diffraction force alone
    /// ([`crate::body::panel_hydrostatics::diffraction_data`]): every record of the device is
    /// built on it, with the incident field attached ([`Model::excitation`]).
    pub panel_diffraction: Option<Arc<HydroData>>,
}

impl Model {
    /// Loads the device's database (`device.hydro`, with its ρ and g) and builds the model.
    pub fn load(device: &DeviceConfig) -> Result<Model> {
        device.validate()?;
        let opts = LoadOptions {
            rho: device.rho,
            g: device.g,
            ulen: device.ulen_m,
            heading_deg: device.heading_deg,
            depth: device.depth_m,
        };
        let hydro = HydroData::load_body(&device.hydro, &opts, device.body.as_deref())?;
        Model::new(device, &hydro)
    }

    /// Builds the model of `device` on the full database `hydro`: reduces it, fits the
    /// radiation state-space (every pair coupled by more than 1 % with several DOFs).
    pub fn new(device: &DeviceConfig, hydro: &HydroData) -> Result<Model> {
        device.validate()?;
        let hydro = prepare_hydro(device, hydro)?;
        let body = device.body(&hydro)?;
        let mut opts = FitOptions::for_body(
            device.radiation.order.into(),
            device.radiation.r2_target,
            hydro.n_dofs(),
        );
        opts.omega_max = device.radiation.omega_max_rad_s;
        let (rf, fit_check) = fit_for_device(device, &body, &hydro, &opts)?;
        let convolution = match device.radiation.method {
            RadiationMethod::StateSpace => None,
            RadiationMethod::Convolution => Some(Convolution::new(
                &hydro,
                device.radiation.convolution_dt_s,
                device.radiation.convolution_memory_s,
                &KernelOptions::default(),
            )?),
        };
        let radiation = Arc::new(RadiationModel::from_fit(&rf));
        let h = body.heave;
        // The ideal PTO's spring adds to C33; the thesis PTO's gas spring acts through the
        // oscillator (its natural period is the buoy's own, [2.59], as the thesis states it).
        let k_pto = match &device.pto {
            PtoConfig::Ideal(p) => p.stiffness_n_per_m,
            PtoConfig::Thesis(_) => 0.0,
        };
        let c = body.stiffness[(h, h)] + k_pto;
        if c.is_nan() || c <= 0.0 {
            return Err(Error::invalid(
                "device.hydro",
                format!("heave stiffness C33 + K_pto = {c} N/m must be > 0"),
            ));
        }
        let natural_period = std::f64::consts::TAU * (body.inertia[(h, h)] / c).sqrt();
        let thesis = match &device.pto {
            PtoConfig::Ideal(_) => None,
            PtoConfig::Thesis(p) => Some(Arc::new(super::thesis_pto::ThesisDevice::from_parts(
                hydro.clone(),
                radiation.clone(),
                device,
                p,
            )?)),
        };
        let froude_krylov = match &body.nonlinear {
            Some(nl) => Some(Arc::new(FastTransfer::new(
                nl.profile(),
                hydro.omega_range().1,
                hydro.rho,
                hydro.g,
                hydro.depth,
                body.dofs.contains(&crate::hydro::Dof::Surge),
            )?)),
            None => None,
        };
        let panel_diffraction = match &body.panel {
            Some(ph) => Some(Arc::new(crate::body::panel_hydrostatics::diffraction_data(
                &hydro,
                ph.mesh(),
                ph.reference_height(),
            )?)),
            None => None,
        };
        Ok(Model {
            device: device.clone(),
            hydro,
            body,
            fit: rf,
            fit_check,
            radiation,
            convolution,
            natural_period,
            thesis,
            froude_krylov,
            panel_diffraction,
        })
    }

    /// What the device's configuration leaves doubtful without being wrong, in words: the
    /// thesis PTO's water depths when the data are deep water and the anchor is not (see
    /// [`crate::pto::thesis::water_depth_warning`]), and a state-space radiation fit whose
    /// power error over the checked band exceeds `device.radiation.power_tolerance`.
    pub fn warnings(&self) -> Vec<String> {
        let fit = match self.convolution {
            None => self.fit_check.warning(),
            Some(_) => None,
        };
        self.thesis
            .iter()
            .filter_map(|d| d.depth_warning.clone())
            .chain(fit)
            .collect()
    }

    /// The frequency-domain model of the same device.
    pub fn frequency_domain(&self) -> Result<FrequencyDomain> {
        FrequencyDomain::from_parts(self.body.clone(), self.hydro.clone())
    }

    /// The wave components of `sea` for a run of `config` (seeded; band = the data's).
    pub fn components(&self, sea: &SeaState, config: &SimulationConfig) -> Result<Discretised> {
        let mut disc = Discretisation::new(config.duration_s, config.seed);
        disc.n_components = config.wave_components;
        sea.components(self.hydro.omega_range(), &disc)
    }

    /// Runs `strategy` in `sea` (see [`Model::simulate_components`]).
    pub fn simulate(
        &self,
        sea: &SeaState,
        strategy: &Strategy,
        config: &SimulationConfig,
    ) -> Result<Response> {
        sea.validate()?;
        let d = self.components(sea, config)?;
        let (h, t) = sea_height_period(sea, &d.components);
        let regular = matches!(sea, SeaState::Regular { .. }).then_some(t);
        self.simulate_components(&d.components, h, t, regular, strategy, config)
    }

    /// Runs `strategy` on the given components from rest, with the controller's threshold
    /// resolved for height `h` and period `t`; `regular_period` averages over whole periods.
    /// With threshold latching the step is bounded by t / [`MAX_STEP_PER_PERIOD`]: the held
    /// buoy's equations alone would let the step grow past a brief threshold crossing of η.
    pub fn simulate_components(
        &self,
        components: &WaveComponents,
        h: f64,
        t: f64,
        regular_period: Option<f64>,
        strategy: &Strategy,
        config: &SimulationConfig,
    ) -> Result<Response> {
        config.validate()?;
        let exc = self.excitation(components, config)?;
        self.simulate_excitation(&Arc::new(exc), h, t, regular_period, strategy, config)
    }

    /// The excitation force and elevation of `components` on this device over a run of
    /// `config` (its duration and ramp), precomputed once for any number of runs.
    pub fn excitation(
        &self,
        components: &WaveComponents,
        config: &SimulationConfig,
    ) -> Result<WaveExcitation> {
        let ramp = Ramp {
            duration: config.ramp_s,
        };
        if let Some(diffraction) = &self.panel_diffraction {
            let incident = crate::waves::field::IncidentWave::new(
                components,
                self.hydro.heading_deg.to_radians(),
                self.hydro.depth,
                self.hydro.rho,
                self.hydro.g,
                ramp,
            )?;
            return WaveExcitation::new(components, diffraction, config.duration_s, ramp)?
                .with_incident_wave(incident)
                .with_linear_reference(components, &self.hydro, diffraction);
        }
        match &self.froude_krylov {
            Some(t) => WaveExcitation::with_froude_krylov(
                components,
                &self.hydro,
                t.as_ref(),
                config.duration_s,
                ramp,
            ),
            None => WaveExcitation::new(components, &self.hydro, config.duration_s, ramp),
        }
    }

    /// Runs `strategy` on a prebuilt excitation (a sweep builds it once per sea state and
    /// seed and shares it between strategies and tuning evaluations), with the controller's
    /// threshold resolved for height `h` and period `t`. Any PTO, either radiation model.
    pub fn simulate_excitation(
        &self,
        exc: &Arc<WaveExcitation>,
        h: f64,
        t: f64,
        regular_period: Option<f64>,
        strategy: &Strategy,
        config: &SimulationConfig,
    ) -> Result<Response> {
        config.validate()?;
        if let (Some(dev), PtoConfig::Thesis(_)) = (&self.thesis, &self.device.pto) {
            // Its latching runs have no damper: the generators behind the flywheels load it.
            if matches!(strategy, Strategy::DeclutchDuration { .. })
                || strategy.engaged_damping().is_some()
            {
                return Err(Error::invalid(
                    "strategy",
                    "declutching and a latching strategy's damping are modelled with the ideal \
                     PTO only (`device.pto.kind = \"ideal\"`): the thesis PTO's generators load it",
                ));
            }
            let ctx = ControlContext {
                wave_height_m: h,
                wave_period_s: t,
                natural_period_s: self.natural_period,
                pto_damping_n_s_per_m: 0.0,
            };
            let info = RunInfo {
                regular_period,
                natural_period: dev.natural_period_s,
                wave_period_s: t,
            };
            return super::thesis_planned::simulate(dev, exc, strategy, &ctx, config, info);
        }
        let exc: Arc<dyn Excitation> = exc.clone();
        if matches!(strategy, Strategy::LatchOptimal { .. }) {
            return super::bound::best_start(
                &mut |s, replay| {
                    self.run_with(exc.clone(), (h, t), regular_period, s, config, None, replay)
                },
                strategy,
                t,
            );
        }
        self.run(exc, h, t, regular_period, strategy, config, None)
    }

    /// Free decay of the buoy alone (no PTO damping, no control) in still water from
    /// heave `q3_0`, m.
    pub fn free_decay(&self, q3_0: f64, config: &SimulationConfig) -> Result<Response> {
        let n = self.body.n_dofs();
        let mut q0 = vec![0.0; n];
        q0[self.body.heave] = q3_0;
        let cfg = SimulationConfig {
            ramp_s: 0.0,
            transient_s: 0.0,
            ..config.clone()
        };
        self.run(
            Arc::new(Calm),
            0.0,
            1.0,
            None,
            &Strategy::LinearDamping {
                damping_n_s_per_m: 0.0,
            },
            &cfg,
            Some(q0),
        )
    }

    #[allow(clippy::too_many_arguments)]
    fn run(
        &self,
        exc: Arc<dyn Excitation>,
        h: f64,
        t: f64,
        regular_period: Option<f64>,
        strategy: &Strategy,
        config: &SimulationConfig,
        q0: Option<Vec<f64>>,
    ) -> Result<Response> {
        self.run_with(exc, (h, t), regular_period, strategy, config, q0, None)
    }

    /// [`Model::run`] with the planner replaying `replay` (the bound's polish pass).
    #[allow(clippy::too_many_arguments)]
    fn run_with(
        &self,
        exc: Arc<dyn Excitation>,
        (h, t): (f64, f64),
        regular_period: Option<f64>,
        strategy: &Strategy,
        config: &SimulationConfig,
        q0: Option<Vec<f64>>,
        replay: Option<crate::control::predictive::Replay>,
    ) -> Result<Response> {
        let PtoConfig::Ideal(pto) = &self.device.pto else {
            return Err(Error::invalid(
                "device.pto.kind",
                "free decay and calm-water runs are for the ideal PTO (use `kind = \"ideal\"`)",
            ));
        };
        let ctx = ControlContext {
            wave_height_m: h,
            wave_period_s: t,
            natural_period_s: self.natural_period,
            pto_damping_n_s_per_m: pto.damping_n_s_per_m,
        };
        let controller = Controller::new(strategy, &ctx)?;
        let buoy = match &self.convolution {
            None => Buoy::new(self.body.clone(), self.radiation.clone(), exc)?,
            Some(c) => Buoy::with_convolution(
                self.body.clone(),
                ConvolutionMemory::new(c.clone(), self.body.n_dofs()),
                exc,
            )?,
        };
        let n = self.body.n_dofs();
        let q0 = q0.unwrap_or_else(|| vec![0.0; n]);
        let info = RunInfo {
            regular_period,
            natural_period: self.natural_period,
            wave_period_s: t,
        };
        let planner = match controller.planner_settings() {
            Some(s) => {
                let lin = super::planned::linear_heave(
                    &self.body,
                    &self.radiation,
                    pto.stiffness_n_per_m,
                    controller.damping(),
                    matches!(strategy, Strategy::LatchOptimal { .. }),
                )?;
                // No work after the averaging window counts: the planner's horizon ends there.
                let end = super::averaging_window(config, regular_period)?.1;
                let p = Planner::new(&lin, s)?.with_end(end);
                Some(match replay {
                    Some(r) => p.with_replay(r),
                    None => p,
                })
            }
            None => None,
        };
        run_ideal_planned(
            buoy,
            pto,
            controller,
            planner,
            config,
            info,
            &q0,
            &vec![0.0; n],
        )
    }

    /// Eigenvalues (1/s) of the linear coupled system — body, hydrostatics, PTO damper
    /// `b_pto` and spring `k_pto` on heave, radiation states — with state [q, q̇, z]:
    /// q̈ = (M + A∞)⁻¹(−(C + K) q − B_pto q̇ + µ(z)), ż = Ã z + B̃ q̇. A lightly damped pair
    /// λ = −ζω ± iω_d gives the free-decay period 2π/ω_d and envelope e^{−ζω t}.
    pub fn linear_eigenvalues(&self, b_pto: f64, k_pto: f64) -> Result<Vec<Complex64>> {
        let n = self.body.n_dofs();
        let nr = self.radiation.n_states();
        let dim = 2 * n + nr;
        let inv = self
            .body
            .inertia
            .clone()
            .try_inverse()
            .ok_or_else(|| Error::numerical("M + A∞ is singular"))?;
        let h = self.body.heave;
        let mut a = DMatrix::<f64>::zeros(dim, dim);
        // Columns by perturbing each state: the system is linear, so f(e_j) is column j.
        let mut y = vec![0.0; dim];
        let mut mu = vec![0.0; n];
        let mut dz = vec![0.0; nr];
        for j in 0..dim {
            y.fill(0.0);
            y[j] = 1.0;
            let (q, rest) = y.split_at(n);
            let (v, z) = rest.split_at(n);
            self.radiation.force(z, v, &mut mu);
            self.radiation.derivatives(z, v, &mut dz);
            let mut f = vec![0.0; n];
            for i in 0..n {
                let mut s = mu[i];
                for (k, qk) in q.iter().enumerate() {
                    s -= self.body.stiffness[(i, k)] * qk;
                }
                if i == h {
                    s -= k_pto * q[h] + b_pto * v[h];
                }
                f[i] = s;
            }
            for i in 0..n {
                a[(i, j)] = v[i];
                a[(n + i, j)] = (0..n).map(|k| inv[(i, k)] * f[k]).sum();
            }
            for i in 0..nr {
                a[(2 * n + i, j)] = dz[i];
            }
        }
        Ok(a.complex_eigenvalues().iter().copied().collect())
    }
}
