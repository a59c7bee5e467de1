//! The two energy converters [2.50–2.51, 3.9–3.10]: a flywheel on a pinion and gear driven
//! through a one-way clutch, with a generator on the flywheel shaft; and the oscillator's
//! friction [2.54].
//!
//! ```
//! use wecstudy::pto::thesis::converter::{Converter, Direction, Drivetrain};
//! use wecstudy::pto::thesis::generator::PowerCurve;
//! let dt = Drivetrain { j_fw: 3.0, gear_ratio: 10.0, r_pin: 0.25 };
//! let up = Converter { direction: Direction::Up, drivetrain: dt, generator: PowerCurve::default(), pfrac: 1.0, free_decay_s: None };
//! // The oscillator rising at 1 m/s catches a flywheel spinning at 30 rad/s (it would turn at 40):
//! assert!(up.engage_function(1.0, 30.0) > 0.0);
//! // Engaged, and the oscillator decelerating hard: the flywheel overruns, the clutch lets go.
//! assert!(up.clutch_torque(40.0, -50.0) < 0.0);
//! ```
//!
//! Signs: each flywheel turns one way, ξ̇ⱼ ≥ 0. Converter 1 ([`Direction::Up`], s = +1) is
//! driven when the oscillator rises, converter 2 ([`Direction::Down`], s = −1) when it falls.
//! Engaged, ξ̇ⱼ = s ẋ_osc u/r_pin and ξ̈ⱼ = s ẍ_osc u/r_pin [3.9]; free,
//! J ξ̈ⱼ = −Pfrac,j T_gen(ξ̇ⱼ) [2.51, 3.10].
//!
//! The clutch is an ideal one-way (overrunning) clutch: it transmits torque from the pinion to
//! the flywheel only. The torque it carries when engaged is τ = J ξ̈ⱼ + Pfrac,j T_gen(ξ̇ⱼ); it
//! disengages when τ would turn negative, which is the thesis's "free acceleration larger than
//! the oscillator's" condition with the signs taken in the flywheel's own frame. It engages when
//! the oscillator, moving in the converter's direction, reaches the flywheel's speed
//! (s ẋ u/r − ξ̇ crosses zero upwards): the speeds match, so engagement is shock-free.

use serde::{Deserialize, Serialize};

use super::generator::PowerCurve;

/// Which way of the oscillator a converter takes power from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Converter 1: engaged while the oscillator rises.
    Up,
    /// Converter 2: engaged while the oscillator falls.
    Down,
}

impl Direction {
    /// s = +1 for up, −1 for down.
    pub fn sign(self) -> f64 {
        match self {
            Direction::Up => 1.0,
            Direction::Down => -1.0,
        }
    }
}

/// Pinion, gear and flywheel of one converter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drivetrain {
    /// Flywheel inertia J_fw (including the generator rotor), kg·m².
    pub j_fw: f64,
    /// Gear ratio u between pinion and flywheel.
    pub gear_ratio: f64,
    /// Pinion radius r_pin, m.
    pub r_pin: f64,
}

impl Drivetrain {
    /// Flywheel speed per unit oscillator speed, u / r_pin, rad/m.
    pub fn ratio(&self) -> f64 {
        self.gear_ratio / self.r_pin
    }
    /// The flywheel's inertia seen by the oscillator when engaged, J (u/r_pin)², kg.
    pub fn reflected_mass(&self) -> f64 {
        self.j_fw * self.ratio() * self.ratio()
    }
}

/// One flywheel–generator energy converter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Converter {
    /// The oscillator's direction of motion that drives it.
    pub direction: Direction,
    /// Pinion, gear and flywheel.
    pub drivetrain: Drivetrain,
    /// The generator on the flywheel shaft.
    pub generator: PowerCurve,
    /// Controller share Pfrac,j ∈ [0, 1] of the generator's curve (the most it may draw).
    pub pfrac: f64,
    /// The generator controller's free-decay time constant τ, s: the controller asks for the
    /// torque J ξ̇ / τ (proportional to the flywheel speed), within Pfrac,j of the curve, so a
    /// free flywheel below rated power decays as e^{−t/τ}. `None`: always Pfrac,j of the curve.
    pub free_decay_s: Option<f64>,
}

impl Converter {
    /// The flywheel speed the converter would have if engaged at oscillator velocity
    /// `x_dot`: s ẋ u/r_pin [3.9] (negative when the oscillator moves the other way).
    pub fn engaged_speed(&self, x_dot: f64) -> f64 {
        self.direction.sign() * x_dot * self.drivetrain.ratio()
    }

    /// Engage switching function of a free converter: s ẋ u/r − ξ̇. Engages when it crosses
    /// zero upwards (the oscillator catches up with the flywheel).
    pub fn engage_function(&self, x_dot: f64, xi_dot: f64) -> f64 {
        self.engaged_speed(x_dot) - xi_dot
    }

    /// Generator braking torque Pfrac(ξ̇) T_gen(ξ̇), N·m: the controller's torque demand
    /// J ξ̇ / τ, limited to Pfrac,j of the curve's torque (so to its rated power) and to the
    /// generator's maximum torque T_max; without a controller time constant,
    /// min(Pfrac,j T_gen(ξ̇), T_max) ([2.50–2.51], section 2.4).
    pub fn generator_torque(&self, xi_dot: f64) -> f64 {
        let mut cap = self.pfrac * self.generator.torque(xi_dot);
        // unset, T_max is the curve's own peak, which Pfrac T_gen never exceeds
        if let Some(t_max) = self.generator.max_torque_nm {
            cap = cap.min(t_max);
        }
        match self.free_decay_s {
            Some(tau) if xi_dot > 0.0 => cap.min(self.drivetrain.j_fw * xi_dot / tau),
            _ => cap,
        }
    }

    /// The controller's share of the generator's curve at `xi_dot`, Pfrac(ξ̇) ∈ [0, Pfrac,j]
    /// (the P_frac of [2.50–2.51]); Pfrac,j where the curve gives no torque.
    pub fn pfrac_at(&self, xi_dot: f64) -> f64 {
        let full = self.generator.torque(xi_dot);
        if full > 0.0 {
            self.generator_torque(xi_dot) / full
        } else {
            self.pfrac
        }
    }

    /// Free flywheel acceleration ξ̈_free = −Pfrac T_gen(ξ̇)/J [2.51, 3.10], rad/s².
    pub fn free_acceleration(&self, xi_dot: f64) -> f64 {
        -self.generator_torque(xi_dot) / self.drivetrain.j_fw
    }

    /// The generator's share of the transmission force on the oscillator when engaged,
    /// −s Pfrac T_gen u/r_pin, N (the second term of [2.50]; the first, inertial, term is
    /// carried as the reflected mass J (u/r)² on the oscillator).
    pub fn generator_force(&self, xi_dot: f64) -> f64 {
        -self.direction.sign() * self.generator_torque(xi_dot) * self.drivetrain.ratio()
    }

    /// The full transmission force on the oscillator when engaged [2.50]:
    /// F_trans = −s (J ξ̈ u/r + Pfrac T_gen u/r) with ξ̈ = s ẍ u/r, N.
    pub fn transmission_force(&self, xi_dot: f64, x_ddot: f64) -> f64 {
        let r = self.drivetrain.ratio();
        let xi_ddot = self.direction.sign() * x_ddot * r;
        -self.direction.sign()
            * (self.drivetrain.j_fw * xi_ddot * r + self.generator_torque(xi_dot) * r)
    }

    /// Torque through the one-way clutch when engaged, N·m: J ξ̈ + Pfrac T_gen with
    /// ξ̈ = s ẍ u/r. Positive: the pinion drives the flywheel; the clutch releases when it
    /// crosses zero downwards (the disengage switching function).
    pub fn clutch_torque(&self, xi_dot: f64, x_ddot: f64) -> f64 {
        let xi_ddot = self.direction.sign() * x_ddot * self.drivetrain.ratio();
        self.drivetrain.j_fw * xi_ddot + self.generator_torque(xi_dot)
    }

    /// Shaft power drawn by the generator, Pfrac(ξ̇) P_gen(ξ̇) = T ξ̇, W.
    pub fn shaft_power(&self, xi_dot: f64) -> f64 {
        if xi_dot <= 0.0 {
            0.0
        } else if self.free_decay_s.is_none() {
            let p = self.pfrac * self.generator.power(xi_dot);
            self.generator
                .max_torque_nm
                .map_or(p, |t_max| p.min(t_max * xi_dot))
        } else {
            self.generator_torque(xi_dot) * xi_dot
        }
    }

    /// Electrical power, η_el Pfrac P_gen(ξ̇), W.
    pub fn electrical_power(&self, xi_dot: f64) -> f64 {
        self.generator.efficiency * self.shaft_power(xi_dot)
    }

    /// Kinetic energy of the flywheel, ½ J ξ̇², J.
    pub fn kinetic_energy(&self, xi_dot: f64) -> f64 {
        0.5 * self.drivetrain.j_fw * xi_dot * xi_dot
    }
}

/// Viscous friction on the oscillator, F_µ = −µ ẋ_osc [2.54], N.
pub fn friction_force(mu: f64, x_dot: f64) -> f64 {
    -mu * x_dot
}

/// The linear-damping baseline's force on the oscillator, F_damp = −µ_damp ẋ_osc [3.12], N
/// (the thesis writes it without the sign; it must resist the motion). Its power is
/// µ_damp ẋ² [3.13].
pub fn damping_force(mu_damp: f64, x_dot: f64) -> f64 {
    -mu_damp * x_dot
}
