//! Events of a [`Dopri5`] step: where a switching function crosses zero inside an accepted
//! step (sign changes, grazes that return within the step, functions armed at a restart),
//! located on the dense output, and the restart after the system has switched mode. The
//! rules are the module docs' of [`crate::integrator`]; this file is their implementation.
//!
//! ```
//! use wecstudy::integrator::{Direction, Dopri5, EventAction, HybridSystem, Options, Status};
//!
//! /// A clock y = t; the event is y = 1.5, rising, and the run stops there.
//! struct Clock;
//! impl HybridSystem for Clock {
//!     fn dim(&self) -> usize { 1 }
//!     fn rhs(&mut self, _t: f64, _y: &[f64], dy: &mut [f64]) { dy[0] = 1.0; }
//!     fn n_switches(&self) -> usize { 1 }
//!     fn switches(&mut self, _t: f64, y: &[f64], g: &mut [f64]) { g[0] = y[0] - 1.5; }
//!     fn direction(&self, _k: usize) -> Direction { Direction::Rising }
//!     fn on_event(&mut self, _k: usize, _t: f64, _y: &mut [f64]) -> EventAction { EventAction::Stop }
//! }
//! let mut y = [0.0];
//! let out = Dopri5::new(1, Options::default()).integrate(&mut Clock, 0.0, &mut y, 10.0, |_| {});
//! assert!(matches!(out.status, Status::Stopped { .. }));
//! assert!((out.t - 1.5).abs() < 1e-9 && (y[0] - 1.5).abs() < 1e-9);
//! ```

// Index loops over several parallel work vectors read more clearly than zipped iterators here.
#![allow(clippy::needless_range_loop)]

use super::*;

impl Dopri5 {
    /// The earliest event inside the accepted step [t, t + h]: (switch, time), located on
    /// the dense output (module docs: sign changes, grazes, functions armed at a restart).
    pub(super) fn scan_events<S: HybridSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        h: f64,
        stats: &mut Stats,
    ) -> Option<(usize, f64)> {
        let t1 = t + h;
        let ns = sys.n_switches();
        let mut event: Option<(usize, f64)> = None;
        if ns > 0 {
            sys.switches(t1, &self.y1, &mut self.g1[..ns]);
            stats.switch_evals += 1;
            if self.rates {
                self.rates = sys.switch_rates(t1, &self.y1, &self.k[6], &mut self.dg1[..ns]);
            }
            // A function that was at zero at the restart is armed with its sign a
            // little way into the step, so a crossing later in this step is still seen.
            let probe = (t + 2.0 * self.opts.event_time_tol).min(t1);
            let mut probed = false;
            for k in 0..ns {
                let mut a = t;
                if !self.armed[k] {
                    if !probed {
                        let refs = coeffs(&self.r);
                        dense_eval(&refs, t, h, probe, &mut self.yt);
                        sys.switches(probe, &self.yt, &mut self.gt[..ns]);
                        stats.switch_evals += 1;
                        probed = true;
                    }
                    if self.gt[k] == 0.0 || !self.gt[k].is_finite() {
                        continue;
                    }
                    self.g0[k] = self.gt[k];
                    self.armed[k] = true;
                    a = probe;
                }
                let dir = sys.direction(k);
                let te = if dir.fires(self.g0[k], self.g1[k]) {
                    Some(self.locate(sys, k, (a, self.g0[k]), (t1, self.g1[k]), t, h, stats))
                } else if self.rates
                    && dir.may_graze(self.g0[k], self.g1[k], self.dg0[k], self.dg1[k])
                {
                    self.graze(sys, k, a, t, h, stats)
                } else {
                    None
                };
                if let Some(te) = te
                    && event.is_none_or(|(_, tb)| te < tb)
                {
                    event = Some((k, te));
                }
            }
        }

        event
    }

    /// Switching function `k` fired at `t` (y already at the event): lets the system switch
    /// mode and restarts there; returns the status to end the run with, if any.
    pub(super) fn handle_event<S: HybridSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        k: usize,
        t: f64,
        y: &mut [f64],
        stats: &mut Stats,
    ) -> Option<Status> {
        if sys.on_event(k, t, y) == EventAction::Stop {
            return Some(Status::Stopped { t, switch: k });
        }
        if y.iter().any(|v| !v.is_finite()) {
            return Some(Status::NonFinite { t });
        }
        sys.rhs(t, y, &mut self.k[0]);
        stats.rhs_evals += 1;
        self.arm_switches(sys, t, y, stats);
        None
    }

    /// Evaluates the switching functions at a (re)start and arms those not at zero.
    pub(super) fn arm_switches<S: HybridSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
        stats: &mut Stats,
    ) {
        let ns = sys.n_switches();
        if self.g0.len() < ns {
            self.g0.resize(ns, 0.0);
            self.g1.resize(ns, 0.0);
            self.gt.resize(ns, 0.0);
            self.gs.resize(ns, 0.0);
            self.dg0.resize(ns, f64::NAN);
            self.dg1.resize(ns, f64::NAN);
            self.armed.resize(ns, false);
        }
        if ns == 0 {
            return;
        }
        sys.switches(t, y, &mut self.g0[..ns]);
        stats.switch_evals += 1;
        // Expects k[0] = f(t, y), as at every (re)start.
        self.dg0[..ns].fill(f64::NAN);
        self.dg1[..ns].fill(f64::NAN);
        self.rates = sys.switch_rates(t, y, &self.k[0], &mut self.dg0[..ns]);
        for k in 0..ns {
            self.armed[k] = self.g0[k] != 0.0 && self.g0[k].is_finite();
        }
    }

    /// Switching function `k` has the same sign at `start` and at t + h but turns between
    /// them towards zero: locates the extremum (the root of dg_k/dt, Illinois on the dense
    /// output and its derivative) and, if g has crossed zero there in its direction,
    /// returns the first crossing. `None` when the extremum stays short of zero.
    pub(super) fn graze<S: HybridSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        k: usize,
        start: f64,
        t: f64,
        h: f64,
        stats: &mut Stats,
    ) -> Option<f64> {
        let ns = sys.n_switches();
        let t1 = t + h;
        let (mut a, mut b) = (start, t1);
        let (mut da, mut db) = (self.dg0[k], self.dg1[k]);
        if turn_stays_clear(self.g0[k], self.g1[k], (a, da), (b, db)) {
            return None;
        }
        // The extremum need not be found to the event tolerance: g is flat there.
        let tol = (1e-9 * h).max(self.opts.event_time_tol);
        let mut side = 0i8;
        let mut g_ext = f64::NAN;
        let mut t_ext = 0.5 * (a + b);
        for _ in 0..100 {
            let mut c = (a * db - b * da) / (db - da);
            if !c.is_finite() || c <= a || c >= b {
                c = 0.5 * (a + b);
            }
            {
                let refs = coeffs(&self.r);
                dense_eval(&refs, t, h, c, &mut self.yt);
                dense_rate(&refs, t, h, c, &mut self.ydt);
            }
            let gc = sys.switch(k, c, &self.yt, &mut self.gs[..ns]);
            stats.switch_evals += 1;
            (t_ext, g_ext) = (c, gc);
            if sys.direction(k).fires(self.g0[k], gc) || gc == 0.0 {
                break; // crossed before the extremum: enough to bracket the first crossing
            }
            if b - a <= tol {
                break;
            }
            if !sys.switch_rates(c, &self.yt, &self.ydt, &mut self.gs[..ns]) {
                break;
            }
            let dc = self.gs[k];
            if !dc.is_finite() {
                break;
            }
            if (dc > 0.0) == (da > 0.0) && dc != 0.0 {
                a = c;
                da = dc;
                if side == 1 {
                    db *= 0.5;
                }
                side = 1;
            } else {
                b = c;
                db = dc;
                if side == -1 {
                    da *= 0.5;
                }
                side = -1;
            }
        }
        let g_start = self.g0[k];
        if !(sys.direction(k).fires(g_start, g_ext) || g_ext == 0.0) {
            return None;
        }
        Some(self.locate(sys, k, (start, g_start), (t_ext, g_ext), t, h, stats))
    }

    /// Locates the crossing of switching function `k` on the dense output of the step
    /// [t, t + h] (Illinois regula falsi) between `lo` = (time, g) before it and `hi` after
    /// it; returns the end of the final bracket, past the crossing.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn locate<S: HybridSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        k: usize,
        lo: (f64, f64),
        hi: (f64, f64),
        t: f64,
        h: f64,
        stats: &mut Stats,
    ) -> f64 {
        let ns = sys.n_switches();
        let (mut a, mut b) = (lo.0, hi.0);
        let (mut ga, mut gb) = (lo.1, hi.1);
        let tol = self.opts.event_time_tol.max(4.0 * f64::EPSILON * b.abs());
        let mut side = 0i8;
        for _ in 0..200 {
            if b - a <= tol {
                break;
            }
            let mut c = (a * gb - b * ga) / (gb - ga);
            if !c.is_finite() || c <= a || c >= b {
                c = 0.5 * (a + b);
            }
            // Keep every new point at least tol/2 inside the bracket, so it always shrinks.
            c = c.max(a + 0.5 * tol).min(b - 0.5 * tol);
            {
                let refs = coeffs(&self.r);
                dense_eval(&refs, t, h, c, &mut self.yt);
            }
            let gc = sys.switch(k, c, &self.yt, &mut self.gs[..ns]);
            stats.switch_evals += 1;
            let crossed_at_c = sys.direction(k).fires(ga, gc) || gc == 0.0;
            if crossed_at_c {
                b = c;
                gb = gc;
                if side == -1 {
                    ga *= 0.5;
                }
                side = -1;
            } else {
                a = c;
                ga = gc;
                if side == 1 {
                    gb *= 0.5;
                }
                side = 1;
            }
        }
        b
    }
}

/// Whether a switching function of one sign at both ends of a step, turning inside it (rates
/// `da` < 0 < `db` from above, `da` > 0 > `db` from below), certainly stays clear of zero, so
/// that [`Dopri5::graze`] need not search the turn. The tangents at the two ends meet at e,
/// beyond a convex turn's extremum (on a parabola g_m + κ (t − t_m)², by κ (t_m − a)(b − t_m)),
/// so e bounds it there. The turn is cleared when m + 2 (e − m), m the end nearer zero, still
/// has m's sign: twice that bound's excursion, room for a curvature that varies across the
/// step. Tested on a swell with a harmonic of up to 8 × its frequency: no turn that reaches
/// zero is cleared on steps up to h ω_max = 1.5 (a run's error control keeps h ω well under
/// 1 for what its state carries). In a wave-driven run most turns are far from zero (the
/// surface metres from the keel), and each search spared is some ten evaluations of the
/// state's dense output and of every switching rate.
fn turn_stays_clear(ga: f64, gb: f64, (a, da): (f64, f64), (b, db): (f64, f64)) -> bool {
    let den = da - db;
    if !(den != 0.0 && den.is_finite() && ga.is_finite() && gb.is_finite()) {
        return false;
    }
    let te = (gb - ga + da * a - db * b) / den;
    if !(te >= a && te <= b) {
        return false;
    }
    let e = ga + da * (te - a);
    // The end nearer zero, and the extremum's excursion beyond it, doubled.
    let m = if ga.abs() <= gb.abs() { ga } else { gb };
    let far = m + 2.0 * (e - m);
    far.is_finite() && far != 0.0 && (far > 0.0) == (m > 0.0)
}

#[cfg(test)]
mod tests {
    use super::turn_stays_clear;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn a_turn_is_cleared_only_where_the_function_stays_clear_of_zero_on_a_resolved_step() {
        // g = c + cos t + A cos(w t + p): a swell and a harmonic of up to 8 × its frequency,
        // on steps of h w ≤ 1.5, turns from above and from below, near zero and far from it.
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let (mut turns, mut cleared, mut far_turns, mut far_cleared) = (0, 0, 0, 0);
        for _ in 0..400_000 {
            let w = 2.0 + 6.0 * rng.random::<f64>();
            let amp = 0.3 * rng.random::<f64>() / w.powi(rng.random_range(0..3));
            let p = std::f64::consts::TAU * rng.random::<f64>();
            let h = (0.01 + 1.49 * rng.random::<f64>()) / w;
            let a = std::f64::consts::TAU * rng.random::<f64>();
            let b = a + h;
            let c = -1.2 + 2.4 * rng.random::<f64>();
            let g = |t: f64| c + t.cos() + amp * (w * t + p).cos();
            let dg = |t: f64| -t.sin() - amp * w * (w * t + p).sin();
            let (ga, gb, da, db) = (g(a), g(b), dg(a), dg(b));
            let above = ga > 0.0 && gb > 0.0 && da < 0.0 && db > 0.0;
            let below = ga < 0.0 && gb < 0.0 && da > 0.0 && db < 0.0;
            if !(above || below) {
                continue;
            }
            turns += 1;
            // The extremum on a fine grid of the step.
            let sign = if above { 1.0 } else { -1.0 };
            let ext = (0..=1000)
                .map(|i| sign * g(a + h * i as f64 / 1000.0))
                .fold(f64::INFINITY, f64::min);
            let clear = turn_stays_clear(ga, gb, (a, da), (b, db));
            if clear {
                cleared += 1;
                assert!(
                    ext > 0.0,
                    "cleared a turn that reaches zero: c {c}, harmonic {amp} at {w}, [{a}, {b}]"
                );
            }
            if ext > 0.1 {
                far_turns += 1;
                far_cleared += usize::from(clear);
            }
        }
        // The filter does its job: the turns that stay 0.1 from zero are cleared.
        assert!(turns > 5_000, "{turns} turns");
        assert!(
            far_cleared as f64 >= 0.95 * far_turns as f64,
            "cleared {far_cleared} of {far_turns} turns 0.1 clear of zero ({cleared} of {turns} in all)"
        );
    }
}
