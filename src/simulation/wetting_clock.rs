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

/// The most evaluations spent locating a crossing inside a step (bisection's 60 would reach
/// 2⁻⁶⁰ of the step; the Illinois iteration takes 5–10 on a step's smooth r).
const LOCATE_ITERATIONS: usize = 60;

/// Where the location stops: its bracket within 10⁻¹² of the step (10⁻¹³ s on a 0.1 s step,
/// far below the dense output's own error).
const LOCATE_TOLERANCE: f64 = 1e-12;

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

    /// Where r crosses `level` between the two ends (of opposite sides): regula falsi with
    /// the Illinois halving (Dowell & Jarratt 1971), which keeps the crossing bracketed as
    /// bisection does and converges superlinearly on the smooth r of one step — each
    /// evaluation costs an elevation, one sum over the wave components on the fast surge
    /// path. It stops when the bracket is within [`LOCATE_TOLERANCE`] of the step, or after
    /// [`LOCATE_ITERATIONS`] evaluations.
    fn locate(
        &mut self,
        step: &Step,
        surface: &dyn Excitation,
        level: f64,
        (mut ta, ra): (f64, f64),
        (mut tb, rb): (f64, f64),
    ) -> f64 {
        let tol = LOCATE_TOLERANCE * (tb - ta);
        let (mut fa, mut fb) = (ra - level, rb - level);
        // The end kept on the last iteration: -1 a, +1 b, 0 neither yet.
        let mut kept = 0i8;
        for _ in 0..LOCATE_ITERATIONS {
            if tb - ta <= tol {
                break;
            }
            let mut tm = (ta * fb - tb * fa) / (fb - fa);
            if !(tm > ta && tm < tb) {
                // Round-off at an end (or a flat r): fall back on the midpoint.
                tm = 0.5 * (ta + tb);
                if tm <= ta || tm >= tb {
                    break;
                }
            }
            let fm = self.relative(step, surface, tm) - level;
            if fm == 0.0 {
                return tm;
            }
            if (fm < 0.0) == (fa < 0.0) {
                ta = tm;
                fa = fm;
                if kept == 1 {
                    fb *= 0.5;
                }
                kept = 1;
            } else {
                tb = tm;
                fb = fm;
                if kept == -1 {
                    fa *= 0.5;
                }
                kept = -1;
            }
        }
        0.5 * (ta + tb)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// η = a sin(ω t), counting its evaluations.
    struct Sine {
        a: f64,
        w: f64,
        calls: AtomicUsize,
    }

    impl Excitation for Sine {
        fn eval(&self, t: f64, _force: &mut [f64]) -> f64 {
            self.elevation(t)
        }
        fn elevation(&self, t: f64) -> f64 {
            self.calls.fetch_add(1, Ordering::Relaxed);
            self.a * (self.w * t).sin()
        }
        fn elevation_rate(&self, t: f64) -> f64 {
            self.a * self.w * (self.w * t).cos()
        }
    }

    #[test]
    fn a_crossing_of_the_keel_is_located_to_1e_12_of_the_step_in_a_few_evaluations() {
        // Heave falls linearly, q₃ = 7.6 − 2 (t − 10) m over a 0.3 s step, under a swell of
        // 1.5 m at 0.8 rad/s: r = q₃ − η falls through the 6 m draft inside the step.
        let (t0, t1) = (10.0, 10.3);
        let sea = Sine {
            a: 1.5,
            w: 0.8,
            calls: AtomicUsize::new(0),
        };
        let q3 = |t: f64| 7.6 - 2.0 * (t - t0);
        let r = |t: f64| q3(t) - 1.5 * (0.8 * t).sin();
        // The state (q₃, q̇₃).
        let (c0, c1) = ([q3(t0), -2.0], [q3(t1) - q3(t0), 0.0]);
        let zero = [0.0; 2];
        let step = Step::from_coefficients(t0, t1, [&c0, &c1, &zero, &zero, &zero]);
        // The crossing by Newton on the closed form, to round-off.
        let mut exact: f64 = 10.15;
        for _ in 0..50 {
            let slope = -2.0 - 1.5 * 0.8 * (0.8 * exact).cos();
            exact -= (r(exact) - 6.0) / slope;
        }
        assert!(r(t0) > 6.0 && r(t1) < 6.0 && exact > t0 && exact < t1);

        let mut clock = WettingClock::new(6.0, 3.0, (0.0, 100.0), 0, 1);
        let before = sea.calls.load(Ordering::Relaxed);
        let tc = clock.locate(&step, &sea, 6.0, (t0, r(t0)), (t1, r(t1)));
        let used = sea.calls.load(Ordering::Relaxed) - before;
        assert!(
            (tc - exact).abs() <= 1e-12 * (t1 - t0),
            "located {tc}, exact {exact}: {:.2e} of the step",
            (tc - exact).abs() / (t1 - t0)
        );
        // Bisection to 2⁻⁶⁰ of the step took 40 evaluations or more; on a smooth r the
        // Illinois iteration converges superlinearly.
        assert!(used <= 12, "{used} evaluations");

        // The whole step through observe: out of the water (r above the draft) until the
        // crossing, and the keel's re-entry at the relative speed η̇ − q̇₃ there.
        clock.observe(&step, &sea);
        assert!(
            (clock.emerged_s() - (exact - t0)).abs() <= 1e-12 && clock.submerged_s() == 0.0,
            "emerged {} s, submerged {} s, against {} s out",
            clock.emerged_s(),
            clock.submerged_s(),
            exact - t0
        );
        let speed = 1.5 * 0.8 * (0.8 * exact).cos() + 2.0;
        let got = clock.reentry_speed().unwrap_or(f64::NAN);
        assert!(
            (got - speed).abs() <= 1e-11,
            "re-entry {got} m/s, against {speed}"
        );
    }
}
