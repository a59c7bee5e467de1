//! The non-causal bound of latching (`latch_optimal`, issue 28), both PTOs: several planned
//! schedules run on the simulated system itself and crossed piece by piece, so that the
//! planner's linear model (its zero-order-hold grid, its split drag, the grid's quantisation of
//! later holds; on the thesis PTO also the clutches it leaves out) cannot leave the bound below
//! a schedule the true system would reward. Every candidate is a complete simulation of the
//! true system and the best run of all is the bound: it is the mean power of a schedule the
//! system really achieves.
//!
//! # Starts ([`best_start`])
//! The planner's schedule depends on its horizon and grid by more than the bound's 0.2 %: at
//! Hs 3.5 m, Te 11 s (900 s, seeds 2 and 3, ideal PTO) perfect prediction's plan (one period,
//! Te/32, no drag) took 182.3 and 190.4 kW where the bound's own (Te/64, drag, 12–24 s) took
//! 179.8–181.7 and 188.0–190.1 kW; on the thesis PTO perfect prediction's power moves with its
//! horizon by ±1 % from one second to the next (Hs 1.5 m, Te 11 s, seed 1: 46.06 kW at
//! 13.75 s, 46.95 kW at 14 s), its plans differing from one horizon to the next by 0.1–0.9 s in
//! most holds. So the bound plans from several starts, its own plan and perfect prediction's
//! at [`PERFECT_START_PERIODS`] wave periods (with the bound's damping), each run on the true
//! system. Each start's planned run is a run of that strategy itself, so the bound is never
//! below perfect prediction at those horizons, by construction.
//!
//! # Crossover ([`crossover`])
//! Two schedules of the same record meet where both latch at the same time and height (within
//! [`SYNC_TIME_S`] and [`SYNC_HEAVE_M`]): the buoy is held there in the same place either way,
//! so what follows up to the next such point depends on that piece's holds and only weakly
//! (through the radiation memory and, on the thesis PTO, the flywheels' speeds) on what came
//! before. The best start is crossed with each other start in turn: per piece between meeting
//! points, the holds of the run whose PTO absorbed more in it (its cumulative work at the
//! latches, `LatchInterval::w_pto`), and the combined schedule replayed ([`Replay`]) on the true
//! system; it replaces the best only if the whole run's mean power is higher. Where the plans
//! differ by horizon piece by piece, the crossover keeps the better piece of each, which no
//! single plan does: on the thesis-PTO records where perfect prediction at some horizon in
//! 4–14 s beat the best single start by up to 1.5 % (Hs 1.5 and 0.5 m, Te 11 s), the crossed
//! bound is above perfect prediction at every one of them (docs/predictive-latching.md).
//!
//! # Polish ([`polish`])
//! The best run's schedule is then replayed with every hold shifted by one offset c, found by
//! successive parabolic interpolation ([`parabolic_max`]) on [−Δ, Δ] (Δ the planning step) to
//! [`OFFSET_TOL_S`], at most [`MAX_REPLAYS`] replays: it removes the planner model's common
//! hold bias (in regular waves on the ideal PTO, (1.5 m, 11 s): −0.23 % → +0.04 % against the
//! best fixed duration). The mean power is smooth in c and near-quadratic about its peak, so
//! a parabola through three runs lands within the tolerance in a few replays.
//!
//! ```
//! use wecstudy::control::Strategy;
//! use wecstudy::control::predictor::PredictorKind;
//! use wecstudy::simulation::{Model, config::{DeviceConfig, SimulationConfig}};
//! use wecstudy::waves::SeaState;
//! # fn main() -> wecstudy::Result<()> {
//! let model = Model::load(&DeviceConfig::default())?;
//! let sea = SeaState::Regular { height: 1.0, period: 8.0 };
//! let cfg = SimulationConfig { duration_s: 200.0, keep_series: false, ..Default::default() };
//! let bound = Strategy::LatchOptimal { horizon_s: None, steps_per_period: None,
//!     damping_n_s_per_m: None };
//! let r = model.simulate(&sea, &bound, &cfg)?;
//! // One of its starts: perfect prediction over one period.
//! let perfect = Strategy::LatchPredictive { predictor: PredictorKind::Perfect,
//!     horizon_s: Some(8.0), order: None, window_s: None, damping_n_s_per_m: None };
//! let p = model.simulate(&sea, &perfect, &cfg)?.summary.mean_power_mech_w;
//! assert!(r.summary.mean_power_mech_w >= p);
//! # Ok(()) }
//! ```

use crate::Result;
use crate::control::Strategy;
use crate::control::predictive::{Replay, resolve};
use crate::control::predictor::PredictorKind;
use crate::simulation::Response;

/// The horizons, in wave periods, of the perfect-prediction plans the bound also starts
/// from (module docs, "Starts"): perfect prediction's default (one period), a quarter period
/// more (where its power peaked on the ideal PTO's large-sea records it beat the bound's own
/// on) and a fifth less (where it peaked on the thesis PTO's Te 11 s records, 0.82 Te).
pub const PERFECT_START_PERIODS: [f64; 3] = [0.8, 1.0, 1.25];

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

/// The recorded latch within `tol` of `t`, the nearest (its index in `starts`, ascending).
fn recorded(starts: &[f64], t: f64, tol: f64) -> Option<usize> {
    let i = starts.partition_point(|&s| s < t);
    [i.checked_sub(1), (i < starts.len()).then_some(i)]
        .into_iter()
        .flatten()
        .min_by(|&a, &b| (starts[a] - t).abs().total_cmp(&(starts[b] - t).abs()))
        .filter(|&k| (starts[k] - t).abs() <= tol)
}

/// The PTO's work of `r` from its start to its latch `i`, J; to its end for `i` past its
/// last latch (the run's PTO energy: on the thesis PTO it counts the speed limit's brake too,
/// which only the last piece's choice sees, and the replay checks every choice).
fn work_to(r: &Response, i: usize) -> f64 {
    r.latches.get(i).map_or(r.summary.energy.pto, |l| l.w_pto)
}

/// Two latches of two runs are the same point of the record (a crossover may switch from one
/// run's schedule to the other's there) when they are this close in time, s.
pub const SYNC_TIME_S: f64 = 0.1;

/// … and in heave, m.
pub const SYNC_HEAVE_M: f64 = 0.1;

/// A run's schedule: its latch times and holds, s (a latch still held at the end held to
/// beyond the run).
fn schedule(r: &Response) -> (Vec<f64>, Vec<f64>) {
    let end = r.summary.window_end_s;
    r.latches
        .iter()
        .map(|l| (l.start, l.end.unwrap_or(end + 1.0) - l.start))
        .unzip()
}

/// The crossover of runs `runs` (module docs, "Crossover"), the first the base: the record
/// cut at the base's latches every other run shares (within [`SYNC_TIME_S`] and
/// [`SYNC_HEAVE_M`]), each piece inside the averaging window from the run whose PTO absorbed
/// the most in it, the others from the base. Returns the combined schedule (latch times,
/// holds), `None` when it is one of the runs.
pub fn crossover(runs: &[&Response]) -> Option<(Vec<f64>, Vec<f64>)> {
    let base = runs.first()?;
    let latch_times: Vec<Vec<f64>> = runs
        .iter()
        .map(|r| r.latches.iter().map(|l| l.start).collect())
        .collect();
    // The shared latches: per cut, each run's latch index, all ascending.
    let mut cuts: Vec<Vec<usize>> = Vec::new();
    for (i, l) in base.latches.iter().enumerate() {
        let shared: Option<Vec<usize>> = runs
            .iter()
            .zip(&latch_times)
            .enumerate()
            .map(|(r, (run, times))| {
                let j = if r == 0 {
                    i
                } else {
                    recorded(times, l.start, SYNC_TIME_S)?
                };
                let ok = (run.latches[j].q3 - l.q3).abs() <= SYNC_HEAVE_M
                    && cuts.last().is_none_or(|c| j > c[r]);
                ok.then_some(j)
            })
            .collect();
        if let Some(c) = shared {
            cuts.push(c);
        }
    }
    let (w0, w1) = (base.summary.window_start_s, base.summary.window_end_s);
    let schedules: Vec<(Vec<f64>, Vec<f64>)> = runs.iter().map(|r| schedule(r)).collect();
    let (mut starts, mut holds) = (Vec::new(), Vec::new());
    let mut used = vec![false; runs.len()];
    // Pieces: [0, first cut), [cut k, cut k + 1), …, [last cut, end).
    for k in 0..=cuts.len() {
        let piece = |r: usize| {
            let i0 = if k == 0 { 0 } else { cuts[k - 1][r] };
            let i1 = cuts.get(k).map_or(runs[r].latches.len(), |c| c[r]);
            let t0 = if k == 0 { 0.0 } else { latch_times[r][i0] };
            let t1 = latch_times[r].get(i1).copied().unwrap_or(w1);
            (i0, i1, t0, t1)
        };
        // The PTO's work over the piece, from the latches' records (the piece that holds the
        // window's start counted whole).
        let energy = |r: usize| {
            let (i0, i1, _, _) = piece(r);
            let w0 = if k == 0 { 0.0 } else { work_to(runs[r], i0) };
            work_to(runs[r], i1) - w0
        };
        let in_window = piece(0).3 > w0;
        let pick = if in_window {
            (0..runs.len())
                .filter(|&r| energy(r).is_finite())
                .max_by(|&x, &y| energy(x).total_cmp(&energy(y)))
                .unwrap_or(0)
        } else {
            0
        };
        used[pick] = true;
        let (i0, i1, _, _) = piece(pick);
        starts.extend_from_slice(&schedules[pick].0[i0..i1]);
        holds.extend_from_slice(&schedules[pick].1[i0..i1]);
    }
    (used.iter().filter(|&&u| u).count() > 1).then_some((starts, holds))
}

/// A quarter of the shortest gap between the latches `starts` (1 s without two): latches of
/// a replay move by about its hold changes, and this tells them apart.
fn match_tol(starts: &[f64]) -> f64 {
    let gap = starts
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    if gap.is_finite() { 0.25 * gap } else { 1.0 }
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
/// planned run of start `s`, `run(s, Some(replay))` a replay of a schedule. Runs every start
/// of [`starts`], crosses the best finished one with each other ([`crossover`]), polishes the
/// best ([`polish`]) and returns the best run.
pub fn best_start(
    run: &mut dyn FnMut(&Strategy, Option<Replay>) -> Result<Response>,
    strategy: &Strategy,
    t: f64,
) -> Result<Response> {
    let mut planned: Vec<(Strategy, Response)> = Vec::new();
    for s in starts(strategy, t) {
        let r = run(&s, None)?;
        planned.push((s, r));
    }
    let power = |r: &Response| {
        if r.summary.status == "finished" {
            r.summary.mean_power_mech_w
        } else {
            f64::NEG_INFINITY
        }
    };
    planned.sort_by(|x, y| power(&y.1).total_cmp(&power(&x.1)));
    let mut planned = planned.into_iter();
    let Some((s, mut best)) = planned.next() else {
        return Err(crate::Error::numerical("the bound ran no start"));
    };
    let others: Vec<(Strategy, Response)> = planned.collect();
    // All finished starts crossed, the best as the base (module docs, "Crossover"), then the
    // best run polished (module docs, "Polish").
    let finished: Vec<&Response> = std::iter::once(&best)
        .chain(others.iter().map(|(_, r)| r))
        .filter(|r| r.summary.status == "finished")
        .collect();
    if let Some((starts, holds)) = crossover(&finished) {
        let tol = match_tol(&starts);
        let r = run(
            &s,
            Some(Replay {
                starts,
                holds,
                offset: 0.0,
                tol,
            }),
        )?;
        if power(&r) > power(&best) {
            best = r;
        }
    }
    let dt = resolve(&s, t).dt_s;
    polish(best, &mut |replay| run(&s, Some(replay)), dt)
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
    let (starts, holds) = schedule(&planned);
    let tol = match_tol(&starts);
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
