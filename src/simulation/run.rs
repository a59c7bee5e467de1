//! One run driver for every PTO kind: the integrator's options, the step bound of threshold
//! latching, the [`Recorder`], the averaging window and the [`Summary`] are set and computed
//! here, once; what differs between PTOs (the energy account, the powers, the series they
//! record, their own summary quantities) each PTO's hybrid system says through [`PtoSystem`].
//!
//! ```no_run
//! use wecstudy::control::Strategy;
//! use wecstudy::simulation::{Model, config::{DeviceConfig, SimulationConfig}};
//! use wecstudy::waves::SeaState;
//! # fn main() -> wecstudy::Result<()> {
//! // Every PTO kind runs through `Model::simulate`, which calls [`run`].
//! let model = Model::load(&DeviceConfig::default())?;
//! let sea = SeaState::Regular { height: 2.26, period: 8.0 };
//! let r = model.simulate(&sea, &Strategy::default(), &SimulationConfig::default())?;
//! println!("{} steps, residual {:.1e}", r.summary.steps, r.summary.energy_residual);
//! # Ok(()) }
//! ```

use std::sync::Arc;
use std::time::Instant;

use super::ideal::LatchInterval;
use super::layout::StateLayout;
use super::response::{EnergyBalance, Recorder, Series, Summary, covered_fraction};
use super::thesis_response::ThesisDetail;
use super::wetting_clock::WettingClock;
use super::{Response, RunInfo, SimulationConfig, averaging_window};
use crate::Result;
use crate::body::Body;
use crate::control::Controller;
use crate::integrator::{Dopri5, HybridSystem, Options, Outcome};
use crate::simulation::buoy::Excitation;

/// What a PTO's hybrid system tells the run driver [`run`] beside its equations.
pub trait PtoSystem: HybridSystem {
    /// Where the buoy's and the PTO's states sit in the state vector.
    fn layout(&self) -> StateLayout;
    /// The rigid body (for the wetting test of the linear model's validity).
    fn body(&self) -> &Body;
    /// The surface elevation at the buoy, m.
    fn elevation(&self, t: f64) -> f64;
    /// The incident wave at the buoy, to read its surface beside the integration.
    fn surface(&self) -> Arc<dyn Excitation>;
    /// Called once before the integration with the averaging window, s (for what a PTO
    /// tracks at the integrator's steps over the window: [`HybridSystem::observe`]).
    fn begin(&mut self, _window: (f64, f64)) {}
    /// The controller the run is under.
    fn controller(&self) -> &Controller;
    /// Every latch so far, in time order.
    fn latches(&self) -> &[LatchInterval];
    /// The longest step while latching by threshold, s (`None`: unbounded). While held, the
    /// buoy's own equations are smooth enough for long steps, which could step over a brief
    /// excursion of η past the release threshold (a crossing and its return inside one step
    /// show no sign change). By default the bound is the wave period over
    /// [`super::model::MAX_STEP_PER_PERIOD`]: without it, fig. 4.4's irregular run takes 28
    /// events at atol 1e-3 and 1e-4 against 32 at tighter tolerances (measured).
    fn latched_step_bound(&self, info: &RunInfo) -> Option<f64> {
        let t = info.wave_period_s;
        (self.controller().threshold().is_some() && t.is_finite() && t > 0.0)
            .then(|| t / super::model::MAX_STEP_PER_PERIOD)
    }
    /// The PTO's part of the run's results, from the finished integration (or an error when
    /// the run is not a converged answer).
    fn report(&mut self, run: &RunRecord) -> Result<PtoReport>;
}

/// What the driver hands a PTO's [`PtoSystem::report`].
#[derive(Debug)]
pub struct RunRecord<'a> {
    /// The samples of the dense output.
    pub recorder: &'a Recorder,
    /// The state at t = 0 and at the run's end.
    pub y0: &'a [f64],
    /// The state at the end of the run.
    pub y_end: &'a [f64],
    /// The state at the start and at the end of the averaging window.
    pub window_states: (&'a [f64], &'a [f64]),
    /// The averaging window, cut to the run's end, s.
    pub window: (f64, f64),
    /// The time dividing the window into the halves settling is judged by
    /// ([`window_midpoint`]), and the state there (`None` when the run ended before it).
    pub midpoint: Option<(f64, &'a [f64])>,
    /// The integration's outcome.
    pub outcome: &'a Outcome,
    /// Whether the time series are wanted.
    pub keep_series: bool,
}

/// A PTO's part of a run's results (see [`Summary`] for each field's meaning).
#[derive(Debug, Clone, Default)]
pub struct PtoReport {
    /// Mean mechanical power into the PTO over the window, W.
    pub mean_power_mech_w: f64,
    /// Mean electrical power, W (`None` where no generator is modelled).
    pub mean_power_elec_w: Option<f64>,
    /// The energy terms over the run.
    pub energy: EnergyBalance,
    /// The PTO's largest stroke, m (`None`: heave's over the window).
    pub max_stroke_m: Option<f64>,
    /// The PTO's damping while free, N·s/m.
    pub pto_damping_n_s_per_m: f64,
    /// Largest wire tension, N (a PTO with a wire).
    pub max_wire_tension_n: Option<f64>,
    /// Fraction of the window with a slack wire.
    pub slack_fraction: Option<f64>,
    /// Retightening impacts in the window.
    pub retightenings: Option<usize>,
    /// Least taut tension over the window, N (at the integrator's steps and the samples).
    pub min_taut_tension_n: Option<f64>,
    /// Share of the generator energy drawn from free-spinning flywheels.
    pub freewheel_share: Option<f64>,
    /// Mean mechanical power over the window's first and second halves, W.
    pub power_halves_w: Option<[f64; 2]>,
    /// Mean absorbed (excitation) power over the window's first and second halves, W.
    pub absorbed_halves_w: Option<[f64; 2]>,
    /// The change of the stored energy over the window, relative to the energy absorbed in it.
    pub stored_drift: Option<f64>,
    /// Energy curtailed by the drivetrain's speed limit over the window, J.
    pub curtailed_energy_j: Option<f64>,
    /// Time over the window with a flywheel held at its speed limit, s.
    pub time_at_speed_limit_s: Option<f64>,
    /// The time series, when kept.
    pub series: Option<Series>,
    /// The thesis PTO's own quantities.
    pub thesis: Option<ThesisDetail>,
}

/// Runs `sys` from state `y0` under `config` and summarises it: one driver for every PTO.
pub fn run<S: PtoSystem>(
    mut sys: S,
    mut y: Vec<f64>,
    config: &SimulationConfig,
    info: RunInfo,
) -> Result<Response> {
    config.validate()?;
    let (a, b) = averaging_window(config, info.regular_period)?;
    let layout = sys.layout();
    let (h, vh) = (layout.heave(), layout.heave_velocity());
    let y0 = y.clone();
    let dim = y.len();
    let mid = window_midpoint(a, b, info.regular_period);
    let mut rec = Recorder::new(dim, config.output_dt_s, 0.0, &y, (a, b), h, vh).with_midpoint(mid);
    let mut max_step = config.max_step_s.unwrap_or(f64::INFINITY);
    if let Some(cap) = sys.latched_step_bound(&info) {
        max_step = max_step.min(cap);
    }
    let opts = Options {
        max_step,
        max_steps: usize::try_from(config.max_steps).unwrap_or(usize::MAX),
        ..Options::with_tolerances(config.rtol, config.atol)
    };
    let mut solver = Dopri5::new(dim, opts);
    sys.begin((a, b));
    let surface = sys.surface();
    let body = sys.body();
    let mut wetting = WettingClock::new(body.draft_m, body.freeboard_m, (a, b), h, vh);
    if let Some(x) = body
        .dofs
        .iter()
        .position(|d| *d == crate::hydro::Dof::Surge)
    {
        // A surging hull is wetted by the surface on its displaced axis (wetting_clock).
        wetting = wetting.with_surge(layout.q().start + x, layout.v().start + x);
    }
    let clock = Instant::now();
    let outcome = solver.integrate(&mut sys, 0.0, &mut y, config.duration_s, |s| {
        rec.observe(s);
        wetting.observe(s, surface.as_ref());
    });
    let wall = clock.elapsed().as_secs_f64();

    let end_t = outcome.t;
    let (wa, wb) = (a.min(end_t), b.min(end_t));
    let ya = rec.at_start.clone().unwrap_or_else(|| y.clone());
    let yb = rec.at_end.clone().unwrap_or_else(|| y.clone());
    let report = sys.report(&RunRecord {
        recorder: &rec,
        y0: &y0,
        y_end: &y,
        window_states: (&ya, &yb),
        window: (wa, wb),
        midpoint: rec
            .at_mid
            .as_deref()
            .filter(|_| mid < end_t)
            .map(|s| (mid, s)),
        outcome: &outcome,
        keep_series: config.keep_series,
    })?;

    // Statistics over the samples in the window.
    let latches = sys.latches().to_vec();
    let (mut sum, mut sum2, mut cnt) = (0.0, 0.0, 0usize);
    for i in 0..rec.len() {
        let t = rec.times[i];
        if t < wa || t > wb {
            continue;
        }
        let q3 = rec.state(i)[h];
        sum += q3;
        sum2 += q3 * q3;
        cnt += 1;
    }
    let std = if cnt > 1 {
        let m = sum / cnt as f64;
        (sum2 / cnt as f64 - m * m).max(0.0).sqrt()
    } else {
        0.0
    };
    let (qmin, qmax, vmax) = rec.extremes;
    let (qmin, qmax) = if qmin.is_finite() {
        (qmin, qmax)
    } else {
        (0.0, 0.0)
    };
    let ctl = sys.controller();
    let summary = Summary {
        mean_power_mech_w: report.mean_power_mech_w,
        mean_power_elec_w: report.mean_power_elec_w,
        heave_amplitude_m: 0.5 * (qmax - qmin),
        heave_std_m: std,
        peak_velocity_m_per_s: vmax,
        max_stroke_m: report
            .max_stroke_m
            .unwrap_or_else(|| qmax.abs().max(qmin.abs())),
        latched_fraction: covered_fraction(latches.iter().map(|l| (l.start, l.end)), wa, wb),
        latches: latches
            .iter()
            .filter(|l| l.start >= wa && l.start <= wb)
            .count(),
        submerged_time_s: wetting.submerged_s(),
        emerged_time_s: wetting.emerged_s(),
        reentry_speed_m_per_s: wetting.reentry_speed(),
        hydrostatics: if sys.body().nonlinear.is_some() || sys.body().panel.is_some() {
            "nonlinear"
        } else {
            "linear"
        },
        hydrostatics_evaluation: match (&sys.body().nonlinear, &sys.body().panel) {
            (Some(_), _) => Some("fast"),
            (None, Some(_)) => Some("panel"),
            (None, None) => None,
        },
        energy_residual: report.energy.relative_residual(),
        energy: report.energy,
        steps: outcome.stats.accepted,
        rejected_steps: outcome.stats.rejected,
        events: outcome.stats.events,
        status: outcome.status.name().to_string(),
        status_detail: outcome.status.to_string(),
        wall_time_s: wall,
        window_start_s: wa,
        window_end_s: wb,
        threshold_m: ctl.threshold(),
        latch_duration_s: ctl.duration(),
        pto_damping_n_s_per_m: report.pto_damping_n_s_per_m,
        natural_period_s: info.natural_period,
        max_wire_tension_n: report.max_wire_tension_n,
        slack_fraction: report.slack_fraction,
        retightenings: report.retightenings,
        min_taut_tension_n: report.min_taut_tension_n,
        freewheel_share: report.freewheel_share,
        settled: settled(
            info.regular_period.is_some(),
            report.power_halves_w,
            report.absorbed_halves_w,
            report.stored_drift,
        ),
        stored_drift: report.stored_drift,
        power_halves_w: report.power_halves_w,
        absorbed_halves_w: report.absorbed_halves_w,
        curtailed_energy_j: report.curtailed_energy_j,
        time_at_speed_limit_s: report.time_at_speed_limit_s,
    };
    Ok(Response {
        summary,
        series: report.series,
        latches,
        outcome,
        thesis: report.thesis,
    })
}

/// The time that divides the window [a, b] into the halves settling is judged by: its middle,
/// or in regular waves of period T the whole number of periods nearest below it (halves of
/// whole periods, so that a periodic steady state's halves have the same mean).
pub fn window_midpoint(a: f64, b: f64, period: Option<f64>) -> f64 {
    match period {
        Some(t) if t > 0.0 => {
            let n = ((b - a) / t + 1e-9).floor();
            a + (n / 2.0).floor() * t
        }
        _ => 0.5 * (a + b),
    }
}

/// The mean rate of accumulator `k` over the window's halves [a, mid] and [mid, b], from the
/// states at a, mid and b (`None` without a midpoint strictly inside the window).
pub fn half_means(run: &RunRecord, k: usize) -> Option<[f64; 2]> {
    let (a, b) = run.window;
    let (ya, yb) = run.window_states;
    let (mid, ym) = run.midpoint?;
    (mid > a && mid < b).then(|| [(ym[k] - ya[k]) / (mid - a), (yb[k] - ym[k]) / (b - mid)])
}

/// How far apart the mean powers of a window's two halves may be, relative to the larger, for
/// the run to count as settled ([`settled`]).
pub const SETTLE_TOLERANCE: f64 = 0.05;

/// Whether a run settled: the stored energy changed over the window by no more than
/// [`SETTLE_TOLERANCE`] of the energy absorbed in it, and in `regular` waves the mean
/// mechanical and the mean absorbed power of the window's two halves (whole periods each)
/// also agree within that share of the larger (`None` when none of the three is known).
///
/// The drift catches what the halves cannot: a flywheel whose speed grows steadily while its
/// generator sits at rated power takes the same power in both halves, and the same excess
/// goes into its store. The halves are not judged in irregular seas: two halves of a random
/// record differ by the sea's own variability (56.2 / 60.4 kW at Hs 2 m, Te 8 s, 800 s
/// window), not by a transient; they are reported.
pub fn settled(
    regular: bool,
    mech: Option<[f64; 2]>,
    absorbed: Option<[f64; 2]>,
    stored_drift: Option<f64>,
) -> Option<bool> {
    let (mech, absorbed) = if regular {
        (mech, absorbed)
    } else {
        (None, None)
    };
    let close = |h: [f64; 2]| {
        let scale = h[0].abs().max(h[1].abs());
        (h[1] - h[0]).abs() <= SETTLE_TOLERANCE * scale
    };
    match (mech, absorbed, stored_drift) {
        (None, None, None) => None,
        (m, a, d) => Some(
            m.is_none_or(close)
                && a.is_none_or(close)
                && d.is_none_or(|d| d.abs() <= SETTLE_TOLERANCE),
        ),
    }
}

/// (E(b) − E(a)) / W, the stored energy's change over the window relative to the energy `w`
/// absorbed in it (`None` when nothing was absorbed).
pub fn relative_drift(e_a: f64, e_b: f64, w: f64) -> Option<f64> {
    (w.abs() > 0.0).then(|| (e_b - e_a) / w.abs())
}
