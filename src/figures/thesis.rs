//! The thesis's figures (chapters 2 and 4), drawn from data computed elsewhere.
//!
//! Each function here is pure apart from writing its figure: it takes the numbers a figure
//! shows (the records [`crate::reproduce`] computes — see `wecstudy figures`) and writes `<stem>.png`, `<stem>.svg` and `<stem>.csv` through the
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
pub use crate::reproduce::records::{
    ControlComparison, DrivetrainVelocities, HeaveCase, PowerCurves, RadiationForces,
    SpectrumRecord, ToleranceStudy,
};
use crate::{Error, Result};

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

/// Draws fig. 4.3 as `fig4_3_drivetrain_velocities.*`.
pub fn fig_4_3(d: &DrivetrainVelocities, dir: &Path) -> Result<Vec<PathBuf>> {
    drivetrain_figure(d)?.save(dir, "fig4_3_drivetrain_velocities")
}

/// Draws fig. 4.3 in a large sea as `fig4_3_large_speed_limit.*`: the velocities with the
/// flywheels' speed limit, and below them the power the limit's brake curtails.
pub fn fig_4_3_large(d: &DrivetrainVelocities, dir: &Path) -> Result<Vec<PathBuf>> {
    drivetrain_figure(d)?
        .panel(
            Panel::new("time t [s]", "brake power [kW]")
                .title(format!(
                    "Curtailed by the speed limit's brake: {:.1} MJ over the window, {:.1} s at the limit",
                    d.curtailed_energy_j / 1e6,
                    d.time_at_speed_limit_s
                ))
                .series(Series::line("brake (curtailed)", d.t.clone(), d.brake_kw.clone()).colour(3)),
        )
        .save(dir, "fig4_3_large_speed_limit")
}

fn drivetrain_figure(d: &DrivetrainVelocities) -> Result<LineFigure> {
    let mut panel = Panel::new("time t [s]", "velocity [m/s]")
        .title(format!(
            "Phase control, {}; flywheels scaled by {}",
            d.sea, d.scaling
        ))
        .series(Series::line("oscillator ẋ_osc", d.t.clone(), d.oscillator.clone()).colour(0));
    for (k, (label, v)) in d.flywheels.iter().enumerate() {
        panel = panel.series(Series::dashed(label.clone(), d.t.clone(), v.clone()).colour(1 + k));
    }
    if d.time_at_speed_limit_s > 0.0
        && let (Some(&t0), Some(&t1)) = (d.t.first(), d.t.last())
    {
        for (label, sign) in [
            ("speed limit +ω_max r/u", 1.0),
            ("speed limit −ω_max r/u", -1.0),
        ] {
            let v = sign * d.speed_limit;
            panel = panel.series(Series::dashed(label, vec![t0, t1], vec![v, v]).colour(4));
        }
    }
    Ok(LineFigure::new(format!(
        "Oscillator and (scaled) flywheel velocities: {:.0} % of the generator energy drawn while free",
        100.0 * d.freewheel_share
    ))
    .panel(panel))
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
