//! The time a run's hull spends fully submerged and out of the water, and the keel's
//! re-entry speed, taken at the integrator's steps: each crossing of the relative heave
//! r = q₃ − η through the top (−freeboard) or the keel (+draft) is located on the step's
//! dense output, so the times do not depend on the output grid.
//!
//! ```
//! use wecstudy::simulation::wetting_clock::WettingClock;
//! // A hull with 6 m of draft and 3 m of freeboard, a window of 0–100 s, heave and its
//! // velocity at indices 0 and 1 of the state.
//! let clock = WettingClock::new(6.0, 3.0, (0.0, 100.0), 0, 1);
//! assert_eq!((clock.submerged_s(), clock.emerged_s()), (0.0, 0.0));
//! assert_eq!(clock.reentry_speed(), None);
//! ```
//!
//! A crossing and its return inside one step are not seen (as on an output grid, but at
//! the integrator's far finer steps); the located crossing is accurate to the dense
//! output's 4th order. The re-entry speed is −ṙ = η̇ − q̇₃ where r falls through the draft.
//!
//! A surging hull under nonlinear hydrostatics ([`WettingClock::with_surge`]) is wetted by
//! the surface on its displaced axis, η(X, t), which is what its forces see: the clock reads
//! η there (from the record's surge + heave sums on the fast path, from the incident field on
//! the panel path), and the re-entry speed is then dη/dt along the surge motion. A linear run
//! keeps η at the mean position, where its model takes the wave.

use std::any::Any;

use crate::body::Wetting;
use crate::integrator::Step;
use crate::simulation::buoy::Excitation;
use crate::waves::WaveExcitation;

/// The step of the central difference for dη/dt on the panel path's incident field, s:
/// its error (ω δ)²/6 ≤ 10⁻⁸ of η̇ for ω ≤ 7 rad/s.
const RATE_STEP_S: f64 = 3e-5;

/// Bisection iterations to locate a crossing inside a step: 2⁻⁶⁰ of the step.
const LOCATE_ITERATIONS: usize = 60;

/// Accumulates the time submerged and out of the water over a window (module docs).
#[derive(Debug, Clone)]
pub struct WettingClock {
    /// The two levels of r: [−freeboard, draft], m.
    levels: [f64; 2],
    window: (f64, f64),
    heave: (usize, usize),
    /// Surge and its velocity in the state, where the surface is read on the displaced axis.
    surge: Option<(usize, usize)>,
    buf: Vec<f64>,
    /// (t, r) at the end of the last step seen.
    prev: Option<(f64, f64)>,
    submerged: f64,
    emerged: f64,
    reentry: Option<f64>,
}

impl WettingClock {
    /// A clock for a hull of `draft_m` below and `freeboard_m` above its still waterline,
    /// over `window`, with heave and its velocity at state indices `q3`, `v3`.
    pub fn new(draft_m: f64, freeboard_m: f64, window: (f64, f64), q3: usize, v3: usize) -> Self {
        WettingClock {
            levels: [-freeboard_m, draft_m],
            window,
            heave: (q3, v3),
            surge: None,
            buf: vec![0.0; q3.max(v3) + 1],
            prev: None,
            submerged: 0.0,
            emerged: 0.0,
            reentry: None,
        }
    }

    /// The same clock reading the surface on the hull's axis displaced to surge (state
    /// indices `q1`, `v1` of surge and its velocity) where the record carries the wave in
    /// space: the fast path's surge + heave sums or the panel path's incident field (module
    /// docs). Elsewhere (a linear run, a measured record) η stays the one at the body.
    pub fn with_surge(mut self, q1: usize, v1: usize) -> Self {
        self.surge = Some((q1, v1));
        let top = self.buf.len().max(q1.max(v1) + 1);
        self.buf.resize(top, 0.0);
        self
    }

    /// Time over the window fully submerged (r below −freeboard), s.
    pub fn submerged_s(&self) -> f64 {
        self.submerged
    }

    /// Time over the window out of the water (r above the draft), s.
    pub fn emerged_s(&self) -> f64 {
        self.emerged
    }

    /// The fastest re-entry of the keel inside the window, m/s (`None`: none).
    pub fn reentry_speed(&self) -> Option<f64> {
        self.reentry
    }

    /// r = q₃ − η at `t` of `step`.
    fn relative(&mut self, step: &Step, surface: &dyn Excitation, t: f64) -> f64 {
        step.interpolate(t, &mut self.buf);
        self.buf[self.heave.0] - self.elevation(surface, t)
    }

    /// η at `t` where the hull is, from the state in `buf` (module docs).
    fn elevation(&self, surface: &dyn Excitation, t: f64) -> f64 {
        match (
            self.surge,
            (surface as &dyn Any).downcast_ref::<WaveExcitation>(),
        ) {
            (Some((q1, _)), Some(w)) => {
                let x = self.buf[q1];
                if let Some(f) = w.plane_froude_krylov() {
                    f.elevation(t, x)
                } else if let Some(field) = w.incident_wave() {
                    field.elevation(x, 0.0, t)
                } else {
                    surface.elevation(t)
                }
            }
            _ => surface.elevation(t),
        }
    }

    /// dη/dt where the hull is, along its surge velocity, from the state in `buf`.
    fn elevation_rate(&self, surface: &dyn Excitation, t: f64) -> f64 {
        match (
            self.surge,
            (surface as &dyn Any).downcast_ref::<WaveExcitation>(),
        ) {
            (Some((q1, v1)), Some(w)) => {
                let (x, v) = (self.buf[q1], self.buf[v1]);
                if let Some(f) = w.plane_froude_krylov() {
                    f.elevation_rate(t, x, v)
                } else if let Some(field) = w.incident_wave() {
                    let d = RATE_STEP_S;
                    (field.elevation(x + v * d, 0.0, t + d)
                        - field.elevation(x - v * d, 0.0, t - d))
                        / (2.0 * d)
                } else {
                    surface.elevation_rate(t)
                }
            }
            _ => surface.elevation_rate(t),
        }
    }

    /// Takes one accepted step of the run, with the incident surface at the body.
    pub fn observe(&mut self, step: &Step, surface: &dyn Excitation) {
        let (t0, t1) = (step.t0, step.t1);
        if t1 <= t0 || t1.is_nan() || t0.is_nan() {
            return;
        }
        let r0 = match self.prev {
            Some((t, r)) if t == t0 => r,
            _ => self.relative(step, surface, t0),
        };
        let r1 = self.relative(step, surface, t1);
        self.prev = Some((t1, r1));
        if t1 < self.window.0 || t0 > self.window.1 {
            return;
        }
        // Cut the step at each level crossing; classify each piece by its ends' mean side.
        let mut cuts = [(t0, r0), (t1, r1), (t1, r1)];
        let mut n = 1;
        let levels = self.levels;
        for (i, &level) in levels.iter().enumerate() {
            if (r0 - level) * (r1 - level) < 0.0 {
                let tc = self.locate(step, surface, level, (t0, r0), (t1, r1));
                if i == 1 && r1 < level && tc >= self.window.0 && tc <= self.window.1 {
                    let v3 = self.velocity(step, tc);
                    let speed = self.elevation_rate(surface, tc) - v3;
                    self.reentry = Some(self.reentry.map_or(speed, |v| v.max(speed)));
                }
                cuts[n] = (tc, level);
                n += 1;
            }
        }
        cuts[n] = (t1, r1);
        cuts[..=n].sort_by(|a, b| a.0.total_cmp(&b.0));
        for w in cuts[..=n].windows(2) {
            let (a, b) = (w[0].0.max(self.window.0), w[1].0.min(self.window.1));
            if b <= a {
                continue;
            }
            let r = 0.5 * (w[0].1 + w[1].1);
            match Wetting::at(r, self.levels[1], -self.levels[0]) {
                Wetting::Submerged => self.submerged += b - a,
                Wetting::Emerged => self.emerged += b - a,
                Wetting::InWater => {}
            }
        }
    }

    fn velocity(&mut self, step: &Step, t: f64) -> f64 {
        step.interpolate(t, &mut self.buf);
        self.buf[self.heave.1]
    }

    /// Where r crosses `level` between the two ends (of opposite sides), by bisection.
    fn locate(
        &mut self,
        step: &Step,
        surface: &dyn Excitation,
        level: f64,
        (mut ta, ra): (f64, f64),
        (mut tb, _): (f64, f64),
    ) -> f64 {
        let below = ra < level;
        for _ in 0..LOCATE_ITERATIONS {
            let tm = 0.5 * (ta + tb);
            if tm <= ta || tm >= tb {
                break;
            }
            if (self.relative(step, surface, tm) < level) == below {
                ta = tm;
            } else {
                tb = tm;
            }
        }
        0.5 * (ta + tb)
    }
}
