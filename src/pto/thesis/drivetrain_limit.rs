//! The drivetrain's speed limit: no flywheel turns faster than the generator's maximum speed
//! ω_max. Above rated power the generator draws only P_r, so without a limit an engaged
//! flywheel that the oscillator keeps driving gains speed without bound (1 762 rad/s after
//! 400 s at H 8 m, T 9 s). A brake on the flywheel shaft (or a dump load on the converter)
//! holds it at ω_max instead: the flywheel's speed is then constant, and through the engaged
//! clutch so is the oscillator's, s ẋ_osc = ω_max r_pin/u (with a taut wire the span's rate
//! too), an exact velocity constraint like latching's. The brake's torque is whatever holds
//! it; the energy it takes, T_brake ω_max, is *curtailed*: delivered into the PTO by the waves
//! and dumped, not converted. The hold ends when the brake torque the constraint needs falls
//! to zero (the oscillator would slow down on its own); the flywheel then runs engaged again.
//!
//! ```
//! use wecstudy::pto::thesis::converter::{Converter, Direction, Drivetrain};
//! use wecstudy::pto::thesis::drivetrain_limit::{brake_torque, held_velocity};
//! use wecstudy::pto::thesis::generator::PowerCurve;
//! let dt = Drivetrain { j_fw: 80.0, gear_ratio: 10.0, r_pin: 0.25 };
//! let up = Converter { direction: Direction::Up, drivetrain: dt, generator: PowerCurve::default(), pfrac: 1.0, free_decay_s: Some(4.0) };
//! // The default limit is twice the rated speed, 160 rad/s: 4 m/s of the oscillator.
//! assert!((held_velocity(&up) - 4.0).abs() < 1e-12);
//! // Held there with a net 40 kN pulling it up, the brake takes 40 kN × r/u = 1 kN·m.
//! assert!((brake_torque(&up, 30e3, 10e3) - 1e3).abs() < 1e-9);
//! ```
//!
//! The generator's maximum torque T_max caps its braking torque in
//! [`Converter::generator_torque`]; this module is the speed limit.

use super::converter::Converter;

/// The oscillator's velocity while converter `c`'s flywheel is held at its maximum speed:
/// s ω_max r_pin/u, m/s (signed: positive for the up converter).
pub fn held_velocity(c: &Converter) -> f64 {
    c.direction.sign() * c.generator.max_speed() / c.drivetrain.ratio()
}

/// The brake torque that holds converter `c`'s engaged flywheel at ω_max, N·m: with ẍ_osc = 0,
/// 0 = F_o + T − s T_brake u/r_pin, so T_brake = s (F_o + T) r_pin/u. `f_o` is the force on the
/// oscillator other than the wire and the brake (gas, weight, friction, damping and the
/// engaged generator's share of [2.50]), `tension` the wire's. Positive while the oscillator
/// pushes the flywheel past its limit; the hold ends when it falls through zero.
pub fn brake_torque(c: &Converter, f_o: f64, tension: f64) -> f64 {
    c.direction.sign() * (f_o + tension) / c.drivetrain.ratio()
}

/// The brake's impulsive hold when an impulse (a retightening, a clutch catch) has driven an
/// engaged flywheel past ω_max with the wire taut: the oscillator, its flywheel and the buoy
/// along the wire are brought to the oscillator velocity change `dv` (< 0 in the converter's
/// direction) together. `beta` = wᵀM⁻¹w, `m_eff` the oscillator's mass with the engaged
/// flywheel's reflected inertia. Returns the wire's impulse on the oscillator (the buoy's
/// velocity changes by −M⁻¹w·I) and the brake's, both N·s: the buoy's span rate changes by
/// −β I, the oscillator's velocity by (I − P)/m_eff, and both by `dv`.
pub fn hold_impulse(dv: f64, beta: f64, m_eff: f64) -> (f64, f64) {
    let wire = -dv / beta;
    (wire, wire - m_eff * dv)
}

/// Whether a flywheel at `xi_dot` has reached the limit `max_speed` (within `tol`, rad/s).
pub fn at_limit(xi_dot: f64, max_speed: f64, tol: f64) -> bool {
    xi_dot >= max_speed - tol
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pto::thesis::converter::{Direction, Drivetrain};
    use crate::pto::thesis::generator::PowerCurve;

    fn conv(direction: Direction) -> Converter {
        Converter {
            direction,
            drivetrain: Drivetrain {
                j_fw: 80.0,
                gear_ratio: 10.0,
                r_pin: 0.25,
            },
            generator: PowerCurve::default(),
            pfrac: 1.0,
            free_decay_s: Some(4.0),
        }
    }

    #[test]
    fn the_down_converter_holds_the_oscillator_falling() {
        let down = conv(Direction::Down);
        assert!((held_velocity(&down) + 4.0).abs() < 1e-12);
        // net force down (F_o + T < 0) pushes the down flywheel on: the brake resists it
        assert!(brake_torque(&down, -50e3, 10e3) > 0.0);
        assert!(brake_torque(&down, 0.0, 10e3) < 0.0);
    }

    #[test]
    fn the_hold_impulse_brings_buoy_and_oscillator_to_the_same_velocity_change() {
        let (beta, m_eff, dv) = (1.0 / 94_000.0, 130_000.0, -0.3);
        let (wire, brake) = hold_impulse(dv, beta, m_eff);
        assert!((-beta * wire - dv).abs() < 1e-15);
        assert!(((wire - brake) / m_eff - dv).abs() < 1e-15);
        // the wire pulls (the brake slows the oscillator, the wire the buoy with it)
        assert!(wire > 0.0 && brake > wire);
    }
}
