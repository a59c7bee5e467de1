//! The bound's polish pass (`latch_optimal`, issue 28): the planner's schedule is refined
//! against the simulated system itself, so that the planner's linear model (its
//! zero-order-hold grid, its split drag, the grid's quantisation of later holds) cannot
//! leave the bound below a schedule the true system would reward. The planned run's
//! latches are replayed ([`Replay`]) with every hold shifted by one offset c, c found by
//! golden section on [−Δ, Δ] (Δ the planning step) to [`OFFSET_TOL_S`]; the best run of all,
//! the planned run (c = 0) included, is the bound. Every candidate is a complete
//! simulation of the true system, so the bound is the mean power of a schedule the system
//! really achieves, and never below the planner's own.
//!
//! ```
//! use wecstudy::simulation::bound::golden_max;
//! // The maximum of a parabola peaked at 0.3 on [−1, 1], to 1e-3.
//! let (x, _) = golden_max(&mut |x: f64| Ok(-(x - 0.3) * (x - 0.3)), -1.0, 1.0, 1e-3).unwrap();
//! assert!((x - 0.3).abs() < 1e-3);
//! ```

use crate::Result;
use crate::control::predictive::Replay;
use crate::simulation::Response;

/// The polish pass stops when the offset's bracket is this narrow, s.
pub const OFFSET_TOL_S: f64 = 2e-3;

/// Golden-section search for the maximum of `f` on [a, b] to `tol`: the best point
/// evaluated and its value.
pub fn golden_max(
    f: &mut dyn FnMut(f64) -> Result<f64>,
    mut a: f64,
    mut b: f64,
    tol: f64,
) -> Result<(f64, f64)> {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c)?, f(d)?);
    while b - a > tol {
        if fc > fd {
            (b, d, fd) = (d, c, fc);
            c = b - g * (b - a);
            fc = f(c)?;
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + g * (b - a);
            fd = f(d)?;
        }
    }
    Ok(if fc > fd { (c, fc) } else { (d, fd) })
}

/// The bound: `run(None)` is the planned run, `run(Some(replay))` a replay of its schedule;
/// `dt` the planning step, s. Returns the best finished run (module docs).
pub fn polish(
    run: &mut dyn FnMut(Option<Replay>) -> Result<Response>,
    dt: f64,
) -> Result<Response> {
    let planned = run(None)?;
    if planned.summary.status != "finished" || planned.latches.is_empty() {
        return Ok(planned);
    }
    let end = planned.summary.window_end_s;
    let starts: Vec<f64> = planned.latches.iter().map(|l| l.start).collect();
    // A latch still held at the end stays held (to beyond the run).
    let holds: Vec<f64> = planned
        .latches
        .iter()
        .map(|l| l.end.unwrap_or(end + 1.0) - l.start)
        .collect();
    // Latches of a replay move by about the offset: a quarter of the shortest gap between
    // recorded latches tells them apart.
    let gap = starts
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    let tol = if gap.is_finite() { 0.25 * gap } else { 1.0 };
    let mut best = planned;
    let mut f = |c: f64| -> Result<f64> {
        let r = run(Some(Replay {
            starts: starts.clone(),
            holds: holds.clone(),
            offset: c,
            tol,
        }))?;
        let p = r.summary.mean_power_mech_w;
        if r.summary.status == "finished" && p > best.summary.mean_power_mech_w {
            best = r;
        }
        Ok(if p.is_finite() { p } else { f64::NEG_INFINITY })
    };
    golden_max(&mut f, -dt, dt, OFFSET_TOL_S)?;
    Ok(best)
}
