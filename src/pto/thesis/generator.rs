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
#[serde(deny_unknown_fields)]
pub struct PowerCurve {
    /// Rated (maximum) mechanical power drawn from the shaft, W.
    pub rated_power_w: f64,
    /// Shaft speed at which the rated power is reached, rad/s.
    pub rated_speed_rad_s: f64,
    /// Exponent n of the rising part, P ∝ ω^n (n > 1 so that T(0) = 0).
    pub exponent: f64,
    /// Electrical efficiency η_el ∈ (0, 1]: P_elec = η_el · P_shaft.
    pub efficiency: f64,
}

impl Default for PowerCurve {
    fn default() -> Self {
        PowerCurve {
            rated_power_w: 500e3,
            rated_speed_rad_s: 80.0,
            exponent: 2.0,
            efficiency: 0.92,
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
