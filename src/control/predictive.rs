//! Predictive latching (the thesis's first future study, chapter 5): at each latch the
//! controller forecasts the heave excitation force over a horizon
//! ([`super::predictor`]) and picks the release time that maximises the energy the
//! *linear* heave model absorbs over that horizon. The same [`Planner`] with the true future
//! and a longer, finer horizon is the non-causal bound `latch_optimal`
//! (the `latch_optimal` strategy kind).
//!
//! # The planning problem
//! The linear heave model [2.48, 3.12] with state x = [q₃, q̇₃, z] (z the radiation states
//! driven by q̇₃ alone): (M + A∞) q̈ = F − (C + K) q − B q̇ − c̃ᵀz, ż = Ã z + b̃ q̇; held:
//! q̇ = 0, ż = Ã z. Both are discretised exactly on a grid of step Δ (zero-order hold of
//! the force at each step's midpoint). For each candidate hold j Δ the model is held j
//! steps, released, runs free to its next velocity zero, where it is latched again and
//! released by one of two continuation policies — the same hold j Δ (the periodic optimum in
//! regular waves), or a quarter natural period before the forecast force's next peak in the
//! stroke's direction (velocity in phase with the force) — and so on to the horizon. The
//! value of a candidate is the better of the two: the damper's work B∫q̇² over the horizon
//! plus the mechanical energy ½(M+A∞)q̇² + ½(C+K)q² left at its end. The best candidate is refined between grid points by a parabola through it
//! and its neighbours. A horizon that reaches the end of the run's averaging window
//! ([`Planner::with_end`]) is cut there and values no energy left at its end: no work after
//! the window counts, and beyond the record the excitation is not defined (held at its last
//! value, a stored ½(C+K)q² would otherwise make holding to the end look best).
//!
//!
//! # Cost
//! The model is linear between latches, so the planner propagates it in closed form: the
//! forced response P from rest over the horizon once per plan, the powers of the free and
//! held transitions once per run, and a free stroke released at step r from x_r as
//! x_{r+m} = P_{r+m} + Φᵐ(x_r − P_r) (plus the drag's kicks to the velocity, a scalar
//! convolution): a step costs a d-long dot product instead of a d×d product. The numbers a
//! stroke reads step by step lie side by side (the velocity rows of Φᵐ, and its velocity
//! columns reversed, so that the drag's convolution is one dot product in four running sums):
//! the bound's planned run took 813 → 695 million instructions on the bench's core case,
//! 658 M with the stroke's dot product four terms a loop, and 508 M with the search compiled
//! for each state size (`search`: the same sums; `wecstudy bench predictive`;
//! docs/predictive-latching.md, "Cost", has the whole run's figures). The AR model
//! is fitted on a fixed grid of the record's samples whose normal equations slide with the
//! window ([`super::predictor::SlidingFit`]), so a refit costs O(p²) per new sample.
//!
//! ```
//! use nalgebra::{DMatrix, DVector};
//! use wecstudy::control::predictive::{LinearHeave, Planner, PlannerSettings};
//! use wecstudy::control::predictor::PredictorKind;
//! // A buoy without radiation memory: M = 85 t, C = 5e5 N/m, B = 1e5 N·s/m.
//! let model = LinearHeave { mass: 85e3, stiffness: 5e5, damping: 1e5,
//!     rad_a: DMatrix::zeros(0, 0), rad_b: DVector::zeros(0), rad_c: DVector::zeros(0), drag: 0.0 };
//! let s = PlannerSettings::for_period(PredictorKind::Perfect, 8.0, 1.0, 32.0);
//! let mut p = Planner::new(&model, s).unwrap();
//! // Latched at the bottom (q = −0.5 m) as the force F = −1e5 cos(ω t) (T = 8 s) is at its
//! // most downward: the release waits for the force to turn up, before its peak at T/2.
//! let w = std::f64::consts::TAU / 8.0;
//! let hold = p.plan(0.0, &[-0.5, 0.0], &|t| -1e5 * (w * t).cos());
//! println!("release after {hold:.2} s");
//! assert!(hold > 1.0 && hold < 4.0, "{hold}");
//! ```

use nalgebra::{DMatrix, DVector};

use super::kalman::{Covariance, steady_forecast};

mod search;
pub use super::plan_settings::{
    OPTIMAL_HORIZON_PERIODS, OPTIMAL_STEPS_PER_PERIOD, PREDICTIVE_HORIZON_PERIODS,
    PREDICTIVE_STEPS_PER_PERIOD, PlannerSettings, resolve, validate,
};
use super::predictor::{ArModel, PredictorKind, SlidingFit};
use crate::{Error, Result};

/// The linear heave model the planner predicts with (built by the simulation from the
/// device's body and radiation fit; see the module docs for the equations).
#[derive(Debug, Clone, PartialEq)]
pub struct LinearHeave {
    /// M + A∞,33, kg.
    pub mass: f64,
    /// C33 + K_pto, N/m.
    pub stiffness: f64,
    /// The damper B while free, N·s/m.
    pub damping: f64,
    /// Ã (n_r × n_r).
    pub rad_a: DMatrix<f64>,
    /// b̃: ż = Ã z + b̃ q̇₃.
    pub rad_b: DVector<f64>,
    /// c̃: the radiation force on heave is −c̃ᵀ z.
    pub rad_c: DVector<f64>,
    /// ½ρ C_D S of heave, kg/m [2.46]: the bound's model adds the drag −d|q̇|q̇ (split off
    /// each step, implicitly); 0 in predictive latching's linear model.
    pub drag: f64,
}

/// A recorded latching schedule (latch times and holds), replayed with every hold shifted
/// by `offset`: a latch within `tol` of a recorded one is held as long plus the offset, any
/// other is declined (the buoy stays free). The bound's polish pass runs these on the
/// simulated system itself.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    /// Latch times, s, ascending.
    pub starts: Vec<f64>,
    /// Their holds, s.
    pub holds: Vec<f64>,
    /// Added to every hold, s.
    pub offset: f64,
    /// Largest distance from a recorded latch that still matches it, s.
    pub tol: f64,
}

impl Replay {
    /// The hold for a latch at `t`, s (0: decline).
    pub fn hold_at(&self, t: f64) -> f64 {
        let i = self.starts.partition_point(|&s| s < t);
        let near = [i.checked_sub(1), (i < self.starts.len()).then_some(i)]
            .into_iter()
            .flatten()
            .min_by(|&a, &b| {
                (self.starts[a] - t)
                    .abs()
                    .total_cmp(&(self.starts[b] - t).abs())
            });
        match near {
            Some(k) if (self.starts[k] - t).abs() <= self.tol => {
                (self.holds[k] + self.offset).max(0.0)
            }
            _ => 0.0,
        }
    }
}

/// The release planner of predictive latching and of the bound (module docs).
#[derive(Debug, Clone)]
pub struct Planner {
    settings: PlannerSettings,
    d: usize,
    mass: f64,
    stiffness: f64,
    damping: f64,
    /// Δ d / (M + A∞): the drag's step factor.
    drag_step: f64,
    /// Free transition Φ_f (row-major d×d) and force input Γ_f.
    phi_f: Vec<f64>,
    gam_f: Vec<f64>,
    /// Powers Φ_fᵐ, m = 0 … steps (each column-major d×d): a free stroke is propagated in
    /// closed form from its release (module docs, "Cost").
    pow_f: Vec<f64>,
    /// The velocity rows of those powers, (Φ_fᵐ)₁., m = 0 … steps, one after another: what
    /// a free stroke reads at each step.
    pow_v: Vec<f64>,
    /// The velocity columns of those powers, reversed: for component i the steps + 1
    /// numbers (Φ_f^{steps−j})ᵢ₁, j = 0 … steps, so that the drag's kicks δ_l are summed
    /// with (Φ_f^{m−l})ᵢ₁ as one dot product of adjacent numbers.
    col_rev: Vec<f64>,
    /// Powers of the held transition of z, Φ_hᵐ, m = 0 … steps (each n_r × n_r).
    pow_h: Vec<f64>,
    steps: usize,
    /// Work space.
    forecast: Vec<f64>,
    /// The forced response P_k from a zero state at the plan's start, k = 0 … n.
    part: Vec<f64>,
    held: Vec<f64>,
    values: Vec<f64>,
    x: Vec<f64>,
    x1: Vec<f64>,
    y: Vec<f64>,
    /// The drag's velocity kicks δ_m of the stroke being propagated.
    kicks: Vec<f64>,
    /// The base policy's release step from each step for an upward (downward) stroke.
    release_up: Vec<usize>,
    release_down: Vec<usize>,
    /// A quarter of the model's natural period, in grid steps.
    lead: usize,
    /// The end of the run's averaging window, s: no work after it counts, so a horizon that
    /// reaches it is cut there and values no energy left at its end (`INFINITY`: no end).
    end_s: f64,
    /// The last AR fit, the time it was made at and its window's mean square.
    fit: Option<(ArModel, f64, f64)>,
    /// The sliding normal equations the AR model is fitted from.
    sliding: SlidingFit,
    /// The Kalman filter's covariance and the record sample it has been carried to.
    kalman: Option<(Covariance, usize)>,
    /// A recorded schedule to replay instead of planning (the bound's polish pass).
    replay: Option<Replay>,
    /// The hold search's coarse stride, in grid steps ([`Planner::with_coarse_stride`]).
    stride: usize,
    /// Number of releases planned.
    pub decisions: usize,
}

/// The powers Φ⁰ … Φ^`m` of the row-major n×n `phi`, one after another.
fn powers(phi: &[f64], n: usize, m: usize) -> Vec<f64> {
    let nn = n * n;
    let mut out = vec![0.0; (m + 1) * nn];
    for i in 0..n {
        out[i * n + i] = 1.0;
    }
    for k in 1..=m {
        let (done, rest) = out.split_at_mut(k * nn);
        let prev = &done[(k - 1) * nn..];
        for i in 0..n {
            for j in 0..n {
                rest[i * n + j] = (0..n).map(|l| phi[i * n + l] * prev[l * n + j]).sum();
            }
        }
    }
    out
}

impl Planner {
    /// The planner of `model` under `settings`; errors name the setting at fault.
    pub fn new(model: &LinearHeave, settings: PlannerSettings) -> Result<Planner> {
        let pos = |v: f64, f: &str| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::invalid(f, format!("{v} must be finite and > 0")))
            }
        };
        pos(settings.horizon_s, "control.horizon_s")?;
        pos(settings.dt_s, "control planning step")?;
        pos(settings.sample_s, "control predictor sample interval")?;
        pos(settings.window_s, "control.window_s")?;
        pos(model.mass, "linear model mass")?;
        if settings.order == 0 {
            return Err(Error::invalid("control.order", "0 must be ≥ 1"));
        }
        if settings.window_s < (2 * settings.order + 2) as f64 * settings.sample_s {
            return Err(Error::invalid(
                "control.window_s",
                format!(
                    "{} s holds fewer than 2 × order + 2 = {} samples {} s apart",
                    settings.window_s,
                    2 * settings.order + 2,
                    settings.sample_s
                ),
            ));
        }
        let nr = model.rad_a.nrows();
        let d = 2 + nr;
        let dt = settings.dt_s;
        // Augmented [[A, g], [0, 0]] Δ: its exponential holds Φ and Γ (zero-order hold).
        let mut aug = DMatrix::<f64>::zeros(d + 1, d + 1);
        aug[(0, 1)] = 1.0;
        aug[(1, 0)] = -model.stiffness / model.mass;
        aug[(1, 1)] = -model.damping / model.mass;
        for i in 0..nr {
            aug[(1, 2 + i)] = -model.rad_c[i] / model.mass;
            aug[(2 + i, 1)] = model.rad_b[i];
            for j in 0..nr {
                aug[(2 + i, 2 + j)] = model.rad_a[(i, j)];
            }
        }
        aug[(1, d)] = 1.0 / model.mass;
        let e = (aug * dt).exp();
        let phi_f: Vec<f64> = (0..d * d).map(|k| e[(k / d, k % d)]).collect();
        let gam_f: Vec<f64> = (0..d).map(|i| e[(i, d)]).collect();
        let eh = (&model.rad_a * dt).exp();
        let phi_h: Vec<f64> = (0..nr * nr).map(|k| eh[(k / nr, k % nr)]).collect();
        if phi_f.iter().chain(&phi_h).any(|v| !v.is_finite()) {
            return Err(Error::numerical(
                "the linear heave model's transition is not finite",
            ));
        }
        let steps = (settings.horizon_s / dt).round().max(2.0) as usize;
        // The powers take (steps + 1) d² numbers: a horizon of a million planning steps
        // is no plan (the study's checks keep it to periods of steps).
        if steps > 1_000_000 {
            return Err(Error::invalid(
                "control.horizon_s",
                format!(
                    "{} s is {steps} planning steps of {dt} s: at most 1 000 000",
                    settings.horizon_s
                ),
            ));
        }
        let pow_f = powers(&phi_f, d, steps);
        let pow_h = powers(&phi_h, nr, steps);
        let dd = d * d;
        let pow_v: Vec<f64> = (0..=steps)
            .flat_map(|m| pow_f[m * dd + d..m * dd + 2 * d].iter().copied())
            .collect();
        let mut col_rev = vec![0.0; d * (steps + 1)];
        for i in 0..d {
            for j in 0..=steps {
                col_rev[i * (steps + 1) + steps - j] = pow_f[j * dd + i * d + 1];
            }
        }
        // Each power by columns: a latch forms the state Φᵐ y as Σ_c (Φᵐ)_{·c} y_c.
        let mut pow_f = pow_f;
        for pm in pow_f.chunks_exact_mut(dd) {
            for i in 0..d {
                for c in 0..i {
                    pm.swap(i * d + c, c * d + i);
                }
            }
        }
        Ok(Planner {
            settings,
            d,
            mass: model.mass,
            stiffness: model.stiffness,
            damping: model.damping,
            drag_step: settings.dt_s * model.drag.max(0.0) / model.mass,
            phi_f,
            gam_f,
            pow_f,
            pow_v,
            col_rev,
            pow_h,
            steps,
            forecast: vec![0.0; steps],
            part: vec![0.0; (steps + 1) * d],
            held: vec![0.0; (steps + 1) * d],
            values: vec![0.0; steps],
            y: vec![0.0; d],
            kicks: Vec::with_capacity(steps + 1),
            release_up: vec![0; steps],
            release_down: vec![0; steps],
            lead: (0.25 * std::f64::consts::TAU * (model.mass / model.stiffness.max(1e-300)).sqrt()
                / dt)
                .round() as usize,
            x: vec![0.0; d],
            x1: vec![0.0; d],
            end_s: f64::INFINITY,
            fit: None,
            sliding: SlidingFit::new(settings.order),
            kalman: None,
            replay: None,
            stride: 1,
            decisions: 0,
        })
    }

    /// The same planner, told that the run's averaging window ends at `end_s` (module docs:
    /// the end of the record).
    pub fn with_end(mut self, end_s: f64) -> Planner {
        self.end_s = end_s;
        self
    }

    /// The same planner searching its holds coarse to fine: the value of every `stride`-th
    /// hold, then of every hold within `stride` of the best of those (1: every hold, the
    /// default). The value of a hold is smooth in it on a fine grid (the linear model's
    /// strokes), so the coarse pass finds the peak and the fine one places it; the search
    /// costs about n/stride + 2 stride values instead of n.
    pub fn with_coarse_stride(mut self, stride: usize) -> Planner {
        self.stride = stride.max(1);
        self
    }

    /// The same planner replaying `replay` instead of planning.
    pub fn with_replay(mut self, replay: Replay) -> Planner {
        self.replay = Some(replay);
        self
    }

    /// The settings.
    pub fn settings(&self) -> &PlannerSettings {
        &self.settings
    }

    /// The state size 2 + n_r the planner expects.
    pub fn dim(&self) -> usize {
        self.d
    }

    /// The hold (s, ≥ 0) that maximises the predicted value at a latch at `t0` with the
    /// model's state `x0` = [q₃, q̇₃ (0), z] ([`Planner::dim`] long), `force` the heave
    /// excitation of the record: the predictor reads it at times ≤ t0 only, except
    /// [`PredictorKind::Perfect`], which reads the future.
    pub fn plan(&mut self, t0: f64, x0: &[f64], force: &dyn Fn(f64) -> f64) -> f64 {
        self.decisions += 1;
        if let Some(r) = &self.replay {
            return r.hold_at(t0);
        }
        self.fill_forecast(t0, force);
        let n = self.horizon_steps(t0);
        if n < 2 {
            return 0.0;
        }
        self.fill_base_policy(n);
        self.search_holds(x0, n)
    }

    /// The planning steps from `t0`: the horizon, cut at the window's end.
    fn horizon_steps(&self, t0: f64) -> usize {
        let left = ((self.end_s - t0) / self.settings.dt_s).floor();
        if left < self.steps as f64 {
            left.max(0.0) as usize
        } else {
            self.steps
        }
    }

    /// For each step k, where the base policy releases a stroke latched at k: `lead` steps
    /// before the next peak of the forecast force in the stroke's direction (at once when
    /// that is already past; at the horizon when no peak is left).
    fn fill_base_policy(&mut self, n: usize) {
        let f = &self.forecast[..n];
        for (sign, out) in [(1.0, &mut self.release_up), (-1.0, &mut self.release_down)] {
            let mut next = n;
            for k in (0..n).rev() {
                let v = sign * f[k];
                let prev = if k > 0 {
                    sign * f[k - 1]
                } else {
                    f64::NEG_INFINITY
                };
                let after = if k + 1 < n {
                    sign * f[k + 1]
                } else {
                    f64::NEG_INFINITY
                };
                if v > 0.0 && v >= prev && v >= after {
                    next = k;
                }
                out[k] = next.saturating_sub(self.lead);
            }
        }
    }

    /// The forecast of the force at the grid's midpoints t0 + (k + ½)Δ.
    fn fill_forecast(&mut self, t0: f64, force: &dyn Fn(f64) -> f64) {
        let dt = self.settings.dt_s;
        let s = self.settings;
        let mid = |k: usize| t0 + (k as f64 + 0.5) * dt;
        if s.predictor == PredictorKind::Perfect {
            for k in 0..self.steps {
                self.forecast[k] = force(mid(k));
            }
            return;
        }
        // The model is fitted on the record's samples at kΔs, k ≤ t0/Δs, of the past
        // window (causal by construction), sliding along the record ([`SlidingFit`]); the
        // forecast starts from the newest samples at t0 − iΔs, i ≥ 0, oldest first.
        let available = (t0 / s.sample_s).floor() as usize + 1;
        let window = ((s.window_s / s.sample_s).floor() as usize).min(available);
        let stale = match &self.fit {
            Some((_, at, _)) => t0 - at >= s.refit_s || t0 < *at,
            None => true,
        };
        if stale {
            let fit = self.sliding.fit(available - window, available, &mut |k| {
                force(k as f64 * s.sample_s)
            });
            let ms = self.sliding.mean_square();
            self.fit = fit.map(|ar| (ar, t0, ms));
        }
        let tail = match s.predictor {
            PredictorKind::Kalman => 4 * s.order,
            _ => s.order,
        };
        let m = window.min(tail.max(2));
        let past: Vec<f64> = (0..m)
            .map(|i| force(t0 - (m - 1 - i) as f64 * s.sample_s))
            .collect();
        let ahead = ((self.steps as f64 * dt) / s.sample_s).ceil() as usize + 3;
        let fc = match &self.fit {
            None => vec![0.0; ahead],
            Some((ar, _, var)) => match s.predictor {
                PredictorKind::Kalman => {
                    // The covariance is carried along the record's grid, one step a sample
                    // from the first fit's window on, with the model of the time.
                    let (a, q, r) = (&ar.coefficients, ar.residual_variance, s.noise * var);
                    let (cov, at) = self.kalman.get_or_insert_with(|| {
                        (Covariance::broad(s.order, *var), available - window)
                    });
                    cov.advance(a, q, r, available.saturating_sub(*at));
                    *at = (*at).max(available);
                    steady_forecast(a, &cov.gain(a, q, r), &past, ahead)
                }
                _ => ar.forecast(&past, ahead),
            },
        };
        // samples at u = 0 (the last measured, t0), 1, 2, … (forecast); Catmull-Rom between.
        let last = past.last().copied().unwrap_or(0.0);
        let before = if m >= 2 { past[m - 2] } else { last };
        let at = |i: isize| -> f64 {
            match i {
                i if i < -1 => before,
                -1 => before,
                0 => last,
                i => fc[((i - 1) as usize).min(fc.len() - 1)],
            }
        };
        for k in 0..self.steps {
            let u = (mid(k) - t0) / s.sample_s;
            let i = u.floor() as isize;
            let f = u - i as f64;
            let (p0, p1, p2, p3) = (at(i - 1), at(i), at(i + 1), at(i + 2));
            self.forecast[k] = 0.5
                * (2.0 * p1
                    + (-p0 + p2) * f
                    + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * f * f
                    + (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * f * f * f);
        }
    }

    /// The forecast of the last [`Planner::plan`] at t0 + (k + ½)Δ, k = 0, 1, … (for the
    /// prediction-accuracy figures).
    pub fn last_forecast(&self) -> &[f64] {
        &self.forecast
    }

    /// Forecasts the force at t0 + (k + ½)Δ over the horizon without planning (the
    /// prediction-accuracy check against horizon).
    pub fn forecast_at(&mut self, t0: f64, force: &dyn Fn(f64) -> f64) -> &[f64] {
        self.fill_forecast(t0, force);
        &self.forecast
    }
}
