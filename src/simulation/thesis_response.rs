//! What a run of the thesis PTO returns ([`ThesisResponse`]): its summary, time series and
//! energy account, and the same run in the core's terms ([`ThesisResponse::to_core`]) so that
//! studies and output treat every PTO kind alike.
//!
//! ```no_run
//! use wecstudy::control::Strategy;
//! use wecstudy::hydro::HydroData;
//! use wecstudy::pto::thesis::ThesisPtoConfig;
//! use wecstudy::simulation::config::{DeviceConfig, SimulationConfig};
//! use wecstudy::simulation::thesis_pto::{ThesisDevice, simulate};
//! use wecstudy::waves::SeaState;
//! # fn main() -> wecstudy::Result<()> {
//! let device = ThesisDevice::new(&HydroData::builtin()?, &DeviceConfig::default(), &ThesisPtoConfig::default())?;
//! let sea = SeaState::Regular { height: 2.26, period: 8.0 };
//! let r = simulate(&device, &sea, &Strategy::default(), &SimulationConfig::default())?;
//! println!("residual {:.1e}; {} retightenings", r.summary.energy_residual, r.summary.retightenings);
//! let core = r.to_core(device.natural_period_s);
//! # let _ = core; Ok(()) }
//! ```

use crate::integrator::Outcome;
use crate::simulation::ideal::LatchInterval;
use crate::simulation::response::{EnergyBalance, Series, Summary};

/// One run's summary (averages over the window after the transient).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ThesisSummary {
    /// How the integration ended (`finished`, …).
    pub status: String,
    /// Start and end of the averaging window, s.
    pub window_s: (f64, f64),
    /// Mean electrical power, W.
    pub mean_power_elec_w: f64,
    /// Mean generator shaft power (both generators), W.
    pub mean_power_gen_w: f64,
    /// Mean mechanical power, the energy delivered into the PTO: generator shaft + friction +
    /// damping + the PTO's impact losses (see the module docs), W.
    pub mean_power_mech_w: f64,
    /// Mean dynamic power of the wire on the PTO, ∫(T − T0) ẋ_osc plus its impulsive work at
    /// events, over the window, W: equal to the mechanical power over a periodic steady state.
    pub mean_power_wire_dynamic_w: f64,
    /// Mean linear-damping power µ_damp ẋ² [3.13], W.
    pub mean_power_damping_w: f64,
    /// Mean power absorbed from the waves (excitation work rate), W.
    pub mean_power_absorbed_w: f64,
    /// Heave amplitude (max − min)/2 in the window, m.
    pub heave_amplitude_m: f64,
    /// Largest |heave velocity| in the window, m/s.
    pub peak_heave_velocity_m_s: f64,
    /// Largest |x_osc| over the run, m.
    pub max_stroke_m: f64,
    /// Largest wire tension over the run, N.
    pub max_tension_n: f64,
    /// Fraction of the window with the wire slack.
    pub slack_fraction: f64,
    /// Retightening impacts of a slack wire in the window.
    pub retightenings: usize,
    /// Least tension of the taut wire over the window's samples, N.
    pub min_taut_tension_n: f64,
    /// Share of the window's generator shaft energy drawn while that converter's clutch was
    /// free (the flywheel feeding the generator, section 2.4); 0 without generator energy.
    pub freewheel_share: f64,
    /// Fraction of the window latched.
    pub latched_fraction: f64,
    /// Energy lost in impacts (retightening, clutch catches, latching) over the run, J.
    pub impact_loss_j: f64,
    /// Energy balance residual over the run divided by the work of the excitation.
    pub energy_residual: f64,
    /// Number of events (wire, clutch, latch).
    pub events: usize,
    /// Accepted steps.
    pub steps: usize,
    /// The latch release threshold η_thres used, m (threshold strategy only).
    pub release_threshold_m: Option<f64>,
}

/// Time series at the output interval.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ThesisSeries {
    /// Time, s.
    pub t: Vec<f64>,
    /// Surface elevation at the buoy, m.
    pub eta: Vec<f64>,
    /// Heave, m.
    pub heave: Vec<f64>,
    /// Heave velocity, m/s.
    pub heave_velocity: Vec<f64>,
    /// Surge (0 when not modelled), m.
    pub surge: Vec<f64>,
    /// Oscillator position, m.
    pub x_osc: Vec<f64>,
    /// Oscillator velocity, m/s.
    pub x_osc_dot: Vec<f64>,
    /// Flywheel speeds ξ̇₁ (up), rad/s.
    pub flywheel_up: Vec<f64>,
    /// Flywheel speeds ξ̇₂ (down), rad/s.
    pub flywheel_down: Vec<f64>,
    /// Wire tension, N.
    pub tension: Vec<f64>,
    /// Gas force, N.
    pub gas_force: Vec<f64>,
    /// Clutch 1 engaged.
    pub engaged_up: Vec<bool>,
    /// Clutch 2 engaged.
    pub engaged_down: Vec<bool>,
    /// Wire taut.
    pub taut: Vec<bool>,
    /// Oscillator latched.
    pub latched: Vec<bool>,
    /// Power into the PTO's sinks (friction, damping, generator shafts), W.
    pub power_mech: Vec<f64>,
    /// Electrical power, W.
    pub power_elec: Vec<f64>,
    /// Clutch torques (0 when free), N·m.
    pub clutch_torque_up: Vec<f64>,
    /// Clutch torque of converter 2, N·m.
    pub clutch_torque_down: Vec<f64>,
    /// The model's DOF names, in the order of the per-DOF columns below.
    pub dof_names: Vec<&'static str>,
    /// Per DOF (outer index): displacement q, m or rad.
    pub q: Vec<Vec<f64>>,
    /// Per DOF: velocity q̇, m/s or rad/s.
    pub qdot: Vec<Vec<f64>>,
    /// Per DOF: excitation force τexc, N or N·m.
    pub f_exc: Vec<Vec<f64>>,
    /// Per DOF: radiation force µrad, N or N·m.
    pub f_rad: Vec<Vec<f64>>,
    /// Per DOF: drag force τdrag, N or N·m.
    pub f_drag: Vec<Vec<f64>>,
    /// Energy accumulated from t = 0, J: [excitation, radiated, drag, PTO (friction +
    /// damping + generators)], as the balance books them.
    pub work: [Vec<f64>; 4],
}

/// The energy account of a run from t = 0, J (see [`ThesisResponse::energy`]).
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
                + self.impacts)
    }
}

/// What a run returns.
#[derive(Debug, Clone, PartialEq)]
pub struct ThesisResponse {
    /// Averages and extremes.
    pub summary: ThesisSummary,
    /// Time series (empty when `keep_series` is off).
    pub series: ThesisSeries,
    /// Energy account over the whole run.
    pub energy: EnergyAccount,
    /// Event log: (time, what happened).
    pub events: Vec<(f64, &'static str)>,
    /// Every latch, with its start and release times and the heave it held.
    pub latches: Vec<LatchInterval>,
    /// The integration's outcome.
    pub outcome: Outcome,
    /// Standard deviation of heave over the window, m.
    pub heave_std_m: f64,
    /// Time in the window with the hull fully under the surface / out of the water, s.
    pub wetting_s: (f64, f64),
    /// Wall time of the integration, s.
    pub wall_time_s: f64,
    /// The linear damping used, N·s/m (0 unless the damping baseline ran).
    pub damping_n_s_per_m: f64,
    /// Events after which a wire or clutch switch was left on the far side of its crossing
    /// (it would then never fire): 0 unless the event handling misses a case.
    pub stale_switches: usize,
}

impl ThesisResponse {
    /// The run in the core's terms ([`crate::simulation::Response`]), so that studies and
    /// output treat every PTO kind alike: the PTO energy is friction + damping + generators,
    /// the impulse energy the impact losses, the stroke the oscillator's, and the electrical
    /// power the generators' (`None` for the linear-damping baseline, whose power is
    /// mechanical, [3.13]). The series columns are named as in [`ThesisSeries`] (flags as 0/1).
    pub fn to_core(&self, natural_period_s: f64) -> crate::simulation::Response {
        let e = &self.energy;
        let mut energy = EnergyBalance {
            excitation: e.excitation,
            stored_change: e.stored_change,
            radiation: e.radiated,
            drag: e.drag,
            pto: e.friction + e.damping + e.generator,
            impulse: e.impacts,
            residual: 0.0,
        };
        energy.residual = energy.excitation
            - (energy.stored_change + energy.radiation + energy.drag + energy.pto + energy.impulse);
        let s = &self.summary;
        let (wa, wb) = s.window_s;
        let summary = Summary {
            mean_power_mech_w: s.mean_power_mech_w,
            // the linear-damping baseline (µ_damp > 0) runs with the flywheels off
            mean_power_elec_w: (self.damping_n_s_per_m == 0.0).then_some(s.mean_power_elec_w),
            heave_amplitude_m: s.heave_amplitude_m,
            heave_std_m: self.heave_std_m,
            peak_velocity_m_per_s: s.peak_heave_velocity_m_s,
            max_stroke_m: s.max_stroke_m,
            latched_fraction: s.latched_fraction,
            latches: self
                .latches
                .iter()
                .filter(|l| l.start >= wa && l.start <= wb)
                .count(),
            submerged_time_s: self.wetting_s.0,
            emerged_time_s: self.wetting_s.1,
            energy_residual: energy.relative_residual(),
            energy,
            steps: self.outcome.stats.accepted,
            rejected_steps: self.outcome.stats.rejected,
            events: self.outcome.stats.events,
            status: self.outcome.status.name().to_string(),
            status_detail: self.outcome.status.to_string(),
            wall_time_s: self.wall_time_s,
            window_start_s: wa,
            window_end_s: wb,
            threshold_m: s.release_threshold_m,
            latch_duration_s: None,
            pto_damping_n_s_per_m: self.damping_n_s_per_m,
            natural_period_s,
            max_wire_tension_n: Some(s.max_tension_n),
            slack_fraction: Some(s.slack_fraction),
            retightenings: Some(s.retightenings),
            min_taut_tension_n: Some(s.min_taut_tension_n),
            freewheel_share: (self.damping_n_s_per_m == 0.0).then_some(s.freewheel_share),
        };
        let series = (!self.series.t.is_empty()).then(|| {
            let x = &self.series;
            let flag = |v: &[bool]| {
                v.iter()
                    .map(|b| if *b { 1.0 } else { 0.0 })
                    .collect::<Vec<f64>>()
            };
            let mut out = Series::default();
            out.push("t", x.t.clone());
            out.push("eta", x.eta.clone());
            for (i, name) in x.dof_names.iter().enumerate() {
                out.push(format!("q_{name}"), x.q[i].clone());
            }
            for (i, name) in x.dof_names.iter().enumerate() {
                out.push(format!("v_{name}"), x.qdot[i].clone());
            }
            for (label, f) in [
                ("f_exc", &x.f_exc),
                ("f_rad", &x.f_rad),
                ("f_drag", &x.f_drag),
            ] {
                for (i, name) in x.dof_names.iter().enumerate() {
                    out.push(format!("{label}_{name}"), f[i].clone());
                }
            }
            out.push("x_osc", x.x_osc.clone());
            out.push("v_osc", x.x_osc_dot.clone());
            out.push("flywheel_up_rad_s", x.flywheel_up.clone());
            out.push("flywheel_down_rad_s", x.flywheel_down.clone());
            out.push("wire_tension", x.tension.clone());
            out.push("f_gas", x.gas_force.clone());
            out.push("clutch_up", flag(&x.engaged_up));
            out.push("clutch_down", flag(&x.engaged_down));
            out.push("wire_taut", flag(&x.taut));
            out.push("latched", flag(&x.latched));
            out.push("p_mech", x.power_mech.clone());
            out.push("p_elec", x.power_elec.clone());
            out.push("clutch_torque_up", x.clutch_torque_up.clone());
            out.push("clutch_torque_down", x.clutch_torque_down.clone());
            for (label, w) in ["w_exc", "w_rad", "w_drag", "w_pto"].iter().zip(&x.work) {
                out.push(*label, w.clone());
            }
            out
        });
        crate::simulation::Response {
            summary,
            series,
            latches: self.latches.clone(),
            outcome: self.outcome.clone(),
        }
    }
}
