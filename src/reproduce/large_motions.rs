//! Large motions, linear against nonlinear hydrostatics (docs/nonlinear-hydrostatics.md): mean
//! power against H at T = 8 s (fig. 4.7's lower panel) with optimal linear damping and with
//! latching tuned jointly with its damping, and the heave of a large regular wave latched by
//! [2.60], each on the built-in buoy with `hydrostatics = "linear"` and `"nonlinear"`.
//!
//! ```no_run
//! use wecstudy::reproduce::{Context, Options, large_motions};
//! let r = large_motions::hydrostatics(&Options { quick: true }, &Context::default())?;
//! assert_eq!(r.record.heights.len(), r.record.tuned[1].len());
//! # Ok::<(), wecstudy::Error>(())
//! ```

use super::power::{optimal_damping, tuned_latching};
use super::records::HydrostaticsComparison;
use super::{Context, Options, Reproduced, T_DESIGN, checked, latching, regular, run_config};
use crate::Result;
use crate::simulation::Model;
use crate::simulation::config::DeviceConfig;
use crate::simulation::hull::Hydrostatics;

/// The comparison (module docs).
pub fn hydrostatics(opts: &Options, _ctx: &Context) -> Result<Reproduced<HydrostaticsComparison>> {
    let load = |h| {
        Model::load(&DeviceConfig {
            hydrostatics: h,
            ..DeviceConfig::default()
        })
    };
    let (lin, nl) = (load(Hydrostatics::Linear)?, load(Hydrostatics::Nonlinear)?);
    let (heights, evals, d) = if opts.quick {
        (vec![1.0, 5.0], 4, 60.0)
    } else {
        (vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0], 12, 100.0)
    };
    let cfg = run_config(d, d / 2.0, false);
    let mut damping = [Vec::new(), Vec::new()];
    let mut tuned = [Vec::new(), Vec::new()];
    for (k, m) in [&lin, &nl].into_iter().enumerate() {
        for &h in &heights {
            let sea = regular(h, T_DESIGN);
            damping[k].push(optimal_damping(m, &sea, &cfg, evals)?.0);
            tuned[k].push(tuned_latching(m, &sea, &cfg, 3 * evals)?);
        }
    }
    let h_big = 6.0;
    let rec = run_config(if opts.quick { 80.0 } else { 200.0 }, 40.0, true);
    let mut heave = [Vec::new(), Vec::new()];
    let (mut t, mut eta) = (Vec::new(), Vec::new());
    for (k, m) in [&lin, &nl].into_iter().enumerate() {
        let r = checked(
            m.simulate(&regular(h_big, T_DESIGN), &latching(), &rec)?,
            "heave",
        )?;
        let s = r.series.unwrap_or_default();
        heave[k] = s.column("q_heave").unwrap_or_default().to_vec();
        if k == 0 {
            t = s.column("t").unwrap_or_default().to_vec();
            eta = s.column("eta").unwrap_or_default().to_vec();
        }
    }
    let last = heights.len() - 1;
    let headline = format!(
        "T = {T_DESIGN} s, H = {} m: tuned latching {:.0} kW linear, {:.0} kW nonlinear; optimal damping {:.0} / {:.0} kW",
        heights[last],
        tuned[0][last] / 1e3,
        tuned[1][last] / 1e3,
        damping[0][last] / 1e3,
        damping[1][last] / 1e3
    );
    Ok(Reproduced {
        record: HydrostaticsComparison {
            period: T_DESIGN,
            heights,
            damping,
            tuned,
            sea: format!("regular H = {h_big} m, T = {T_DESIGN} s, latching by [2.60]"),
            t,
            eta,
            heave,
        },
        headline,
    })
}
