//! The generator on each flywheel shaft: a power curve P_gen(ξ̇) rising to a rated power,
//! the torque it puts on the flywheel, and the electrical power through an efficiency
//! (thesis section 4, "the power is obtained by using a generator power curve").
//!
//! ```
//! use wecstudy::pto::thesis::generator::PowerCurve;
//! let g = PowerCurve::new(300e3, 100.0, 3.0, 0.92).unwrap();
//! assert_eq!(g.power(200.0), 300e3); // rated above the rated speed
//! assert!((g.torque(50.0) * 50.0 - g.power(50.0)).abs() < 1e-9);
//! assert!((g.electrical_power(100.0) - 0.92 * 300e3).abs() < 1e-6);
//! ```

use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// A generator power curve: P(ω) = P_r (ω/ω_r)^n below the rated speed ω_r, P_r above,
/// and zero at ω ≤ 0 (the flywheels spin one way only).
///
/// The thesis maps rotation speed to power with "the generator's curve" without giving it;
/// this is the usual shape of a variable-speed generator's curve (a power law up to rated,
/// flat after). The torque T = P/ω is continuous everywhere (T(0) = 0 for n > 1), so the
/// free flywheel [2.51] slows down smoothly and never reverses.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PowerCurve {
    /// Rated (maximum) mechanical power drawn from the shaft, W.
    pub rated_power_w: f64,
    /// Shaft speed at which the rated power is reached, rad/s.
    pub rated_speed_rad_s: f64,
    /// Exponent n of the rising part, P ∝ ω^n (n > 1 so that T(0) = 0).
    pub exponent: f64,
    /// Electrical efficiency η_el ∈ (0, 1]: P_elec = η_el · P_shaft.
    pub efficiency: f64,
    /// The drivetrain's maximum shaft speed ω_max, rad/s: a brake holds the flywheel there
    /// ([`crate::pto::thesis::drivetrain_limit`]). Unset: [`DEFAULT_MAX_SPEED_FACTOR`] × the
    /// rated speed; `inf`: no limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_speed_rad_s: Option<f64>,
    /// The generator's maximum torque T_max, N·m: its braking torque never exceeds it. Unset:
    /// the rated torque P_r/ω_r, the curve's own peak (so it binds only when set lower).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_torque_nm: Option<f64>,
}

/// The default maximum speed over the rated speed (docs/device.md: a 2:1 constant-power
/// range; 160 rad/s for the default curve, above the design wave's 128 rad/s peak).
pub const DEFAULT_MAX_SPEED_FACTOR: f64 = 2.0;

impl Default for PowerCurve {
    fn default() -> Self {
        PowerCurve {
            rated_power_w: 500e3,
            rated_speed_rad_s: 80.0,
            exponent: 2.0,
            efficiency: 0.92,
            max_speed_rad_s: None,
            max_torque_nm: None,
        }
    }
}

impl PowerCurve {
    /// A checked power curve (see the fields for the domains).
    pub fn new(
        rated_power_w: f64,
        rated_speed_rad_s: f64,
        exponent: f64,
        efficiency: f64,
    ) -> Result<Self> {
        let c = PowerCurve {
            rated_power_w,
            rated_speed_rad_s,
            exponent,
            efficiency,
            max_speed_rad_s: None,
            max_torque_nm: None,
        };
        c.validate("generator")?;
        Ok(c)
    }

    /// Checks the domains; `prefix` names the table in error messages (e.g. `pto.generator`).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        if !(self.rated_power_w.is_finite() && self.rated_power_w >= 0.0) {
            return Err(Error::invalid(
                format!("{prefix}.rated_power_w"),
                "must be finite and ≥ 0",
            ));
        }
        if !(self.rated_speed_rad_s.is_finite() && self.rated_speed_rad_s > 0.0) {
            return Err(Error::invalid(
                format!("{prefix}.rated_speed_rad_s"),
                "must be finite and > 0",
            ));
        }
        if !(self.exponent.is_finite() && self.exponent > 1.0) {
            return Err(Error::invalid(
                format!("{prefix}.exponent"),
                "must be > 1 (zero torque at rest)",
            ));
        }
        if !(self.efficiency > 0.0 && self.efficiency <= 1.0) {
            return Err(Error::invalid(
                format!("{prefix}.efficiency"),
                "must be in (0, 1]",
            ));
        }
        if let Some(w) = self.max_speed_rad_s
            && (w.is_nan() || w <= self.rated_speed_rad_s)
        {
            return Err(Error::invalid(
                format!("{prefix}.max_speed_rad_s"),
                format!(
                    "must be above the rated speed {} rad/s (or `inf` for no limit), got {w}",
                    self.rated_speed_rad_s
                ),
            ));
        }
        if let Some(t) = self.max_torque_nm
            && !(t.is_finite() && t > 0.0)
        {
            return Err(Error::invalid(
                format!("{prefix}.max_torque_nm"),
                format!("must be finite and > 0, got {t}"),
            ));
        }
        Ok(())
    }

    /// Shaft power drawn at speed `omega` (rad/s), W.
    pub fn power(&self, omega: f64) -> f64 {
        if omega <= 0.0 {
            0.0
        } else if omega >= self.rated_speed_rad_s {
            self.rated_power_w
        } else {
            self.rated_power_w * ratio_pow(omega / self.rated_speed_rad_s, self.exponent)
        }
    }

    /// Braking torque on the shaft at `omega`, N·m: T = P(ω)/ω (T_gen of [2.50–2.51]).
    pub fn torque(&self, omega: f64) -> f64 {
        if omega <= 0.0 {
            0.0
        } else if omega >= self.rated_speed_rad_s {
            self.rated_power_w / omega
        } else {
            let r = omega / self.rated_speed_rad_s;
            self.rated_power_w / self.rated_speed_rad_s * ratio_pow(r, self.exponent - 1.0)
        }
    }

    /// The maximum shaft speed ω_max, rad/s (`inf`: none).
    pub fn max_speed(&self) -> f64 {
        self.max_speed_rad_s
            .unwrap_or(DEFAULT_MAX_SPEED_FACTOR * self.rated_speed_rad_s)
    }

    /// The maximum torque T_max, N·m.
    pub fn max_torque(&self) -> f64 {
        self.max_torque_nm
            .unwrap_or(self.rated_power_w / self.rated_speed_rad_s)
    }

    /// Electrical power at `omega`, W: η_el · P(ω).
    pub fn electrical_power(&self, omega: f64) -> f64 {
        self.efficiency * self.power(omega)
    }
}

/// rᵉ, with the default curve's exponents 1 and 2 as products: the same correctly rounded
/// values as `powf` at a fraction of its cost (the right-hand side takes several per call).
fn ratio_pow(r: f64, e: f64) -> f64 {
    if e == 1.0 {
        r
    } else if e == 2.0 {
        r * r
    } else {
        r.powf(e)
    }
}
