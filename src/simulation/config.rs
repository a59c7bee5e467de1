//! What a run is made of: the device (`[device]` of a study file) and the numerics
//! (`[simulation]`). Both deserialise from TOML with every field optional; the
//! defaults are the built-in buoy (model.md section 8) and tolerances ten times tighter
//! than the thesis's (see [`SimulationConfig::rtol`]).
//!
//! ```
//! use wecstudy::simulation::config::{DeviceConfig, SimulationConfig, PtoConfig};
//! let dev: DeviceConfig = toml::from_str(r#"
//!     mass_kg = 25000
//!     dofs = ["heave"]
//!     [pto]
//!     kind = "ideal"
//!     damping_n_s_per_m = 3.0e5
//! "#).unwrap();
//! dev.validate().unwrap();
//! assert_eq!(dev.dof_list().unwrap().len(), 1);
//! let PtoConfig::Ideal(p) = &dev.pto else { unreachable!() };
//! assert_eq!(p.damping_n_s_per_m, 3.0e5);
//! // The ideal PTO has no tether: surge or pitch with it is refused.
//! let surge: DeviceConfig = toml::from_str("dofs = [\"surge\", \"heave\"]").unwrap();
//! assert!(surge.validate().unwrap_err().to_string().contains("device.dofs"));
//! let sim = SimulationConfig::default();
//! assert_eq!((sim.rtol, sim.atol), (1e-5, 1e-7));
//! ```

use serde::{Deserialize, Serialize};

use nalgebra::DMatrix;

pub use super::drag::{DragConfig, PerDof};
use super::hull::{HullConfig, Hydrostatics};
use crate::body::Body;
use crate::hydro::{Dof, HydroData};
use crate::{Error, Result};

/// Radius of the built-in hull's hemisphere, m (model.md section 8: "8 m wide").
pub const BUILTIN_HULL_RADIUS_M: f64 = 4.0;

/// The buoy and its power take-off: the `[device]` table of a study file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DeviceConfig {
    /// Hydrodynamic database: `"builtin"` (default), `builtin:<name>`, a WAMIT `.out`
    /// or stem, a Capytaine `.nc`, a NEMOH run folder or an AQWA `.AH1` (see `HydroData::load`).
    pub hydro: String,
    /// Modelled degrees of freedom by name (`"surge"`, `"heave"`, `"pitch"`); heave is required.
    pub dofs: Vec<String>,
    /// Structural mass of the buoy m_b, kg (thesis: 25 t).
    pub mass_kg: f64,
    /// Pitch moment of inertia about the body origin, kg·m²; needed only with pitch
    /// (falls back to the database's mass matrix when that has one).
    pub pitch_inertia_kg_m2: Option<f64>,
    /// Water density override, kg/m³ (default: the database's, normally 1025).
    pub rho: Option<f64>,
    /// Gravity override, m/s² (default: the database's, normally 9.81).
    pub g: Option<f64>,
    /// Wave heading β, degrees (default 0: waves along +x): the excitation read is the
    /// data's at this heading (it must be one of theirs).
    pub heading_deg: f64,
    /// WAMIT length scale ULEN, m, and water depth, m, where the files do not state them.
    pub ulen_m: Option<f64>,
    /// See `ulen_m`; `inf` for deep water.
    pub depth_m: Option<f64>,
    /// One body of a multi-body dataset, by name or 1-based number; the others are held
    /// fixed and their couplings dropped (`hydro::body`).
    pub body: Option<String>,
    /// Depth of the hull's bottom below the still waterline at equilibrium, m (default 6:
    /// the built-in hull's). Used only to report time out of the water.
    pub draft_m: f64,
    /// Height of the hull's top above the still waterline, m (default 3: a 9 m hull
    /// with a 6 m draft). Used only to report time fully submerged.
    pub freeboard_m: f64,
    /// Depth of the hydrodynamic data's reference point (its rotation centre) below the
    /// still waterline, m (default 2.5: the built-in data's centre of gravity). The thesis
    /// PTO's wire attachment is measured from it.
    pub reference_depth_m: f64,
    /// Heave's hydrostatics and Froude–Krylov force: `"linear"` (default) or `"nonlinear"`,
    /// on the hull's instantaneous wetted surface ([`super::hull`]).
    pub hydrostatics: Hydrostatics,
    /// The hull's shape, which nonlinear hydrostatics need (default: the built-in hull).
    pub hull: HullConfig,
    /// Quadratic drag [2.46].
    pub drag: DragConfig,
    /// Radiation force model [2.40–2.41].
    pub radiation: RadiationConfig,
    /// The power take-off, tagged by `kind`.
    pub pto: PtoConfig,
}

impl Default for DeviceConfig {
    fn default() -> Self {
        DeviceConfig {
            hydro: "builtin".into(),
            dofs: vec!["heave".into()],
            mass_kg: 25_000.0,
            pitch_inertia_kg_m2: None,
            rho: None,
            g: None,
            heading_deg: 0.0,
            ulen_m: None,
            depth_m: None,
            body: None,
            draft_m: crate::hydro::builtin::DRAFT,
            freeboard_m: 9.0 - crate::hydro::builtin::DRAFT,
            reference_depth_m: crate::hydro::builtin::REFERENCE_DEPTH,
            hydrostatics: Hydrostatics::Linear,
            hull: HullConfig::default(),
            drag: DragConfig::default(),
            radiation: RadiationConfig::default(),
            pto: PtoConfig::default(),
        }
    }
}

impl DeviceConfig {
    /// The rigid body ([`Body`]) of this device on `hydro`, which must already be reduced to the device's DOFs
    /// (and carry the ρ, g the run uses).
    pub fn body(&self, hydro: &HydroData) -> Result<Body> {
        let device = self;
        let dofs = device.dof_list()?;
        if hydro.dofs != dofs {
            return Err(Error::invalid(
                "device.dofs",
                format!(
                    "the hydrodynamic data holds {:?}, the device models {:?}",
                    hydro.dofs, dofs
                ),
            ));
        }
        let n = dofs.len();
        let mut mass = DMatrix::zeros(n, n);
        for (k, &d) in dofs.iter().enumerate() {
            mass[(k, k)] = match d {
                Dof::Pitch => match device.pitch_inertia_kg_m2 {
                    Some(i) => i,
                    None => hydro
                        .mass_matrix
                        .as_ref()
                        .map(|m| m[(k, k)])
                        .filter(|i| *i > 0.0)
                        .ok_or_else(|| {
                            Error::invalid(
                                "device.pitch_inertia_kg_m2",
                                format!(
                                    "pitch is modelled but {} has no mass matrix: give the inertia",
                                    hydro.source
                                ),
                            )
                        })?,
                },
                _ => device.mass_kg,
            };
        }
        let drag = dofs
            .iter()
            .map(|&d| Ok(0.5 * hydro.rho * device.drag.cd_area(d, hydro)?))
            .collect::<Result<Vec<f64>>>()?;
        // A hull given by its profile sets the draft and freeboard the wetting is judged by.
        let (draft, freeboard) = match &device.hull.profile {
            Some(_) => {
                let p = device.hull.profile()?;
                (-p.z_bottom(), p.z_top())
            }
            None => (device.draft_m, device.freeboard_m),
        };
        let body = Body::from_parts(
            dofs,
            mass,
            hydro.added_mass_inf.clone(),
            hydro.hydrostatic.clone(),
            drag,
            draft,
            freeboard,
        )?;
        match device.hydrostatics {
            Hydrostatics::Linear => Ok(body),
            Hydrostatics::Nonlinear => device.hull.attach(hydro, body, device.reference_depth_m),
        }
    }

    /// The modelled DOFs in the order given, checked: known names, no repeats, heave present,
    /// only surge, heave and pitch (the buoy's plane of motion).
    pub fn dof_list(&self) -> Result<Vec<Dof>> {
        let mut out = Vec::with_capacity(self.dofs.len());
        for (i, name) in self.dofs.iter().enumerate() {
            let field = format!("device.dofs[{i}]");
            let dof = Dof::parse(name).ok_or_else(|| {
                Error::invalid(&field, format!("unknown degree of freedom `{name}`"))
            })?;
            if !matches!(dof, Dof::Surge | Dof::Heave | Dof::Pitch) {
                return Err(Error::invalid(
                    &field,
                    format!("`{dof}` is out of the plane of motion: use surge, heave, pitch"),
                ));
            }
            if out.contains(&dof) {
                return Err(Error::invalid(&field, format!("`{dof}` is listed twice")));
            }
            out.push(dof);
        }
        if !out.contains(&Dof::Heave) {
            return Err(Error::invalid(
                "device.dofs",
                "heave must be modelled (the PTO acts on it)",
            ));
        }
        Ok(out)
    }

    /// Checks every field's domain; errors name the field as written in the study file.
    pub fn validate(&self) -> Result<()> {
        if self.hydro.trim().is_empty() {
            return Err(Error::invalid(
                "device.hydro",
                "empty source: use \"builtin\" or a file path",
            ));
        }
        let dofs = self.dof_list()?;
        if matches!(self.pto, PtoConfig::Ideal(_)) && dofs.len() > 1 {
            // It has no tether: surge would drift (C11 = 0) and pitch be held by C55 alone.
            return Err(Error::invalid(
                "device.dofs",
                format!(
                    "{:?}: the ideal PTO acts on heave only and has no tether to restore surge or \
                     pitch; model `dofs = [\"heave\"]`, or use `pto.kind = \"thesis\"`, whose taut \
                     wire restores them",
                    self.dofs
                ),
            ));
        }
        positive("device.mass_kg", self.mass_kg)?;
        if let Some(v) = self.pitch_inertia_kg_m2 {
            positive("device.pitch_inertia_kg_m2", v)?;
        }
        if let Some(v) = self.rho {
            positive("device.rho", v)?;
        }
        if let Some(v) = self.g {
            positive("device.g", v)?;
        }
        if !self.heading_deg.is_finite() {
            return Err(Error::invalid(
                "device.heading_deg",
                "must be a finite angle",
            ));
        }
        if let Some(v) = self.ulen_m {
            positive("device.ulen_m", v)?;
        }
        if let Some(v) = self.depth_m.filter(|d| !d.is_infinite()) {
            positive("device.depth_m", v)?;
        }
        positive("device.draft_m", self.draft_m)?;
        positive("device.freeboard_m", self.freeboard_m)?;
        if !(self.reference_depth_m.is_finite() && self.reference_depth_m >= 0.0) {
            return Err(Error::invalid(
                "device.reference_depth_m",
                format!("must be finite and ≥ 0, got {}", self.reference_depth_m),
            ));
        }
        self.hull.evaluation()?;
        self.drag.validate(&dofs)?;
        self.radiation.validate()?;
        self.pto.validate()
    }
}

/// How the radiation memory µrad is computed (`device.radiation.method`: `"state_space"` or
/// `"convolution"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RadiationMethod {
    /// The fitted state-space model [2.40–2.41] (fast; the default).
    #[default]
    StateSpace,
    /// Direct convolution of K(t) with the velocity history [2.37], sampled every
    /// `convolution_dt_s` at located events (slow: the ground truth the fit is checked against).
    Convolution,
}

impl RadiationMethod {
    /// The method named `s`; the old kebab-case `state-space` is refused with a message
    /// naming `state_space`, as the strategy kinds are.
    pub fn parse(s: &str) -> std::result::Result<RadiationMethod, String> {
        match s {
            "state_space" => Ok(RadiationMethod::StateSpace),
            "convolution" => Ok(RadiationMethod::Convolution),
            "state-space" => Err(
                "radiation method `state-space` is spelled `state_space` now (snake_case, as every value in a study file)"
                    .to_string(),
            ),
            _ => Err(format!(
                "unknown radiation method `{s}`, expected one of state_space, convolution"
            )),
        }
    }
}

impl<'de> Deserialize<'de> for RadiationMethod {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        RadiationMethod::parse(&s).map_err(serde::de::Error::custom)
    }
}

/// The state-space order per fitted pair: chosen to reach `r2_target`, or fixed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FitOrder {
    /// Lowest order reaching the target R².
    #[default]
    Auto,
    /// This many states per pair.
    Fixed(usize),
}

impl Serialize for FitOrder {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        match self {
            FitOrder::Auto => s.serialize_str("auto"),
            FitOrder::Fixed(n) => s.serialize_u64(*n as u64),
        }
    }
}

impl<'de> Deserialize<'de> for FitOrder {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            N(u64),
            S(String),
        }
        match Raw::deserialize(d)? {
            Raw::N(n) => Ok(FitOrder::Fixed(n as usize)),
            Raw::S(s) if s.eq_ignore_ascii_case("auto") => Ok(FitOrder::Auto),
            Raw::S(s) => Err(serde::de::Error::custom(format!(
                "order must be \"auto\" or a number, not `{s}`"
            ))),
        }
    }
}

impl From<FitOrder> for Option<usize> {
    /// The fixed number of states, `None` for the automatic order.
    fn from(o: FitOrder) -> Option<usize> {
        match o {
            FitOrder::Auto => None,
            FitOrder::Fixed(n) => Some(n),
        }
    }
}

/// The `[device.radiation]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RadiationConfig {
    /// `"state-space"` (default) or `"convolution"`.
    pub method: RadiationMethod,
    /// `"auto"` (default) or a fixed number of states per pair.
    pub order: FitOrder,
    /// The R² that B, A − A∞ and K(t) must reach for the automatic order (default
    /// [`crate::radiation::fit::DEFAULT_R2_TARGET`], 0.9999, as `wecstudy fit`).
    pub r2_target: f64,
    /// Velocity sampling interval of the direct convolution, s (default 0.02).
    pub convolution_dt_s: f64,
    /// Memory length of the direct convolution, s (default 60: K(t) of the built-in buoy
    /// has decayed by many orders there).
    pub convolution_memory_s: f64,
    /// Highest data frequency the fit uses, rad/s (default: all); see `FitOptions::omega_max`.
    pub omega_max_rad_s: Option<f64>,
    /// Largest error of the optimal damper's frequency-domain power, fitted against data, over
    /// the band the fit is checked on (default 0.01; see `simulation::fit_check`).
    pub power_tolerance: f64,
    /// That band, rad/s, `[low, high]` (default: the sea states' of `simulate` and `sweep`,
    /// else 0.5–2 ω_N).
    pub check_band_rad_s: Option<[f64; 2]>,
}

impl Default for RadiationConfig {
    fn default() -> Self {
        RadiationConfig {
            method: RadiationMethod::StateSpace,
            order: FitOrder::Auto,
            r2_target: crate::radiation::fit::DEFAULT_R2_TARGET,
            convolution_dt_s: 0.02,
            convolution_memory_s: 60.0,
            omega_max_rad_s: None,
            power_tolerance: crate::simulation::fit_check::DEFAULT_POWER_TOLERANCE,
            check_band_rad_s: None,
        }
    }
}

impl RadiationConfig {
    /// Checks the order (1–40) and the R² target (0, 1).
    pub fn validate(&self) -> Result<()> {
        if let FitOrder::Fixed(n) = self.order
            && !(1..=40).contains(&n)
        {
            return Err(Error::invalid(
                "device.radiation.order",
                format!("{n} states: use 1 to 40, or \"auto\""),
            ));
        }
        positive("device.radiation.convolution_dt_s", self.convolution_dt_s)?;
        positive(
            "device.radiation.convolution_memory_s",
            self.convolution_memory_s,
        )?;
        if self.convolution_memory_s < self.convolution_dt_s {
            return Err(Error::invalid(
                "device.radiation.convolution_memory_s",
                "must be at least convolution_dt_s",
            ));
        }
        if let Some(w) = self.omega_max_rad_s {
            positive("device.radiation.omega_max_rad_s", w)?;
        }
        positive("device.radiation.power_tolerance", self.power_tolerance)?;
        if let Some([lo, hi]) = self.check_band_rad_s {
            positive("device.radiation.check_band_rad_s", lo)?;
            if !(hi.is_finite() && hi >= lo) {
                return Err(Error::invalid(
                    "device.radiation.check_band_rad_s",
                    format!("[{lo}, {hi}]: the high end must be ≥ the low one"),
                ));
            }
        }
        if !(self.r2_target > 0.0 && self.r2_target < 1.0) {
            return Err(Error::invalid(
                "device.radiation.r2_target",
                format!("{} is not in (0, 1)", self.r2_target),
            ));
        }
        Ok(())
    }
}

/// The power take-off, tagged by `kind` (`"ideal"`; the thesis's PTO adds `"thesis"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum PtoConfig {
    /// A linear damper and spring on heave against the sea bed, with a hard latch.
    Ideal(IdealPtoConfig),
    /// The thesis's PTO: wire, oscillator, gas spring, clutched flywheel generators
    /// (`kind = "thesis"`; see `pto::thesis` and `simulation::thesis_pto`).
    Thesis(crate::pto::thesis::ThesisPtoConfig),
}

impl Default for PtoConfig {
    fn default() -> Self {
        PtoConfig::Ideal(IdealPtoConfig::default())
    }
}

impl PtoConfig {
    /// Checks the chosen PTO's fields.
    pub fn validate(&self) -> Result<()> {
        match self {
            PtoConfig::Ideal(p) => p.validate(),
            PtoConfig::Thesis(p) => p.validate(),
        }
    }
}

/// The ideal PTO: force −B_pto q̇₃ − K_pto q₃ on heave (`kind = "ideal"`).
///
/// The damping is what the PTO applies when the strategy does not set its own
/// (`Strategy::LinearDamping` overrides it). Default 200 kN·s/m: of the order of
/// the built-in buoy's B(ω) + optimal detuning term at T ≈ 6–8 s (the
/// frequency-domain optimum there is a few hundred kN·s/m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IdealPtoConfig {
    /// Linear damping B_pto, N·s/m.
    pub damping_n_s_per_m: f64,
    /// Linear spring K_pto, N/m (default 0: the buoy's own hydrostatics only).
    pub stiffness_n_per_m: f64,
}

impl Default for IdealPtoConfig {
    fn default() -> Self {
        IdealPtoConfig {
            damping_n_s_per_m: 2.0e5,
            stiffness_n_per_m: 0.0,
        }
    }
}

impl IdealPtoConfig {
    /// Both coefficients finite and ≥ 0.
    pub fn validate(&self) -> Result<()> {
        non_negative("device.pto.damping_n_s_per_m", self.damping_n_s_per_m)?;
        non_negative("device.pto.stiffness_n_per_m", self.stiffness_n_per_m)
    }
}

/// The most wave components a run may ask for: each costs memory and time at every point of
/// the excitation's precomputation, and 100 000 over a 2.8 rad/s band already make a record
/// that repeats only after 2π·N/Δω ≈ 2.6 days.
pub const MAX_WAVE_COMPONENTS: usize = 100_000;

/// The numerics and output of one run: the `[simulation]` table of a study file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationConfig {
    /// Simulated time, s (default 600).
    pub duration_s: f64,
    /// Length of the cosine ramp on η and τexc, s (default 20).
    pub ramp_s: f64,
    /// Averages (power, amplitude, …) start here, s (default 100; must be ≥ ramp_s and < duration_s).
    /// In regular waves the averaging window is shortened to whole wave periods.
    pub transient_s: f64,
    /// Relative tolerance of the integrator (default 1e-5; the thesis's ode45 ran at 1e-4).
    ///
    /// Why tighter than the thesis: the energy balance of a run (work of the waves =
    /// ΔE + radiated + drag + absorbed) closes only to the integration error, which scales
    /// with rtol. At the thesis's 1e-4 / 1e-5 it closes to 1–2·10⁻⁴ of the absorbed energy
    /// on the built-in buoy; at the defaults to ≈1.5·10⁻⁵, for about 1.5× the steps.
    pub rtol: f64,
    /// Absolute tolerance of the integrator (default 1e-7, rtol × 1 cm; thesis: 1e-5).
    ///
    /// Why so small: where the states are small the absolute tolerance, not the relative
    /// one, sets the step, and the energy balance then closes only to what atol allows. In
    /// the smallest sea of the north-sea grid (Hs 0.5 m, Te 4 s) the linear-damping baseline
    /// closes to 1.2–1.7·10⁻⁴ at atol 1e-6 whatever the rtol (1.2·10⁻⁴ at rtol 1e-7), to
    /// 4·10⁻⁵ at 1e-7. In the design wave atol 1e-7 costs 0.1 % more steps.
    pub atol: f64,
    /// Interval of the written time series, s (default 0.1; 0 writes every accepted step).
    pub output_dt_s: f64,
    /// Largest step the integrator may take, s (default: none).
    pub max_step_s: Option<f64>,
    /// Step budget: the run stops with `MaxSteps` beyond it (default 10 000 000).
    pub max_steps: u64,
    /// Seed of the random phases of an irregular sea (default 1: same seed, same sea).
    pub seed: u64,
    /// Number of wave components of an irregular sea (default: as many as make the record
    /// not repeat within the duration, ⌈(ω_max − ω_min) · duration / 2π⌉ over the data's band).
    pub wave_components: Option<usize>,
    /// Whether to keep the time series in the response (default true; sweeps turn it off).
    pub keep_series: bool,
}

impl Default for SimulationConfig {
    fn default() -> Self {
        SimulationConfig {
            duration_s: 600.0,
            ramp_s: 20.0,
            transient_s: 100.0,
            rtol: 1e-5,
            atol: 1e-7,
            output_dt_s: 0.1,
            max_step_s: None,
            max_steps: 10_000_000,
            seed: 1,
            wave_components: None,
            keep_series: true,
        }
    }
}

impl SimulationConfig {
    /// Checks every field; errors name it as `simulation.<field>`.
    pub fn validate(&self) -> Result<()> {
        positive("simulation.duration_s", self.duration_s)?;
        non_negative("simulation.ramp_s", self.ramp_s)?;
        non_negative("simulation.transient_s", self.transient_s)?;
        if self.transient_s < self.ramp_s {
            return Err(Error::invalid(
                "simulation.transient_s",
                format!(
                    "{} s starts the averages inside the {} s ramp",
                    self.transient_s, self.ramp_s
                ),
            ));
        }
        if self.transient_s >= self.duration_s {
            return Err(Error::invalid(
                "simulation.transient_s",
                format!(
                    "{} s leaves nothing to average in a {} s run",
                    self.transient_s, self.duration_s
                ),
            ));
        }
        for (f, v) in [
            ("simulation.rtol", self.rtol),
            ("simulation.atol", self.atol),
        ] {
            positive(f, v)?;
            if v >= 1.0 {
                return Err(Error::invalid(
                    f,
                    format!("{v} is not a tolerance (use < 1)"),
                ));
            }
        }
        if self.rtol < 1e-14 {
            return Err(Error::invalid(
                "simulation.rtol",
                format!("{} is below round-off (use ≥ 1e-14)", self.rtol),
            ));
        }
        non_negative("simulation.output_dt_s", self.output_dt_s)?;
        if let Some(h) = self.max_step_s {
            positive("simulation.max_step_s", h)?;
        }
        if self.max_steps == 0 {
            return Err(Error::invalid("simulation.max_steps", "must be at least 1"));
        }
        if self.wave_components == Some(0) {
            return Err(Error::invalid(
                "simulation.wave_components",
                "must be at least 1",
            ));
        }
        if let Some(n) = self.wave_components.filter(|&n| n > MAX_WAVE_COMPONENTS) {
            return Err(Error::invalid(
                "simulation.wave_components",
                format!(
                    "{n} is above the limit of {MAX_WAVE_COMPONENTS}: a record that does not \
                     repeat within the duration needs ⌈Δω·duration/2π⌉ (about 1300 for 1200 s; \
                     leave it unset for that)"
                ),
            ));
        }
        Ok(())
    }
}

fn positive(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!("{} must be finite and > 0", crate::num(v)),
        ))
    }
}

pub(super) fn non_negative(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!("{} must be finite and ≥ 0", crate::num(v)),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_tables_give_the_builtin_defaults() {
        let d: DeviceConfig = toml::from_str("").unwrap();
        assert_eq!(d, DeviceConfig::default());
        d.validate().unwrap();
        let s: SimulationConfig = toml::from_str("").unwrap();
        s.validate().unwrap();
        let b = crate::hydro::HydroData::builtin().unwrap();
        assert!(
            (d.drag.cd_area(Dof::Heave, &b).unwrap() - 0.2 * std::f64::consts::PI * 16.0).abs()
                < 1e-12
        );
    }

    #[test]
    fn unknown_fields_are_refused_also_inside_the_pto() {
        assert!(toml::from_str::<DeviceConfig>("mass = 1").is_err());
        assert!(toml::from_str::<DeviceConfig>("[pto]\nkind = \"ideal\"\ndamping = 1").is_err());
        assert!(toml::from_str::<DeviceConfig>("[pto]\nkind = \"magic\"").is_err());
        assert!(toml::from_str::<SimulationConfig>("dt = 1").is_err());
    }

    #[test]
    fn order_reads_auto_or_a_number_and_round_trips() {
        let r: RadiationConfig = toml::from_str("order = 4\nmethod = \"convolution\"").unwrap();
        assert_eq!(
            (r.order, r.method),
            (FitOrder::Fixed(4), RadiationMethod::Convolution)
        );
        let r: RadiationConfig = toml::from_str("order = \"auto\"").unwrap();
        assert_eq!(r.order, FitOrder::Auto);
        assert!(toml::from_str::<RadiationConfig>("order = \"many\"").is_err());
        let d = DeviceConfig::default();
        let back: DeviceConfig = toml::from_str(&toml::to_string(&d).unwrap()).unwrap();
        assert_eq!(back, d);
    }

    #[test]
    fn bad_values_name_their_field() {
        let d = DeviceConfig {
            mass_kg: -1.0,
            ..Default::default()
        };
        assert!(
            d.validate()
                .unwrap_err()
                .to_string()
                .contains("device.mass_kg")
        );
        let d = DeviceConfig {
            dofs: vec!["surge".into()],
            ..Default::default()
        };
        assert!(
            d.validate()
                .unwrap_err()
                .to_string()
                .contains("device.dofs")
        );
        let d = DeviceConfig {
            dofs: vec!["heave".into(), "roll".into()],
            ..Default::default()
        };
        assert!(
            d.validate()
                .unwrap_err()
                .to_string()
                .contains("device.dofs[1]")
        );
        let s = SimulationConfig {
            transient_s: 700.0,
            ..Default::default()
        };
        assert!(
            s.validate()
                .unwrap_err()
                .to_string()
                .contains("simulation.transient_s")
        );
        let s = SimulationConfig {
            atol: 0.0,
            ..Default::default()
        };
        assert!(
            s.validate()
                .unwrap_err()
                .to_string()
                .contains("simulation.atol")
        );
    }
}
