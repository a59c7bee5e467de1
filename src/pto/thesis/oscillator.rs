//! The oscillator and the coupled buoy–wire–oscillator–flywheel mechanics: given the buoy's own
//! forces and the PTO's state and mode, the accelerations of everything and the wire tension
//! [2.49, 2.57–2.58, 3.7–3.8, 3.11]. Pure and allocation-free; the hybrid system in
//! `simulation::thesis_pto` calls it from its right-hand side.
//!
//! ```
//! use wecstudy::pto::thesis::{ThesisPto, ThesisPtoConfig, BuoyStatics};
//! use wecstudy::pto::thesis::oscillator::{Mode, PtoState};
//! let statics = BuoyStatics { rho: 1025.0, g: 9.81, displaced_volume: 234.57, mass: 25_000.0, reference_depth: 2.5 };
//! let pto = ThesisPto::new(&ThesisPtoConfig::default(), &statics, None, None, 0, None).unwrap();
//! // Heave only, buoy at rest with its excess buoyancy as its only force: nothing moves and
//! // the wire carries the pretension.
//! let minv = [1.0 / 94_000.0];
//! let fb = [pto.pretension];
//! let wk = pto.wire.kinematics(&[0.0], &[0.0]);
//! let s = PtoState::REST;
//! let a = pto.accelerations(Mode::TAUT_FREE, &minv, 1, &fb, &wk, &s, pto.gas.force(s.x), 0.0);
//! assert!(a.qdd[0].abs() < 1e-9 && a.x_ddot.abs() < 1e-9);
//! assert!((a.tension - pto.pretension).abs() < 1e-6 * pto.pretension);
//! ```
//!
//! Latching acts on the oscillator as an *exact constraint*: while latched ẋ_osc = 0 (the
//! latch valves of the real PTO hold it without a force that does work), so with a taut wire
//! the span is held and the buoy is free only across the wire; the holding force is whatever
//! the constraint needs. The thesis's PD regulator plus reaction force (its figure 3.6 and
//! [3.11]) approximates this constraint and creeps by F/P; the exact constraint cannot creep
//! (the oscillator's velocity is identically zero while latched and its position is not
//! integrated away from the latch position).

use super::ThesisPto;
use super::wire::{WireKinematics, latched_tension, quad, taut_tension};

/// The discrete state of the PTO.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mode {
    /// Wire taut (W_T = 1 of [3.6]).
    pub taut: bool,
    /// Oscillator latched (held by the latch valves).
    pub latched: bool,
    /// Converter 1 (up) and 2 (down) engaged through their one-way clutches.
    pub engaged: [bool; 2],
    /// An engaged converter's flywheel held at its maximum speed by the brake
    /// ([`super::drivetrain_limit`]; never set without `engaged`).
    pub limited: [bool; 2],
}

impl Mode {
    /// Taut wire, unlatched, both converters free (the state at rest).
    pub const TAUT_FREE: Mode = Mode {
        taut: true,
        latched: false,
        engaged: [false, false],
        limited: [false, false],
    };

    /// Whether a flywheel is held at its speed limit.
    pub fn any_limited(&self) -> bool {
        self.limited[0] || self.limited[1]
    }
}

/// The PTO's continuous state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PtoState {
    /// Oscillator position x_osc, m (0 at equilibrium, positive up).
    pub x: f64,
    /// Oscillator velocity ẋ_osc, m/s.
    pub x_dot: f64,
    /// Flywheel speeds ξ̇₁ (up converter) and ξ̇₂ (down converter), rad/s.
    pub xi_dot: [f64; 2],
}

impl PtoState {
    /// Everything at rest at equilibrium.
    pub const REST: PtoState = PtoState {
        x: 0.0,
        x_dot: 0.0,
        xi_dot: [0.0, 0.0],
    };
}

/// Everything the mechanics gives for one state and mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Accelerations {
    /// Buoy accelerations q̈ over the model DOFs (entries past the DOF count are 0).
    pub qdd: [f64; 3],
    /// Oscillator acceleration ẍ_osc, m/s².
    pub x_ddot: f64,
    /// Flywheel accelerations ξ̈₁, ξ̈₂, rad/s².
    pub xi_ddot: [f64; 2],
    /// Wire tension, N (0 when slack; the latch's share is in [`Accelerations::latch_force`]).
    pub tension: f64,
    /// Gas spring force on the oscillator, N [2.52].
    pub gas_force: f64,
    /// Friction force on the oscillator, N [2.54].
    pub friction_force: f64,
    /// Linear-damping force on the oscillator, N [3.12].
    pub damping_force: f64,
    /// Transmission force of the engaged converters on the oscillator, N [2.50].
    pub transmission_force: f64,
    /// Torque through each one-way clutch, N·m (0 when free).
    pub clutch_torque: [f64; 2],
    /// The force holding the latched oscillator, N (0 when unlatched).
    pub latch_force: f64,
    /// The brake torque holding each flywheel at its maximum speed, N·m (0 unless held;
    /// included in the clutch torque).
    pub brake_torque: [f64; 2],
    /// The oscillator's inertia including engaged flywheels, kg.
    pub m_eff: f64,
}

impl ThesisPto {
    /// The oscillator's inertia with the engaged flywheels, m_osc + Σ J (u/r)², kg.
    pub fn effective_mass(&self, engaged: [bool; 2]) -> f64 {
        let mut m = self.m_osc;
        for (j, c) in self.converters.iter().enumerate() {
            if engaged[j] && self.flywheels {
                m += c.drivetrain.reflected_mass();
            }
        }
        m
    }

    /// Forces on the oscillator other than the wire, the latch and the flywheels' inertia:
    /// F_gas − m_osc g + F_µ + F_damp + Σ_engaged (generator share of F_trans), N [2.49].
    /// Returns (total, gas, friction, damping, generator).
    pub fn oscillator_forces(
        &self,
        engaged: [bool; 2],
        s: &PtoState,
        mu_damp: f64,
    ) -> (f64, f64, f64, f64, f64) {
        self.oscillator_forces_with_gas(engaged, s, self.gas.force(s.x), mu_damp)
    }

    /// [`ThesisPto::oscillator_forces`] with the gas force F_gas(s.x) given.
    fn oscillator_forces_with_gas(
        &self,
        engaged: [bool; 2],
        s: &PtoState,
        gas: f64,
        mu_damp: f64,
    ) -> (f64, f64, f64, f64, f64) {
        let fr = super::converter::friction_force(self.friction, s.x_dot);
        let damp = super::converter::damping_force(mu_damp, s.x_dot);
        let mut gen_f = 0.0;
        if self.flywheels {
            for (j, c) in self.converters.iter().enumerate() {
                if engaged[j] {
                    gen_f += c.generator_force(s.xi_dot[j]);
                }
            }
        }
        (
            gas - self.m_osc * self.g + fr + damp + gen_f,
            gas,
            fr,
            damp,
            gen_f,
        )
    }

    /// The coupled accelerations [3.7–3.10] in `mode`.
    ///
    /// `minv` is M⁻¹ (n×n, row-major) for M = m_b I + A∞ over the model DOFs; `fb` the buoy's
    /// forces other than the wire (excitation, hydrostatics with the excess buoyancy, radiation,
    /// drag); `wk` the wire's kinematics at the buoy's state; `gas_force` F_gas(s.x) [2.52]
    /// (`self.gas.force(s.x)`: the caller evaluates it, so that one that meets the same x again
    /// and again, a latched oscillator's, evaluates it once); `mu_damp` the linear-damping
    /// coefficient (0 unless the damping baseline runs). While latched the converters run free
    /// whatever `mode.engaged` says.
    #[allow(clippy::too_many_arguments)]
    pub fn accelerations(
        &self,
        mode: Mode,
        minv: &[f64],
        n: usize,
        fb: &[f64],
        wk: &WireKinematics,
        s: &PtoState,
        gas_force: f64,
        mu_damp: f64,
    ) -> Accelerations {
        let engaged = if mode.latched || !self.flywheels {
            [false, false]
        } else {
            mode.engaged
        };
        let (f_o, gas, fr, damp, _gen) =
            self.oscillator_forces_with_gas(engaged, s, gas_force, mu_damp);
        let m_eff = self.effective_mass(engaged);
        let a_b = quad(minv, n, &wk.w, fb);
        let beta = quad(minv, n, &wk.w, &wk.w);
        // A flywheel held at its speed limit holds the oscillator's velocity as a latch
        // holds it at zero: the span's acceleration is zero while taut.
        let held =
            !mode.latched && (engaged[0] && mode.limited[0] || engaged[1] && mode.limited[1]);
        let tension = match (mode.taut, mode.latched || held) {
            (false, _) => 0.0,
            (true, false) => taut_tension(a_b, beta, wk.kappa, m_eff, f_o),
            (true, true) => latched_tension(a_b, beta, wk.kappa),
        };
        let mut qdd = [0.0; 3];
        for (i, out) in qdd.iter_mut().enumerate().take(n) {
            let mut acc = 0.0;
            for j in 0..n {
                acc += minv[i * n + j] * (fb[j] - tension * wk.w[j]);
            }
            *out = acc;
        }
        let (x_ddot, latch_force) = if mode.latched {
            (0.0, -(f_o + tension))
        } else if held {
            (0.0, 0.0)
        } else if mode.taut {
            let mut a = wk.kappa;
            for (i, q) in qdd.iter().enumerate().take(n) {
                a += wk.w[i] * q;
            }
            (a, 0.0)
        } else {
            (f_o / m_eff, 0.0)
        };
        let mut xi_ddot = [0.0; 2];
        let mut clutch = [0.0; 2];
        let mut brake = [0.0; 2];
        let mut trans = 0.0;
        for (j, c) in self.converters.iter().enumerate() {
            if !self.flywheels {
                continue;
            }
            if engaged[j] {
                xi_ddot[j] = c.direction.sign() * x_ddot * c.drivetrain.ratio();
                clutch[j] = c.clutch_torque(s.xi_dot[j], x_ddot);
                trans += c.transmission_force(s.xi_dot[j], x_ddot);
                if mode.limited[j] {
                    brake[j] = super::drivetrain_limit::brake_torque(c, f_o, tension);
                    clutch[j] += brake[j];
                    trans -= c.direction.sign() * brake[j] * c.drivetrain.ratio();
                }
            } else {
                xi_ddot[j] = c.free_acceleration(s.xi_dot[j]);
            }
        }
        Accelerations {
            qdd,
            x_ddot,
            xi_ddot,
            tension,
            gas_force: gas,
            friction_force: fr,
            damping_force: damp,
            transmission_force: trans,
            clutch_torque: clutch,
            latch_force,
            brake_torque: brake,
            m_eff,
        }
    }
}
