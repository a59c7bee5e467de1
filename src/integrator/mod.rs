//! Adaptive Dormand–Prince 4(5) with dense output and located events, for hybrid
//! (mode-switching) systems — the thesis's `ode45` (section 3.1), written so that a
//! switch is never taken at a step's end only (model.md section 6).
//!
//! ```
//! use wecstudy::integrator::{Direction, Dopri5, EventAction, HybridSystem, Options, Status};
//!
//! /// A ball falling from 1 m; the event is the floor, and the run stops there.
//! struct Ball;
//! impl HybridSystem for Ball {
//!     fn dim(&self) -> usize { 2 }
//!     fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) { dy[0] = y[1]; dy[1] = -9.81; }
//!     fn n_switches(&self) -> usize { 1 }
//!     fn switches(&mut self, _t: f64, y: &[f64], g: &mut [f64]) { g[0] = y[0]; }
//!     fn direction(&self, _k: usize) -> Direction { Direction::Falling }
//!     fn on_event(&mut self, _k: usize, _t: f64, _y: &mut [f64]) -> EventAction { EventAction::Stop }
//! }
//! let mut y = [1.0, 0.0];
//! let mut solver = Dopri5::new(2, Options::default());
//! let out = solver.integrate(&mut Ball, 0.0, &mut y, 10.0, |_step| {});
//! assert!(matches!(out.status, Status::Stopped { .. }));
//! assert!((out.t - (2.0 / 9.81f64).sqrt()).abs() < 1e-9);
//! ```
//!
//! # Design
//! - The integrator knows neither physics nor control: the state vector, the mode and
//!   the switching functions g_k(t, y) are the [`HybridSystem`]'s. An event fires where
//!   a switching function crosses zero in its [`Direction`] within an accepted step.
//! - The crossing is located on the step's continuous extension (Hairer's 4th-order
//!   dense output of DOPRI5) by the Illinois variant of regula falsi, to
//!   [`Options::event_time_tol`]; each iterate evaluates only the function being located
//!   ([`HybridSystem::switch`]). The step is cut at the event (the part after it is
//!   discarded), [`HybridSystem::on_event`] switches the mode and may change the state
//!   (an impact), and integration restarts there with a fresh first stage.
//! - The event is placed at the end of the final bracket, on the far side of the
//!   crossing, so a switching function that survives the mode change does not fire again
//!   at the restart. A function that is exactly zero at a restart (e.g. a velocity that
//!   an impact set to zero) takes its starting sign from a probe a little way into the
//!   next step, so a crossing later in that step is still found.
//! - A crossing need not show as a sign change between step ends: a function that
//!   passes its threshold and returns within one step (a release that the elevation only
//!   grazes) has equal signs at both ends. Systems that give
//!   [`HybridSystem::switch_rates`] have such steps searched: where the rate at the two
//!   ends says g has an extremum between them on the side of zero it would cross from,
//!   the extremum is located (a root of dg/dt on the dense output and its derivative),
//!   and if g has crossed there, the first crossing is located as any other. So whether
//!   an event fires does not depend on the step size or the tolerance, only on g, on steps
//!   that resolve g. A turn that the tangents at the two ends show to stay well clear of
//!   zero (its estimated excursion, doubled, leaves g's sign) is not searched: in a
//!   wave-driven run most turns are metres from their threshold
//!   (`events::turn_stays_clear`, tested on steps up to h ω = 1.5 of the fastest content of
//!   g; the search itself assumes one extremum in the step, so it too needs g resolved).
//! - A system should leave each event in a mode whose switching functions are not
//!   already past their thresholds (e.g. do not latch when the release condition already
//!   holds): a function that starts on the wrong side never crosses, so never fires.
//! - Components from [`HybridSystem::error_controlled`] on (quadratures such as energy
//!   accumulators) are integrated with the same stages but excluded from error control.
//! - Guards: a step below [`Options::min_step`], non-finite values, more than
//!   [`Options::max_steps`], and more than [`Options::chatter_max_events`] events each
//!   within [`Options::chatter_window`] of the one before end the run with a [`Status`]
//!   saying what happened and when — never a hang, never a panic.
//!
//! Coefficients: Dormand & Prince (1980); dense output and step-size control as in
//! Hairer, Nørsett & Wanner, *Solving ODEs I*, code DOPRI5 (PI controller, β = 0.04).

// Index loops over several parallel work vectors read more clearly than zipped iterators here.
#![allow(clippy::needless_range_loop)]

mod events;
mod outcome;
mod system;

pub use outcome::{Options, Outcome, Stats, Status};
pub use system::{Direction, EventAction, HybridSystem};

/// One accepted (sub)step, with its continuous extension, handed to the observer.
pub struct Step<'a> {
    /// Start of the step.
    pub t0: f64,
    /// End of the step (an event time where the step was cut).
    pub t1: f64,
    h: f64,
    r: [&'a [f64]; 5],
}

impl Step<'_> {
    /// The state at `t` ∈ [t0, t1] from the 4th-order dense output, into `out`.
    pub fn interpolate(&self, t: f64, out: &mut [f64]) {
        dense_eval(&self.r, self.t0, self.h, t, out);
    }
    /// Length of the state vector.
    pub fn dim(&self) -> usize {
        self.r[0].len()
    }

    /// A step over [t0, t1] whose continuous extension has the coefficient vectors `r`
    /// (y(θ) = r₀ + θ (r₁ + (1 − θ) (r₂ + θ (r₃ + (1 − θ) r₄))), θ = (t − t0)/(t1 − t0)): for
    /// testing an observer on a state of known form.
    #[cfg(test)]
    pub(crate) fn from_coefficients(t0: f64, t1: f64, r: [&[f64]; 5]) -> Step<'_> {
        Step {
            t0,
            t1,
            h: t1 - t0,
            r,
        }
    }
}

/// The five coefficient vectors of a step's continuous extension, as slices (a free
/// function, so the solver can read them while writing its other work vectors).
#[inline]
fn coeffs(r: &[Vec<f64>; 5]) -> [&[f64]; 5] {
    [&r[0], &r[1], &r[2], &r[3], &r[4]]
}

/// The time derivative of the DOPRI5 continuous extension at `t` (same step), into `out`.
#[inline]
fn dense_rate(r: &[&[f64]; 5], t0: f64, h: f64, t: f64, out: &mut [f64]) {
    let th = if h != 0.0 { (t - t0) / h } else { 0.0 };
    let th1 = 1.0 - th;
    for i in 0..out.len() {
        // y = r0 + θ R, R = r1 + (1−θ) Q, Q = r2 + θ P, P = r3 + (1−θ) r4.
        let p = r[3][i] + th1 * r[4][i];
        let q = r[2][i] + th * p;
        let dq = p - th * r[4][i];
        let rr = r[1][i] + th1 * q;
        let dr = -q + th1 * dq;
        out[i] = (rr + th * dr) / h;
    }
}

/// Evaluates the DOPRI5 continuous extension at `t` for a step that started at `t0` with length `h`.
#[inline]
fn dense_eval(r: &[&[f64]; 5], t0: f64, h: f64, t: f64, out: &mut [f64]) {
    let th = if h != 0.0 { (t - t0) / h } else { 0.0 };
    let th1 = 1.0 - th;
    for i in 0..out.len() {
        out[i] = r[0][i] + th * (r[1][i] + th1 * (r[2][i] + th * (r[3][i] + th1 * r[4][i])));
    }
}

// Dormand–Prince 5(4) tableau.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// Step-size control (PI, as DOPRI5): fac = err^EXPO / facold^BETA, with SAFE and the floor
// 1e-4 on facold.
const BETA: f64 = 0.04;
const EXPO: f64 = 0.2 - BETA * 0.75;
const SAFE: f64 = 0.9;
const LN_FAC_FLOOR: f64 = -9.210340371976182; // ln 1e-4

/// The PI step-size controller of DOPRI5: fac = err^EXPO / facold^BETA, clamped to
/// [0.1, 5] after the safety factor, no growth right after a rejection.
struct Control {
    /// ln of the previous accepted step's error, floored at 1e-4.
    ln_facold: f64,
    last_rejected: bool,
}

impl Control {
    /// At the start and after every event.
    fn new() -> Control {
        Control {
            ln_facold: LN_FAC_FLOOR,
            last_rejected: false,
        }
    }

    /// The next step after accepting one of length `h` with error `err` ≤ 1. Powers as
    /// exponentials of logarithms: one ln and one exp instead of two powf per step (pow took
    /// a tenth of a sweep's time).
    fn accepted(&mut self, h: f64, err: f64) -> f64 {
        let ln_err = err.ln();
        let fac = ((EXPO * ln_err - BETA * self.ln_facold).exp() / SAFE).clamp(0.1, 5.0);
        let mut hnew = h / fac;
        if self.last_rejected {
            hnew = hnew.min(h);
        }
        self.ln_facold = ln_err.max(LN_FAC_FLOOR);
        self.last_rejected = false;
        hnew
    }

    /// The retry after rejecting a step of length `h` with error `err` > 1.
    fn rejected(&mut self, h: f64, err: f64) -> f64 {
        self.last_rejected = true;
        h / ((EXPO * err.ln()).exp() / SAFE).min(5.0)
    }
}

/// The solver and its work space (allocated once; a run allocates nothing while stepping).
#[derive(Debug, Clone)]
pub struct Dopri5 {
    opts: Options,
    n: usize,
    k: [Vec<f64>; 7],
    y1: Vec<f64>,
    ys: Vec<f64>,
    r: [Vec<f64>; 5],
    g0: Vec<f64>,
    g1: Vec<f64>,
    gt: Vec<f64>,
    /// Scratch for the iterates of event location (apart from `gt`, which holds the probe's
    /// values while the step's switches are scanned).
    gs: Vec<f64>,
    dg0: Vec<f64>,
    dg1: Vec<f64>,
    rates: bool,
    armed: Vec<bool>,
    yt: Vec<f64>,
    ydt: Vec<f64>,
}

impl Dopri5 {
    /// A solver for systems of dimension `dim`.
    pub fn new(dim: usize, opts: Options) -> Self {
        let v = || vec![0.0; dim];
        Dopri5 {
            opts,
            n: dim,
            k: [v(), v(), v(), v(), v(), v(), v()],
            y1: v(),
            ys: v(),
            r: [v(), v(), v(), v(), v()],
            g0: Vec::new(),
            g1: Vec::new(),
            gt: Vec::new(),
            gs: Vec::new(),
            dg0: Vec::new(),
            dg1: Vec::new(),
            rates: false,
            armed: Vec::new(),
            yt: v(),
            ydt: v(),
        }
    }

    /// The options in use.
    pub fn options(&self) -> &Options {
        &self.opts
    }

    fn resize(&mut self, dim: usize) {
        if dim != self.n {
            *self = Dopri5::new(dim, self.opts.clone());
        }
    }

    /// Integrates `sys` from `t0` to `t_end`, starting from and leaving the state in `y`.
    ///
    /// `observer` is called once for every accepted (sub)step, in order, with the step's
    /// dense output; it is where a caller samples output or accumulates statistics.
    ///
    /// Each step: `stages` (try a step), `error_norm`, then for an accepted one
    /// `dense_coefficients`, `scan_events` and either `accept` or `handle_event`.
    pub fn integrate<S, O>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y: &mut [f64],
        t_end: f64,
        mut observer: O,
    ) -> Outcome
    where
        S: HybridSystem + ?Sized,
        O: FnMut(&Step),
    {
        let n = sys.dim();
        assert_eq!(y.len(), n, "state length must equal HybridSystem::dim()");
        self.resize(n);
        let nerr = sys.error_controlled().min(n);
        let mut stats = Stats::default();
        let mut t = t0;
        let done = |status: Status, t: f64, stats: Stats| Outcome { status, t, stats };
        if t_end.is_nan() || t_end <= t0 {
            return done(Status::Finished, t, stats);
        }
        if y.iter().any(|v| !v.is_finite()) {
            return done(Status::NonFinite { t }, t, stats);
        }
        let h_max = self.opts.max_step.min(t_end - t0);

        sys.rhs(t, y, &mut self.k[0]);
        stats.rhs_evals += 1;
        self.arm_switches(sys, t, y, &mut stats);

        let mut h = match self.opts.initial_step {
            Some(h) => h.min(h_max),
            None => {
                let h = self.initial_step(sys, t, y, nerr, h_max);
                stats.rhs_evals += 1;
                h
            }
        };
        let mut control = Control::new();
        let mut chatter = 0usize;
        let mut last_event_t = f64::NEG_INFINITY;
        let mut nonfinite_retries = 0usize;

        loop {
            if stats.accepted + stats.rejected >= self.opts.max_steps {
                return done(Status::MaxSteps { t }, t, stats);
            }
            let remaining = t_end - t;
            if remaining <= self.opts.min_step.max(1e-14 * t.abs()) {
                return done(Status::Finished, t, stats);
            }
            if h >= remaining {
                h = remaining;
            }
            if h < self.opts.min_step {
                return done(Status::StepSizeTooSmall { t, h }, t, stats);
            }

            // Try a step.
            self.stages(sys, t, y, h);
            stats.rhs_evals += 6;
            let Some(err) = self.error_norm(y, h, nerr) else {
                nonfinite_retries += 1;
                stats.rejected += 1;
                if nonfinite_retries > 60 {
                    return done(Status::NonFinite { t }, t, stats);
                }
                h *= 0.1;
                control.last_rejected = true;
                continue;
            };
            nonfinite_retries = 0;
            if err > 1.0 {
                stats.rejected += 1;
                h = control.rejected(h, err);
                continue;
            }

            // Accepted: dense output, then the events inside the step.
            stats.accepted += 1;
            self.dense_coefficients(y, h);
            match self.scan_events(sys, t, h, &mut stats) {
                None => {
                    let step = Step {
                        t0: t,
                        t1: t + h,
                        h,
                        r: self.step_refs(),
                    };
                    observer(&step);
                    sys.observe(&step);
                    t += h;
                    self.accept(sys, y);
                    h = control.accepted(h, err).min(h_max);
                }
                Some((k, te)) => {
                    let step = Step {
                        t0: t,
                        t1: te,
                        h,
                        r: self.step_refs(),
                    };
                    observer(&step);
                    sys.observe(&step);
                    dense_eval(&self.step_refs(), t, h, te, y);
                    t = te;
                    stats.events += 1;
                    if t - last_event_t <= self.opts.chatter_window {
                        chatter += 1;
                        if chatter >= self.opts.chatter_max_events {
                            let status = Status::Chattering {
                                t,
                                events: chatter + 1,
                            };
                            return done(status, t, stats);
                        }
                    } else {
                        chatter = 0;
                    }
                    last_event_t = t;
                    if let Some(status) = self.handle_event(sys, k, t, y, &mut stats) {
                        return done(status, t, stats);
                    }
                    control = Control::new();
                    h = h.min(h_max);
                }
            }
        }
    }

    /// Hairer's scaled RMS norm of the embedded error estimate of the step just tried, on the
    /// error-controlled part only; `None` when the step or its estimate is not finite.
    fn error_norm(&self, y: &[f64], h: f64, nerr: usize) -> Option<f64> {
        let (rtol, atol) = (self.opts.rtol, self.opts.atol);
        let n = self.n;
        // Slices of their known lengths first, so that the loops carry no bounds checks.
        let (y1, k7) = (&self.y1[..n], &self.k[6][..n]);
        if y1.iter().chain(k7).any(|v| !v.is_finite()) {
            return None;
        }
        if nerr == 0 {
            return Some(0.0);
        }
        let [k1, _, k3, k4, k5, k6, _] = &self.k;
        let (k1, k3, k4, k5, k6) = (
            &k1[..nerr],
            &k3[..nerr],
            &k4[..nerr],
            &k5[..nerr],
            &k6[..nerr],
        );
        let (y, y1, k7) = (&y[..nerr], &y1[..nerr], &k7[..nerr]);
        let mut err = 0.0;
        for i in 0..nerr {
            let e =
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            let sc = atol + rtol * y[i].abs().max(y1[i].abs());
            err += (e / sc) * (e / sc);
        }
        let err = (err / nerr as f64).sqrt();
        err.is_finite().then_some(err)
    }

    /// The continuous extension of the accepted step of length `h` from `y` (into `self.r`).
    fn dense_coefficients(&mut self, y: &[f64], h: f64) {
        let n = self.n;
        let [k1, _, k3, k4, k5, k6, k7] = &self.k;
        let (k1, k3, k4, k5, k6, k7) = (&k1[..n], &k3[..n], &k4[..n], &k5[..n], &k6[..n], &k7[..n]);
        let (y, y1) = (&y[..n], &self.y1[..n]);
        let [r0, r1, r2, r3, r4] = &mut self.r;
        let (r0, r1, r2, r3, r4) = (
            &mut r0[..n],
            &mut r1[..n],
            &mut r2[..n],
            &mut r3[..n],
            &mut r4[..n],
        );
        for i in 0..n {
            let ydiff = y1[i] - y[i];
            let bspl = h * k1[i] - ydiff;
            r0[i] = y[i];
            r1[i] = ydiff;
            r2[i] = bspl;
            r3[i] = ydiff - h * k7[i] - bspl;
            r4[i] =
                h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
    }

    /// Moves to the end of an accepted step without an event: y = y1, FSAL, and the switching
    /// functions' values there become the next step's starting values.
    fn accept<S: HybridSystem + ?Sized>(&mut self, sys: &S, y: &mut [f64]) {
        y.copy_from_slice(&self.y1);
        self.k.swap(0, 6); // FSAL
        for k in 0..sys.n_switches() {
            if !self.armed[k] && self.g1[k] != 0.0 && self.g1[k].is_finite() {
                self.armed[k] = true;
            }
            self.g0[k] = self.g1[k];
            self.dg0[k] = self.dg1[k];
        }
    }

    fn step_refs(&self) -> [&[f64]; 5] {
        coeffs(&self.r)
    }

    /// Stages 2–7 of a step of length `h` from (t, y), with k[0] = f(t, y); y1 = 5th-order solution.
    fn stages<S: HybridSystem + ?Sized>(&mut self, sys: &mut S, t: f64, y: &[f64], h: f64) {
        let n = self.n;
        let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
        let ys = &mut self.ys;
        for i in 0..n {
            ys[i] = y[i] + h * A21 * k1[i];
        }
        sys.rhs(t + C2 * h, ys, k2);
        for i in 0..n {
            ys[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        sys.rhs(t + C3 * h, ys, k3);
        for i in 0..n {
            ys[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        sys.rhs(t + C4 * h, ys, k4);
        for i in 0..n {
            ys[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        sys.rhs(t + C5 * h, ys, k5);
        for i in 0..n {
            ys[i] =
                y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        sys.rhs(t + h, ys, k6);
        let y1 = &mut self.y1;
        for i in 0..n {
            y1[i] =
                y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        sys.rhs(t + h, y1, k7);
    }

    /// Hairer's initial step estimate (uses k[0] = f(t, y); one extra evaluation into k[1]).
    fn initial_step<S: HybridSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
        nerr: usize,
        h_max: f64,
    ) -> f64 {
        let (rtol, atol) = (self.opts.rtol, self.opts.atol);
        let m = nerr.max(1) as f64;
        let (mut dnf, mut dny) = (0.0, 0.0);
        for i in 0..nerr {
            let sk = atol + rtol * y[i].abs();
            dnf += (self.k[0][i] / sk).powi(2);
            dny += (y[i] / sk).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        h = h.min(h_max);
        for i in 0..self.n {
            self.ys[i] = y[i] + h * self.k[0][i];
        }
        let (ys, k1) = (&self.ys, &mut self.k[1]);
        sys.rhs(t + h, ys, k1);
        let mut der2 = 0.0;
        for i in 0..nerr {
            let sk = atol + rtol * y[i].abs();
            der2 += ((self.k[1][i] - self.k[0][i]) / sk).powi(2);
        }
        let der2 = (der2 / m).sqrt() / h;
        let der12 = der2.max((dnf / m).sqrt());
        let h1 = if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(0.2)
        };
        (100.0 * h).min(h1).min(h_max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Decay;
    impl HybridSystem for Decay {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = -y[0];
        }
        fn n_switches(&self) -> usize {
            0
        }
        fn switches(&mut self, _t: f64, _y: &[f64], _g: &mut [f64]) {}
        fn direction(&self, _k: usize) -> Direction {
            Direction::Either
        }
        fn on_event(&mut self, _k: usize, _t: f64, _y: &mut [f64]) -> EventAction {
            EventAction::Continue
        }
    }

    #[test]
    fn exponential_decay_matches_closed_form_within_tolerance() {
        for &tol in &[1e-4, 1e-7, 1e-10] {
            let mut y = [1.0];
            let mut s = Dopri5::new(1, Options::with_tolerances(tol, tol));
            let out = s.integrate(&mut Decay, 0.0, &mut y, 5.0, |_| {});
            assert_eq!(out.status, Status::Finished);
            assert!(
                (y[0] - (-5.0f64).exp()).abs() < 50.0 * tol,
                "tol {tol}: {}",
                y[0]
            );
        }
    }

    /// g(t) = ±(c − (t − 5)²): with c = 1e-8 beyond zero only for 0.2 ms around t = 5,
    /// inside one step of a trivially smooth ODE (the step grows to seconds).
    struct Graze {
        rates: bool,
        direction: Direction,
        sign: f64,
        offset: f64,
        fired: Vec<f64>,
    }
    impl HybridSystem for Graze {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, _t: f64, _y: &[f64], dy: &mut [f64]) {
            dy[0] = 1.0;
        }
        fn n_switches(&self) -> usize {
            1
        }
        fn switches(&mut self, t: f64, _y: &[f64], g: &mut [f64]) {
            g[0] = self.sign * (self.offset - (t - 5.0) * (t - 5.0));
        }
        fn switch_rates(&mut self, t: f64, _y: &[f64], _dy: &[f64], dg: &mut [f64]) -> bool {
            dg[0] = self.sign * (-2.0 * (t - 5.0));
            self.rates
        }
        fn direction(&self, _k: usize) -> Direction {
            self.direction
        }
        fn on_event(&mut self, _k: usize, t: f64, _y: &mut [f64]) -> EventAction {
            self.fired.push(t);
            EventAction::Continue
        }
    }

    #[test]
    fn a_crossing_that_returns_within_one_step_is_found_with_switch_rates() {
        for (direction, sign) in [
            (Direction::Rising, 1.0),
            (Direction::Falling, -1.0),
            (Direction::Either, 1.0),
            (Direction::Either, -1.0),
        ] {
            for tol in [1e-3, 1e-6] {
                let mut sys = Graze {
                    rates: true,
                    direction,
                    sign,
                    offset: 1e-8,
                    fired: vec![],
                };
                let mut y = [0.0];
                let mut s = Dopri5::new(1, Options::with_tolerances(tol, tol));
                let out = s.integrate(&mut sys, 0.0, &mut y, 20.0, |_| {});
                assert_eq!(out.status, Status::Finished);
                assert!(out.stats.accepted < 20, "{:?}", out.stats);
                // Both crossings, 5 ∓ 1e-4, to the event tolerance (the second only for Either).
                let expect: &[f64] = if direction == Direction::Either {
                    &[5.0 - 1e-4, 5.0 + 1e-4]
                } else {
                    &[5.0 - 1e-4]
                };
                assert_eq!(
                    sys.fired.len(),
                    expect.len(),
                    "{direction:?} {sign}: {:?}",
                    sys.fired
                );
                for (a, b) in sys.fired.iter().zip(expect) {
                    assert!((a - b).abs() < 1e-9, "{direction:?}: {a} vs {b}");
                }
            }
        }
        // Without rates the same crossing falls between two step ends and is not seen:
        // the reason the rates exist.
        let mut sys = Graze {
            rates: false,
            direction: Direction::Rising,
            sign: 1.0,
            offset: 1e-8,
            fired: vec![],
        };
        let mut y = [0.0];
        Dopri5::new(1, Options::default()).integrate(&mut sys, 0.0, &mut y, 20.0, |_| {});
        assert!(sys.fired.is_empty(), "{:?}", sys.fired);
    }

    /// y = t, with g₀ = t (0.9 − t), g₁ = 0.8 − t and g₂ = t (0.5 − t), all falling: g₀ and g₂
    /// are zero at the start, so they are armed from the probe a little way into the first step.
    struct ThreeSwitches;
    impl HybridSystem for ThreeSwitches {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, _t: f64, _y: &[f64], dy: &mut [f64]) {
            dy[0] = 1.0;
        }
        fn n_switches(&self) -> usize {
            3
        }
        fn switches(&mut self, _t: f64, y: &[f64], g: &mut [f64]) {
            g[0] = y[0] * (0.9 - y[0]);
            g[1] = 0.8 - y[0];
            g[2] = y[0] * (0.5 - y[0]);
        }
        fn direction(&self, _k: usize) -> Direction {
            Direction::Falling
        }
        fn on_event(&mut self, _k: usize, _t: f64, _y: &mut [f64]) -> EventAction {
            EventAction::Stop
        }
    }

    /// Locating one switch's crossing must not overwrite the probe values another switch is
    /// armed with in the same step: in one step over [0, 1] the probe (for g₀) also holds g₂'s
    /// value, g₁ is located next (at 0.8), and g₂ must still be armed with its probe value,
    /// so that its earlier crossing at 0.5 is the event.
    #[test]
    fn a_switch_armed_at_the_probe_keeps_the_probe_value_while_another_is_located() {
        let opts = Options {
            initial_step: Some(1.0),
            ..Options::default()
        };
        let mut y = [0.0];
        let out = Dopri5::new(1, opts).integrate(&mut ThreeSwitches, 0.0, &mut y, 2.0, |_| {});
        let Status::Stopped { t, switch } = out.status else {
            panic!("{:?}", out.status)
        };
        assert_eq!(switch, 2, "at t = {t}");
        assert!((t - 0.5).abs() < 1e-9, "{t}");
        assert_eq!(out.stats.accepted, 1);
    }

    #[test]
    fn an_extremum_short_of_zero_fires_nothing() {
        let mut sys = Graze {
            rates: true,
            direction: Direction::Rising,
            sign: 1.0,
            offset: -1e-8,
            fired: vec![],
        };
        let mut y = [0.0];
        let out = Dopri5::new(1, Options::default()).integrate(&mut sys, 0.0, &mut y, 20.0, |_| {});
        assert_eq!(out.status, Status::Finished);
        assert!(sys.fired.is_empty(), "{:?}", sys.fired);
    }

    #[test]
    fn dense_output_is_fourth_order_accurate() {
        let mut y = [1.0];
        let mut s = Dopri5::new(1, Options::with_tolerances(1e-9, 1e-12));
        let mut worst: f64 = 0.0;
        let mut buf = [0.0];
        s.integrate(&mut Decay, 0.0, &mut y, 3.0, |st| {
            for j in 0..=10 {
                let tt = st.t0 + (st.t1 - st.t0) * j as f64 / 10.0;
                st.interpolate(tt, &mut buf);
                worst = worst.max((buf[0] - (-tt).exp()).abs());
            }
        });
        assert!(worst < 1e-8, "dense output error {worst}");
    }
}
