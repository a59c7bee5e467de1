//! What a run returns: the [`Summary`] numbers a study needs and the time [`Series`],
//! with the [`Recorder`] that samples the dense output during the run (shared by
//! every PTO kind).
//!
//! ```
//! use wecstudy::simulation::response::Series;
//! let mut s = Series::default();
//! s.push("t", vec![0.0, 0.1]);
//! s.push("eta", vec![0.0, 0.02]);
//! assert_eq!(s.column("eta").unwrap()[1], 0.02);
//! assert_eq!(s.len(), 2);
//! ```

use serde::Serialize;

use crate::integrator::Step;

/// The numbers of one run. Averages are over the window [`Summary::window_start_s`,
/// `window_end_s`] (after the transient; whole wave periods in regular waves).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Summary {
    /// Mean mechanical power absorbed by the PTO over the window, W (exact: from the
    /// integrated PTO work at the window's ends).
    pub mean_power_mech_w: f64,
    /// Mean electrical power, W: = mechanical for the ideal PTO, the generators' for the
    /// thesis PTO; `None` where no generator is modelled (the thesis PTO's linear-damping
    /// baseline, flywheels off, whose power is mechanical [3.13]).
    pub mean_power_elec_w: Option<f64>,
    /// Half the range of heave over the window, m.
    pub heave_amplitude_m: f64,
    /// Standard deviation of heave over the window, m.
    pub heave_std_m: f64,
    /// Largest |q̇₃| over the window, m/s.
    pub peak_velocity_m_per_s: f64,
    /// Largest |q₃| over the window (the PTO's stroke from equilibrium), m.
    pub max_stroke_m: f64,
    /// Fraction of the window spent latched.
    pub latched_fraction: f64,
    /// Number of latches that started in the window.
    pub latches: usize,
    /// Time in the window with the hull fully under the local surface, s (sampled at the output interval).
    pub submerged_time_s: f64,
    /// Time in the window with the hull out of the water, s (sampled at the output interval).
    pub emerged_time_s: f64,
    /// The fastest re-entry of the keel into the water in the window, m/s: the relative
    /// speed η̇ − q̇₃ where the hull's bottom crosses the local surface downwards (sampled at
    /// the output interval; `None`: it never left the water). What a slamming load scales with.
    pub reentry_speed_m_per_s: Option<f64>,
    /// Which hydrostatics the run used: `linear` or `nonlinear`.
    pub hydrostatics: &'static str,
    /// Which evaluation ran nonlinear hydrostatics: `fast` (axisymmetric, tabulated) or
    /// `panel` (the mesh's panels); `None` with linear ones.
    pub hydrostatics_evaluation: Option<&'static str>,
    /// |W_exc − ΔE_stored − W_rad − W_drag − W_pto| / W_pto over the whole run (see [`EnergyBalance`]).
    pub energy_residual: f64,
    /// The run's energy terms.
    pub energy: EnergyBalance,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
    /// Events handled (velocity zeros and releases).
    pub events: usize,
    /// How the integration ended (`finished`, `step_too_small`, …).
    pub status: String,
    /// The status in words (with the time it ended at).
    pub status_detail: String,
    /// Wall time of the integration, s.
    pub wall_time_s: f64,
    /// Start of the averaging window, s.
    pub window_start_s: f64,
    /// End of the averaging window, s.
    pub window_end_s: f64,
    /// Release threshold used, m (threshold latching).
    pub threshold_m: Option<f64>,
    /// Latch duration used, s (duration latching).
    pub latch_duration_s: Option<f64>,
    /// PTO damping while free, N·s/m.
    pub pto_damping_n_s_per_m: f64,
    /// Heave natural period of the buoy [2.59], s.
    pub natural_period_s: f64,
    /// Largest wire tension, N (thesis PTO only).
    pub max_wire_tension_n: Option<f64>,
    /// Fraction of the window with a slack wire (thesis PTO only).
    pub slack_fraction: Option<f64>,
    /// Retightening impacts of a slack wire in the window (thesis PTO only).
    pub retightenings: Option<usize>,
    /// Least tension of the taut wire over the window, at the integrator's steps and the
    /// output grid, N (thesis PTO only; 0 where the wire goes slack).
    pub min_taut_tension_n: Option<f64>,
    /// Share of the window's generator energy drawn from free-spinning flywheels (thesis
    /// PTO with its converters, section 2.4).
    pub freewheel_share: Option<f64>,
    /// Whether the run settled: the stored energy changed over the window by less than
    /// [`crate::simulation::run::SETTLE_TOLERANCE`] of the absorbed energy and, in regular
    /// waves, the mean mechanical and absorbed powers of the window's two halves agree within
    /// that share (`None`: not judged; see [`crate::simulation::run::settled`]).
    /// A run that did not is flagged: its mean power is a transient's.
    pub settled: Option<bool>,
    /// Mean mechanical power over the window's first and second halves, W (regular waves:
    /// whole periods each).
    pub power_halves_w: Option<[f64; 2]>,
    /// Mean absorbed (excitation) power over the window's halves, W.
    pub absorbed_halves_w: Option<[f64; 2]>,
    /// The stored energy's change over the window relative to the energy absorbed in it
    /// (a flywheel gaining speed without end shows here).
    pub stored_drift: Option<f64>,
    /// Energy curtailed over the window by the drivetrain's speed limit (the brake that holds
    /// a flywheel at its maximum speed), J (thesis PTO only).
    pub curtailed_energy_j: Option<f64>,
    /// Time in the window with a flywheel held at its speed limit, s (thesis PTO only).
    pub time_at_speed_limit_s: Option<f64>,
}

/// The energy terms of a run from t = 0 to its end, J. With zero initial stored
/// energy, `excitation = stored_change + radiation + drag + pto + impulse` up to the
/// integration error; `radiation` is ∫ −µrad·q̇ dt, i.e. the energy radiated *plus*
/// what is still held in the radiation states at the end (not separated).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct EnergyBalance {
    /// ∫ τexc·q̇ dt.
    pub excitation: f64,
    /// Change of ½q̇ᵀ(M+A∞)q̇ + ½qᵀCq (+ ½K_pto q₃²).
    pub stored_change: f64,
    /// ∫ −µrad·q̇ dt.
    pub radiation: f64,
    /// ∫ −τdrag·q̇ dt.
    pub drag: f64,
    /// ∫ P_pto dt.
    pub pto: f64,
    /// Kinetic energy removed at latches (the located velocity zero's residual), J.
    pub impulse: f64,
    /// excitation − (stored_change + radiation + drag + pto + impulse).
    pub residual: f64,
}

impl EnergyBalance {
    /// The residual relative to the absorbed energy (or, when nothing is absorbed, to the
    /// energy dissipated by radiation and drag; 0 when no energy moved at all).
    pub fn relative_residual(&self) -> f64 {
        let scale = if self.pto.abs() > 0.0 {
            self.pto.abs()
        } else {
            (self.radiation + self.drag).abs()
        };
        if scale > 0.0 {
            self.residual.abs() / scale
        } else {
            self.residual.abs()
        }
    }
}

/// The energy-balance residual, relative to the absorbed energy, a run is held to (10⁻⁴).
/// The residual is the integration error: a run above it is flagged (a warning from
/// `simulate`, a message on its sweep cell), not failed.
pub const ENERGY_RESIDUAL_LIMIT: f64 = 1e-4;

/// Whether a relative residual is within [`ENERGY_RESIDUAL_LIMIT`] (NaN is not).
pub fn energy_balance_closes(relative_residual: f64) -> bool {
    relative_residual <= ENERGY_RESIDUAL_LIMIT
}

/// Named columns of equal length (t first), ready for Parquet.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Series {
    /// (name, values) in output order.
    pub columns: Vec<(String, Vec<f64>)>,
}

impl Series {
    /// Appends a column.
    pub fn push(&mut self, name: impl Into<String>, values: Vec<f64>) {
        self.columns.push((name.into(), values));
    }
    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, |(_, v)| v.len())
    }
    /// True without rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Samples a run's dense output: the state on a regular grid (or at every step end),
/// the state exactly at the window's ends, and heave extremes at step ends and grid points.
#[derive(Debug, Clone)]
pub struct Recorder {
    dim: usize,
    dt: f64,
    next: f64,
    /// Sample times, s.
    pub times: Vec<f64>,
    /// Sampled states, row-major (`times.len()` × dim).
    pub states: Vec<f64>,
    window: (f64, f64),
    /// State at the window's start.
    pub at_start: Option<Vec<f64>>,
    /// State at the window's end.
    pub at_end: Option<Vec<f64>>,
    /// The time dividing the window into the halves a run's settling is judged by
    /// ([`Recorder::with_midpoint`]), and the state there.
    mid: f64,
    /// State at the window's midpoint.
    pub at_mid: Option<Vec<f64>>,
    heave: (usize, usize),
    /// (min q₃, max q₃, max |q̇₃|) over the window.
    pub extremes: (f64, f64, f64),
    buf: Vec<f64>,
}

impl Recorder {
    /// A recorder for states of length `dim`, sampling every `dt` seconds from `t0`
    /// (every step end when `dt` is 0), with initial state `y0`. `q3`, `v3` are the
    /// indices of heave and its velocity; `window` the averaging window.
    pub fn new(
        dim: usize,
        dt: f64,
        t0: f64,
        y0: &[f64],
        window: (f64, f64),
        q3: usize,
        v3: usize,
    ) -> Recorder {
        let mut r = Recorder {
            dim,
            dt,
            next: t0 + dt,
            times: vec![t0],
            states: y0.to_vec(),
            window,
            at_start: None,
            at_end: None,
            mid: f64::NAN,
            at_mid: None,
            heave: (q3, v3),
            extremes: (f64::INFINITY, f64::NEG_INFINITY, 0.0),
            buf: vec![0.0; dim],
        };
        if window.0 <= t0 {
            r.at_start = Some(y0.to_vec());
        }
        r
    }

    /// Also records the state at `t` (the window's midpoint: see [`super::run`]).
    pub fn with_midpoint(mut self, t: f64) -> Recorder {
        self.mid = t;
        if t <= self.times[0] {
            self.at_mid = Some(self.state(0).to_vec());
        }
        self
    }

    fn extreme(&mut self, t: f64) {
        if t >= self.window.0 && t <= self.window.1 {
            let (q, v) = (self.buf[self.heave.0], self.buf[self.heave.1]);
            self.extremes.0 = self.extremes.0.min(q);
            self.extremes.1 = self.extremes.1.max(q);
            self.extremes.2 = self.extremes.2.max(v.abs());
        }
    }

    /// Records what falls in one accepted step.
    pub fn observe(&mut self, step: &Step) {
        for (w, slot) in [(self.window.0, 0), (self.window.1, 1)] {
            let taken = if slot == 0 {
                self.at_start.is_some()
            } else {
                self.at_end.is_some()
            };
            if !taken && w > step.t0 && w <= step.t1 {
                step.interpolate(w, &mut self.buf);
                if slot == 0 {
                    self.at_start = Some(self.buf.clone());
                } else {
                    self.at_end = Some(self.buf.clone());
                }
            }
        }
        if self.at_mid.is_none() && self.mid > step.t0 && self.mid <= step.t1 {
            step.interpolate(self.mid, &mut self.buf);
            self.at_mid = Some(self.buf.clone());
        }
        if self.dt > 0.0 {
            while self.next <= step.t1 {
                let t = self.next;
                step.interpolate(t, &mut self.buf);
                self.times.push(t);
                self.states.extend_from_slice(&self.buf);
                self.extreme(t);
                self.next = self.times[0] + self.dt * self.times.len() as f64;
            }
        } else {
            step.interpolate(step.t1, &mut self.buf);
            self.times.push(step.t1);
            self.states.extend_from_slice(&self.buf);
        }
        self.step_extremes(step);
    }

    /// Heave's and its velocity's extremes in one step: at its end and its midpoint, and
    /// where a parabola through the start, the midpoint and the end peaks inside the step,
    /// so a smooth extremum between step ends is found to the dense output's accuracy
    /// (step ends alone miss it by ½ |ẍ| (h/2)²). They need heave and its velocity only:
    /// the leading components up to them are interpolated (`Step::interpolate` fills
    /// `out.len()` of them).
    fn step_extremes(&mut self, step: &Step) {
        let (t0, t1) = (step.t0, step.t1);
        if t1 < self.window.0 || t0 > self.window.1 || t1 <= t0 {
            return;
        }
        let k = self.heave.0.max(self.heave.1) + 1;
        let (iq, iv) = self.heave;
        let at = |buf: &mut [f64], t: f64| {
            step.interpolate(t, &mut buf[..k]);
            (buf[iq], buf[iv])
        };
        let tm = 0.5 * (t0 + t1);
        let ends = [
            at(&mut self.buf, t0),
            at(&mut self.buf, tm),
            at(&mut self.buf, t1),
        ];
        let mut candidates = [t1, tm, f64::NAN, f64::NAN];
        for (c, pick) in [|p: (f64, f64)| p.0, |p: (f64, f64)| p.1]
            .into_iter()
            .enumerate()
        {
            let [a, m, b] = ends.map(pick);
            if (m - a) * (m - b) > 0.0 {
                // p(θ) = αθ² + βθ + a through (0, a), (½, m), (1, b), vertex at −β/2α
                let alpha = 2.0 * (a + b - 2.0 * m);
                let beta = (b - a) - alpha;
                let theta = -beta / (2.0 * alpha);
                if theta > 0.0 && theta < 1.0 {
                    candidates[2 + c] = t0 + theta * (t1 - t0);
                }
            }
        }
        for t in candidates {
            if t.is_finite() {
                at(&mut self.buf, t);
                self.extreme(t);
            }
        }
    }

    /// The state of sample `i`.
    pub fn state(&self, i: usize) -> &[f64] {
        &self.states[i * self.dim..(i + 1) * self.dim]
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }
}

/// Fraction of [a, b] covered by the intervals `(start, end)` (an open end runs to b).
pub fn covered_fraction(
    intervals: impl Iterator<Item = (f64, Option<f64>)>,
    a: f64,
    b: f64,
) -> f64 {
    if b <= a {
        return 0.0;
    }
    let mut total = 0.0;
    for (s, e) in intervals {
        let e = e.unwrap_or(b);
        let lo = s.max(a);
        let hi = e.min(b);
        if hi > lo {
            total += hi - lo;
        }
    }
    total / (b - a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn covered_fraction_clips_intervals_to_the_window() {
        let iv = [(0.0, Some(2.0)), (3.0, Some(4.0)), (9.0, None)];
        let f = covered_fraction(iv.into_iter(), 1.0, 11.0);
        assert!((f - (1.0 + 1.0 + 2.0) / 10.0).abs() < 1e-15);
    }

    #[test]
    fn relative_residual_is_scaled_by_the_absorbed_energy() {
        let e = EnergyBalance {
            pto: 1e6,
            residual: -5.0,
            ..Default::default()
        };
        assert!((e.relative_residual() - 5e-6).abs() < 1e-18);
    }
}
