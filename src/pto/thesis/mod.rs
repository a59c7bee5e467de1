//! The thesis's power take-off (sections 2.4 and 3.3; model.md section 4): a wire from the buoy
//! to an oscillator in a cylinder on the sea bed, a two-reservoir gas spring, friction, and two
//! flywheel–generator converters behind one-way clutches, one for each direction of motion.
//!
//! ```
//! use wecstudy::pto::thesis::{BuoyStatics, ThesisPto, ThesisPtoConfig};
//! let statics = BuoyStatics { rho: 1025.0, g: 9.81, displaced_volume: 234.57, mass: 25_000.0, reference_depth: 2.5 };
//! let pto = ThesisPto::new(&ThesisPtoConfig::default(), &statics, None, None, 0, None).unwrap();
//! let check = pto.consistency(25_000.0, 77_000.0, 505_000.0, 5.0);
//! assert!(check.ok, "{:?}", check.problems);
//! assert!(check.static_residual_n.abs() < 1e-6);          // balanced at x_osc = 0
//! assert!(check.gas_stiffness_n_per_m < check.c33_n_per_m); // softer than the waterplane
//! ```
//!
//! The pieces, each pure and tested on its own:
//! - [`gas_spring`]: force, energy and stiffness of the gas spring [2.52], charged for balance;
//! - [`converter`]: the clutched flywheel converters [2.50–2.51, 3.9–3.10], friction [2.54],
//!   the damping baseline [3.12–3.13];
//! - [`generator`]: the generator's power curve and efficiency, its maximum speed and torque;
//! - [`drivetrain_limit`]: the brake that holds a flywheel at the maximum speed;
//! - [`wire`]: the wire's exact geometry, taut tension and retightening impact [2.57–2.58, 3.7–3.8];
//! - [`oscillator`]: the coupled accelerations in every mode, latching as an exact constraint.
//!
//! [`ThesisPtoConfig`] holds the device values (defaults in `docs/device.md`, with the reason for
//! each); [`ThesisPto::new`] derives the gas pressures from the buoy's excess buoyancy so that a
//! changed buoy never leaves the system unbalanced, and [`ThesisPto::consistency`] returns the
//! numbers that say whether the device is physically sensible.

pub mod converter;
pub mod drivetrain_limit;
pub mod gas_spring;
pub mod generator;
pub mod oscillator;
pub mod wire;

use serde::{Deserialize, Serialize};

use crate::{Error, Result};
use converter::{Converter, Direction, Drivetrain};
use gas_spring::GasSpring;
use generator::PowerCurve;
use wire::WireGeometry;

/// Water depth used for the wire when neither the configuration nor the hydrodynamic data give
/// one (model.md section 8), m.
pub const DEFAULT_DEPTH_M: f64 = 50.0;

/// The default generator controller's free-decay time constant τ, s (docs/device.md): long
/// enough that a flywheel freed at the end of one stroke still spins when its clutch engages
/// again a wave period later (8 s in the design wave).
pub const FREE_DECAY_S: f64 = 4.0;

/// An optional number that is set by default: a number, or `"none"` for unset (read and
/// written so, that a file saying "unset" reads back unset).
mod unset_as_none {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            Some(x) => s.serialize_f64(*x),
            None => s.serialize_str("none"),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            N(f64),
            S(String),
        }
        match Raw::deserialize(d)? {
            Raw::N(x) => Ok(Some(x)),
            Raw::S(s) if s == "none" => Ok(None),
            Raw::S(s) => Err(serde::de::Error::custom(format!(
                "expected a number of seconds or \"none\", not `{s}`"
            ))),
        }
    }
}

/// How the wire behaves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WireModel {
    /// Inextensible and one-sided: taut or slack, retightening with a plastic impact.
    #[default]
    Slack,
    /// Always taut (a rod, or a wire that never slackens): for checks against a linear PTO.
    AlwaysTaut,
}

/// The thesis PTO's parameters (a `[pto]` table of a study file; units in the names).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ThesisPtoConfig {
    /// Oscillator (piston and rack) mass m_osc, kg.
    pub m_osc_kg: f64,
    /// Gas cylinder bore d_cyl, m.
    pub d_cyl_m: f64,
    /// Bottom position to equilibrium, l_stroke, m.
    pub l_stroke_m: f64,
    /// Lower reservoir volume at the bottom position, V0l, m³.
    pub v0_lower_m3: f64,
    /// Upper reservoir volume at the bottom position, V0u, m³.
    pub v0_upper_m3: f64,
    /// Lower reservoir pressure at equilibrium (the charge; the upper one is derived), Pa.
    pub p_lower_eq_pa: f64,
    /// Ratio of specific heats γ.
    pub gamma: f64,
    /// Pinion radius r_pin, m.
    pub r_pin_m: f64,
    /// Gear ratio u.
    pub gear_ratio: f64,
    /// Flywheel inertia per converter, J_fw, kg·m².
    pub j_fw_kgm2: f64,
    /// Whether the converters are connected (false: the damping baseline's "flywheels off").
    pub flywheels: bool,
    /// Generator power curve (same on both converters).
    pub generator: PowerCurve,
    /// Controller share Pfrac of the up converter's generator, [0, 1].
    pub pfrac_up: f64,
    /// Controller share Pfrac of the down converter's generator, [0, 1].
    pub pfrac_down: f64,
    /// The generator controller's free-decay time constant τ, s: torque J ξ̇/τ up to the
    /// generator's rated power (see [`converter::Converter::free_decay_s`]); unset: the fixed
    /// shares `pfrac_up`, `pfrac_down` of the curve, written `free_decay_s = "none"` (a key
    /// left out is the default τ, so "unset" needs a word of its own).
    #[serde(with = "unset_as_none")]
    pub free_decay_s: Option<f64>,
    /// Oscillator friction µ, N·s/m [2.54].
    pub friction_n_s_per_m: f64,
    /// Water depth for the wire (anchor depth), m; unset: the hydro data's depth, else 50 m.
    pub depth_m: Option<f64>,
    /// Depth of the wire's attachment below the body's reference point (the hydrodynamic
    /// data's rotation centre, `device.reference_depth_m` below the waterline), m.
    pub attach_depth_m: f64,
    /// Wire behaviour.
    pub wire: WireModel,
}

impl Default for ThesisPtoConfig {
    fn default() -> Self {
        ThesisPtoConfig {
            m_osc_kg: 2000.0,
            d_cyl_m: 0.5,
            l_stroke_m: 3.0,
            v0_lower_m3: 1.0,
            v0_upper_m3: 5.0,
            p_lower_eq_pa: 1.0e6,
            gamma: 1.4,
            r_pin_m: 0.25,
            gear_ratio: 10.0,
            j_fw_kgm2: 80.0,
            flywheels: true,
            generator: PowerCurve::default(),
            pfrac_up: 1.0,
            pfrac_down: 1.0,
            free_decay_s: Some(FREE_DECAY_S),
            friction_n_s_per_m: 1000.0,
            depth_m: None,
            attach_depth_m: 3.5,
            wire: WireModel::Slack,
        }
    }
}

impl ThesisPtoConfig {
    /// Checks the fields' domains (those that do not depend on the buoy); errors name the
    /// field as `pto.<field>`. The charge's feasibility is checked by [`ThesisPto::new`].
    pub fn validate(&self) -> Result<()> {
        let cfg = self;
        non_negative("device.pto.m_osc_kg", cfg.m_osc_kg)?;
        if cfg.m_osc_kg == 0.0 && cfg.wire == WireModel::Slack {
            return Err(Error::invalid(
                "device.pto.m_osc_kg",
                "a massless oscillator needs `wire = \"always_taut\"` (a slack wire leaves it undefined)",
            ));
        }
        positive("device.pto.r_pin_m", cfg.r_pin_m)?;
        positive("device.pto.gear_ratio", cfg.gear_ratio)?;
        positive("device.pto.j_fw_kgm2", cfg.j_fw_kgm2)?;
        non_negative("device.pto.friction_n_s_per_m", cfg.friction_n_s_per_m)?;
        for (f, v) in [
            ("device.pto.pfrac_up", cfg.pfrac_up),
            ("device.pto.pfrac_down", cfg.pfrac_down),
        ] {
            if !(0.0..=1.0).contains(&v) {
                return Err(Error::invalid(f, format!("must be in [0, 1], got {v}")));
            }
        }
        cfg.generator.validate("device.pto.generator")?;
        if let Some(tau) = cfg.free_decay_s {
            positive("device.pto.free_decay_s", tau)?;
        }
        for (f, v) in [
            ("device.pto.d_cyl_m", cfg.d_cyl_m),
            ("device.pto.l_stroke_m", cfg.l_stroke_m),
            ("device.pto.v0_lower_m3", cfg.v0_lower_m3),
            ("device.pto.v0_upper_m3", cfg.v0_upper_m3),
            ("device.pto.p_lower_eq_pa", cfg.p_lower_eq_pa),
        ] {
            positive(f, v)?;
        }
        if !(cfg.gamma.is_finite() && cfg.gamma > 1.0) {
            return Err(Error::invalid(
                "device.pto.gamma",
                format!("must be > 1, got {}", cfg.gamma),
            ));
        }
        non_negative("device.pto.attach_depth_m", cfg.attach_depth_m)?;
        if let Some(d) = cfg.depth_m {
            positive("device.pto.depth_m", d)?;
        }
        Ok(())
    }
}

/// The buoy's static properties the PTO is balanced against.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BuoyStatics {
    /// Water density, kg/m³.
    pub rho: f64,
    /// Gravity, m/s².
    pub g: f64,
    /// Displaced volume at equilibrium, m³.
    pub displaced_volume: f64,
    /// Structural mass m_b, kg.
    pub mass: f64,
    /// Depth of the body's reference point (the hydrodynamic data's rotation centre) below
    /// the still waterline, m: the wire's attachment is measured from it.
    pub reference_depth: f64,
}

impl BuoyStatics {
    /// The excess buoyancy (ρV − m_b) g, N: the wire's pretension at rest.
    pub fn excess_buoyancy(&self) -> f64 {
        (self.rho * self.displaced_volume - self.mass) * self.g
    }
}

/// The assembled PTO: derived gas spring, converters, wire geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct ThesisPto {
    /// Oscillator mass, kg.
    pub m_osc: f64,
    /// Gravity, m/s².
    pub g: f64,
    /// Wire pretension at rest = the buoy's excess buoyancy, N.
    pub pretension: f64,
    /// The gas spring, balanced at x_osc = 0.
    pub gas: GasSpring,
    /// Converter 1 (up) and 2 (down).
    pub converters: [Converter; 2],
    /// Whether the converters are connected.
    pub flywheels: bool,
    /// Friction µ, N·s/m.
    pub friction: f64,
    /// The wire's geometry.
    pub wire: WireGeometry,
    /// Wire behaviour.
    pub wire_model: WireModel,
    /// The anchor's depth, m (see [`anchor_depth`]).
    pub depth: f64,
}

fn positive(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!("must be finite and > 0, got {v}"),
        ))
    }
}

fn non_negative(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!("must be finite and ≥ 0, got {v}"),
        ))
    }
}

impl ThesisPto {
    /// Checks `cfg` and assembles the PTO for a buoy with `statics`. `hydro_depth` is the hydro
    /// data's depth (None: infinite or unknown); `surge`, `heave`, `pitch` are the positions of
    /// those DOFs in the model's DOF list.
    pub fn new(
        cfg: &ThesisPtoConfig,
        statics: &BuoyStatics,
        hydro_depth: Option<f64>,
        surge: Option<usize>,
        heave: usize,
        pitch: Option<usize>,
    ) -> Result<ThesisPto> {
        positive("buoy.rho", statics.rho)?;
        positive("buoy.g", statics.g)?;
        positive("buoy.displaced_volume", statics.displaced_volume)?;
        positive("buoy.mass_kg", statics.mass)?;
        cfg.validate()?;
        let pretension = statics.excess_buoyancy();
        if pretension <= 0.0 {
            return Err(Error::invalid(
                "buoy.mass_kg",
                format!(
                    "the buoy ({} kg) is not lighter than the water it displaces: no pretension",
                    statics.mass
                ),
            ));
        }
        let gas = GasSpring::balanced(
            cfg.d_cyl_m,
            cfg.gamma,
            cfg.l_stroke_m,
            cfg.v0_lower_m3,
            cfg.v0_upper_m3,
            cfg.p_lower_eq_pa,
            cfg.m_osc_kg * statics.g - pretension,
        )?;
        let depth = anchor_depth(cfg.depth_m, hydro_depth)?;
        // The wire's geometry is measured from the body's reference point.
        let wire = WireGeometry::new(
            depth - statics.reference_depth,
            cfg.attach_depth_m,
            surge,
            heave,
            pitch,
        )?;
        let dt = Drivetrain {
            j_fw: cfg.j_fw_kgm2,
            gear_ratio: cfg.gear_ratio,
            r_pin: cfg.r_pin_m,
        };
        let converters = [
            Converter {
                direction: Direction::Up,
                drivetrain: dt,
                generator: cfg.generator,
                pfrac: cfg.pfrac_up,
                free_decay_s: cfg.free_decay_s,
            },
            Converter {
                direction: Direction::Down,
                drivetrain: dt,
                generator: cfg.generator,
                pfrac: cfg.pfrac_down,
                free_decay_s: cfg.free_decay_s,
            },
        ];
        Ok(ThesisPto {
            m_osc: cfg.m_osc_kg,
            g: statics.g,
            pretension,
            gas,
            converters,
            flywheels: cfg.flywheels,
            friction: cfg.friction_n_s_per_m,
            wire,
            wire_model: cfg.wire,
            depth,
        })
    }

    /// Potential energy of the oscillator side at `x`, relative to equilibrium, J:
    /// gas energy change plus the oscillator's weight, E_gas(x) − E_gas(0) + m_osc g x.
    pub fn potential_energy(&self, x: f64) -> f64 {
        self.gas.energy(x) - self.gas.energy(0.0) + self.m_osc * self.g * x
    }

    /// The numbers that say whether the device is consistent, for a buoy of structural mass
    /// `m_b`, heave added mass at infinite frequency `a_inf33`, heave stiffness `c33` and the
    /// shortest wave period of interest `t_wave_min` (s).
    pub fn consistency(&self, m_b: f64, a_inf33: f64, c33: f64, t_wave_min: f64) -> Consistency {
        let static_residual_n = self.gas.force(0.0) - self.m_osc * self.g + self.pretension;
        let k_gas = self.gas.stiffness(0.0);
        let reflected = self.converters[0].drivetrain.reflected_mass();
        let inertia = m_b + a_inf33;
        let tau = 2.0 * std::f64::consts::PI;
        let t_alone = tau * (inertia / c33).sqrt();
        let t_pto = tau * ((inertia + self.m_osc) / (c33 + k_gas)).sqrt();
        let (lo, hi) = self.gas.travel_limits();
        let mut problems = Vec::new();
        if static_residual_n.abs() > 1e-6 * self.pretension {
            problems.push(format!(
                "static residual {static_residual_n:.3e} N at x_osc = 0"
            ));
        }
        if k_gas >= c33 {
            problems.push(format!(
                "gas spring ({k_gas:.3e} N/m) not softer than C33 ({c33:.3e} N/m)"
            ));
        }
        if reflected >= 2.0 * inertia {
            problems.push(format!(
                "reflected flywheel inertia {reflected:.0} kg swamps m_b + A∞ = {inertia:.0} kg (want < 2×)"
            ));
        }
        // A flywheel that stops before its next stroke stores nothing (section 2.4).
        let c = &self.converters[0];
        let w_r = c.generator.rated_speed_rad_s;
        let t_free = c.drivetrain.j_fw * w_r / c.generator_torque(w_r).max(f64::MIN_POSITIVE);
        if t_free < 0.5 * t_wave_min {
            problems.push(format!(
                "a free flywheel decays in {t_free:.2} s, less than half the shortest wave period {t_wave_min} s: it stores nothing between strokes"
            ));
        }
        if t_pto.max(t_alone) >= 0.6 * t_wave_min {
            problems.push(format!(
                "heave natural period {:.2} s not well below the shortest wave period {t_wave_min} s (want < 60 %)",
                t_pto.max(t_alone)
            ));
        }
        Consistency {
            pretension_n: self.pretension,
            static_residual_n,
            gas_stiffness_n_per_m: k_gas,
            c33_n_per_m: c33,
            gas_pressures_eq_pa: self.gas.pressures(0.0),
            reflected_mass_kg: reflected,
            free_decay_time_s: t_free,
            buoy_inertia_kg: inertia,
            natural_period_alone_s: t_alone,
            natural_period_with_pto_s: t_pto,
            travel_limits_m: (lo, hi),
            ok: problems.is_empty(),
            problems,
        }
    }
}

/// Relative difference below which the anchor's depth and the data's are one depth.
pub const DEPTH_MATCH: f64 = 1e-3;

/// The wire's anchor depth, m: `depth_m` when given, else the hydrodynamic data's depth
/// (`hydro_depth`, None for deep water), else [`DEFAULT_DEPTH_M`]. One water depth holds for
/// the BEM data, the wave power flux (both take the data's) and the anchor: an anchor given
/// at another depth than finite-depth data is an error naming `device.pto.depth_m`. Deep-water
/// data with a finite anchor disagree by nature; [`water_depth_warning`] says for which waves
/// that matters.
pub fn anchor_depth(depth_m: Option<f64>, hydro_depth: Option<f64>) -> Result<f64> {
    let data = hydro_depth.filter(|d| d.is_finite() && *d > 0.0);
    match (depth_m, data) {
        (Some(d), _) if !(d.is_finite() && d > 0.0) => Err(Error::invalid(
            "device.pto.depth_m",
            format!("must be finite and > 0, got {d}"),
        )),
        (Some(d), Some(h)) if (d - h).abs() > DEPTH_MATCH * h => Err(Error::invalid(
            "device.pto.depth_m",
            format!(
                "the anchor at {d} m, but the hydrodynamic data (and so the wave power flux) are \
                 for water {h} m deep: one sea floor for all three; leave depth_m unset to anchor \
                 at the data's depth"
            ),
        )),
        (Some(d), _) => Ok(d),
        (None, Some(h)) => Ok(h),
        (None, None) => Ok(DEFAULT_DEPTH_M),
    }
}

/// The longest wave period for which water `depth` m deep is deep water (depth ≥ half the
/// deep-water wavelength gT²/2π, so tanh kh > 0.996), s: √(4π depth / g).
pub fn deep_water_period_limit(depth: f64, g: f64) -> f64 {
    (4.0 * std::f64::consts::PI * depth / g).sqrt()
}

/// The warning for deep-water data (`hydro_depth` None) with the wire anchored `anchor` m
/// down: the BEM data and the wave power flux treat waves longer than
/// [`deep_water_period_limit`] as deeper than the anchor's sea floor is. None when the data
/// have a depth (then [`anchor_depth`] has made the three one).
pub fn water_depth_warning(hydro_depth: Option<f64>, anchor: f64, g: f64) -> Option<String> {
    if hydro_depth.is_some_and(|d| d.is_finite()) {
        return None;
    }
    Some(format!(
        "the hydrodynamic data and the wave power flux are for deep water, the wire's anchor is \
         {anchor} m down: that is deep water only for periods up to {:.1} s; longer waves feel \
         the sea floor the data do not have (use BEM data computed at the anchor's depth)",
        deep_water_period_limit(anchor, g)
    ))
}

/// The outcome of [`ThesisPto::consistency`].
#[derive(Debug, Clone, PartialEq)]
pub struct Consistency {
    /// Wire pretension at rest (ρV − m_b) g, N.
    pub pretension_n: f64,
    /// F_gas(0) − m_osc g + pretension: the oscillator's force imbalance at rest, N.
    pub static_residual_n: f64,
    /// Gas spring stiffness at equilibrium, N/m.
    pub gas_stiffness_n_per_m: f64,
    /// Heave hydrostatic stiffness C33, N/m.
    pub c33_n_per_m: f64,
    /// Gas pressures (lower, upper) at equilibrium, Pa.
    pub gas_pressures_eq_pa: (f64, f64),
    /// One flywheel's inertia seen by the oscillator, J (u/r)², kg.
    pub reflected_mass_kg: f64,
    /// Time constant of a free flywheel's speed at the generator's rated speed,
    /// J ω_r / T(ω_r), s.
    pub free_decay_time_s: f64,
    /// m_b + A∞,33, kg.
    pub buoy_inertia_kg: f64,
    /// Heave natural period of the buoy alone [2.59], s.
    pub natural_period_alone_s: f64,
    /// Heave natural period with the taut wire, oscillator mass and gas stiffness (flywheels free), s.
    pub natural_period_with_pto_s: f64,
    /// Oscillator positions at which a reservoir would be emptied, m.
    pub travel_limits_m: (f64, f64),
    /// True when nothing below is flagged.
    pub ok: bool,
    /// What is inconsistent, in words with the numbers.
    pub problems: Vec<String>,
}
