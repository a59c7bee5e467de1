//! Heave records: figs. 4.1 (the buoy alone), 4.2 (latching), 4.6 (with and without phase
//! control on the thesis PTO) and 4.3 (the thesis PTO's drivetrain velocities, in the design
//! wave and in a large one where the speed limit binds).
//!
//! ```no_run
//! use wecstudy::reproduce::{Context, Options, heave};
//! let r = heave::fig_4_2(&Options { quick: true }, &Context::default())?;
//! assert_eq!(r.record.len(), 2); // regular and irregular
//! # Ok::<(), wecstudy::Error>(())
//! ```

use super::{
    Context, H_DESIGN, Options, Reproduced, T_DESIGN, checked, column, irregular, latching,
    record_length, regular, run_config, with_pto,
};
use crate::Result;
use crate::control::Strategy;
use crate::reproduce::records::{ControlComparison, DrivetrainVelocities, HeaveCase};
use crate::simulation::config::{DeviceConfig, IdealPtoConfig, PtoConfig, SimulationConfig};
use crate::simulation::{Model, Response};
use crate::waves::SeaState;

fn heave_case(
    model: &Model,
    sea: &SeaState,
    strategy: &Strategy,
    cfg: &SimulationConfig,
    title: String,
) -> Result<(HeaveCase, Response)> {
    let r = checked(model.simulate(sea, strategy, cfg)?, &title)?;
    let case = HeaveCase {
        title,
        t: column(&r, "t")?,
        eta: column(&r, "eta")?,
        heave: column(&r, "q_heave")?,
    };
    Ok((case, r))
}

/// The regular and the irregular design sea (H or Hs = 2.26 m, T or Te = 8 s) on one model
/// and strategy: the two cases figs. 4.1 and 4.2 draw, each with its response.
fn design_cases(
    model: &Model,
    strategy: &Strategy,
    cfg: &SimulationConfig,
) -> Result<([HeaveCase; 2], [Response; 2])> {
    let (reg, rr) = heave_case(
        model,
        &regular(H_DESIGN, T_DESIGN),
        strategy,
        cfg,
        format!("Regular wave H = {H_DESIGN} m, T = {T_DESIGN} s"),
    )?;
    let (irr, ri) = heave_case(
        model,
        &irregular(H_DESIGN, T_DESIGN),
        strategy,
        cfg,
        format!(
            "Irregular sea (JONSWAP) Hs = {H_DESIGN} m, Te = {T_DESIGN} s, seed {}",
            cfg.seed
        ),
    )?;
    Ok(([reg, irr], [rr, ri]))
}

/// Fig. 4.1: the buoy alone (no PTO force, no control) in the design sea states.
pub fn fig_4_1(opts: &Options, ctx: &Context) -> Result<Reproduced<Vec<HeaveCase>>> {
    let alone = with_pto(
        ctx.model()?,
        IdealPtoConfig {
            damping_n_s_per_m: 0.0,
            stiffness_n_per_m: 0.0,
        },
    );
    let d = record_length(opts);
    let cfg = run_config(d, d / 2.0, true);
    let (record, [rr, ri]) = design_cases(&alone, &Strategy::None, &cfg)?;
    let record = Vec::from(record);
    Ok(Reproduced {
        record,
        headline: format!(
            "buoy alone: regular heave amplitude {:.2} m (wave amplitude {:.2} m), peak velocity {:.2} m/s; irregular std {:.2} m; T_N = {:.2} s",
            rr.summary.heave_amplitude_m,
            H_DESIGN / 2.0,
            rr.summary.peak_velocity_m_per_s,
            ri.summary.heave_std_m,
            rr.summary.natural_period_s
        ),
    })
}

/// Fig. 4.2: heave with latching phase control (thesis threshold [2.60], default PTO damping).
pub fn fig_4_2(opts: &Options, ctx: &Context) -> Result<Reproduced<Vec<HeaveCase>>> {
    let model = ctx.model()?;
    let d = record_length(opts);
    let cfg = run_config(d, d / 2.0, true);
    let (record, [rr, ri]) = design_cases(model, &latching(), &cfg)?;
    let record = Vec::from(record);
    Ok(Reproduced {
        record,
        headline: format!(
            "latching (threshold {:.2} m): regular amplitude {:.2} m, latched {:.0} % of the time, {:.1} kW; irregular {:.1} kW",
            rr.summary.threshold_m.unwrap_or(f64::NAN),
            rr.summary.heave_amplitude_m,
            100.0 * rr.summary.latched_fraction,
            rr.summary.mean_power_mech_w / 1e3,
            ri.summary.mean_power_mech_w / 1e3
        ),
    })
}

/// Fig. 4.6: heave with the PTO engaged, without control and with latching, regular design wave.
pub fn fig_4_6(opts: &Options, _ctx: &Context) -> Result<Reproduced<ControlComparison>> {
    // The thesis's figure is of its own PTO (electrical power, 170 kW / 9 kW).
    let device = DeviceConfig {
        pto: PtoConfig::Thesis(crate::pto::thesis::ThesisPtoConfig::default()),
        ..DeviceConfig::default()
    };
    let model = Model::load(&device)?;
    let d = record_length(opts);
    let cfg = run_config(d, d / 2.0, true);
    let sea = regular(H_DESIGN, T_DESIGN);
    let without = checked(model.simulate(&sea, &Strategy::None, &cfg)?, "no control")?;
    let with = checked(model.simulate(&sea, &latching(), &cfg)?, "phase control")?;
    let elec = |s: &crate::simulation::Summary| s.mean_power_elec_w.unwrap_or(f64::NAN);
    let record = ControlComparison {
        sea: format!("regular wave H = {H_DESIGN} m, T = {T_DESIGN} s (thesis PTO)"),
        t: column(&with, "t")?,
        heave_without: column(&without, "q_heave")?,
        heave_with: column(&with, "q_heave")?,
        velocity_without: column(&without, "v_heave")?,
        velocity_with: column(&with, "v_heave")?,
        power_without: elec(&without.summary),
        power_with: elec(&with.summary),
        power_kind: "electrical".into(),
    };
    let (a, b) = (&without.summary, &with.summary);
    Ok(Reproduced {
        record,
        headline: format!(
            "thesis PTO: mean electrical power {:.1} kW without vs {:.1} kW with phase control (×{:.1}; thesis 9 / 170 kW); amplitude {:.2} → {:.2} m; peak velocity {:.2} → {:.2} m/s; slack {:.1} / {:.1} %",
            elec(a) / 1e3,
            elec(b) / 1e3,
            elec(b) / elec(a),
            a.heave_amplitude_m,
            b.heave_amplitude_m,
            a.peak_velocity_m_per_s,
            b.peak_velocity_m_per_s,
            100.0 * a.slack_fraction.unwrap_or(0.0),
            100.0 * b.slack_fraction.unwrap_or(0.0)
        ),
    })
}

/// Fig. 4.3: the thesis PTO under latching in the design regular wave: the oscillator's
/// velocity and each flywheel's speed scaled to the oscillator's (ξ̇ r_pin / u), which meet
/// while that flywheel's clutch is engaged.
pub fn fig_4_3(opts: &Options, _ctx: &Context) -> Result<Reproduced<DrivetrainVelocities>> {
    drivetrain_velocities(opts, H_DESIGN, T_DESIGN)
}

/// Fig. 4.3 in a large regular wave (H 8 m, T 9 s), where both generators reach rated
/// power and the drivetrain's speed limit binds: the flywheels run along the limit while
/// the brake curtails what the generators cannot take (issue 30).
pub fn fig_4_3_large(opts: &Options, _ctx: &Context) -> Result<Reproduced<DrivetrainVelocities>> {
    drivetrain_velocities(opts, H_LARGE, T_LARGE)
}

/// The large wave of [`fig_4_3_large`], m and s.
const H_LARGE: f64 = 8.0;
const T_LARGE: f64 = 9.0;

fn drivetrain_velocities(
    opts: &Options,
    height: f64,
    period: f64,
) -> Result<Reproduced<DrivetrainVelocities>> {
    let pto = crate::pto::thesis::ThesisPtoConfig::default();
    let (r, u) = (pto.r_pin_m, pto.gear_ratio);
    let limit = pto.generator.max_speed();
    let device = DeviceConfig {
        pto: PtoConfig::Thesis(pto),
        ..DeviceConfig::default()
    };
    let model = Model::load(&device)?;
    let d = if opts.quick { 60.0 } else { 200.0 };
    let cfg = run_config(d, d / 2.0, true);
    let sea = regular(height, period);
    let resp = checked(
        model.simulate(&sea, &latching(), &cfg)?,
        "thesis PTO, phase control",
    )?;
    // converter 2 turns forward while the oscillator moves down: −ξ̇₂ r/u overlays ẋ_osc
    // the figure shows the averaging window (after the transient)
    let t_all = column(&resp, "t")?;
    let first = t_all
        .iter()
        .position(|t| *t >= cfg.transient_s)
        .unwrap_or(0);
    let window = |v: Vec<f64>| v[first.min(v.len())..].to_vec();
    let scale = |v: Vec<f64>, sign: f64| {
        window(v)
            .into_iter()
            .map(|w| sign * w * r / u)
            .collect::<Vec<_>>()
    };
    let s = &resp.summary;
    let record = DrivetrainVelocities {
        sea: format!(
            "regular wave H = {height} m, T = {period} s, t ≥ {} s",
            cfg.transient_s
        ),
        t: window(t_all.clone()),
        oscillator: window(column(&resp, "v_osc")?),
        flywheels: vec![
            (
                "flywheel 1 (up) ξ̇₁ r/u".into(),
                scale(column(&resp, "flywheel_up_rad_s")?, 1.0),
            ),
            (
                "flywheel 2 (down) −ξ̇₂ r/u".into(),
                scale(column(&resp, "flywheel_down_rad_s")?, -1.0),
            ),
        ],
        scaling: format!("r_pin/u = {r} m / {u}"),
        freewheel_share: s.freewheel_share.unwrap_or(0.0),
        speed_limit: limit * r / u,
        brake_kw: window(column(&resp, "p_brake")?)
            .into_iter()
            .map(|p| p / 1e3)
            .collect(),
        curtailed_energy_j: s.curtailed_energy_j.unwrap_or(0.0),
        time_at_speed_limit_s: s.time_at_speed_limit_s.unwrap_or(0.0),
    };
    Ok(Reproduced {
        record,
        headline: format!(
            "thesis PTO, latching, H {height} m, T {period} s: mean power {:.1} kW mechanical, {:.1} kW electrical, {:.0} % of it drawn from free-spinning flywheels; peak heave velocity {:.2} m/s; latched {:.0} %; slack {:.1} %; at the speed limit {:.1} s, {:.1} MJ curtailed; {}",
            s.mean_power_mech_w / 1e3,
            s.mean_power_elec_w.unwrap_or(f64::NAN) / 1e3,
            100.0 * s.freewheel_share.unwrap_or(0.0),
            s.peak_velocity_m_per_s,
            100.0 * s.latched_fraction,
            100.0 * s.slack_fraction.unwrap_or(0.0),
            s.time_at_speed_limit_s.unwrap_or(0.0),
            s.curtailed_energy_j.unwrap_or(0.0) / 1e6,
            match s.settled {
                Some(true) => "settled",
                Some(false) => "NOT settled",
                None => "settling not judged",
            }
        ),
    })
}
