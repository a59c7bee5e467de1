//! The bound's polish pass (`latch_optimal`, issue 28): the planner's schedule is refined
//! against the simulated system itself, so that the planner's linear model (its
//! zero-order-hold grid, its split drag, the grid's quantisation of later holds) cannot
//! leave the bound below a schedule the true system would reward. The planned run's
//! latches are replayed ([`Replay`]) with every hold shifted by one offset c, c found by
//! successive parabolic interpolation on [−Δ, Δ] (Δ the planning step) to [`OFFSET_TOL_S`],
//! at most [`MAX_REPLAYS`] replays: the mean power is smooth in c and near-quadratic about
//! its peak, so a parabola through three runs lands within the tolerance in a few replays.
//! The best run of all, the planned run (c = 0) included, is the
//! bound. Every candidate is a complete simulation of the true system, so the bound is the
//! mean power of a schedule the system really achieves, and never below the planner's own.
//!
//! # Starts ([`best_start`], both PTOs)
//! The planner's schedule depends on its horizon and grid by more than the bound's 0.2 %
//! in large seas: at Hs 3.5 m, Te 11 s (900 s, seeds 2 and 3) perfect prediction's plan
//! (one period, Te/32, no drag) took 182.3 and 190.4 kW where the bound's own (Te/64, drag,
//! 12–24 s) took 179.8–181.7 and 188.0–190.1 kW, and a finer grid was not better (Te/64
//! below Te/32 on all six records there). So the bound plans from several starts, its own
//! plan and perfect prediction's at [`PERFECT_START_PERIODS`] wave periods (with the bound's
//! damping), runs each on the true system and polishes the best planned run. Each start's
//! planned run is a run of that strategy itself, so the bound is never below perfect
//! prediction at those horizons, by construction.
//!
//! ```
//! use wecstudy::simulation::bound::parabolic_max;
//! // The maximum of a quartic peaked at 0.3 on [−1, 1], from f(0) = known, to 1e-3.
//! let mut f = |x: f64| Ok(-(x - 0.3).powi(2) - (x - 0.3).powi(4));
//! let f0 = f(0.0).unwrap();
//! let (x, _, evals) = parabolic_max(&mut f, f0, 1.0, 1e-3, 8).unwrap();
//! assert!((x - 0.3).abs() < 1e-3, "{x}");
//! assert!(evals <= 8);
//! ```

use crate::Result;
use crate::control::Strategy;
use crate::control::predictive::{Replay, resolve};
use crate::control::predictor::PredictorKind;
use crate::simulation::Response;

/// The horizons, in wave periods, of the perfect-prediction plans the bound also starts
/// from (module docs, "Starts"): perfect prediction's default (one period) and a quarter
/// period more, where its power peaked on the large-sea records it beat the bound's own on.
pub const PERFECT_START_PERIODS: [f64; 2] = [1.0, 1.25];

/// The polish pass stops when its next offset is this close to one it ran, s.
pub const OFFSET_TOL_S: f64 = 2e-3;

/// The polish pass runs at most this many replays.
pub const MAX_REPLAYS: usize = 6;

/// The maximum of `f` on [−`half`, `half`] by successive parabolic interpolation, from
/// f(0) = `f0`: first ±`half`/2, then the vertex of the parabola through the best point
/// and its neighbours (the middle of the wider gap when it is not concave, a step out when
/// the best is at an end), until the next point is within `tol` of one evaluated or
/// `max_evals` are spent. Returns the best point, its value and the evaluations made.
pub fn parabolic_max(
    f: &mut dyn FnMut(f64) -> Result<f64>,
    f0: f64,
    half: f64,
    tol: f64,
    max_evals: usize,
) -> Result<(f64, f64, usize)> {
    let mut pts: Vec<(f64, f64)> = vec![(0.0, f0)];
    let mut evals = 0;
    for c in [-0.5 * half, 0.5 * half] {
        if evals < max_evals {
            pts.push((c, f(c)?));
            evals += 1;
        }
    }
    while evals < max_evals {
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let b = (0..pts.len())
            .max_by(|&i, &j| pts[i].1.total_cmp(&pts[j].1))
            .unwrap_or(0);
        let next = if b == 0 || b + 1 == pts.len() {
            // The best is at an end: step out by its gap to the neighbour, up to the bound.
            let (c, o) = if b == 0 {
                (pts[0].0, pts.get(1).map_or(half, |p| p.0))
            } else {
                (pts[b].0, pts[b - 1].0)
            };
            (c + (c - o)).clamp(-half, half)
        } else {
            let ((x0, y0), (x1, y1), (x2, y2)) = (pts[b - 1], pts[b], pts[b + 1]);
            let num = (x1 - x0).powi(2) * (y1 - y2) - (x1 - x2).powi(2) * (y1 - y0);
            let den = (x1 - x0) * (y1 - y2) - (x1 - x2) * (y1 - y0);
            let v = if den != 0.0 {
                x1 - 0.5 * num / den
            } else {
                f64::NAN
            };
            if v.is_finite() && v > x0 && v < x2 {
                v
            } else if x2 - x1 > x1 - x0 {
                0.5 * (x1 + x2)
            } else {
                0.5 * (x0 + x1)
            }
        };
        if pts.iter().any(|p| (p.0 - next).abs() < tol) {
            break;
        }
        pts.push((next, f(next)?));
        evals += 1;
    }
    let best = pts
        .iter()
        .copied()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0.0, f0));
    Ok((best.0, best.1, evals))
}

/// The bound's starts for `strategy` (a `latch_optimal`) in a sea of period `t`: the
/// strategy itself, then perfect prediction at each of [`PERFECT_START_PERIODS`] × `t`
/// with the bound's damping (module docs, "Starts").
pub fn starts(strategy: &Strategy, t: f64) -> Vec<Strategy> {
    let damping_n_s_per_m = match *strategy {
        Strategy::LatchOptimal {
            damping_n_s_per_m, ..
        } => damping_n_s_per_m,
        _ => return vec![*strategy],
    };
    let mut all = vec![*strategy];
    all.extend(
        PERFECT_START_PERIODS
            .iter()
            .map(|k| Strategy::LatchPredictive {
                predictor: PredictorKind::Perfect,
                horizon_s: Some(k * t),
                order: None,
                window_s: None,
                damping_n_s_per_m,
            }),
    );
    all
}

/// The bound `strategy` (a `latch_optimal`) in a sea of period `t`: `run(s, None)` is the
/// planned run of start `s`, `run(s, Some(replay))` a replay of its schedule. Runs every
/// start of [`starts`], polishes the best finished one ([`polish`]) and returns the best run.
pub fn best_start(
    run: &mut dyn FnMut(&Strategy, Option<Replay>) -> Result<Response>,
    strategy: &Strategy,
    t: f64,
) -> Result<Response> {
    let mut best: Option<(Strategy, Response)> = None;
    for s in starts(strategy, t) {
        let r = run(&s, None)?;
        let better = best.as_ref().is_none_or(|(_, b)| {
            b.summary.status != "finished"
                || (r.summary.status == "finished"
                    && r.summary.mean_power_mech_w > b.summary.mean_power_mech_w)
        });
        if better {
            best = Some((s, r));
        }
    }
    let Some((s, planned)) = best else {
        return Err(crate::Error::numerical("the bound ran no start"));
    };
    let dt = resolve(&s, t).dt_s;
    polish(planned, &mut |replay| run(&s, Some(replay)), dt)
}

/// The polish pass on `planned`, a finished planned run (else returned as it is):
/// `replay(r)` runs its schedule replayed as `r`; `dt` the planning step, s. Returns the best
/// finished run (module docs).
pub fn polish(
    planned: Response,
    replay: &mut dyn FnMut(Replay) -> Result<Response>,
    dt: f64,
) -> Result<Response> {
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
    let f0 = planned.summary.mean_power_mech_w;
    let mut best = planned;
    let mut f = |c: f64| -> Result<f64> {
        let r = replay(Replay {
            starts: starts.clone(),
            holds: holds.clone(),
            offset: c,
            tol,
        })?;
        let p = r.summary.mean_power_mech_w;
        if r.summary.status == "finished" && p > best.summary.mean_power_mech_w {
            best = r;
        }
        Ok(if p.is_finite() { p } else { f64::NEG_INFINITY })
    };
    parabolic_max(&mut f, f0, dt, OFFSET_TOL_S, MAX_REPLAYS)?;
    Ok(best)
}
