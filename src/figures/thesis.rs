//! The thesis's figures (chapters 2 and 4), drawn from data computed elsewhere.
//!
//! Each function here is pure apart from writing its figure: it takes the numbers a figure
//! shows (computed by the library's waves, radiation and simulation modules — see
//! `wecstudy figures`) and writes `<stem>.png`, `<stem>.svg` and `<stem>.csv` through the
//! plotting layer. Nothing here simulates anything.
//!
//! ```no_run
//! use wecstudy::figures::thesis::{self, HeaveCase};
//! let t: Vec<f64> = (0..400).map(|i| i as f64 * 0.1).collect();
//! let eta: Vec<f64> = t.iter().map(|t| 1.13 * (std::f64::consts::TAU * t / 8.0).cos()).collect();
//! let case = HeaveCase { title: "Regular wave H = 2.26 m, T = 8 s".into(), t: t.clone(), eta: eta.clone(), heave: eta };
//! thesis::fig_4_1(&[case], std::path::Path::new("results/figures")).unwrap();
//! ```

use std::path::{Path, PathBuf};

use super::line::Legend;
use super::{LineFigure, Panel, Series};
use crate::{Error, Result};

/// Fig. 2.6: a wave spectrum and one elevation record drawn from it.
#[derive(Debug, Clone)]
pub struct SpectrumRecord {
    /// Significant wave height Hs (m).
    pub hs: f64,
    /// Energy period Te (s).
    pub te: f64,
    /// Peak period Tp (s) (from Te through the spectrum's shape).
    pub tp: f64,
    /// Name of the spectral shape, e.g. `JONSWAP γ = 3.3`.
    pub shape: String,
    /// Angular frequencies ω [rad/s].
    pub omega: Vec<f64>,
    /// One-sided spectral density S(ω) [m²·s/rad].
    pub density: Vec<f64>,
    /// Times of the record (s).
    pub t: Vec<f64>,
    /// Surface elevation η(t) at the buoy (m).
    pub eta: Vec<f64>,
    /// Seed of the random phases.
    pub seed: u64,
}

/// Draws fig. 2.6 (spectrum above, elevation below) as `fig2_6_spectrum.*`.
pub fn fig_2_6(d: &SpectrumRecord, dir: &Path) -> Result<Vec<PathBuf>> {
    let fig = LineFigure::new(format!(
        "{} spectrum, Hs = {:.2} m, Te = {:.1} s (Tp = {:.2} s), and an elevation record",
        d.shape, d.hs, d.te, d.tp
    ))
    .panel(
        Panel::new("angular frequency ω [rad/s]", "S(ω) [m²·s/rad]")
            .title("Spectral density")
            .series(Series::line("S(ω)", d.omega.clone(), d.density.clone())),
    )
    .panel(
        Panel::new("time t [s]", "elevation η [m]")
            .title(format!(
                "Elevation at the buoy (random phases, seed {})",
                d.seed
            ))
            .legend(Legend::Hidden)
            .series(Series::line("η", d.t.clone(), d.eta.clone())),
    );
    fig.save(dir, "fig2_6_spectrum")
}

/// A heave record with the surface elevation at the buoy (figs. 4.1 and 4.2).
#[derive(Debug, Clone)]
pub struct HeaveCase {
    /// Panel title: the sea state, e.g. `Regular wave H = 2.26 m, T = 8 s`.
    pub title: String,
    /// Times (s).
    pub t: Vec<f64>,
    /// Surface elevation η at the buoy (m).
    pub eta: Vec<f64>,
    /// Heave displacement of the buoy q₃ (m).
    pub heave: Vec<f64>,
}

fn heave_figure(title: &str, cases: &[HeaveCase], heave_label: &str) -> Result<LineFigure> {
    if cases.is_empty() {
        return Err(Error::invalid(
            "cases",
            format!("`{title}` needs at least one record"),
        ));
    }
    let mut fig = LineFigure::new(title);
    for c in cases {
        fig = fig.panel(
            Panel::new("time t [s]", "η, heave [m]")
                .title(c.title.clone())
                .series(Series::dashed("wave elevation η", c.t.clone(), c.eta.clone()).colour(0))
                .series(Series::line(heave_label, c.t.clone(), c.heave.clone()).colour(1)),
        );
    }
    Ok(fig)
}

/// Draws fig. 4.1 — heave of the buoy alone (no PTO), regular and irregular, with η — as
/// `fig4_1_heave_buoy_alone.*`.
pub fn fig_4_1(cases: &[HeaveCase], dir: &Path) -> Result<Vec<PathBuf>> {
    heave_figure(
        "Heave of the buoy alone (no PTO) and the wave elevation",
        cases,
        "heave q₃ (buoy alone)",
    )?
    .save(dir, "fig4_1_heave_buoy_alone")
}

/// Draws fig. 4.2 — heave with latching phase control, regular and irregular, with η — as
/// `fig4_2_heave_phase_control.*`.
pub fn fig_4_2(cases: &[HeaveCase], dir: &Path) -> Result<Vec<PathBuf>> {
    heave_figure(
        "Heave with latching phase control and the wave elevation",
        cases,
        "heave q₃ (latching)",
    )?
    .save(dir, "fig4_2_heave_phase_control")
}

/// Fig. 4.3: oscillator velocity and flywheel velocities (scaled to the oscillator's).
#[derive(Debug, Clone)]
pub struct DrivetrainVelocities {
    /// Sea state, e.g. `regular wave H = 2.26 m, T = 8 s`.
    pub sea: String,
    /// Times (s).
    pub t: Vec<f64>,
    /// Oscillator velocity ẋ_osc [m/s].
    pub oscillator: Vec<f64>,
    /// Each flywheel's angular velocity times its scale (r_pin / u), in m/s, with its label.
    pub flywheels: Vec<(String, Vec<f64>)>,
    /// How the flywheel speeds were scaled, e.g. `ω_fw · r_pin / u`.
    pub scaling: String,
    /// Share of the generator energy drawn while the clutch was free (section 2.4).
    pub freewheel_share: f64,
}

/// Draws fig. 4.3 as `fig4_3_drivetrain_velocities.*`.
pub fn fig_4_3(d: &DrivetrainVelocities, dir: &Path) -> Result<Vec<PathBuf>> {
    let mut panel = Panel::new("time t [s]", "velocity [m/s]")
        .title(format!(
            "Phase control, {}; flywheels scaled by {}",
            d.sea, d.scaling
        ))
        .series(Series::line("oscillator ẋ_osc", d.t.clone(), d.oscillator.clone()).colour(0));
    for (k, (label, v)) in d.flywheels.iter().enumerate() {
        panel = panel.series(Series::dashed(label.clone(), d.t.clone(), v.clone()).colour(1 + k));
    }
    LineFigure::new(format!(
        "Oscillator and (scaled) flywheel velocities: {:.0} % of the generator energy drawn while free",
        100.0 * d.freewheel_share
    ))
    .panel(panel)
        .save(dir, "fig4_3_drivetrain_velocities")
}

/// Fig. 4.4: accuracy and cost of the integrator against its tolerance.
#[derive(Debug, Clone)]
pub struct ToleranceStudy {
    /// Absolute tolerances studied (rtol = atol / 10, as in the thesis).
    pub atol: Vec<f64>,
    /// RMS error of ẋ_osc against the reference, regular wave [m/s].
    pub rms_regular: Vec<f64>,
    /// RMS error of ẋ_osc against the reference, irregular sea [m/s].
    pub rms_irregular: Vec<f64>,
    /// Wall-clock run time, regular wave (s).
    pub time_regular: Vec<f64>,
    /// Wall-clock run time, irregular sea (s).
    pub time_irregular: Vec<f64>,
    /// The reference tolerance, e.g. `atol 1e-10, rtol 1e-11`.
    pub reference: String,
    /// Simulated duration of each run (s).
    pub duration: f64,
}

/// Draws fig. 4.4 as `fig4_4_tolerance.*` (log–log; run time in ms).
pub fn fig_4_4(d: &ToleranceStudy, dir: &Path) -> Result<Vec<PathBuf>> {
    let ms = |v: &[f64]| v.iter().map(|s| s * 1e3).collect::<Vec<_>>();
    LineFigure::new(format!(
        "Integrator tolerance study: error and cost ({} s runs, reference {})",
        d.duration, d.reference
    ))
    .share_x()
    .panel(
        Panel::new(
            "absolute tolerance atol (rtol = atol/10)",
            "RMS error of the heave velocity [m/s]",
        )
        .log_x()
        .log_y()
        .legend(Legend::LowerRight)
        .series(Series::line_markers(
            "regular wave",
            d.atol.clone(),
            d.rms_regular.clone(),
        ))
        .series(Series::line_markers(
            "irregular sea",
            d.atol.clone(),
            d.rms_irregular.clone(),
        )),
    )
    .panel(
        Panel::new("absolute tolerance atol (rtol = atol/10)", "run time [ms]")
            .log_x()
            .log_y()
            .legend(Legend::UpperRight)
            .series(Series::line_markers(
                "regular wave",
                d.atol.clone(),
                ms(&d.time_regular),
            ))
            .series(Series::line_markers(
                "irregular sea",
                d.atol.clone(),
                ms(&d.time_irregular),
            )),
    )
    .save(dir, "fig4_4_tolerance")
}

/// Fig. 4.5: the heave radiation force from state-space models against the exact convolution.
#[derive(Debug, Clone)]
pub struct RadiationForces {
    /// Sea state or motion that drove the force, for the title.
    pub motion: String,
    /// Times (s).
    pub t: Vec<f64>,
    /// Each approximation's force (N) with its label (e.g. `2-state fit`).
    pub models: Vec<(String, Vec<f64>)>,
    /// The direct convolution of K(t) with the velocity history (N).
    pub exact: Vec<f64>,
}

/// Draws fig. 4.5 as `fig4_5_radiation_force.*` (forces in kN; the lower panel shows each
/// model's difference from the convolution).
pub fn fig_4_5(d: &RadiationForces, dir: &Path) -> Result<Vec<PathBuf>> {
    let kn = |v: &[f64]| v.iter().map(|f| f / 1e3).collect::<Vec<_>>();
    let mut top = Panel::new("time t [s]", "radiation force µ_rad,3 [kN]")
        .title(d.motion.clone())
        .series(
            Series::line("exact convolution", d.t.clone(), kn(&d.exact))
                .colour(7)
                .width(5),
        );
    let mut bottom = Panel::new("time t [s]", "model − convolution [kN]")
        .title("Error of each state-space model");
    for (k, (label, f)) in d.models.iter().enumerate() {
        if f.len() != d.exact.len() {
            return Err(Error::invalid(
                format!("models[{k}] ({label})"),
                format!("{} samples for {} times", f.len(), d.exact.len()),
            ));
        }
        top = top.series(Series::dashed(label.clone(), d.t.clone(), kn(f)).colour(k));
        let err: Vec<f64> = f.iter().zip(&d.exact).map(|(a, b)| (a - b) / 1e3).collect();
        bottom = bottom.series(Series::line(label.clone(), d.t.clone(), err).colour(k));
    }
    LineFigure::new("Heave radiation force: state-space models against direct convolution")
        .share_x()
        .panel(top)
        .panel(bottom)
        .save(dir, "fig4_5_radiation_force")
}

/// Fig. 4.6: heave (and heave velocity) with and without phase control, mean powers in the legend.
#[derive(Debug, Clone)]
pub struct ControlComparison {
    /// Sea state, for the title.
    pub sea: String,
    /// Times (s).
    pub t: Vec<f64>,
    /// Heave without control (m).
    pub heave_without: Vec<f64>,
    /// Heave with phase control (m).
    pub heave_with: Vec<f64>,
    /// Heave velocity without control [m/s].
    pub velocity_without: Vec<f64>,
    /// Heave velocity with phase control [m/s].
    pub velocity_with: Vec<f64>,
    /// Mean power without control (W).
    pub power_without: f64,
    /// Mean power with phase control (W).
    pub power_with: f64,
    /// Which power: `electrical` or `mechanical`.
    pub power_kind: String,
}

/// Draws fig. 4.6 as `fig4_6_with_without_control.*`.
pub fn fig_4_6(d: &ControlComparison, dir: &Path) -> Result<Vec<PathBuf>> {
    let without = format!(
        "no control: mean {} power {:.1} kW",
        d.power_kind,
        d.power_without / 1e3
    );
    let with = format!(
        "phase control: mean {} power {:.1} kW",
        d.power_kind,
        d.power_with / 1e3
    );
    LineFigure::new(format!("Heave with and without phase control, {}", d.sea))
        .share_x()
        .panel(
            Panel::new("time t [s]", "heave q₃ [m]")
                .series(
                    Series::dashed(without.clone(), d.t.clone(), d.heave_without.clone()).colour(0),
                )
                .series(Series::line(with.clone(), d.t.clone(), d.heave_with.clone()).colour(1)),
        )
        .panel(
            Panel::new("time t [s]", "heave velocity q̇₃ [m/s]")
                .legend(Legend::Hidden)
                .series(Series::dashed(without, d.t.clone(), d.velocity_without.clone()).colour(0))
                .series(Series::line(with, d.t.clone(), d.velocity_with.clone()).colour(1)),
        )
        .save(dir, "fig4_6_with_without_control")
}

/// Fig. 4.7: mean mechanical power against period and against height, damping vs phase control.
#[derive(Debug, Clone)]
pub struct PowerCurves {
    /// Wave height of the period sweep (m).
    pub height: f64,
    /// Periods (s).
    pub periods: Vec<f64>,
    /// Optimal linear damping, power against period (W).
    pub damping_vs_period: Vec<f64>,
    /// Phase control with the thesis's threshold [2.60] and the PTO's damping, power
    /// against period (W).
    pub phase_vs_period: Vec<f64>,
    /// Phase control with threshold and damping tuned jointly, power against period (W).
    pub tuned_vs_period: Vec<f64>,
    /// Wave period of the height sweep (s).
    pub period: f64,
    /// Heights (m).
    pub heights: Vec<f64>,
    /// Optimal linear damping, power against height (W).
    pub damping_vs_height: Vec<f64>,
    /// Phase control with the thesis's threshold [2.60] and the PTO's damping, power
    /// against height (W).
    pub phase_vs_height: Vec<f64>,
    /// Phase control with threshold and damping tuned jointly, power against height (W).
    pub tuned_vs_height: Vec<f64>,
    /// `regular waves` or `irregular seas (H = Hs, T = Te)`.
    pub waves: String,
}

/// Draws fig. 4.7 as `fig4_7_power_curves.*` (powers in kW).
pub fn fig_4_7(d: &PowerCurves, dir: &Path) -> Result<Vec<PathBuf>> {
    let kw = |v: &[f64]| v.iter().map(|p| p / 1e3).collect::<Vec<_>>();
    LineFigure::new("Mean mechanical power: optimal linear damping vs phase control")
        .panel(
            Panel::new("wave period T [s]", "mean power [kW]")
                .title(format!("H = {} m; {}", d.height, d.waves))
                .legend(Legend::UpperLeft)
                .series(
                    Series::line_markers(
                        "optimal linear damping",
                        d.periods.clone(),
                        kw(&d.damping_vs_period),
                    )
                    .colour(0),
                )
                .series(
                    Series::line_markers(
                        "latching, threshold [2.60]",
                        d.periods.clone(),
                        kw(&d.phase_vs_period),
                    )
                    .colour(1),
                )
                .series(
                    Series::line_markers(
                        "latching, threshold and damping tuned",
                        d.periods.clone(),
                        kw(&d.tuned_vs_period),
                    )
                    .colour(2),
                ),
        )
        .panel(
            Panel::new("wave height H [m]", "mean power [kW]")
                .title(format!("T = {} s; {}", d.period, d.waves))
                .legend(Legend::UpperLeft)
                .series(
                    Series::line_markers(
                        "optimal linear damping",
                        d.heights.clone(),
                        kw(&d.damping_vs_height),
                    )
                    .colour(0),
                )
                .series(
                    Series::line_markers(
                        "latching, threshold [2.60]",
                        d.heights.clone(),
                        kw(&d.phase_vs_height),
                    )
                    .colour(1),
                )
                .series(
                    Series::line_markers(
                        "latching, threshold and damping tuned",
                        d.heights.clone(),
                        kw(&d.tuned_vs_height),
                    )
                    .colour(2),
                ),
        )
        .save(dir, "fig4_7_power_curves")
}
