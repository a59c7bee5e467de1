//! The thesis PTO's own part of a run's results ([`ThesisDetail`] in
//! [`crate::simulation::Response::thesis`]): its energy account term by term, the powers
//! the core summary does not carry and the event log. Everything else of the run (the
//! powers, extremes, wire and flywheel numbers, the series) is in the core `Response`.
//!
//! ```no_run
//! use wecstudy::control::Strategy;
//! use wecstudy::simulation::{Model, config::{DeviceConfig, SimulationConfig}};
//! use wecstudy::waves::SeaState;
//! # fn main() -> wecstudy::Result<()> {
//! let device: DeviceConfig = toml::from_str("[pto]\nkind = \"thesis\"\n").unwrap();
//! let sea = SeaState::Regular { height: 2.26, period: 8.0 };
//! let r = Model::load(&device)?.simulate(&sea, &Strategy::default(), &SimulationConfig::default())?;
//! let thesis = r.thesis.expect("a thesis-PTO run");
//! println!("shafts {:.0} kW; {} events", thesis.mean_power_gen_w / 1e3, thesis.events.len());
//! # Ok(()) }
//! ```

use crate::simulation::response::EnergyBalance;

/// The energy account of a run from t = 0, J (see [`ThesisDetail::account`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EnergyAccount {
    /// Work of the excitation force on the buoy.
    pub excitation: f64,
    /// Stored energy at the end minus at the start (buoy kinetic and hydrostatic, oscillator
    /// kinetic, gas and gravity, flywheels).
    pub stored_change: f64,
    /// Radiated (including what the radiation states hold).
    pub radiated: f64,
    /// Dissipated by drag.
    pub drag: f64,
    /// Dissipated by oscillator friction.
    pub friction: f64,
    /// Taken by the linear damper.
    pub damping: f64,
    /// Taken by the generators (shaft).
    pub generator: f64,
    /// Lost in impacts.
    pub impacts: f64,
    /// Of `impacts`, lost by the retightening impulses themselves (the wire's share).
    pub wire_impacts: f64,
    /// Taken by the speed limit's brake (curtailed: into the PTO, not converted).
    pub curtailed: f64,
}

impl EnergyAccount {
    /// excitation − (everything else): zero for a closed balance.
    pub fn residual(&self) -> f64 {
        self.excitation
            - (self.stored_change
                + self.radiated
                + self.drag
                + self.friction
                + self.damping
                + self.generator
                + self.curtailed
                + self.impacts)
    }
}

/// The thesis PTO's quantities beside the core summary.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ThesisDetail {
    /// Mean generator shaft power (both generators) over the window, W.
    pub mean_power_gen_w: f64,
    /// Mean dynamic power of the wire on the PTO, ∫(T − T0) ẋ_osc plus its impulsive work at
    /// events, over the window, W: equal to the mechanical power over a periodic steady state.
    pub mean_power_wire_dynamic_w: f64,
    /// Mean linear-damping power µ_damp ẋ² [3.13] over the window, W.
    pub mean_power_damping_w: f64,
    /// Mean power absorbed from the waves (excitation work rate) over the window, W.
    pub mean_power_absorbed_w: f64,
    /// Energy lost in impacts (retightening, clutch catches, latching) over the run, J.
    pub impact_loss_j: f64,
    /// The energy account over the whole run.
    pub account: EnergyAccount,
    /// Event log: (time, what happened).
    pub events: Vec<(f64, &'static str)>,
}

impl EnergyAccount {
    /// The account in the core's terms: the PTO energy is friction + damping + generators +
    /// the speed limit's brake, the impulse energy the impact losses.
    pub fn balance(&self) -> EnergyBalance {
        let mut e = EnergyBalance {
            excitation: self.excitation,
            stored_change: self.stored_change,
            radiation: self.radiated,
            drag: self.drag,
            pto: self.friction + self.damping + self.generator + self.curtailed,
            impulse: self.impacts,
            residual: 0.0,
        };
        e.residual = e.excitation - (e.stored_change + e.radiation + e.drag + e.pto + e.impulse);
        e
    }
}
