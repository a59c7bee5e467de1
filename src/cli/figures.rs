//! `wecstudy figures [--out results/figures] [--only 2.6,4.5] [--quick]`: the thesis's figures
//! reproduced on the built-in buoy.
//!
//! ```text
//! wecstudy figures                         # every figure into results/figures/
//! wecstudy figures --out results/gallery   # the README gallery
//! wecstudy figures --only 2.6 --quick      # one figure from a short record
//! ```
//!
//! Each figure is computed by the library (waves, radiation, simulation) and drawn by
//! [`crate::figures::thesis`]; each is written as PNG, SVG and the CSV of its data, and its
//! headline number is printed. `--quick` shortens the records (the figures keep their layout;
//! the numbers are then less converged) — the tests use it.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::control::{Strategy, ThresholdRule};
use crate::figures::thesis::{
    self, ControlComparison, DrivetrainVelocities, HeaveCase, PowerCurves, RadiationForces,
    SpectrumRecord, ToleranceStudy,
};
use crate::hydro::HydroData;
use crate::radiation::{FitOptions, heave_radiation_forces};
use crate::simulation::config::{DeviceConfig, IdealPtoConfig, PtoConfig, SimulationConfig};
use crate::simulation::tolerance::tolerance_study;
use crate::simulation::{Model, Response};
use crate::waves::{Discretisation, Normalisation, SeaState, Spectrum, SpectrumShape};
use crate::{Error, Result};

/// Arguments of `wecstudy figures`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// Folder the figures are written to.
    #[arg(long, default_value = "results/figures")]
    pub out: PathBuf,
    /// Only these figures, by thesis number (e.g. `2.6,4.5`); all by default.
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
    /// Short records and coarse sweeps, for tests and previews.
    #[arg(long)]
    pub quick: bool,
}

/// One figure written.
#[derive(Debug, Clone)]
pub struct Made {
    /// Thesis number, e.g. `2.6`.
    pub id: &'static str,
    /// The headline number(s) of the figure, one line.
    pub headline: String,
    /// The files written (PNG, SVG, CSV).
    pub files: Vec<PathBuf>,
}

/// The figures this build can draw, by thesis number.
pub const FIGURES: &[(&str, &str)] = &[
    (
        "2.6",
        "JONSWAP spectrum Hs = 2.26 m, Te = 8 s, and an elevation record",
    ),
    (
        "4.1",
        "heave of the buoy alone, regular and irregular, with η",
    ),
    (
        "4.2",
        "heave with phase control, regular and irregular, with η",
    ),
    (
        "4.3",
        "oscillator and scaled flywheel velocities, phase control, thesis PTO",
    ),
    (
        "4.4",
        "RMS error of the heave velocity and run time against tolerance",
    ),
    (
        "4.5",
        "heave radiation force: 2-state vs high-order state space vs direct convolution",
    ),
    (
        "4.6",
        "heave with and without phase control on the thesis PTO, mean electrical powers in the legend",
    ),
    (
        "4.7",
        "mean power against T (H = 2 m) and H (T = 8 s): optimal linear damping vs phase control",
    ),
];

/// What the figures share: the built-in buoy's model, built once on first use.
#[derive(Default)]
pub struct Context {
    model: std::sync::OnceLock<Model>,
}

impl Context {
    /// The default device (built-in buoy, ideal PTO, heave) ready to simulate.
    pub fn model(&self) -> Result<&Model> {
        if let Some(m) = self.model.get() {
            return Ok(m);
        }
        let m = Model::load(&DeviceConfig::default())?;
        Ok(self.model.get_or_init(|| m))
    }
}

type Maker = fn(&Args, &Context) -> Result<Made>;

fn maker(id: &str) -> Option<Maker> {
    match id {
        "2.6" => Some(fig_2_6),
        "4.1" => Some(fig_4_1),
        "4.2" => Some(fig_4_2),
        "4.3" => Some(fig_4_3),
        "4.4" => Some(fig_4_4),
        "4.5" => Some(fig_4_5),
        "4.6" => Some(fig_4_6),
        "4.7" => Some(fig_4_7),
        _ => None,
    }
}

/// Draws the selected figures (all when `args.only` is empty) and returns what was written;
/// with all figures, also writes the gallery index `README.md` beside them.
pub fn make(args: &Args) -> Result<Vec<Made>> {
    let ids: Vec<&str> = if args.only.is_empty() {
        FIGURES.iter().map(|f| f.0).collect()
    } else {
        args.only
            .iter()
            .map(|s| s.trim().trim_start_matches("fig").trim_start_matches('.'))
            .collect()
    };
    let mut makers = Vec::new();
    for id in &ids {
        let m = maker(id).ok_or_else(|| {
            let known: Vec<&str> = FIGURES.iter().map(|f| f.0).collect();
            Error::invalid(
                "--only",
                format!("no figure `{id}` (this build draws {})", known.join(", ")),
            )
        })?;
        makers.push(m);
    }
    let ctx = Context::default();
    let made = makers
        .iter()
        .map(|m| m(args, &ctx))
        .collect::<Result<Vec<_>>>()?;
    if args.only.is_empty() {
        write_index(args, &made)?;
    }
    Ok(made)
}

/// Runs `wecstudy figures`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let start = Instant::now();
    let made = make(args)?;
    for m in &made {
        println!("fig {}: {}", m.id, m.headline);
    }
    let n: usize = made.iter().map(|m| m.files.len()).sum();
    println!(
        "wrote {n} files to {} in {:.1} s",
        args.out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Writes `README.md` in the output folder: each figure with its headline, image and data.
fn write_index(args: &Args, made: &[Made]) -> Result<PathBuf> {
    let mut md = String::from(
        "# The thesis's figures, reproduced on the built-in buoy\n\n\
         Generated by `wecstudy figures",
    );
    if args.out != Path::new("results/figures") {
        md.push_str(&format!(" --out {}", args.out.display()));
    }
    if args.quick {
        md.push_str(" --quick");
    }
    md.push_str(
        "` (from a checkout: `cargo run --release -- figures ...`); do not edit by hand.\n\
         Each figure is a PNG, an SVG and the CSV of the data drawn. The headline numbers are\n\
         those printed by the command. Device: `DeviceConfig::default()` (built-in buoy, heave,\n\
         ideal PTO); latching uses the thesis's threshold rule [2.60].\n",
    );
    if args.out.join("north_sea").is_dir() {
        md.push_str(
            "\nPower matrices, capture widths, the latching / damping ratio and the AEP contributions\n\
             of the `studies/north_sea.toml` sweep are in [north_sea/](north_sea/README.md).\n",
        );
    }
    if args.out.join("north_sea_thesis_pto").is_dir() {
        md.push_str(
            "The same study on the thesis's PTO (`studies/north_sea_thesis_pto.toml`) is in\n\
             [north_sea_thesis_pto/](north_sea_thesis_pto/README.md).\n",
        );
    }
    for m in made {
        let title = FIGURES.iter().find(|f| f.0 == m.id).map_or("", |f| f.1);
        md.push_str(&format!(
            "\n## Figure {}: {title}\n\n{}\n\n",
            m.id, m.headline
        ));
        let name = |ext: &str| {
            m.files
                .iter()
                .find(|f| f.extension().is_some_and(|e| e == ext))
                .and_then(|f| f.file_name())
                .map(|n| n.to_string_lossy().into_owned())
        };
        if let (Some(png), Some(svg), Some(csv)) = (name("png"), name("svg"), name("csv")) {
            md.push_str(&format!(
                "![Figure {}]({png})\n\n[SVG]({svg}) · [data (CSV)]({csv})\n",
                m.id
            ));
        }
    }
    let path = args.out.join("README.md");
    std::fs::write(&path, md).map_err(|e| Error::file(path.display(), e))?;
    Ok(path)
}

/// Fig. 2.6: the JONSWAP spectrum of the thesis's design sea state and one elevation record.
fn fig_2_6(args: &Args, _ctx: &Context) -> Result<Made> {
    let (hs, te, gamma, seed) = (2.26, 8.0, 3.3, 1);
    let shape = SpectrumShape::jonswap(gamma);
    let spectrum = Spectrum::from_te(shape.clone(), hs, te, Normalisation::Exact)?;
    let omega: Vec<f64> = (0..=600).map(|i| 0.2 + 2.0 * i as f64 / 600.0).collect();
    let density: Vec<f64> = omega.iter().map(|w| spectrum.density(*w)).collect();
    let duration = if args.quick { 100.0 } else { 200.0 };
    let sea = SeaState::irregular(shape, hs, te);
    // a band well beyond the spectrum's energy (0.2–4 rad/s holds all but ~1e-4 of m0)
    let d = sea.components((0.2, 4.0), &Discretisation::new(duration, seed))?;
    let dt = 0.1;
    let n = (duration / dt).round() as usize;
    let t: Vec<f64> = (0..=n).map(|i| i as f64 * dt).collect();
    let eta: Vec<f64> = t
        .iter()
        .map(|t| d.components.elevation_direct(*t))
        .collect();
    let files = thesis::fig_2_6(
        &SpectrumRecord {
            hs,
            te,
            tp: spectrum.tp(),
            shape: format!("JONSWAP γ = {gamma}"),
            omega,
            density,
            t,
            eta: eta.clone(),
            seed,
        },
        &args.out,
    )?;
    let rms = (eta.iter().map(|e| e * e).sum::<f64>() / eta.len() as f64).sqrt();
    Ok(Made {
        id: "2.6",
        headline: format!(
            "Tp = {:.2} s (Te/Tp = {:.3}); {} components: Hm0 = {:.3} m, Te = {:.2} s; record 4·rms(η) = {:.2} m over {duration} s",
            spectrum.tp(),
            te / spectrum.tp(),
            d.components.len(),
            d.components.hm0(),
            d.components.te(),
            4.0 * rms
        ),
        files,
    })
}

/// A latched-like heave velocity history: from rest, strokes of `stroke_s` seconds (half-sine
/// velocity, `travel_m` metres each, alternating up and down) released every `every_s`
/// seconds, held still in between — the broadband motion latching produces, and a hard
/// case for a low-order radiation model.
pub fn latched_velocity(
    dt: f64,
    duration: f64,
    stroke_s: f64,
    every_s: f64,
    travel_m: f64,
) -> Vec<f64> {
    let n = (duration / dt).round() as usize + 1;
    let peak = std::f64::consts::FRAC_PI_2 * travel_m / stroke_s;
    (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            let k = (t / every_s).floor();
            let local = t - k * every_s;
            let sign = if (k as i64) % 2 == 0 { 1.0 } else { -1.0 };
            if local < stroke_s {
                sign * peak * (std::f64::consts::PI * local / stroke_s).sin()
            } else {
                0.0
            }
        })
        .collect()
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

/// Fig. 4.5: the heave radiation force of the built-in buoy for a latched-like motion, by
/// the thesis's 2-state model, the automatically selected order, and direct convolution.
fn fig_4_5(args: &Args, _ctx: &Context) -> Result<Made> {
    let hydro = HydroData::builtin()?;
    let dt = 0.02;
    let duration = if args.quick { 24.0 } else { 40.0 };
    // strokes of 1.4 s (about half the built-in buoy's natural period in heave) every 4 s
    // (half of T = 8 s), 3.2 m each: the amplitude and speed of the thesis's fig. 4.6
    let (stroke, every, travel) = (1.4, 4.0, 3.2);
    let v = latched_velocity(dt, duration, stroke, every, travel);
    // the high-order model at R² ≥ 0.999 on K (the thesis compared 2 states with 21)
    let opts = FitOptions {
        r2_target: 0.999,
        ..FitOptions::default()
    };
    let f = heave_radiation_forces(&hydro, dt, &v, 2, &opts)?;
    let low = format!(
        "{}-state fit (R² of K = {:.3})",
        f.low_fit.order, f.low_fit.r2_k
    );
    let high = format!(
        "{}-state fit (R² of K = {:.3})",
        f.high_fit.order, f.high_fit.r2_k
    );
    let files = thesis::fig_4_5(
        &RadiationForces {
            motion: format!(
                "Latched-like heave motion: {travel} m strokes of {stroke} s every {every} s, from rest"
            ),
            t: f.t.clone(),
            models: vec![(low, f.low_order.clone()), (high, f.high_order.clone())],
            exact: f.convolution.clone(),
        },
        &args.out,
    )?;
    let err = |m: &[f64]| {
        let e: Vec<f64> = m.iter().zip(&f.convolution).map(|(a, b)| a - b).collect();
        rms(&e) / rms(&f.convolution)
    };
    Ok(Made {
        id: "4.5",
        headline: format!(
            "RMS error relative to the convolution's RMS ({:.0} kN): {}-state {:.1} %, {}-state {:.2} %",
            rms(&f.convolution) / 1e3,
            f.low_fit.order,
            100.0 * err(&f.low_order),
            f.high_fit.order,
            100.0 * err(&f.high_order)
        ),
        files,
    })
}

/// The thesis's design sea state: H (or Hs) = 2.26 m, T (or Te) = 8 s.
const H_DESIGN: f64 = 2.26;
const T_DESIGN: f64 = 8.0;

fn regular(h: f64, t: f64) -> SeaState {
    SeaState::Regular {
        height: h,
        period: t,
    }
}

fn irregular(hs: f64, te: f64) -> SeaState {
    SeaState::irregular(SpectrumShape::jonswap(3.3), hs, te)
}

fn latching() -> Strategy {
    Strategy::LatchThreshold {
        threshold_m: None,
        rule: ThresholdRule::Thesis,
        damping_n_s_per_m: None,
    }
}

/// A run of `duration` s with a 20 s ramp, averaged after `transient` s, series at 0.1 s.
fn run_config(duration: f64, transient: f64, keep_series: bool) -> SimulationConfig {
    SimulationConfig {
        duration_s: duration,
        ramp_s: 20.0,
        transient_s: transient,
        output_dt_s: 0.1,
        keep_series,
        ..SimulationConfig::default()
    }
}

/// The model with its PTO replaced (same hydrodynamics and radiation fit).
fn with_pto(model: &Model, pto: IdealPtoConfig) -> Model {
    let mut m = model.clone();
    m.device.pto = PtoConfig::Ideal(pto);
    m
}

fn column(r: &Response, name: &str) -> Result<Vec<f64>> {
    r.series
        .as_ref()
        .and_then(|s| s.column(name))
        .map(|c| c.to_vec())
        .ok_or_else(|| Error::numerical(format!("the run returned no `{name}` series")))
}

fn checked(r: Response, what: &str) -> Result<Response> {
    if r.outcome.status.is_success() {
        Ok(r)
    } else {
        Err(Error::numerical(format!(
            "{what}: {}",
            r.summary.status_detail
        )))
    }
}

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

fn record_length(args: &Args) -> f64 {
    if args.quick { 60.0 } else { 160.0 }
}

/// Fig. 4.1: the buoy alone (no PTO force, no control) in the design sea states.
fn fig_4_1(args: &Args, ctx: &Context) -> Result<Made> {
    let alone = with_pto(
        ctx.model()?,
        IdealPtoConfig {
            damping_n_s_per_m: 0.0,
            stiffness_n_per_m: 0.0,
        },
    );
    let d = record_length(args);
    let cfg = run_config(d, d / 2.0, true);
    let (reg, rr) = heave_case(
        &alone,
        &regular(H_DESIGN, T_DESIGN),
        &Strategy::None,
        &cfg,
        format!("Regular wave H = {H_DESIGN} m, T = {T_DESIGN} s"),
    )?;
    let (irr, ri) = heave_case(
        &alone,
        &irregular(H_DESIGN, T_DESIGN),
        &Strategy::None,
        &cfg,
        format!(
            "Irregular sea (JONSWAP) Hs = {H_DESIGN} m, Te = {T_DESIGN} s, seed {}",
            cfg.seed
        ),
    )?;
    let files = thesis::fig_4_1(&[reg, irr], &args.out)?;
    Ok(Made {
        id: "4.1",
        headline: format!(
            "buoy alone: regular heave amplitude {:.2} m (wave amplitude {:.2} m), peak velocity {:.2} m/s; irregular std {:.2} m; T_N = {:.2} s",
            rr.summary.heave_amplitude_m,
            H_DESIGN / 2.0,
            rr.summary.peak_velocity_m_per_s,
            ri.summary.heave_std_m,
            rr.summary.natural_period_s
        ),
        files,
    })
}

/// Fig. 4.2: heave with latching phase control (thesis threshold [2.60], default PTO damping).
fn fig_4_2(args: &Args, ctx: &Context) -> Result<Made> {
    let model = ctx.model()?;
    let d = record_length(args);
    let cfg = run_config(d, d / 2.0, true);
    let (reg, rr) = heave_case(
        model,
        &regular(H_DESIGN, T_DESIGN),
        &latching(),
        &cfg,
        format!("Regular wave H = {H_DESIGN} m, T = {T_DESIGN} s"),
    )?;
    let (irr, ri) = heave_case(
        model,
        &irregular(H_DESIGN, T_DESIGN),
        &latching(),
        &cfg,
        format!(
            "Irregular sea (JONSWAP) Hs = {H_DESIGN} m, Te = {T_DESIGN} s, seed {}",
            cfg.seed
        ),
    )?;
    let files = thesis::fig_4_2(&[reg, irr], &args.out)?;
    Ok(Made {
        id: "4.2",
        headline: format!(
            "latching (threshold {:.2} m): regular amplitude {:.2} m, latched {:.0} % of the time, {:.1} kW; irregular {:.1} kW",
            rr.summary.threshold_m.unwrap_or(f64::NAN),
            rr.summary.heave_amplitude_m,
            100.0 * rr.summary.latched_fraction,
            rr.summary.mean_power_mech_w / 1e3,
            ri.summary.mean_power_mech_w / 1e3
        ),
        files,
    })
}

/// Fig. 4.4: the tolerance study (phase control, regular and irregular), reference atol 1e-10.
fn fig_4_4(args: &Args, ctx: &Context) -> Result<Made> {
    let model = ctx.model()?;
    let d = if args.quick { 40.0 } else { 120.0 };
    let base = run_config(d, d / 2.0, true);
    let atols: Vec<f64> = if args.quick {
        vec![1e-3, 1e-5, 1e-7]
    } else {
        (3..=9).map(|k| 10f64.powi(-k)).collect()
    };
    let reference = 1e-10;
    let strategy = latching();
    let reg_sea = regular(H_DESIGN, T_DESIGN);
    let irr_sea = irregular(H_DESIGN, T_DESIGN);
    let reg = tolerance_study(&base, &atols, reference, |c| {
        model.simulate(&reg_sea, &strategy, c)
    })?;
    let irr = tolerance_study(&base, &atols, reference, |c| {
        model.simulate(&irr_sea, &strategy, c)
    })?;
    let files = thesis::fig_4_4(
        &ToleranceStudy {
            atol: atols.clone(),
            rms_regular: reg.iter().map(|p| p.rms_velocity_error).collect(),
            rms_irregular: irr.iter().map(|p| p.rms_velocity_error).collect(),
            time_regular: reg.iter().map(|p| p.wall_time_s).collect(),
            time_irregular: irr.iter().map(|p| p.wall_time_s).collect(),
            reference: format!("atol {reference:.0e}, rtol {:.0e}", reference / 10.0),
            duration: d,
        },
        &args.out,
    )?;
    let at = |pts: &[crate::simulation::tolerance::TolerancePoint], a: f64| {
        pts.iter()
            .find(|p| (p.atol / a - 1.0).abs() < 1e-9)
            .copied()
    };
    let thesis_point = at(&reg, 1e-5).or_else(|| reg.first().copied());
    // The same switching sequence at every tolerance (the integrator's switch rates)?
    let same_events = |pts: &[crate::simulation::tolerance::TolerancePoint]| {
        pts.iter().all(|p| p.events == pts[0].events)
    };
    let headline = match thesis_point {
        Some(p) => format!(
            "regular, atol {:e} (the thesis's atol): RMS error {:.2e} m/s ({:.1e} of RMS q̇₃), {} steps, {:.2} ms wall; irregular at the same atol {:.2e} m/s; {}",
            p.atol,
            p.rms_velocity_error,
            p.rms_velocity_error / p.rms_velocity,
            p.steps,
            1e3 * p.wall_time_s,
            at(&irr, p.atol).map_or(f64::NAN, |q| q.rms_velocity_error),
            if same_events(&reg) && same_events(&irr) {
                "every tolerance takes the same latch and release events".to_string()
            } else {
                format!(
                    "event counts differ between tolerances (regular {:?}, irregular {:?})",
                    reg.iter().map(|p| p.events).collect::<Vec<_>>(),
                    irr.iter().map(|p| p.events).collect::<Vec<_>>()
                )
            }
        ),
        None => "no tolerance studied".to_string(),
    };
    Ok(Made {
        id: "4.4",
        headline,
        files,
    })
}

/// Fig. 4.6: heave with the PTO engaged, without control and with latching, regular design wave.
fn fig_4_6(args: &Args, _ctx: &Context) -> Result<Made> {
    // The thesis's figure is of its own PTO (electrical power, 170 kW / 9 kW).
    let device = DeviceConfig {
        pto: PtoConfig::Thesis(crate::pto::thesis::ThesisPtoConfig::default()),
        ..DeviceConfig::default()
    };
    let model = Model::load(&device)?;
    let d = record_length(args);
    let cfg = run_config(d, d / 2.0, true);
    let sea = regular(H_DESIGN, T_DESIGN);
    let without = checked(model.simulate(&sea, &Strategy::None, &cfg)?, "no control")?;
    let with = checked(model.simulate(&sea, &latching(), &cfg)?, "phase control")?;
    let elec = |s: &crate::simulation::Summary| s.mean_power_elec_w.unwrap_or(f64::NAN);
    let files = thesis::fig_4_6(
        &ControlComparison {
            sea: format!("regular wave H = {H_DESIGN} m, T = {T_DESIGN} s (thesis PTO)"),
            t: column(&with, "t")?,
            heave_without: column(&without, "q_heave")?,
            heave_with: column(&with, "q_heave")?,
            velocity_without: column(&without, "v_heave")?,
            velocity_with: column(&with, "v_heave")?,
            power_without: elec(&without.summary),
            power_with: elec(&with.summary),
            power_kind: "electrical".into(),
        },
        &args.out,
    )?;
    let (a, b) = (&without.summary, &with.summary);
    Ok(Made {
        id: "4.6",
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
        files,
    })
}

fn damping_of(model: &Model) -> f64 {
    match &model.device.pto {
        PtoConfig::Ideal(p) => p.damping_n_s_per_m,
        PtoConfig::Thesis(_) => 0.0,
    }
}

/// The best mean power over the linear damping coefficient, tuned as a study tunes it
/// (`study::tuning::maximise`: Brent's method on ln B) in [1 kN·s/m, 10 MN·s/m].
/// Returns (power, damping).
fn optimal_damping(
    model: &Model,
    sea: &SeaState,
    cfg: &SimulationConfig,
    evaluations: usize,
) -> Result<(f64, f64)> {
    let spec = crate::study::tuning::TuneSpec {
        lower: 1e3,
        upper: 1e7,
        log: true,
        max_evaluations: evaluations.max(3),
        tolerance: 1e-3,
    };
    let best = crate::study::tuning::maximise(&spec, |damping_n_s_per_m| {
        let s = Strategy::LinearDamping { damping_n_s_per_m };
        let r = checked(model.simulate(sea, &s, cfg)?, "linear damping")?;
        Ok((r.summary.mean_power_mech_w, ()))
    })?;
    Ok((best.power, best.param))
}

/// Latching with its threshold (0 … 1.2 H/2) and damping (10⁴ … 10⁷ N·s/m) tuned jointly
/// for the highest mean power (the study's Nelder–Mead); returns that power, W.
fn tuned_latching(
    model: &Model,
    sea: &SeaState,
    cfg: &SimulationConfig,
    evaluations: usize,
) -> Result<f64> {
    use crate::study::tuning::{JointSpec, TuneSpec, maximise_joint};
    let SeaState::Regular { height, .. } = *sea else {
        return Err(crate::Error::invalid("sea", "fig. 4.7 runs regular waves"));
    };
    let axis = |lower, upper, log| TuneSpec {
        lower,
        upper,
        log,
        max_evaluations: evaluations,
        tolerance: 1e-3,
    };
    let spec = JointSpec {
        axes: [axis(0.0, 0.6 * height, false), axis(1e4, 1e7, true)],
        start: [0.3 * height, damping_of(model)],
        max_evaluations: evaluations.max(4),
        tolerance: 1e-3,
    };
    let best = maximise_joint(&spec, |threshold, damping| {
        let s = Strategy::LatchThreshold {
            threshold_m: Some(threshold),
            rule: ThresholdRule::Thesis,
            damping_n_s_per_m: Some(damping),
        };
        let r = checked(model.simulate(sea, &s, cfg)?, "tuned phase control")?;
        Ok((r.summary.mean_power_mech_w, ()))
    })?;
    Ok(best.power)
}

/// Fig. 4.7: mean mechanical power in regular waves against T (H = 2 m) and H (T = 8 s):
/// optimal linear damping, latching by the thesis's rule [2.60], and latching tuned.
fn fig_4_7(args: &Args, ctx: &Context) -> Result<Made> {
    let model = ctx.model()?;
    let (periods, heights, evals, d): (Vec<f64>, Vec<f64>, usize, f64) = if args.quick {
        (vec![6.0, 10.0], vec![1.0, 3.0], 4, 60.0)
    } else {
        (
            (5..=12).map(|t| t as f64).collect(),
            vec![0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5],
            12,
            100.0,
        )
    };
    let (h_fixed, t_fixed) = (2.0, 8.0);
    let cfg = run_config(d, d / 2.0, false);
    let run = |sea: SeaState| -> Result<(f64, f64, f64)> {
        let (pd, _) = optimal_damping(model, &sea, &cfg, evals)?;
        let pl = checked(model.simulate(&sea, &latching(), &cfg)?, "phase control")?
            .summary
            .mean_power_mech_w;
        let pj = tuned_latching(model, &sea, &cfg, 3 * evals)?;
        Ok((pd, pl, pj))
    };
    let by_t: Vec<(f64, f64, f64)> = periods
        .iter()
        .map(|t| run(regular(h_fixed, *t)))
        .collect::<Result<_>>()?;
    let by_h: Vec<(f64, f64, f64)> = heights
        .iter()
        .map(|h| run(regular(*h, t_fixed)))
        .collect::<Result<_>>()?;
    let files = thesis::fig_4_7(
        &PowerCurves {
            height: h_fixed,
            periods: periods.clone(),
            damping_vs_period: by_t.iter().map(|p| p.0).collect(),
            phase_vs_period: by_t.iter().map(|p| p.1).collect(),
            tuned_vs_period: by_t.iter().map(|p| p.2).collect(),
            period: t_fixed,
            heights: heights.clone(),
            damping_vs_height: by_h.iter().map(|p| p.0).collect(),
            phase_vs_height: by_h.iter().map(|p| p.1).collect(),
            tuned_vs_height: by_h.iter().map(|p| p.2).collect(),
            waves: format!(
                "regular waves; [2.60] latching at {:.0} kN·s/m",
                damping_of(model) / 1e3
            ),
        },
        &args.out,
    )?;
    let range = |f: fn(&(f64, f64, f64)) -> f64| {
        let r: Vec<f64> = by_t.iter().chain(&by_h).map(f).collect();
        let max = r.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (r.iter().copied().fold(f64::INFINITY, f64::min), max)
    };
    let (min, max) = range(|p| p.1 / p.0);
    let (tmin, tmax) = range(|p| p.2 / p.0);
    let (k, _) = periods
        .iter()
        .enumerate()
        .fold((0, f64::INFINITY), |acc, (i, t)| {
            if (t - t_fixed).abs() < acc.1 {
                (i, (t - t_fixed).abs())
            } else {
                acc
            }
        });
    Ok(Made {
        id: "4.7",
        headline: format!(
            "phase control / optimal linear damping: [2.60] {min:.2} … {max:.2}, tuned {tmin:.2} … {tmax:.2}; at H = {h_fixed} m, T = {} s: {:.1} ([2.60]), {:.1} (tuned) vs {:.1} kW",
            periods[k],
            by_t[k].1 / 1e3,
            by_t[k].2 / 1e3,
            by_t[k].0 / 1e3
        ),
        files,
    })
}

/// Fig. 4.3: the thesis PTO under latching in the design regular wave: the oscillator's
/// velocity and each flywheel's speed scaled to the oscillator's (ξ̇ r_pin / u), which meet
/// while that flywheel's clutch is engaged.
fn fig_4_3(args: &Args, _ctx: &Context) -> Result<Made> {
    let pto = crate::pto::thesis::ThesisPtoConfig::default();
    let (r, u) = (pto.r_pin_m, pto.gear_ratio);
    let device = DeviceConfig {
        pto: PtoConfig::Thesis(pto),
        ..DeviceConfig::default()
    };
    let model = Model::load(&device)?;
    let d = if args.quick { 60.0 } else { 200.0 };
    let cfg = run_config(d, d / 2.0, true);
    let sea = regular(H_DESIGN, T_DESIGN);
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
    let files = thesis::fig_4_3(
        &DrivetrainVelocities {
            sea: format!(
                "regular wave H = {H_DESIGN} m, T = {T_DESIGN} s, t ≥ {} s",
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
            freewheel_share: resp.summary.freewheel_share.unwrap_or(0.0),
        },
        &args.out,
    )?;
    let s = &resp.summary;
    Ok(Made {
        id: "4.3",
        headline: format!(
            "thesis PTO, latching: mean power {:.1} kW mechanical, {:.1} kW electrical, {:.0} % of it drawn from free-spinning flywheels; peak heave velocity {:.2} m/s; latched {:.0} %; slack {:.1} %",
            s.mean_power_mech_w / 1e3,
            s.mean_power_elec_w.unwrap_or(f64::NAN) / 1e3,
            100.0 * s.freewheel_share.unwrap_or(0.0),
            s.peak_velocity_m_per_s,
            100.0 * s.latched_fraction,
            100.0 * s.slack_fraction.unwrap_or(0.0)
        ),
        files,
    })
}
