//! The device with the thesis's PTO, ready to simulate: the hydrodynamic data over its DOFs,
//! the radiation model (the model's own, shared), the assembled PTO balanced against the
//! buoy's excess buoyancy, and the one body every PTO uses. [`super::thesis_pto`] runs it.
//!
//! ```
//! use wecstudy::hydro::HydroData;
//! use wecstudy::pto::thesis::ThesisPtoConfig;
//! use wecstudy::simulation::{DeviceConfig, thesis_pto::ThesisDevice};
//! # fn main() -> wecstudy::Result<()> {
//! let dev = ThesisDevice::new(&HydroData::builtin()?, &DeviceConfig::default(), &ThesisPtoConfig::default())?;
//! println!("pretension {:.2} MN, T_N {:.2} s", dev.pto.pretension / 1e6, dev.natural_period_s);
//! # Ok(()) }
//! ```

use std::sync::Arc;

use crate::body::Body;
use crate::hydro::{Dof, HydroData};
use crate::pto::thesis::{BuoyStatics, ThesisPto, ThesisPtoConfig};
use crate::radiation::{FitOptions, RadiationModel};
use crate::simulation::config::{DeviceConfig, RadiationMethod};
use crate::{Error, Result};

/// The device with the thesis's PTO, ready to simulate (the radiation fit done once).
#[derive(Debug, Clone)]
pub struct ThesisDevice {
    /// The hydrodynamic data over the modelled DOFs.
    pub hydro: HydroData,
    /// The stacked radiation state-space model (the model's own, shared).
    pub radiation: Arc<RadiationModel>,
    /// The assembled PTO.
    pub pto: ThesisPto,
    /// Position of heave in the model DOFs.
    pub heave: usize,
    /// Heave natural period of the buoy alone [2.59], s.
    pub natural_period_s: f64,
    /// The buoy's rigid body, the one mass model of every PTO kind: mass, A∞, hydrostatic
    /// stiffness C and drag (built by [`DeviceConfig::body`]), and the wetting test of the
    /// linear model's validity.
    pub body: Body,
    /// Set when the data's, the wave flux's and the anchor's depths are not one (deep-water
    /// data with a finite anchor; see [`crate::pto::thesis::water_depth_warning`]).
    pub depth_warning: Option<String>,
}

impl ThesisDevice {
    /// Builds the device: selects `dev.dofs` from `hydro`, fits the radiation model, balances the
    /// PTO against the buoy's excess buoyancy (displaced volume from the data, else C33/(ρ g) ×
    /// the built-in hemisphere's depth is not guessed: an error).
    pub fn new(
        hydro: &HydroData,
        dev: &DeviceConfig,
        pto_cfg: &ThesisPtoConfig,
    ) -> Result<ThesisDevice> {
        // Checked as the device it builds: this PTO on that buoy, whatever `dev.pto` says.
        DeviceConfig {
            pto: crate::simulation::PtoConfig::Thesis(pto_cfg.clone()),
            ..dev.clone()
        }
        .validate()?;
        if dev.radiation.method != RadiationMethod::StateSpace {
            return Err(Error::invalid(
                "device.radiation.method",
                "the thesis PTO runs with the state-space radiation model only",
            ));
        }
        // The same preparation as every PTO's `Model`: the DOFs selected, and a ρ or g
        // override applied to A, B, A∞, C and F̂ before the fit, so the pretension and the drag
        // (from `from_parts`) see the same fluid as the hydrodynamics.
        let h = crate::simulation::prepare_hydro(dev, hydro)?;
        let mut opts = FitOptions::for_body(
            dev.radiation.order.into(),
            dev.radiation.r2_target,
            h.n_dofs(),
        );
        opts.omega_max = dev.radiation.omega_max_rad_s;
        // The same fit, checked on the same band, as the ideal PTO's `Model`.
        let body = dev.body(&h)?;
        let (rf, _) = crate::simulation::model::fit_for_device(dev, &body, &h, &opts)?;
        let radiation = Arc::new(RadiationModel::from_fit(&rf));
        Self::from_parts(h, radiation, dev, pto_cfg)
    }

    /// Builds the device from data already reduced to `dev.dofs` and a radiation model fitted
    /// to it (for sweeps that reuse one fit, and for tests).
    pub fn from_parts(
        hydro: HydroData,
        radiation: Arc<RadiationModel>,
        dev: &DeviceConfig,
        pto_cfg: &ThesisPtoConfig,
    ) -> Result<ThesisDevice> {
        let n = hydro.n_dofs();
        if n == 0 || n > 3 {
            return Err(Error::invalid(
                "device.dofs",
                format!("{n} DOFs: the thesis PTO takes 1 to 3"),
            ));
        }
        if radiation.n_dofs() != n {
            return Err(Error::invalid(
                "device.radiation",
                format!(
                    "the radiation model has {} DOFs, the data {n}",
                    radiation.n_dofs()
                ),
            ));
        }
        let heave = hydro.require_dof(Dof::Heave)?;
        let surge = hydro.dof_index(Dof::Surge);
        let pitch = hydro.dof_index(Dof::Pitch);
        if dev.rho.is_some_and(|r| r != hydro.rho) || dev.g.is_some_and(|g| g != hydro.g) {
            return Err(Error::invalid(
                "device.rho",
                format!(
                    "the data are for ρ = {} kg/m³, g = {} m/s² but the device sets {:?}, {:?}: \
                     prepare them with simulation::prepare_hydro (ThesisDevice::new does)",
                    hydro.rho, hydro.g, dev.rho, dev.g
                ),
            ));
        }
        let rho = hydro.rho;
        let g = hydro.g;
        let volume = hydro.displaced_volume.ok_or_else(|| {
            Error::file(
                &hydro.source,
                "no displaced volume: the thesis PTO's pretension (ρV − m_b)g needs it",
            )
        })?;
        let body = dev.body(&hydro)?;
        let statics = BuoyStatics {
            rho,
            g,
            displaced_volume: volume,
            mass: body.mass[(heave, heave)],
            reference_depth: dev.reference_depth_m,
        };
        let pto = ThesisPto::new(pto_cfg, &statics, hydro.depth, surge, heave, pitch)?;
        let c33 = hydro.hydrostatic[(heave, heave)];
        if c33.is_nan() || c33 <= 0.0 {
            return Err(Error::file(
                &hydro.source,
                format!("C33 = {c33} N/m: the buoy has no heave stiffness"),
            ));
        }
        let natural_period_s =
            2.0 * std::f64::consts::PI * (body.inertia[(heave, heave)] / c33).sqrt();
        let depth_warning =
            crate::pto::thesis::water_depth_warning(hydro.depth, pto.depth, hydro.g);
        Ok(ThesisDevice {
            depth_warning,
            body,
            hydro,
            radiation,
            pto,
            heave,
            natural_period_s,
        })
    }

    /// Number of modelled DOFs.
    pub fn n_dofs(&self) -> usize {
        self.hydro.n_dofs()
    }
}
