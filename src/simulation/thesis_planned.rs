//! Runs of the thesis PTO, and its planned releases (issue 28): predictive latching
//! (`latch_predictive`) and the non-causal bound (`latch_optimal`) on the thesis's wire,
//! oscillator, gas spring and clutched flywheels. The planner
//! ([`crate::control::predictive::Planner`]) plans on a *linear* heave model of the device
//! ([`linear_heave`]); its releases go through the thesis system's own latch and release
//! events ([`crate::simulation::thesis_pto`], `latch_now`), as every latching strategy's do;
//! the bound's schedule is then polished on the true thesis system
//! ([`crate::simulation::bound::polish`]), so the bound is the power of a schedule the thesis
//! system really achieves, never below the planner's own.
//!
//! # The planner's linear model of the thesis PTO
//! While unlatched with the wire taut, the oscillator follows the buoy along the wire
//! (x_osc = d − d₀, ẋ_osc = wᵀq̇ [2.57–2.58, 3.8]; w_h the wire's heave entry at rest, 1 for a
//! vertical wire), so eliminating the tension between the buoy [2.48, 3.7] and the
//! oscillator [2.49] puts the oscillator's forces on heave, times w_h²:
//! - mass: m_b + A∞,33 + w_h² (m_osc + s m_fw), with m_fw = J_fw (u/r_pin)² one converter's
//!   flywheel engaged (ξ̇ⱼ = |ẋ| u/r_pin: the inertial term J ξ̈ u/r of F_trans [2.50, 3.9];
//!   one of the two converters drives each stroke, up or down) and s = [`ENGAGED_SHARE`] = ½
//!   the share of the stroke it is engaged for;
//! - stiffness: C33 [2.45] + w_h² k_gas, the gas spring [2.52] linearised at its mean
//!   (x_osc = 0, where it balances the pretension and the oscillator's weight);
//! - damping: w_h² (µ + c_gen), friction [2.54] and the generator's term Pfrac T_gen u/r of
//!   F_trans [2.50]: c_gen = (u/r)² T(ω_r)/ω_r, the generator torque per unit flywheel speed at
//!   its rated speed (the mean of the two converters). With the default controller
//!   (torque J ξ̇/τ, τ = 4 s) this is m_fw/τ exactly wherever J ξ̇/τ is below the curve and its
//!   rated power (0.5–3.95 m/s of the oscillator on the default device), so engaged the
//!   converter *is* this mass and damper;
//! - radiation states and (the bound) heave drag as the ideal PTO's model
//!   ([`crate::simulation::planned::linear_heave`]).
//!
//! What it leaves out: the clutches. A converter engages only when the oscillator catches its
//! still-spinning flywheel and lets go when the flywheel overruns (past the stroke's peak
//! speed), so the true stroke is heavier than the model's while engaged and lighter after,
//! and the flywheel's kinetic energy at the overrun goes to the generator instead of back to
//! the buoy; the slack wire and the flywheel's speed limit are not in it either. The model is an
//! approximation for choosing release times; what is measured is always the true system.
//!
//! # The planning grid
//! Predictive latching on the thesis PTO plans on a grid of T/[`STEPS_PER_PERIOD`] = T/128,
//! four times finer than on the ideal PTO (T/32). The planner knows the value of a hold at
//! its grid points only: the best is refined by a parabola through it and its neighbours,
//! and the later holds of its continuation are rounded to the grid. The ideal PTO's power
//! is flat about its best hold (perfect prediction is within 1 % of its bound on T/32); the
//! thesis system's fixed-duration power is peaked about 0.1 s wide (−2 % at ±20 ms at
//! (1 m, 6 s)), and on T/32 (0.19–0.31 s at T = 6–10 s) perfect prediction's releases missed
//! the best duration by 15–30 ms, early or late by wave: −1.49 % of the bound at (1 m, 6 s),
//! −1.69 % at (2.26 m, 8 s), −3.62 % at (2 m, 7 s). Not the model: with the same flywheel
//! share ½ the releases planned on T/128 land within 20 ms of the best duration, and perfect
//! prediction is then within 0.3 % of the bound in every regular wave tested
//! (docs/predictive-latching.md). A full search costs about the square of its steps (a
//! perfect-prediction run went from 1.1× to 2.7× a threshold run), so the holds are searched
//! coarse to fine ([`Planner::with_coarse_stride`]): every fourth (the T/32 grid's) first,
//! then every one within four steps of the best, with the T/128 grid's strokes; the same
//! releases in the regular waves tested, at 1.6–1.8× a threshold run.
//!
//! # The bound
//! `latch_optimal` on the thesis PTO runs the bound's starts on the true system, crosses them
//! piece by piece and polishes the best ([`crate::simulation::bound::best_start`], the ideal
//! PTO's path too): the bound's own plan (its horizon, grid and the drag in its model) and
//! perfect prediction's plans (on T/128, below). On
//! the thesis PTO the linear model is rough, and the bound's finer plan was not always the
//! better (JONSWAP Hs 3.5 m, Te 10 s, seed 3: 174.9 kW against perfect prediction's
//! 178.9 kW). With these starts the bound is never below perfect prediction at their
//! horizons by construction.
//!
//! The thesis's latching strategies tune only their release (the generators' load is the
//! device's generator controller, `device.pto.free_decay_s`, not a strategy's damping), so
//! the planned strategies with the thesis PTO take no `damping_n_s_per_m` either.
//!
//! ```no_run
//! use wecstudy::control::Strategy;
//! use wecstudy::control::predictor::PredictorKind;
//! use wecstudy::simulation::{Model, config::{DeviceConfig, SimulationConfig}};
//! use wecstudy::waves::SeaState;
//! # fn main() -> wecstudy::Result<()> {
//! let device: DeviceConfig = toml::from_str("[pto]\nkind = \"thesis\"\n").unwrap();
//! let sea = SeaState::Regular { height: 2.0, period: 8.0 };
//! let s = Strategy::LatchPredictive { predictor: PredictorKind::Perfect, horizon_s: None,
//!     order: None, window_s: None, damping_n_s_per_m: None };
//! let r = Model::load(&device)?.simulate(&sea, &s, &SimulationConfig::default())?;
//! println!("{:.1} kW, energy residual {:.1e}", r.summary.mean_power_mech_w / 1e3,
//!     r.summary.energy_residual);
//! # Ok(()) }
//! ```

use std::sync::Arc;

use super::thesis_pto::{ThesisDevice, ThesisSystem};
use super::{Response, RunInfo};
use crate::control::predictive::{LinearHeave, PREDICTIVE_STEPS_PER_PERIOD, Planner, Replay};
use crate::control::{Controller, Strategy};
use crate::pto::thesis::ThesisPto;
use crate::simulation::config::SimulationConfig;
use crate::waves::WaveExcitation;
use crate::{Error, Result};

/// The share of one converter's reflected flywheel inertia m_fw the linear model carries:
/// a converter is engaged for about half of each stroke, from catching its still-spinning
/// flywheel on the way to the stroke's peak speed until the flywheel overruns just past it
/// (module docs; the measured effect of the choice is in docs/predictive-latching.md).
pub const ENGAGED_SHARE: f64 = 0.5;

/// Planning grid steps per wave period of predictive latching on the thesis PTO (the ideal
/// PTO's is [`PREDICTIVE_STEPS_PER_PERIOD`], 32): the thesis system's fixed-duration power is
/// peaked about 0.1 s wide, and the planner knows its value at grid points only (the best hold
/// refined by a parabola, later holds rounded to the grid), so on T/32 (0.19–0.31 s at
/// T = 6–10 s) its release missed the peak by 15–30 ms (module docs, "The planning grid").
pub const STEPS_PER_PERIOD: f64 = 128.0;

/// The generators' equivalent damping on the oscillator, c_gen = (u/r)² T(ω_r)/ω_r, N·s/m
/// (module docs; the mean of the two converters; 0 with the flywheels off).
pub fn generator_damping(pto: &ThesisPto) -> f64 {
    if !pto.flywheels {
        return 0.0;
    }
    let per = |c: &crate::pto::thesis::converter::Converter| {
        let r = c.drivetrain.ratio();
        let w = c.generator.rated_speed_rad_s;
        r * r * c.generator_torque(w) / w
    };
    0.5 * (per(&pto.converters[0]) + per(&pto.converters[1]))
}

/// The planner's linear heave model of `dev` (module docs): with the body's heave drag when
/// `drag` (the bound's model).
pub fn linear_heave(dev: &ThesisDevice, drag: bool) -> Result<LinearHeave> {
    let pto = &dev.pto;
    let n = dev.n_dofs();
    let rest = vec![0.0; n];
    let w = pto.wire.kinematics(&rest, &rest).w[dev.heave];
    let w2 = w * w;
    let m_fw = if pto.flywheels {
        pto.converters[0].drivetrain.reflected_mass()
    } else {
        0.0
    };
    let mut lin = super::planned::linear_heave(
        &dev.body,
        &dev.radiation,
        w2 * pto.gas.stiffness(0.0),
        w2 * (pto.friction + generator_damping(pto)),
        drag,
    )?;
    lin.mass += w2 * (pto.m_osc + ENGAGED_SHARE * m_fw);
    if !(lin.mass.is_finite() && lin.stiffness.is_finite() && lin.stiffness > 0.0) {
        return Err(Error::invalid(
            "device.pto",
            "the thesis PTO's linear heave model (for planned releases) needs a finite mass and \
             a positive stiffness",
        ));
    }
    Ok(lin)
}

/// Runs `strategy` on `device` driven by `exc` (controller context `ctx`), through the one
/// run driver ([`crate::simulation::run::run`]); [`crate::simulation::Model::simulate`] calls
/// it. The bound (`latch_optimal`) is polished on the thesis system itself.
pub(crate) fn simulate(
    device: &ThesisDevice,
    exc: &Arc<WaveExcitation>,
    strategy: &Strategy,
    ctx: &crate::control::ControlContext,
    sim: &SimulationConfig,
    info: RunInfo,
) -> Result<Response> {
    if !matches!(strategy, Strategy::LatchOptimal { .. }) {
        return run(
            device,
            exc,
            Controller::new(strategy, ctx)?,
            sim,
            info,
            None,
        );
    }
    // The bound's starts, the best polished on the true system (module docs, "The bound").
    super::bound::best_start(
        &mut |s, replay| run(device, exc, Controller::new(s, ctx)?, sim, info, replay),
        strategy,
        ctx.wave_period_s,
    )
}

/// One run of `device` under `ctl`, its planner (a planned controller's) replaying `replay`
/// when given (the bound's polish pass). `Strategy::LinearDamping` turns the flywheels off and
/// damps the oscillator [3.12]; the others run the converters.
pub(crate) fn run(
    device: &ThesisDevice,
    exc: &Arc<WaveExcitation>,
    ctl: Controller,
    sim: &SimulationConfig,
    info: RunInfo,
    replay: Option<Replay>,
) -> Result<Response> {
    let damping_mode = matches!(ctl.strategy(), Strategy::LinearDamping { .. });
    let owned;
    let dev = if damping_mode && device.pto.flywheels {
        let mut d = device.clone();
        d.pto.flywheels = false;
        owned = d;
        &owned
    } else {
        device
    };
    let mu_damp = if damping_mode { ctl.damping() } else { 0.0 };
    let planner = match ctl.planner_settings() {
        Some(mut s) => {
            let predictive = matches!(ctl.strategy(), Strategy::LatchPredictive { .. });
            if predictive {
                s.dt_s *= PREDICTIVE_STEPS_PER_PERIOD / STEPS_PER_PERIOD;
            }
            let lin = linear_heave(dev, matches!(ctl.strategy(), Strategy::LatchOptimal { .. }))?;
            // No work after the averaging window counts: the planner's horizon ends there.
            let end = super::averaging_window(sim, info.regular_period)?.1;
            let mut p = Planner::new(&lin, s)?.with_end(end);
            if predictive {
                // The holds searched on the ideal PTO's grid first, then finely about the
                // best (module docs, "The planning grid").
                p = p.with_coarse_stride((STEPS_PER_PERIOD / PREDICTIVE_STEPS_PER_PERIOD) as usize);
            }
            Some(match replay {
                Some(r) => p.with_replay(r),
                None => p,
            })
        }
        None => None,
    };
    let sys = ThesisSystem::new(dev, exc, ctl, mu_damp)?.with_planner(planner);
    let y = sys.initial_state();
    crate::simulation::run::run(sys, y, sim, info)
}
