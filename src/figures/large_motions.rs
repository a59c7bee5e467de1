//! The large-motions figure: linear against nonlinear hydrostatics (records of
//! [`crate::reproduce::large_motions`]).
//!
//! ```no_run
//! use wecstudy::reproduce::{Context, Options, large_motions::hydrostatics};
//! let r = hydrostatics(&Options { quick: true }, &Context::default()).unwrap();
//! wecstudy::figures::large_motions::draw(&r.record, std::path::Path::new("gallery")).unwrap();
//! ```

use std::path::{Path, PathBuf};

use super::line::{Legend, LineFigure, Panel, Series};
use crate::Result;
use crate::reproduce::records::HydrostaticsComparison;

/// Draws `nonlinear_hydrostatics.*`: mean power against H (kW), and the heave records.
pub fn draw(d: &HydrostaticsComparison, dir: &Path) -> Result<Vec<PathBuf>> {
    let kw = |v: &[f64]| v.iter().map(|p| p / 1e3).collect::<Vec<_>>();
    let h = &d.heights;
    LineFigure::new("Linear against nonlinear hydrostatics and Froude–Krylov force")
        .panel(
            Panel::new("wave height H [m]", "mean power [kW]")
                .title(format!("regular waves, T = {} s", d.period))
                .legend(Legend::UpperLeft)
                .series(
                    Series::dashed("optimal damping, linear", h.clone(), kw(&d.damping[0]))
                        .colour(0),
                )
                .series(
                    Series::line_markers(
                        "optimal damping, nonlinear",
                        h.clone(),
                        kw(&d.damping[1]),
                    )
                    .colour(0),
                )
                .series(
                    Series::dashed("tuned latching, linear", h.clone(), kw(&d.tuned[0])).colour(2),
                )
                .series(
                    Series::line_markers("tuned latching, nonlinear", h.clone(), kw(&d.tuned[1]))
                        .colour(2),
                ),
        )
        .panel(
            Panel::new("time t [s]", "heave q₃ [m]")
                .title(d.sea.clone())
                .series(Series::dashed("η", d.t.clone(), d.eta.clone()).colour(3))
                .series(Series::dashed("q₃, linear", d.t.clone(), d.heave[0].clone()).colour(0))
                .series(Series::line("q₃, nonlinear", d.t.clone(), d.heave[1].clone()).colour(1)),
        )
        .save(dir, "nonlinear_hydrostatics")
}
