//! The whole WEC with the thesis's PTO as one hybrid system (thesis section 3.3, figure 3.7):
//! buoy, radiation states, wire, oscillator, gas spring, clutched flywheels, latching — and the
//! energy accumulators that close its balance.
//!
//! ```no_run
//! use wecstudy::control::Strategy;
//! use wecstudy::simulation::{Model, config::{DeviceConfig, SimulationConfig}};
//! use wecstudy::waves::SeaState;
//! # fn main() -> wecstudy::Result<()> {
//! // The thesis PTO runs through `Model::simulate`, as every PTO does.
//! let device: DeviceConfig = toml::from_str("[pto]\nkind = \"thesis\"\n").unwrap();
//! let sea = SeaState::Regular { height: 2.26, period: 8.0 };
//! let r = Model::load(&device)?.simulate(&sea, &Strategy::default(), &SimulationConfig::default())?;
//! println!("{:.0} kW electrical, heave amplitude {:.2} m", r.summary.mean_power_elec_w.unwrap_or(0.0) / 1e3, r.summary.heave_amplitude_m);
//! # Ok(()) }
//! ```
//!
//! # The buoy
//! The buoy is the [`Buoy`] every PTO runs on (the model's body, radiation model and
//! excitation): it gives the forces on the hull and (M + A∞)⁻¹, and this system solves the
//! accelerations with the wire's coupling to the oscillator [3.7–3.10].
//!
//! # State and modes
//! y = [q, q̇, z (radiation), x_osc, ẋ_osc, ξ̇₁, ξ̇₂ | energy accumulators]. The accumulators
//! (excitation work, radiated, drag, friction, damping, generator shaft and electrical energy,
//! the wire's dynamic work, impact losses, slack time) are quadratures outside
//! error control.
//!
//! # Mechanical power
//! The mechanical power is the energy delivered into the PTO: generator shaft + friction +
//! damping + the impact losses inside the PTO (clutch catches, latching). The plastic loss of
//! the retightening impulse itself is the wire's (it is lost in the snap, before the oscillator
//! receives anything) and is not counted. Stored energy does not enter, so the static
//! pretension T0, whose work T0 Δx_osc is only a change of the gas spring's stored energy, has
//! no part in it. Over a periodic steady state it equals the wire's dynamic work
//! ∫(T − T0) ẋ_osc plus the wire's impulsive work on the PTO at events
//! (`mean_power_wire_dynamic_w`); the two differ by the change of the PTO's stored energy
//! over the window.
//! The mode is (wire taut/slack, converter 1/2 engaged, latched). While the wire is taut the
//! oscillator's position and velocity are taken from the geometry (x = d − d₀, ẋ = ḋ), and the
//! state's copies follow; while slack or latched they are the state's own.
//!
//! # Switching functions (each positive while the mode holds, an event when it falls through 0)
//! 0. wire: taut → the tension; slack → the slack gap d₀ + x_osc − d (retightening: a plastic
//!    impact, see [`crate::pto::thesis::wire`]); `always_taut` → none.
//! 1. and 2. converter j: free → ξ̇ⱼ − s ẋ u/r + ε (the oscillator catches the flywheel; ε = 10⁻⁶ rad/s
//!    lets a flywheel at rest engage, the tiny speed mismatch is resolved as a plastic clutch impact
//!    and booked); engaged → the clutch torque.
//! 3. control: free and taut → ẋ_osc (latch at its zero; for a taut wire in heave that is the
//!    buoy's heave velocity zero of the thesis), free and slack → none (never latch a falling
//!    oscillator), latched → the controller's release function (rising).
//! 4. and 5. converter j's speed limit ([`crate::simulation::thesis_pto`]'s `limit` module).
//! 6. … with nonlinear hydrostatics, one per wetting level of the hull
//!    ([`Buoy::wetting_switches`], either direction): the step restarts there, nothing else.
//!
//! Latching is an exact constraint on the oscillator (see [`crate::pto::thesis::oscillator`]).
//! The natural period given to the controller is [2.59]'s, of the buoy alone (m_b + A∞,33 and
//! C33; the PTO's inertia and gas stiffness are not included, as in the thesis).

// Index loops over small row-major matrices read more clearly than zipped iterators here.
#![allow(clippy::needless_range_loop)]

use std::sync::Arc;

use crate::body::Body;
use crate::control::{Controller, Crossing, Latch, LatchSide};
use crate::integrator::{Direction, EventAction, HybridSystem, Step};
use crate::pto::thesis::WireModel;
use crate::pto::thesis::oscillator::{Accelerations, Mode, PtoState};
use crate::pto::thesis::wire::{WireKinematics, plastic_impact, quad};
use crate::simulation::RunInfo;
use crate::simulation::buoy::Buoy;
use crate::simulation::ideal::LatchInterval;
use crate::simulation::layout::StateLayout;
use crate::simulation::response::Series;
use crate::simulation::run::{PtoReport, PtoSystem, RunRecord};
use crate::waves::WaveExcitation;
use crate::{Error, Result};

/// Speed margin that lets a flywheel at rest engage, rad/s (see the module docs).
pub const ENGAGE_EPS_RAD_S: f64 = 1e-6;

/// Longest step while latching by threshold, s (see [`PtoSystem::latched_step_bound`]): resolves the wire
/// and clutch switches, which have no rates.
pub const MAX_LATCHED_STEP_S: f64 = 0.25;

/// The retightening event fires at a gap of −GAP_EPS_M (a nanometre's overlap), m.
pub const GAP_EPS_M: f64 = 1e-9;

/// A slack gap this small counts as a wire at full length at an event, m.
pub const GAP_TOL_M: f64 = 1e-6;

/// Number of energy accumulators at the end of the state vector.
const N_ACC: usize = 14;
// accumulator offsets
const A_EXC: usize = 0;
const A_RAD: usize = 1;
const A_DRAG: usize = 2;
const A_FRIC: usize = 3;
const A_DAMP: usize = 4;
const A_GEN: usize = 5;
const A_ELEC: usize = 6;
/// The wire's dynamic work on the PTO: ∫(T − T0) ẋ_osc plus its impulses' work at events.
const A_WIRE: usize = 7;
const A_IMPACT: usize = 8;
const A_SLACK: usize = 9;
/// Generator shaft energy drawn from flywheels whose clutch is free (each generator while its
/// own clutch is free, the other's clutch whatever it does).
const A_GEN_FREE: usize = 10;
/// The plastic loss of the retightening impulses (the wire's; not the PTO's).
const A_IMPACT_WIRE: usize = 11;
/// The energy the speed limit's brake takes (curtailed), continuous and impulsive.
const A_CURT: usize = 12;
/// Time with a flywheel held at its speed limit.
const A_LIMIT_TIME: usize = 13;

/// Switches 4 and 5: converter j's speed limit (see the module docs).
const S_LIMIT: usize = 4;
/// Number of switching functions.
const N_SWITCHES: usize = 6;

#[path = "thesis_events.rs"]
mod events;
#[path = "thesis_limit.rs"]
mod limit;
#[path = "thesis_report.rs"]
mod report;

pub use super::thesis_device::ThesisDevice;
pub use super::thesis_response::{EnergyAccount, ThesisDetail};

/// The hybrid system (public so that tests and benchmarks can drive it directly).
pub struct ThesisSystem<'a> {
    dev: &'a ThesisDevice,
    /// The buoy every PTO shares: body, radiation memory and excitation, and its forces.
    buoy: Buoy,
    ctl: Controller,
    mu_damp: f64,
    /// Current mode.
    pub mode: Mode,
    latch: Option<Latch>,
    /// The slack gap the wire had when it went slack (its numerical drift while latched,
    /// ~1e-5 m), from which the gap is measured until it retightens, m.
    gap_offset: f64,
    previous_side: Option<LatchSide>,
    n: usize,
    layout: StateLayout,
    /// Indices of x_osc, ẋ_osc, the flywheel speeds ξ̇₁, ξ̇₂ and the first accumulator.
    x: usize,
    xd: usize,
    fw: [usize; 2],
    acc: usize,
    /// Mode changes: (time, mode after).
    pub mode_log: Vec<(f64, Mode)>,
    /// Event log.
    pub event_log: Vec<(f64, &'static str)>,
    /// Latches so far.
    pub latches: Vec<LatchInterval>,
    /// The retightening impulse's loss in the event being handled, J.
    event_wire_loss: f64,
    /// The speed limit's brake's impulsive loss in the event being handled, J.
    event_brake_loss: f64,
    /// Events after which a wire or clutch switch was left on the far side of its crossing.
    pub stale_switches: usize,
    /// The last oscillator position whose gas force was evaluated, and that force, N.
    gas_memo: (f64, f64),
    /// The last right-hand side's time, mode and state under error control, and what the
    /// switching functions read of its evaluation: the integrator evaluates the switches at
    /// each accepted step's end, where its last stage (FSAL) has just evaluated the same state.
    last_t: f64,
    last_mode: Mode,
    last_y: Vec<f64>,
    last_inputs: SwitchInputs,
    /// The PTO's extremes at the integrator's step ends ([`HybridSystem::observe`]).
    steps: StepExtremes,
    /// Room for a state interpolated at an event.
    observe_buf: Vec<f64>,
    /// The release planner of a planned controller ([`crate::simulation::thesis_planned`]).
    planner: Option<Box<crate::control::predictive::Planner>>,
}

/// The oscillator's largest |x| and the wire's largest tension over the run, and its least
/// taut tension over the averaging window, at the integrator's step ends.
#[derive(Debug, Clone, Copy)]
struct StepExtremes {
    window: (f64, f64),
    stroke: f64,
    tension: f64,
    least_taut: f64,
}

/// What the switching functions read of an evaluation.
#[derive(Debug, Clone, Copy, Default)]
struct SwitchInputs {
    tension: f64,
    x: f64,
    length: f64,
    clutch_torque: [f64; 2],
    brake_torque: [f64; 2],
    x_dot: f64,
    xi_dot: [f64; 2],
    eta: f64,
}

impl SwitchInputs {
    fn of(e: &Eval) -> SwitchInputs {
        SwitchInputs {
            tension: e.acc.tension,
            x: e.s.x,
            length: e.wk.length,
            clutch_torque: e.acc.clutch_torque,
            brake_torque: e.acc.brake_torque,
            x_dot: e.s.x_dot,
            xi_dot: e.s.xi_dot,
            eta: e.eta,
        }
    }
}

/// Everything evaluated at one state.
struct Eval {
    acc: Accelerations,
    wk: WireKinematics,
    s: PtoState,
    eta: f64,
    /// The powers of the excitation, radiation and drag forces (see [`Buoy::loads_heave`]).
    p_exc: f64,
    p_rad: f64,
    p_drag: f64,
}

impl<'a> ThesisSystem<'a> {
    /// The system for `dev` driven by `exc` under `ctl`; `mu_damp` the linear damping on the
    /// oscillator (0 unless the damping baseline runs).
    pub fn new(
        dev: &'a ThesisDevice,
        exc: &Arc<WaveExcitation>,
        ctl: Controller,
        mu_damp: f64,
    ) -> Result<Self> {
        let n = dev.n_dofs();
        if exc.n_dofs() != n {
            return Err(Error::invalid(
                "excitation",
                format!("{} DOFs for a {n}-DOF device", exc.n_dofs()),
            ));
        }
        let layout = StateLayout::new(n, dev.heave, dev.radiation.n_states(), 4, N_ACC);
        let buoy = Buoy::new(dev.body.clone(), dev.radiation.clone(), exc.clone())?;
        let p = layout.pto().start;
        Ok(ThesisSystem {
            dev,
            buoy,
            ctl,
            mu_damp,
            mode: Mode::TAUT_FREE,
            latch: None,
            gap_offset: 0.0,
            previous_side: None,
            n,
            layout,
            x: p,
            xd: p + 1,
            fw: [p + 2, p + 3],
            acc: layout.acc().start,
            mode_log: vec![(0.0, Mode::TAUT_FREE)],
            event_log: Vec::new(),
            latches: Vec::new(),
            event_wire_loss: 0.0,
            event_brake_loss: 0.0,
            stale_switches: 0,
            gas_memo: (f64::NAN, f64::NAN),
            last_t: f64::NAN,
            last_mode: Mode::TAUT_FREE,
            last_y: vec![0.0; layout.error_controlled()],
            last_inputs: SwitchInputs::default(),
            steps: StepExtremes {
                window: (0.0, f64::INFINITY),
                stroke: 0.0,
                tension: 0.0,
                least_taut: f64::INFINITY,
            },
            observe_buf: vec![0.0; layout.dim()],
            planner: None,
        })
    }

    /// Where each state sits: the buoy's, then the PTO's [x_osc, ẋ_osc, ξ̇₁, ξ̇₂], then
    /// the accumulators.
    pub fn layout(&self) -> StateLayout {
        self.layout
    }

    /// The initial state: everything at rest at equilibrium.
    pub fn initial_state(&self) -> Vec<f64> {
        vec![0.0; self.dim()]
    }

    /// Everything at (t, y) in `mode`, with the radiation states' derivatives into `dz` when
    /// given. The buoy's forces are [`Buoy`]'s, with the excess buoyancy (ρV − m_b)g that the
    /// wire's pretension balances as the external force on heave.
    fn eval(&mut self, t: f64, y: &[f64], mode: Mode, dz: Option<&mut [f64]>) -> Eval {
        let n = self.n;
        let pto = &self.dev.pto;
        let rates = self
            .buoy
            .loads_heave(t, &y[..self.layout.buoy_dim()], pto.pretension, dz);
        let wk = pto.wire.kinematics(&y[..n], &y[n..2 * n]);
        let s = self.pto_state(y, mode, &wk);
        // F_gas is a function of x alone and x is bit-constant while latched: evaluated once
        // per latch instead of at every stage (its two powers are the costliest arithmetic here).
        if s.x.to_bits() != self.gas_memo.0.to_bits() {
            self.gas_memo = (s.x, pto.gas.force(s.x));
        }
        let acc = pto.accelerations(
            mode,
            self.buoy.inertia_inverse(),
            n,
            self.buoy.total(),
            &wk,
            &s,
            self.gas_memo.1,
            self.mu_damp,
        );
        Eval {
            acc,
            wk,
            s,
            eta: rates.eta,
            p_exc: rates.p_exc,
            p_rad: rates.p_rad,
            p_drag: rates.p_drag,
        }
    }

    /// The oscillator's position and velocity in `mode` (from the wire's kinematics `wk` while
    /// it is taut and free, else the state's own) and the flywheel speeds.
    fn pto_state(&self, y: &[f64], mode: Mode, wk: &WireKinematics) -> PtoState {
        let xi_dot = [y[self.fw[0]], y[self.fw[1]]];
        if mode.taut && !mode.latched {
            PtoState {
                x: wk.length - self.dev.pto.wire.rest_length(),
                x_dot: wk.rate,
                xi_dot,
            }
        } else {
            PtoState {
                x: y[self.x],
                x_dot: if mode.latched { 0.0 } else { y[self.xd] },
                xi_dot,
            }
        }
    }

    /// Whether switching function `k` reads the accelerations in `mode` (the taut wire's
    /// tension, an engaged clutch's torque), or only positions, velocities and η.
    fn reads_accelerations(&self, k: usize, mode: Mode) -> bool {
        match k {
            0 => self.dev.pto.wire_model == WireModel::Slack && mode.taut,
            1 | 2 => self.dev.pto.flywheels && !mode.latched && mode.engaged[k - 1],
            4 | 5 => self.dev.pto.flywheels && !mode.latched && mode.limited[k - S_LIMIT],
            _ => false,
        }
    }

    /// What the switching functions read at (t, y) in `mode`: from the last right-hand side
    /// when it evaluated the same state (the integrator's FSAL stage at a step's end), else
    /// from a new evaluation, which skips the accelerations (their inputs are then NaN) when
    /// `full` is false.
    fn switch_inputs(&mut self, t: f64, y: &[f64], mode: Mode, full: bool) -> SwitchInputs {
        let same = t.to_bits() == self.last_t.to_bits()
            && mode == self.last_mode
            && y.iter()
                .zip(&self.last_y)
                .all(|(a, b)| a.to_bits() == b.to_bits());
        if same {
            return self.last_inputs;
        }
        if full {
            return SwitchInputs::of(&self.eval(t, y, mode, None));
        }
        let n = self.n;
        let wk = self.dev.pto.wire.kinematics(&y[..n], &y[n..2 * n]);
        let s = self.pto_state(y, mode, &wk);
        SwitchInputs {
            tension: f64::NAN,
            x: s.x,
            length: wk.length,
            clutch_torque: [f64::NAN; 2],
            brake_torque: [f64::NAN; 2],
            x_dot: s.x_dot,
            xi_dot: s.xi_dot,
            eta: self.buoy.elevation(t),
        }
    }

    /// Switching function `k` in `mode` from its inputs `e` (module docs: "Switching
    /// functions").
    fn switch_value(&self, k: usize, t: f64, mode: Mode, e: &SwitchInputs) -> f64 {
        match k {
            0 => match (self.dev.pto.wire_model, mode.taut) {
                (WireModel::AlwaysTaut, _) => 1.0,
                (WireModel::Slack, true) => e.tension,
                // offset by GAP_EPS_M so that a gap that is exactly 0 at a restart (the slack
                // event syncs it to 0) is armed positive and its closing is still seen
                (WireModel::Slack, false) => {
                    self.dev.pto.wire.slack_gap(e.x, e.length) - self.gap_offset + GAP_EPS_M
                }
            },
            1 | 2 => {
                let j = k - 1;
                if !self.dev.pto.flywheels || mode.latched {
                    1.0
                } else if mode.engaged[j] {
                    e.clutch_torque[j]
                } else {
                    -self.dev.pto.converters[j].engage_function(e.x_dot, e.xi_dot[j].max(0.0))
                        + ENGAGE_EPS_RAD_S
                }
            }
            4 | 5 => self.limit_switch(k - S_LIMIT, mode, e.xi_dot, e.brake_torque),
            _ => {
                if !self.ctl.latches() {
                    1.0
                } else if let Some(l) = &self.latch {
                    self.ctl.release_switch(l, t, e.eta)
                } else if mode.taut {
                    e.x_dot
                } else {
                    // No latching on a slack wire: the oscillator's velocity zero there is the
                    // bottom of its own fall, not the buoy's turning point (it would hold the
                    // oscillator with the wire slack for good).
                    1.0
                }
            }
        }
    }

    /// Kinetic energy of the buoy, J.
    fn buoy_kinetic(&self, y: &[f64]) -> f64 {
        let n = self.n;
        self.buoy.body().kinetic_energy(&y[n..2 * n])
    }

    /// Kinetic energy of the buoy, the oscillator and the flywheels, J.
    fn kinetic(&self, y: &[f64]) -> f64 {
        let mut ke = self.buoy_kinetic(y);
        ke += 0.5 * self.dev.pto.m_osc * y[self.xd] * y[self.xd];
        for j in 0..2 {
            ke += self.dev.pto.converters[j].kinetic_energy(y[self.fw[j]]);
        }
        ke
    }

    /// Stored mechanical energy at `y` in the current mode, J (relative to rest).
    pub fn stored_energy(&self, y: &[f64]) -> f64 {
        self.stored_energy_in(y, self.mode)
    }

    /// The mode at time `t`, from the mode log.
    fn mode_at(&self, t: f64) -> Mode {
        let i = self.mode_log.partition_point(|(s, _)| *s <= t);
        self.mode_log
            .get(i.saturating_sub(1))
            .map_or(self.mode, |m| m.1)
    }

    /// Stored mechanical energy at `y` in `mode`, J (relative to rest).
    fn stored_energy_in(&self, y: &[f64], mode: Mode) -> f64 {
        let n = self.n;
        let q = &y[..n];
        let qd = &y[n..2 * n];
        let mut e = self.buoy.mechanical_energy(y);
        e -= self.dev.pto.pretension * q[self.dev.heave];
        let (x, xd) = if mode.taut && !mode.latched {
            let wk = self.dev.pto.wire.kinematics(q, qd);
            (wk.length - self.dev.pto.wire.rest_length(), wk.rate)
        } else {
            (y[self.x], y[self.xd])
        };
        e += 0.5 * self.dev.pto.m_osc * xd * xd + self.dev.pto.potential_energy(x);
        for j in 0..2 {
            e += self.dev.pto.converters[j].kinetic_energy(y[self.fw[j]]);
        }
        e
    }
}

impl HybridSystem for ThesisSystem<'_> {
    fn dim(&self) -> usize {
        self.layout.dim()
    }

    fn error_controlled(&self) -> usize {
        self.layout.error_controlled()
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let n = self.n;
        let mode = self.mode;
        let e = self.eval(t, y, mode, Some(&mut dy[self.layout.z()]));
        self.last_t = t;
        self.last_mode = mode;
        let ec = self.last_y.len();
        self.last_y.copy_from_slice(&y[..ec]);
        self.last_inputs = SwitchInputs::of(&e);
        dy[..n].copy_from_slice(&y[n..2 * n]);
        dy[n..2 * n].copy_from_slice(&e.acc.qdd[..n]);
        dy[self.x] = e.s.x_dot;
        dy[self.xd] = e.acc.x_ddot;
        dy[self.fw[0]] = e.acc.xi_ddot[0];
        dy[self.fw[1]] = e.acc.xi_ddot[1];
        let a = self.acc;
        let xd = e.s.x_dot;
        let (mut pg, mut pel, mut pg_free, mut p_brake) = (0.0, 0.0, 0.0, 0.0);
        if self.dev.pto.flywheels {
            for j in 0..2 {
                let c = &self.dev.pto.converters[j];
                let p = c.shaft_power(e.s.xi_dot[j]);
                pg += p;
                pel += c.generator.efficiency * p;
                if mode.latched || !mode.engaged[j] {
                    pg_free += p;
                }
                p_brake += e.acc.brake_torque[j] * e.s.xi_dot[j];
            }
        }
        dy[a + A_EXC] = e.p_exc;
        dy[a + A_RAD] = e.p_rad;
        dy[a + A_DRAG] = e.p_drag;
        dy[a + A_FRIC] = self.dev.pto.friction * xd * xd;
        dy[a + A_DAMP] = self.mu_damp * xd * xd;
        dy[a + A_GEN] = pg;
        dy[a + A_ELEC] = pel;
        dy[a + A_WIRE] = (e.acc.tension - self.dev.pto.pretension) * xd;
        dy[a + A_IMPACT] = 0.0;
        dy[a + A_SLACK] = if mode.taut { 0.0 } else { 1.0 };
        dy[a + A_GEN_FREE] = pg_free;
        dy[a + A_IMPACT_WIRE] = 0.0;
        dy[a + A_CURT] = p_brake;
        dy[a + A_LIMIT_TIME] = if mode.any_limited() { 1.0 } else { 0.0 };
    }

    fn n_switches(&self) -> usize {
        N_SWITCHES + self.buoy.n_wetting_switches()
    }

    fn switches(&mut self, t: f64, y: &[f64], g: &mut [f64]) {
        let mode = self.mode;
        let e = self.switch_inputs(t, y, mode, true);
        for (k, g) in g.iter_mut().enumerate().take(N_SWITCHES) {
            *g = self.switch_value(k, t, mode, &e);
        }
        if g.len() > N_SWITCHES {
            self.buoy.wetting_switches(t, y, &mut g[N_SWITCHES..]);
        }
    }

    /// Only what switch `k` reads: most located events (latch, release, a clutch catching its
    /// flywheel) need positions and velocities, not the accelerations.
    fn switch(&mut self, k: usize, t: f64, y: &[f64], _scratch: &mut [f64]) -> f64 {
        if k >= N_SWITCHES {
            return self.buoy.wetting_switch(k - N_SWITCHES, t, y);
        }
        let mode = self.mode;
        let e = self.switch_inputs(t, y, mode, self.reads_accelerations(k, mode));
        self.switch_value(k, t, mode, &e)
    }

    fn switch_rates(&mut self, t: f64, y: &[f64], dy: &[f64], dg: &mut [f64]) -> bool {
        // Rates for the latch switch only (the release against the elevation, the
        // oscillator's velocity zero); the wire and clutch functions opt out.
        dg[..3].fill(f64::NAN);
        dg[S_LIMIT..N_SWITCHES].fill(f64::NAN);
        self.buoy
            .wetting_switch_rates(t, y, dy, &mut dg[N_SWITCHES..]);
        dg[3] = if !self.ctl.latches() {
            0.0
        } else if let Some(l) = &self.latch {
            self.ctl.release_switch_rate(l, self.buoy.elevation_rate(t))
        } else if self.mode.taut {
            dy[self.xd]
        } else {
            0.0
        };
        true
    }

    fn direction(&self, k: usize) -> Direction {
        if k >= N_SWITCHES {
            return Direction::Either;
        }
        if k == 3 && self.ctl.latches() {
            if self.latch.is_some() {
                return Direction::Rising;
            }
            return match self.ctl.velocity_crossing(self.previous_side) {
                Crossing::Rising => Direction::Rising,
                Crossing::Falling => Direction::Falling,
                Crossing::Either => Direction::Either,
            };
        }
        Direction::Falling
    }

    /// The wire's tension and the oscillator's position at the step's end, in the step's
    /// mode: from the last right-hand side where it was the step's end (Dormand–Prince's
    /// last stage), else (a step an event cut) evaluated there.
    fn observe(&mut self, step: &Step) {
        let (t, mode) = (step.t1, self.mode);
        let at = if t.to_bits() == self.last_t.to_bits() && mode == self.last_mode {
            self.last_inputs
        } else {
            let mut y = std::mem::take(&mut self.observe_buf);
            step.interpolate(t, &mut y);
            let e = SwitchInputs::of(&self.eval(t, &y, mode, None));
            self.observe_buf = y;
            e
        };
        let s = &mut self.steps;
        s.stroke = s.stroke.max(at.x.abs());
        s.tension = s.tension.max(at.tension);
        if mode.taut && t >= s.window.0 && t <= s.window.1 {
            s.least_taut = s.least_taut.min(at.tension.max(0.0));
        }
    }

    fn on_event(&mut self, k: usize, t: f64, y: &mut [f64]) -> EventAction {
        if k >= N_SWITCHES {
            // The waterline reached a wetting level (Buoy::wetting_switches): the mode does
            // not change, the step restarts there so that none straddles the force's jump.
            return EventAction::Continue;
        }
        self.last_t = f64::NAN;
        self.sync_taut(y);
        self.sync_engaged(y);
        let ke0 = self.kinetic(y);
        let ke0_buoy = self.buoy_kinetic(y);
        self.event_wire_loss = 0.0;
        self.event_brake_loss = 0.0;
        let before = self.mode;
        match k {
            0 => {
                if self.mode.taut {
                    self.slacken(y);
                    self.event_log.push((t, "wire slack"));
                } else {
                    self.retighten(y);
                    self.event_log.push((t, "wire taut (impact)"));
                }
            }
            1 | 2 => {
                let j = k - 1;
                if self.mode.engaged[j] {
                    self.mode.engaged[j] = false;
                    self.mode.limited[j] = false;
                    self.event_log.push((
                        t,
                        if j == 0 {
                            "clutch up released"
                        } else {
                            "clutch down released"
                        },
                    ));
                } else {
                    self.engage(j, y);
                    self.event_log.push((
                        t,
                        if j == 0 {
                            "clutch up engaged"
                        } else {
                            "clutch down engaged"
                        },
                    ));
                }
            }
            4 | 5 => self.on_limit_event(k - S_LIMIT, t),
            _ => {
                if let Some(l) = self.latch.take() {
                    if let Some(last) = self.latches.last_mut() {
                        last.end = Some(t);
                    }
                    self.mode.latched = false;
                    self.previous_side = Some(l.side);
                    self.sync_taut(y);
                    self.event_log.push((t, "released"));
                } else {
                    let mode = self.mode;
                    let e = self.eval(t, y, mode, None);
                    let rising = if e.s.x_dot != 0.0 {
                        e.s.x_dot > 0.0
                    } else {
                        e.acc.x_ddot > 0.0
                    };
                    if self.latch_now(t, y, rising) {
                        self.event_log.push((t, "latched"));
                    } else {
                        self.previous_side = Some(if rising {
                            LatchSide::Bottom
                        } else {
                            LatchSide::Top
                        });
                    }
                }
            }
        }
        // Leave the event in a mode whose switches all start on their own side: each check
        // below would otherwise start a switch past its crossing, where it never fires. One
        // change can call for another (a retightening catches a flywheel), so repeat.
        for _ in 0..8 {
            if !self.settle(t, y) {
                break;
            }
        }
        let mut g = [0.0; N_SWITCHES];
        self.switches(t, y, &mut g);
        if g[..3].iter().chain(&g[S_LIMIT..]).any(|v| *v < 0.0) {
            self.stale_switches += 1;
        }
        for j in 0..2 {
            let handled = k == 1 + j;
            if !handled && before.engaged[j] != self.mode.engaged[j] {
                let what = match (j, self.mode.engaged[j]) {
                    (0, true) => "clutch up engaged",
                    (0, false) => "clutch up released",
                    (_, true) => "clutch down engaged",
                    (_, false) => "clutch down released",
                };
                self.event_log.push((t, what));
            }
        }
        // The brake's impulsive hold is curtailed energy, not an impact of the PTO's.
        let loss = ke0 - self.kinetic(y) - self.event_brake_loss;
        y[self.acc + A_IMPACT] += loss.max(0.0);
        y[self.acc + A_CURT] += self.event_brake_loss;
        y[self.acc + A_IMPACT_WIRE] += self.event_wire_loss;
        // What the buoy gave up through the wire's impulses, less the wire's own loss, went
        // into the PTO (positions do not jump, so no pretension work is done at an event).
        y[self.acc + A_WIRE] += ke0_buoy - self.buoy_kinetic(y) - self.event_wire_loss;
        if self.mode != before {
            self.mode_log.push((t, self.mode));
        }
        EventAction::Continue
    }
}
