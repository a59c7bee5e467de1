//! `wecstudy simulate <STUDY>`: one run of a study's device in one sea state, its time
//! series to Parquet and a printed summary.
//!
//! ```text
//! wecstudy simulate study.toml --height 2.26 --period 8 --strategy latch_threshold --out run.parquet
//! wecstudy simulate study.toml --hs 2.26 --te 8 --strategy linear_damping --param damping_n_s_per_m=3e5
//! wecstudy simulate study.toml --hs 2 --te 9 --param simulation.duration_s=1200 --param device.drag.cd.heave=0.4
//! ```
//!
//! The study file's `[device]` table is a [`DeviceConfig`](crate::simulation::config::DeviceConfig), `[simulation]` a
//! [`SimulationConfig`]; an optional `[control]` table (a [`Strategy`], `kind = …`) and an
//! optional `[sea]` table (a [`SeaState`]) are used when the command line does not give
//! them. Other tables (the study's grids, …) are ignored here. `--param key=value` sets
//! `control.key` for a bare key, or any dotted path (`simulation.duration_s`,
//! `device.pto.damping_n_s_per_m`); the value is read as TOML (a number, `true`, a string).
//!
//! Parquet columns: `t`, `eta`, `q_<dof>`, `v_<dof>`, `f_exc_<dof>`, `f_hst_<dof>`,
//! `f_rad_<dof>`, `f_drag_<dof>`, `f_pto_heave`, `f_latch_heave`, `latched` (0/1),
//! `p_pto` (W) and the cumulative energies `w_exc`, `w_rad`, `w_drag`, `w_pto` (J).

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;

use crate::control::Strategy;
use crate::simulation::case::{Case, Setting};
use crate::simulation::config::SimulationConfig;
use crate::simulation::response::{ENERGY_RESIDUAL_LIMIT, energy_balance_closes};
use crate::simulation::run::SETTLE_TOLERANCE;
use crate::simulation::{Model, Response};
use crate::waves::{SeaState, SpectrumShape};

/// Arguments of `wecstudy simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The study file (TOML with `[device]` and `[simulation]`, optionally `[control]`, `[sea]`).
    pub study: PathBuf,
    /// Significant wave height Hs of an irregular (JONSWAP) sea, m (with --te).
    #[arg(long, requires = "te", conflicts_with_all = ["height", "period"])]
    pub hs: Option<f64>,
    /// Energy period Te of an irregular sea, s (with --hs).
    #[arg(long, requires = "hs")]
    pub te: Option<f64>,
    /// JONSWAP peak enhancement γ of the irregular sea (1 = Pierson–Moskowitz).
    #[arg(long, default_value_t = 3.3)]
    pub gamma: f64,
    /// Height H of a regular wave, m (with --period).
    #[arg(long, requires = "period")]
    pub height: Option<f64>,
    /// Period T of a regular wave, s (with --height).
    #[arg(long, requires = "height")]
    pub period: Option<f64>,
    /// Control: none, linear_damping, latch_threshold, latch_duration (default: the file's, else latch_threshold).
    #[arg(long)]
    pub strategy: Option<String>,
    /// key=value settings (bare key: the strategy's, e.g. threshold_m=0.4; or a dotted path).
    #[arg(long = "param", value_name = "KEY=VALUE")]
    pub params: Vec<String>,
    /// Parquet file for the time series.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Wave heading, degrees (sets `device.heading_deg`: one of the data's headings).
    #[arg(long)]
    pub heading: Option<f64>,
}

/// Runs `wecstudy simulate`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    // Before the run: a folder cannot take the file (the temporary file would be left).
    if let Some(out) = args.out.as_ref().filter(|o| o.is_dir()) {
        anyhow::bail!(
            "{}: `--out` is a folder: give the Parquet file's name (e.g. {})",
            out.display(),
            out.join("run.parquet").display()
        );
    }
    let file = args.study.display().to_string();
    let text =
        std::fs::read_to_string(&args.study).with_context(|| format!("{file}: cannot read"))?;
    let (case, sea) = prepare(args, &text)?;
    let (model, resp) = case.run(&sea)?;
    print!(
        "{}",
        report(&model, &sea, &case.strategy, &case.simulation, &resp)
    );
    if !resp.outcome.status.is_success() {
        // No time series of a run that did not finish: a partial file would read as a result.
        anyhow::bail!(
            "the integration did not finish: {}{}",
            resp.outcome.status,
            args.out
                .as_ref()
                .map(|o| format!(" (nothing written to {})", o.display()))
                .unwrap_or_default()
        );
    }
    if let Some(out) = &args.out {
        let series = resp
            .series
            .as_ref()
            .context("no series kept (simulation.keep_series = false)")?;
        crate::output::write_series(series, out)?;
        println!("time series: {} rows → {}", series.len(), out.display());
    }
    Ok(())
}

/// The case and the sea of `args` with `text` the study file's content (`args.study` names
/// it in errors): the settings of `--strategy`, `--heading` and `--param` applied, the hydro
/// source resolved beside the file, the sea from the arguments or the file's `[sea]`. The one
/// reading of `wecstudy simulate` and the Python binding's `simulate`.
pub fn prepare(args: &Args, text: &str) -> anyhow::Result<(Case, SeaState)> {
    let file = args.study.display().to_string();
    let mut settings = Vec::new();
    if let Some(s) = &args.strategy {
        settings.push(Setting {
            path: "control.kind".into(),
            value: toml::Value::String(s.clone()),
        });
    }
    if let Some(h) = args.heading {
        settings.push(Setting {
            path: "device.heading_deg".into(),
            value: toml::Value::Float(h),
        });
    }
    for p in &args.params {
        settings.push(Setting::parse(p)?);
    }
    let mut case = Case::from_text(text, &file, &settings)?;
    // The same resolution as `sweep`: relative to the study file's folder.
    case.device.hydro = crate::study::resolve_hydro_source(&case.device.hydro, &file)
        .map_err(|e| anyhow::anyhow!("{file}: `device.hydro`: {e}"))?;
    if let Some(m) = &case.device.hull.mesh {
        case.device.hull.mesh = Some(
            crate::simulation::hull::resolve_mesh_path(m, &file)
                .map_err(|e| anyhow::anyhow!("{file}: `device.hull.mesh`: {e}"))?,
        );
    }
    let sea = match (args.hs, args.te, args.height, args.period) {
        (Some(hs), Some(te), _, _) => {
            SeaState::irregular(SpectrumShape::jonswap(args.gamma), hs, te)
        }
        (_, _, Some(height), Some(period)) => SeaState::Regular { height, period },
        _ => case
            .sea
            .clone()
            .context("no sea state: give --hs/--te or --height/--period, or a [sea] table")?,
    };
    Ok((case, sea))
}

/// The printed summary of one run.
pub fn report(
    model: &Model,
    sea: &SeaState,
    strategy: &Strategy,
    cfg: &SimulationConfig,
    r: &Response,
) -> String {
    let s = &r.summary;
    let mut o = String::new();
    let sea_txt = match sea {
        SeaState::Regular { height, period } => format!("regular H = {height} m, T = {period} s"),
        SeaState::Irregular { hs, te, .. } => {
            format!(
                "irregular Hs = {hs} m, Te = {te} s (seed {}, {} s record)",
                cfg.seed, cfg.duration_s
            )
        }
        _ => "measured record".to_string(),
    };
    let _ = writeln!(
        o,
        "device      {} ({} DOFs: {:?}), m = {} kg, T_N = {:.3} s, waves from {}°",
        model.hydro.name,
        model.body.n_dofs(),
        model.device.dofs,
        model.device.mass_kg,
        s.natural_period_s,
        model.hydro.heading_deg
    );
    let orders: Vec<String> = model
        .fit
        .pairs
        .iter()
        .map(|p| p.order.to_string())
        .collect();
    match &model.convolution {
        None => {
            let _ = writeln!(
                o,
                "radiation   state-space, {} states (orders {})",
                model.radiation.n_states(),
                orders.join(", ")
            );
        }
        Some(c) => {
            let _ = writeln!(
                o,
                "radiation   direct convolution, velocity sampled every {} s",
                c.dt()
            );
        }
    }
    let _ = writeln!(o, "fit check   {}", model.fit_check.describe());
    if let Ok(d) = model.device.drag.describe(&model.hydro) {
        let _ = writeln!(o, "drag        {d}");
    }
    let _ = writeln!(o, "sea         {sea_txt}");
    let mut strat = strategy.name().to_string();
    if let Some(t) = s.threshold_m {
        let _ = write!(strat, ", threshold {t:.4} m");
    }
    if let Some(d) = s.latch_duration_s {
        let _ = write!(strat, ", hold {d:.3} s");
    }
    let _ = writeln!(
        o,
        "control     {strat}, PTO damping {:.4e} N·s/m",
        s.pto_damping_n_s_per_m
    );
    let _ = writeln!(
        o,
        "window      {:.1} … {:.1} s",
        s.window_start_s, s.window_end_s
    );
    let _ = writeln!(
        o,
        "mean power  {:.2} kW mechanical (into the PTO), {}",
        s.mean_power_mech_w / 1e3,
        match s.mean_power_elec_w {
            None => "no generator modelled (linear-damping baseline: flywheels off)".to_string(),
            Some(p) if s.max_wire_tension_n.is_none() => {
                format!("{:.2} kW electrical (equal for the ideal PTO)", p / 1e3)
            }
            Some(p) => format!("{:.2} kW electrical", p / 1e3),
        }
    );
    let _ = writeln!(
        o,
        "heave       amplitude {:.3} m, std {:.3} m, max stroke {:.3} m",
        s.heave_amplitude_m, s.heave_std_m, s.max_stroke_m
    );
    let _ = writeln!(o, "velocity    peak {:.3} m/s", s.peak_velocity_m_per_s);
    if let (Some(tension), Some(slack)) = (s.max_wire_tension_n, s.slack_fraction) {
        let _ = writeln!(
            o,
            "wire        max tension {:.1} kN, least taut {:.1} kN, slack {:.1} % of the window, {} retightening impacts",
            tension / 1e3,
            s.min_taut_tension_n.unwrap_or(f64::NAN) / 1e3,
            100.0 * slack,
            s.retightenings.unwrap_or(0)
        );
    }
    if let Some(share) = s.freewheel_share {
        let _ = writeln!(
            o,
            "flywheels   {:.1} % of the generator energy drawn by each generator while its own clutch is free",
            100.0 * share
        );
    }
    if let (Some(curtailed), Some(held)) = (s.curtailed_energy_j, s.time_at_speed_limit_s) {
        let window = (s.window_end_s - s.window_start_s).max(f64::MIN_POSITIVE);
        let limit = match &model.device.pto {
            crate::simulation::PtoConfig::Thesis(p) => p.generator.max_speed(),
            crate::simulation::PtoConfig::Ideal(_) => f64::NAN,
        };
        let _ = writeln!(
            o,
            "drivetrain  speed limit {limit:.1} rad/s: a flywheel held there {held:.2} s of the \
             window, {:.3} MJ curtailed by its brake ({:.2} kW, not converted)",
            curtailed / 1e6,
            curtailed / window / 1e3
        );
    }
    let _ = writeln!(
        o,
        "latching    {} latches, latched {:.1} % of the window",
        s.latches,
        100.0 * s.latched_fraction
    );
    let reentry = match s.reentry_speed_m_per_s {
        Some(v) => format!(", fastest keel re-entry {v:.2} m/s"),
        None => String::new(),
    };
    if s.hydrostatics == "nonlinear" {
        let _ = writeln!(
            o,
            "wetting     nonlinear hydrostatics ({} evaluation): fully submerged {:.2} s, out of the water {:.2} s{reentry}",
            s.hydrostatics_evaluation.unwrap_or("fast"),
            s.submerged_time_s,
            s.emerged_time_s
        );
    } else {
        let _ = writeln!(
            o,
            "validity    linear hydrostatics: fully submerged {:.2} s, out of the water {:.2} s{reentry}",
            s.submerged_time_s, s.emerged_time_s
        );
    }
    let e = &s.energy;
    let _ = writeln!(
        o,
        "energy      W_exc {:.4e} J = ΔE {:.3e} + W_rad {:.4e} + W_drag {:.4e} + W_pto {:.4e} + W_impact {:.3e}; residual {:.2e} of W_pto ({:+.3e} J)",
        e.excitation,
        e.stored_change,
        e.radiation,
        e.drag,
        e.pto,
        e.impulse,
        s.energy_residual,
        e.residual
    );
    if let Some(t) = &r.thesis {
        let a = &t.account;
        let _ = writeln!(
            o,
            "            W_pto = shafts {:.4e} + friction {:.4e} + damping {:.4e} + brake (curtailed) {:.4e}; W_impact = wire retightening {:.4e} + clutch catches and latching {:.4e}",
            a.generator,
            a.friction,
            a.damping,
            a.curtailed,
            a.wire_impacts,
            a.impacts - a.wire_impacts
        );
    }
    if let (Some(settled), Some(m), Some(a)) = (s.settled, s.power_halves_w, s.absorbed_halves_w) {
        let _ = writeln!(
            o,
            "settling    the window's halves: {:.2} / {:.2} kW mechanical, {:.2} / {:.2} kW absorbed; stored energy {:+.2} % of the absorbed: {}",
            m[0] / 1e3,
            m[1] / 1e3,
            a[0] / 1e3,
            a[1] / 1e3,
            100.0 * s.stored_drift.unwrap_or(0.0),
            if settled {
                format!(
                    "settled (within {:.0} %{})",
                    100.0 * SETTLE_TOLERANCE,
                    if r.summary.natural_period_s > 0.0 && matches!(sea, SeaState::Regular { .. }) {
                        ""
                    } else {
                        "; the halves of an irregular record are not judged"
                    }
                )
            } else {
                format!(
                    "NOT settled (apart by more than {:.0} %): the mean power is a transient's; run longer or check the drivetrain's limits",
                    100.0 * SETTLE_TOLERANCE
                )
            }
        );
    }
    let finished = r.outcome.status.is_success();
    if finished && !energy_balance_closes(s.energy_residual) {
        let _ = writeln!(
            o,
            "warning     the energy balance closes only to {:.1e} (> {:.0e}): this is the \
             integration error; tighten simulation.rtol (now {:e})",
            s.energy_residual, ENERGY_RESIDUAL_LIMIT, cfg.rtol
        );
    }
    if !finished {
        let _ = writeln!(o, "warning     {}", failure_advice(model, sea, s));
    }
    for w in model.warnings() {
        let _ = writeln!(o, "warning     {w}");
    }
    let _ = writeln!(
        o,
        "numerics    {}: {} steps ({} rejected), {} events, rtol {:e}, atol {:e}, wall {:.1} ms",
        s.status_detail,
        s.steps,
        s.rejected_steps,
        s.events,
        cfg.rtol,
        cfg.atol,
        s.wall_time_s * 1e3
    );
    o
}

/// What to do about a run that did not finish. An explicit integrator's step is bounded by
/// stability at about the fastest time scale of the system; when the PTO's damping makes that
/// (m + A∞)/B far shorter than the wave period the run is stiff, and a tighter rtol only makes
/// the steps smaller still.
fn failure_advice(model: &Model, sea: &SeaState, s: &crate::simulation::Summary) -> String {
    let k = model.body.heave;
    let inertia = model.body.inertia[(k, k)];
    let b = s.pto_damping_n_s_per_m;
    let period = match sea {
        SeaState::Regular { period, .. } => *period,
        SeaState::Irregular { te, .. } => *te,
        _ => s.natural_period_s,
    };
    let tau = inertia / b;
    if b > 0.0 && tau < 1e-3 * period {
        format!(
            "the run is stiff: the PTO damping {b:.3e} N·s/m relaxes the buoy in (m + A∞)/B = \
             {tau:.2e} s, {:.0e} times shorter than the {period} s wave period, and an explicit \
             integrator's step is bounded by that time scale whatever the tolerance (a tighter \
             rtol does not help); such a damping holds the buoy practically still: use a damping \
             below {:.1e} N·s/m (τ ≥ T/1000), or latching to hold it",
            period / tau,
            1e3 * inertia / period
        )
    } else {
        "the integration did not finish (see `numerics` above): a step size that collapses or a \
         step budget that runs out at an ordinary damping points to an event that chatters or a \
         model out of its domain; check the parameters before the tolerances"
            .to_string()
    }
}
