//! The hybrid system of the buoy with the ideal PTO ([`crate::pto::ideal`]) and a
//! controller ([`crate::control::Controller`]).
//!
//! # State layout
//! `y = [buoy (2n + n_r, see` [`super::buoy`]`) | W_exc, W_rad, W_drag, W_pto]`: the four
//! energy accumulators are quadratures (not error-controlled) of the powers
//! τexc·q̇, −µrad·q̇, −τdrag·q̇ and B_pto q̇₃². Starting from zero they give the energy
//! balance W_exc = Δ(½q̇ᵀ(M+A∞)q̇ + ½qᵀCq + ½K_pto q₃²) + W_rad + W_drag + W_pto
//! (+ the kinetic energy removed when a latch zeroes the residual velocity of its
//! located event, a few 1e-20 J, kept in [`IdealSystem::impulse_energy`]).
//!
//! # Modes and events
//! - Free: the PTO force −B q̇₃ − K q₃ acts on heave. With a latching controller the one
//!   switching function is q̇₃, watched in the direction the next velocity zero will
//!   cross (known from the acceleration at the last release); at its event the
//!   controller decides to latch (and the velocity is set exactly to 0) or not.
//! - Latched: heave held by the exact constraint (q̇₃ = q̈₃ = 0); the switching function
//!   is the controller's release function (elevation threshold or elapsed time), rising.
//! - Declutched (a declutching controller's [`Mode::Latched`]): the buoy free, the PTO's
//!   damping force off (its spring, if any, stays) for the controller's duration; the
//!   damper then acts again until the next velocity zero, whose direction is the opposite
//!   of the velocity's sign at the re-engagement.
//!
//! ```
//! use std::sync::Arc;
//! use nalgebra::DMatrix;
//! use wecstudy::body::Body;
//! use wecstudy::hydro::Dof;
//! use wecstudy::simulation::{Calm, buoy::{Buoy, RadiationForce}};
//! /// No radiation memory (A∞ only), for the example.
//! struct NoMemory;
//! impl RadiationForce for NoMemory {
//!     fn n_states(&self) -> usize { 0 }
//!     fn derivatives(&self, _z: &[f64], _v: &[f64], _dz: &mut [f64]) {}
//!     fn force(&self, _z: &[f64], _v: &[f64], f: &mut [f64]) { f.fill(0.0) }
//! }
//! # fn main() -> wecstudy::Result<()> {
//! let one = |x| DMatrix::from_element(1, 1, x);
//! let body = Body::from_parts(vec![Dof::Heave], one(25e3), one(60e3), one(5e5), vec![0.0], 4.0, 5.0)?;
//! let buoy = Buoy::new(body, Arc::new(NoMemory), Arc::new(Calm))?;
//! use wecstudy::control::{ControlContext, Controller, Strategy};
//! use wecstudy::integrator::{Dopri5, HybridSystem, Options};
//! use wecstudy::pto::ideal::IdealPto;
//! use wecstudy::simulation::ideal::{IdealSystem, W_PTO};
//! let ctx = ControlContext { wave_height_m: 2.0, wave_period_s: 8.0, natural_period_s: 2.6, pto_damping_n_s_per_m: 1e5 };
//! let ctl = Controller::new(&Strategy::None, &ctx)?;
//! let mut sys = IdealSystem::new(buoy, IdealPto::new(1e5, 0.0), ctl);
//! let mut y = sys.initial_state(&[0.5], &[0.0]);           // released from 0.5 m in still water
//! let e0 = sys.stored_energy(&y);
//! Dopri5::new(sys.dim(), Options::with_tolerances(1e-8, 1e-9)).integrate(&mut sys, 0.0, &mut y, 20.0, |_| {});
//! // The damper absorbed what the buoy lost: ½ C q₀² = W_pto + what is still stored.
//! let absorbed = y[sys.energy_offset() + W_PTO];
//! assert!((absorbed + sys.stored_energy(&y) - e0).abs() < 1e-6 * e0);
//! # Ok(()) }
//! ```

use crate::control::predictive::Planner;
use crate::control::{Controller, Crossing, Latch, LatchSide};
use crate::integrator::{Direction, EventAction, HybridSystem};
use crate::pto::ideal::IdealPto;
use crate::simulation::buoy::Buoy;

/// The buoy's heave mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    /// Free, watching the heave velocity in this direction for the next zero.
    Free(Crossing),
    /// Held by a latch (or, for a declutching controller, free with the damper off).
    Latched(Latch),
}

/// One latch: from its velocity zero to its release event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatchInterval {
    /// Where the buoy was held.
    pub side: LatchSide,
    /// Latch time (the located velocity zero), s.
    pub start: f64,
    /// Release time (the located release event), s; `None` while still held at the end.
    pub end: Option<f64>,
    /// Heave at the latch, m.
    pub q3: f64,
    /// Heave velocity at the located event before it was set to 0, m/s (the event's
    /// location error: of the order of the event time tolerance times q̈₃).
    pub v3_at_latch: f64,
    /// The PTO's work from the run's start to the latch, J (what the bound's crossover
    /// compares runs by, piece by piece between latches).
    pub w_pto: f64,
}

/// Offsets of the energy accumulators after the buoy's states.
pub const W_EXC: usize = 0;
/// Offset of the radiation work ∫ −µrad·q̇.
pub const W_RAD: usize = 1;
/// Offset of the drag work ∫ −τdrag·q̇.
pub const W_DRAG: usize = 2;
/// Offset of the PTO damper's work ∫ B q̇₃².
pub const W_PTO: usize = 3;

/// The buoy, the ideal PTO and a controller as one [`HybridSystem`].
#[derive(Debug)]
pub struct IdealSystem {
    buoy: Buoy,
    pto: IdealPto,
    controller: Controller,
    mode: Mode,
    latches: Vec<LatchInterval>,
    /// Velocity zeros at which the controller declined to latch.
    pub declined: usize,
    /// Kinetic energy removed by zeroing the (tolerance-sized) heave velocity at latches, J.
    pub impulse_energy: f64,
    scratch: Vec<f64>,
    /// Next velocity sample time of a convolution memory (∞ without one).
    next_sample: f64,
    /// The release planner of a planned controller (predictive latching, the bound).
    planner: Option<Box<Planner>>,
}

impl IdealSystem {
    /// The system of `buoy` with `pto` (its damping replaced by the controller's) under `controller`.
    pub fn new(buoy: Buoy, pto: IdealPto, controller: Controller) -> IdealSystem {
        let dim = buoy.dim() + 4;
        let pto = IdealPto::new(controller.damping(), pto.stiffness);
        IdealSystem {
            buoy,
            pto,
            controller,
            mode: Mode::Free(Crossing::Either),
            latches: Vec::with_capacity(1024),
            declined: 0,
            impulse_energy: 0.0,
            scratch: vec![0.0; dim],
            next_sample: f64::INFINITY,
            planner: None,
        }
    }

    /// The same system with a release planner for a planned controller.
    pub fn with_planner(mut self, planner: Option<Planner>) -> IdealSystem {
        self.planner = planner.map(Box::new);
        self
    }

    /// The planner, if any (its decision count).
    pub fn planner(&self) -> Option<&Planner> {
        self.planner.as_deref()
    }

    /// The buoy.
    pub fn buoy(&self) -> &Buoy {
        &self.buoy
    }

    /// Mutable access to the buoy (for evaluating forces after a run).
    pub fn buoy_mut(&mut self) -> &mut Buoy {
        &mut self.buoy
    }

    /// The PTO in use (damping as set by the controller).
    pub fn pto(&self) -> &IdealPto {
        &self.pto
    }

    /// The controller.
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// The current mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Every latch so far, in time order.
    pub fn latches(&self) -> &[LatchInterval] {
        &self.latches
    }

    /// Index of the first energy accumulator in the state.
    pub fn energy_offset(&self) -> usize {
        self.buoy.dim()
    }

    /// A state with displacements `q` and velocities `v` (per DOF), radiation states and
    /// accumulators at zero.
    /// With a convolution memory, this also stores the first velocity sample (t = 0).
    pub fn initial_state(&mut self, q: &[f64], v: &[f64]) -> Vec<f64> {
        let n = self.buoy.n_dofs();
        let mut y = vec![0.0; self.dim()];
        y[..n].copy_from_slice(&q[..n]);
        y[n..2 * n].copy_from_slice(&v[..n]);
        if let Some(dt) = self.buoy.convolution_dt() {
            self.buoy.sample_velocity(0.0, &v[..n]);
            self.next_sample = dt;
        }
        y
    }

    /// Index of the convolution's sampling switch, if any (after the latch switch).
    /// Index of the first wetting switch ([`Buoy::wetting_switches`]): after the latch and
    /// sample switches.
    fn first_wetting_switch(&self) -> usize {
        usize::from(self.controller.latches()) + usize::from(self.buoy.convolution_dt().is_some())
    }

    fn sample_switch(&self) -> Option<usize> {
        self.buoy
            .convolution_dt()
            .map(|_| usize::from(self.controller.latches()))
    }

    /// Mechanical energy stored in the buoy and the PTO spring at state `y`, J.
    pub fn stored_energy(&self, y: &[f64]) -> f64 {
        self.buoy.mechanical_energy(y) + self.pto.stored_energy(y[self.buoy.heave()])
    }

    /// The PTO force on heave at state `y`, N (the spring alone while declutched).
    pub fn pto_force(&self, y: &[f64]) -> f64 {
        let h = self.buoy.heave();
        let v3 = if self.declutched() {
            0.0
        } else {
            y[self.buoy.n_dofs() + h]
        };
        self.pto.force(y[h], v3)
    }

    /// Whether the damper is off (a declutching controller in its switched state).
    fn declutched(&self) -> bool {
        matches!(self.mode, Mode::Latched(_)) && self.controller.declutches()
    }

    /// The heave acceleration the free equations give at (t, y).
    fn free_heave_acceleration(&mut self, t: f64, y: &[f64]) -> f64 {
        let n = self.buoy.n_dofs();
        let h = self.buoy.heave();
        let d = self.buoy.dim();
        let f = self.pto.force(y[h], y[n + h]);
        let mut dy = std::mem::take(&mut self.scratch);
        self.buoy.rhs_heave(t, &y[..d], &mut dy[..d], f, false);
        let a = dy[n + h];
        self.scratch = dy;
        a
    }
}

fn to_direction(c: Crossing) -> Direction {
    match c {
        Crossing::Rising => Direction::Rising,
        Crossing::Falling => Direction::Falling,
        Crossing::Either => Direction::Either,
    }
}

impl HybridSystem for IdealSystem {
    fn dim(&self) -> usize {
        self.buoy.dim() + 4
    }

    fn error_controlled(&self) -> usize {
        self.buoy.dim()
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let n = self.buoy.n_dofs();
        let h = self.buoy.heave();
        let d = self.buoy.dim();
        let declutched = self.declutched();
        let held = matches!(self.mode, Mode::Latched(_)) && !declutched;
        let f = self.pto_force(y);
        let r = self.buoy.rhs_heave(t, &y[..d], &mut dy[..d], f, held);
        let v3 = if held || declutched { 0.0 } else { y[n + h] };
        dy[d + W_EXC] = r.p_exc;
        dy[d + W_RAD] = r.p_rad;
        dy[d + W_DRAG] = r.p_drag;
        dy[d + W_PTO] = self.pto.power(v3);
    }

    fn n_switches(&self) -> usize {
        self.first_wetting_switch() + self.buoy.n_wetting_switches()
    }

    fn switches(&mut self, t: f64, y: &[f64], g: &mut [f64]) {
        let n = self.buoy.n_dofs();
        let h = self.buoy.heave();
        let w = self.first_wetting_switch();
        self.buoy.wetting_switches(t, y, &mut g[w..]);
        if let Some(k) = self.sample_switch() {
            g[k] = t - self.next_sample;
        }
        if !self.controller.latches() {
            return;
        }
        match self.mode {
            Mode::Free(_) => g[0] = y[n + h],
            Mode::Latched(l) => {
                let eta = self.buoy.elevation(t);
                g[0] = self.controller.release_switch(&l, t, eta);
            }
        }
    }

    fn switch_rates(&mut self, t: f64, y: &[f64], dy: &[f64], dg: &mut [f64]) -> bool {
        let n = self.buoy.n_dofs();
        let h = self.buoy.heave();
        let w = self.first_wetting_switch();
        self.buoy.wetting_switch_rates(t, y, dy, &mut dg[w..]);
        if let Some(k) = self.sample_switch() {
            dg[k] = 1.0;
        }
        if self.controller.latches() {
            dg[0] = match self.mode {
                Mode::Free(_) => dy[n + h],
                Mode::Latched(l) => {
                    let rate = self.buoy.elevation_rate(t);
                    self.controller.release_switch_rate(&l, rate)
                }
            };
        }
        true
    }

    fn direction(&self, k: usize) -> Direction {
        if k >= self.first_wetting_switch() {
            return Direction::Either;
        }
        if Some(k) == self.sample_switch() {
            return Direction::Rising;
        }
        match self.mode {
            Mode::Free(c) => to_direction(c),
            Mode::Latched(l) => to_direction(self.controller.release_crossing(&l)),
        }
    }

    fn on_event(&mut self, k: usize, t: f64, y: &mut [f64]) -> EventAction {
        let n = self.buoy.n_dofs();
        let h = self.buoy.heave();
        if k >= self.first_wetting_switch() {
            // The waterline reached a wetting level: nothing changes but the step's restart
            // there, so that no step straddles the surface force's jump.
            return EventAction::Continue;
        }
        if Some(k) == self.sample_switch() {
            // A velocity sample of the convolution memory, at its grid time.
            let dt = self.buoy.convolution_dt().unwrap_or(f64::INFINITY);
            let tk = self.next_sample;
            self.buoy.sample_velocity(tk, &y[n..2 * n]);
            self.next_sample = tk + dt;
            let _ = t;
            return EventAction::Continue;
        }
        match self.mode {
            Mode::Free(c) => {
                let rising = match c {
                    Crossing::Rising => true,
                    Crossing::Falling => false,
                    Crossing::Either => self.free_heave_acceleration(t, y) > 0.0,
                };
                let eta = self.buoy.elevation(t);
                let decision = match (
                    self.controller.on_velocity_zero(t, eta, rising),
                    self.planner.as_deref_mut(),
                ) {
                    (Some(l), Some(p)) => {
                        super::planned::plan_release(p, &self.controller, &self.buoy, t, y, l)
                    }
                    (d, _) => d,
                };
                match decision {
                    Some(latch) => {
                        let v3 = y[n + h];
                        if !self.controller.declutches() {
                            let before = self.buoy.body().kinetic_energy(&y[n..2 * n]);
                            y[n + h] = 0.0;
                            self.impulse_energy +=
                                before - self.buoy.body().kinetic_energy(&y[n..2 * n]);
                        }
                        let w_pto = y[self.energy_offset() + W_PTO];
                        self.latches.push(LatchInterval {
                            side: latch.side,
                            start: t,
                            end: None,
                            q3: y[h],
                            v3_at_latch: v3,
                            w_pto,
                        });
                        self.mode = Mode::Latched(latch);
                    }
                    None => {
                        self.declined += 1;
                        self.mode = Mode::Free(if rising {
                            Crossing::Falling
                        } else {
                            Crossing::Rising
                        });
                    }
                }
            }
            Mode::Latched(_) => {
                if let Some(last) = self.latches.last_mut() {
                    last.end = Some(t);
                }
                // The first motion after release sets which velocity zero comes next: the
                // sign of the velocity (declutching: the buoy moved meanwhile), or of the
                // acceleration where the velocity is zero (a held buoy).
                self.mode = Mode::Free(Crossing::Either);
                let v3 = y[n + h];
                let a = if self.controller.declutches() && v3 != 0.0 {
                    v3
                } else {
                    self.free_heave_acceleration(t, y)
                };
                self.mode = Mode::Free(if a > 0.0 {
                    Crossing::Falling
                } else if a < 0.0 {
                    Crossing::Rising
                } else {
                    Crossing::Either
                });
            }
        }
        EventAction::Continue
    }
}
