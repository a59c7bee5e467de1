//! The drivetrain's speed limit in the thesis PTO's hybrid system
//! ([`crate::pto::thesis::drivetrain_limit`] has the mechanics): the switches that hold an
//! engaged flywheel at its maximum speed and let it go, and the brake's impulsive hold after
//! an impulse has driven a flywheel past it.
//!
//! Switches 4 and 5, converter j: engaged and below the limit → ω_max − ξ̇ⱼ + ε (ε =
//! [`LIMIT_EPS_RAD_S`], so that a flywheel let go exactly at ω_max is armed positive); held
//! → the brake torque (the hold ends when it would have to drive the flywheel); otherwise
//! none. Mode `limited[j]` is set only with `engaged[j]`.

use super::ThesisSystem;
use crate::pto::thesis::drivetrain_limit::{held_velocity, hold_impulse};
use crate::pto::thesis::oscillator::Mode;
use crate::pto::thesis::wire::quad;

/// The speed switch's arming margin, rad/s (see the module docs).
pub const LIMIT_EPS_RAD_S: f64 = 1e-9;

/// A flywheel within this of its limit at an event counts as at it, rad/s (the located
/// event's speed error and the drift of a held span's rate are far below).
pub const HOLD_TOL_RAD_S: f64 = 1e-6;

/// An impulsive overshoot of the oscillator's held velocity below this (m/s) is brought back
/// with the buoy along the wire even where the wire would have to push (it is the located
/// event's error, not an impulse).
const HOLD_DRIFT_M_PER_S: f64 = 1e-6;

impl ThesisSystem<'_> {
    /// Switch 4 + j in `mode` from the flywheel speeds and brake torques it reads.
    pub(super) fn limit_switch(
        &self,
        j: usize,
        mode: Mode,
        xi_dot: [f64; 2],
        brake_torque: [f64; 2],
    ) -> f64 {
        if !self.dev.pto.flywheels || mode.latched || !mode.engaged[j] {
            1.0
        } else if mode.limited[j] {
            brake_torque[j]
        } else {
            self.dev.pto.converters[j].generator.max_speed() - xi_dot[j] + LIMIT_EPS_RAD_S
        }
    }

    /// Switch 4 + j fired: a held flywheel's brake torque fell through zero (let it go), or an
    /// engaged one reached ω_max (the settling that ends every event holds it).
    pub(super) fn on_limit_event(&mut self, j: usize, t: f64) {
        if self.mode.limited[j] {
            self.mode.limited[j] = false;
            self.event_log.push((t, "speed limit released"));
        }
    }

    /// One settling pass of the speed limit (see `settle`): a held converter that is no longer
    /// engaged is not held; an engaged flywheel at or past ω_max is held there if the brake has
    /// to hold it (and brought back to it when an impulse drove it past); a held one whose
    /// brake would have to drive it is let go. True when the mode changed.
    pub(super) fn settle_limit(&mut self, t: f64, y: &mut [f64]) -> bool {
        if !self.dev.pto.flywheels || self.mode.latched {
            self.mode.limited = [false, false];
            return false;
        }
        for j in 0..2 {
            if !self.mode.engaged[j] {
                self.mode.limited[j] = false;
            }
        }
        for j in 0..2 {
            if !self.mode.engaged[j] {
                continue;
            }
            let max = self.dev.pto.converters[j].generator.max_speed();
            let xi = y[self.fw[j]];
            if self.mode.limited[j] {
                let brake = self.eval(t, y, self.mode, None).acc.brake_torque[j];
                if brake < 0.0 {
                    self.mode.limited[j] = false;
                    self.event_log.push((t, "speed limit released"));
                    return true;
                }
            } else if xi >= max - HOLD_TOL_RAD_S {
                let mut trial = self.mode;
                trial.limited[j] = true;
                let pushed = self.eval(t, y, trial, None).acc.brake_torque[j] > 0.0;
                if xi > max || pushed {
                    self.hold(j, t, y);
                    let brake = self.eval(t, y, self.mode, None).acc.brake_torque[j];
                    if brake > 0.0 {
                        self.event_log.push((t, "speed limit"));
                    } else {
                        self.mode.limited[j] = false;
                    }
                    return true;
                }
            }
        }
        false
    }

    /// Holds engaged converter `j`'s flywheel at ω_max and the oscillator at its held velocity:
    /// with the wire taut the buoy comes along through the wire ([`hold_impulse`]); where the
    /// wire would have to push for that, it goes slack and the oscillator is held alone. The
    /// kinetic energy this takes is the brake's (curtailed, booked by the event).
    fn hold(&mut self, j: usize, t: f64, y: &mut [f64]) {
        let ke0 = self.kinetic(y);
        let c = self.dev.pto.converters[j];
        let target = held_velocity(&c);
        if self.mode.taut {
            let n = self.n;
            let wk = self.dev.pto.wire.kinematics(&y[..n], &y[n..2 * n]);
            let dv = target - wk.rate;
            let beta = quad(self.buoy.inertia_inverse(), n, &wk.w, &wk.w);
            let m_eff = self.dev.pto.effective_mass(self.mode.engaged);
            let (wire, _) = hold_impulse(dv, beta, m_eff);
            if wire >= 0.0 || dv.abs() < HOLD_DRIFT_M_PER_S {
                self.kick_buoy(y, &wk.w, wire);
            } else {
                self.slacken(y);
                self.event_log.push((t, "wire slack"));
            }
        }
        y[self.xd] = target;
        y[self.fw[j]] = c.generator.max_speed();
        self.mode.limited[j] = true;
        self.sync_taut(y);
        self.event_brake_loss += ke0 - self.kinetic(y);
    }
}
