//! The thesis PTO's report of a run: its powers and energies from the accumulators over the
//! window, the oscillator's stroke and the wire's tensions from the recorded samples, and the
//! time series a user keeps ([`crate::simulation::run::PtoSystem::report`] of
//! [`super::ThesisSystem`]).
//!
//! ```no_run
//! use wecstudy::control::Strategy;
//! use wecstudy::simulation::{Model, config::{DeviceConfig, SimulationConfig}};
//! use wecstudy::waves::SeaState;
//! # fn main() -> wecstudy::Result<()> {
//! let device: DeviceConfig = toml::from_str("[pto]\nkind = \"thesis\"\n").unwrap();
//! let sea = SeaState::Regular { height: 2.26, period: 8.0 };
//! let r = Model::load(&device)?.simulate(&sea, &Strategy::default(), &SimulationConfig::default())?;
//! println!("{:.0} kW mechanical", r.summary.mean_power_mech_w / 1e3);
//! # Ok(()) }
//! ```

use super::*;

impl PtoSystem for ThesisSystem<'_> {
    fn layout(&self) -> StateLayout {
        self.layout
    }

    fn body(&self) -> &Body {
        self.buoy.body()
    }

    fn elevation(&self, t: f64) -> f64 {
        self.buoy.elevation(t)
    }

    fn surface(&self) -> std::sync::Arc<dyn crate::simulation::buoy::Excitation> {
        self.buoy.excitation().clone()
    }

    fn begin(&mut self, window: (f64, f64)) {
        self.steps.window = window;
    }

    fn controller(&self) -> &Controller {
        &self.ctl
    }

    fn latches(&self) -> &[LatchInterval] {
        &self.latches
    }

    /// While latched the held system is smooth and steps grow long. The release switch has
    /// rates (a brief excursion of η past the threshold is found anyway), but the wire and
    /// clutch switches have none: a brief crossing and return inside one long step would show
    /// no sign change. So the bound is T/32 in regular waves and never more than
    /// [`MAX_LATCHED_STEP_S`] (docs/model.md section 11 has what it was measured to change).
    fn latched_step_bound(&self, info: &RunInfo) -> Option<f64> {
        self.ctl.threshold().map(|_| {
            info.regular_period.map_or(MAX_LATCHED_STEP_S, |t| {
                (t / crate::simulation::model::MAX_STEP_PER_PERIOD).min(MAX_LATCHED_STEP_S)
            })
        })
    }

    fn report(&mut self, run: &RunRecord) -> Result<PtoReport> {
        let y = run.y_end;
        let a = self.acc;
        let account = EnergyAccount {
            excitation: y[a + A_EXC],
            stored_change: self.stored_energy(y),
            radiated: y[a + A_RAD],
            drag: y[a + A_DRAG],
            friction: y[a + A_FRIC],
            damping: y[a + A_DAMP],
            generator: y[a + A_GEN],
            impacts: y[a + A_IMPACT],
            wire_impacts: y[a + A_IMPACT_WIRE],
            curtailed: y[a + A_CURT],
        };
        // A run whose switches were left past their crossings has a mode sequence no tolerance
        // makes right: refuse it rather than report a number. (A balance that does not close is
        // the integration error, flagged for every run by the summary's residual.)
        if self.stale_switches > 0 {
            return Err(Error::numerical(format!(
                "thesis PTO run: after {} events a wire or clutch switch was left past its \
                 crossing (the event handling misses this case), so the mode sequence is not \
                 to be trusted",
                self.stale_switches
            )));
        }
        let (t_tr, t_b) = run.window;
        let (y_tr, y_b) = run.window_states;
        let window = (t_b - t_tr).max(f64::MIN_POSITIVE);
        let mean = |k: usize| (y_b[a + k] - y_tr[a + k]) / window;
        let detail = ThesisDetail {
            mean_power_gen_w: mean(A_GEN),
            mean_power_wire_dynamic_w: mean(A_WIRE),
            mean_power_damping_w: mean(A_DAMP),
            mean_power_absorbed_w: mean(A_EXC),
            impact_loss_j: y[a + A_IMPACT],
            account,
            events: std::mem::take(&mut self.event_log),
        };
        let retightenings = detail
            .events
            .iter()
            .filter(|(t, what)| *t >= t_tr && *t <= t_b && *what == "wire taut (impact)")
            .count();
        // the linear-damping baseline (µ_damp > 0) runs with the flywheels off: no generator
        let with_generators = self.mu_damp == 0.0;
        let mut report = PtoReport {
            mean_power_mech_w: mean(A_FRIC) + mean(A_DAMP) + mean(A_GEN) + mean(A_IMPACT)
                - mean(A_IMPACT_WIRE),
            mean_power_elec_w: with_generators.then(|| mean(A_ELEC)),
            energy: account.balance(),
            pto_damping_n_s_per_m: self.mu_damp,
            slack_fraction: Some(mean(A_SLACK)),
            retightenings: Some(retightenings),
            freewheel_share: with_generators.then(|| {
                if mean(A_GEN) > 0.0 {
                    mean(A_GEN_FREE) / mean(A_GEN)
                } else {
                    0.0
                }
            }),
            power_halves_w: self.mech_halves(run),
            absorbed_halves_w: crate::simulation::run::half_means(run, a + A_EXC),
            stored_drift: crate::simulation::run::relative_drift(
                self.stored_energy_in(y_tr, self.mode_at(t_tr)),
                self.stored_energy_in(y_b, self.mode_at(t_b)),
                y_b[a + A_EXC] - y_tr[a + A_EXC],
            ),
            curtailed_energy_j: Some(mean(A_CURT) * window),
            time_at_speed_limit_s: Some(mean(A_LIMIT_TIME) * window),
            ..Default::default()
        };
        // Extremes of the PTO and the series, from the samples with the mode from the log.
        // ... and at the integrator's steps (ThesisSystem::observe), which the samples miss.
        let (stroke, tension, least, series) = self.sampled(run);
        let at_steps = self.steps;
        report.max_stroke_m = Some(stroke.max(at_steps.stroke));
        report.max_wire_tension_n = Some(tension.max(at_steps.tension));
        report.min_taut_tension_n = Some(least.min(at_steps.least_taut));
        report.series = series;
        report.thesis = Some(detail);
        Ok(report)
    }
}

impl ThesisSystem<'_> {
    /// The mean mechanical power (as `mean_power_mech_w`) over the window's two halves.
    fn mech_halves(&self, run: &RunRecord) -> Option<[f64; 2]> {
        let a = self.acc;
        let h = |k| crate::simulation::run::half_means(run, a + k);
        let [f, d, g, i, w] = [A_FRIC, A_DAMP, A_GEN, A_IMPACT, A_IMPACT_WIRE].map(h);
        let (f, d, g, i, w) = (f?, d?, g?, i?, w?);
        Some([0, 1].map(|k| f[k] + d[k] + g[k] + i[k] - w[k]))
    }

    /// The oscillator's largest |x| and the wire's largest tension over the run, its least
    /// taut tension over the window, and (when kept) the time series, from the recorded
    /// samples with the mode of each from the mode log.
    fn sampled(&mut self, run: &RunRecord) -> (f64, f64, f64, Option<Series>) {
        let rec = run.recorder;
        let (t_tr, t_b) = run.window;
        let n = self.n;
        let dev = self.dev;
        let fw = self.fw;
        let keep = run.keep_series;
        let m = if keep { rec.len() } else { 0 };
        let names: Vec<&str> = dev.hydro.dofs.iter().map(|d| d.name()).collect();
        // per-DOF columns: q, v, f_exc, f_rad, f_drag
        let mut per_dof: Vec<Vec<Vec<f64>>> = (0..5)
            .map(|_| (0..n).map(|_| Vec::with_capacity(m)).collect())
            .collect();
        const COLS: [&str; 18] = [
            "t",
            "eta",
            "x_osc",
            "v_osc",
            "flywheel_up_rad_s",
            "flywheel_down_rad_s",
            "wire_tension",
            "f_gas",
            "clutch_up",
            "clutch_down",
            "wire_taut",
            "latched",
            "p_mech",
            "p_elec",
            "clutch_torque_up",
            "clutch_torque_down",
            "p_wire",
            "p_brake",
        ];
        let mut cols: Vec<Vec<f64>> = (0..COLS.len()).map(|_| Vec::with_capacity(m)).collect();
        let mut work: Vec<Vec<f64>> = (0..4).map(|_| Vec::with_capacity(m)).collect();
        let (mut stroke, mut tension, mut least) = (0.0f64, 0.0f64, f64::INFINITY);
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        let mut log_i = 0usize;
        let log = std::mem::take(&mut self.mode_log);
        for k in 0..rec.len() {
            let t = rec.times[k];
            while log_i + 1 < log.len() && log[log_i + 1].0 <= t {
                log_i += 1;
            }
            let mode = log[log_i].1;
            let ys = rec.state(k);
            let e = self.eval(t, ys, mode, None);
            stroke = stroke.max(e.s.x.abs());
            tension = tension.max(e.acc.tension);
            if t >= t_tr && t <= t_b && mode.taut {
                least = least.min(e.acc.tension);
            }
            if !keep {
                continue;
            }
            let (p_shaft, p_elec) = if dev.pto.flywheels {
                (0..2).fold((0.0, 0.0), |(ps, pe), j| {
                    let c = &dev.pto.converters[j];
                    (
                        ps + c.shaft_power(ys[fw[j]]),
                        pe + c.electrical_power(ys[fw[j]]),
                    )
                })
            } else {
                (0.0, 0.0)
            };
            // p_mech: what the converters take (shafts, friction, damping; while latched the
            // shafts of the free flywheels, the oscillator still); p_wire: the wire's power on
            // the oscillator, T ẋ_osc (they differ by the PTO's stored power, and by the slack
            // wire's zero); p_brake: the speed limit's brake, curtailed.
            let p_sinks = (dev.pto.friction + self.mu_damp) * e.s.x_dot * e.s.x_dot + p_shaft;
            let p_brake: f64 = (0..2).map(|j| e.acc.brake_torque[j] * ys[fw[j]]).sum();
            for (c, v) in cols.iter_mut().zip([
                t,
                e.eta,
                e.s.x,
                e.s.x_dot,
                ys[fw[0]],
                ys[fw[1]],
                e.acc.tension,
                e.acc.gas_force,
                flag(mode.engaged[0] && !mode.latched),
                flag(mode.engaged[1] && !mode.latched),
                flag(mode.taut),
                flag(mode.latched),
                p_sinks,
                p_elec,
                e.acc.clutch_torque[0],
                e.acc.clutch_torque[1],
                e.acc.tension * e.s.x_dot,
                p_brake,
            ]) {
                c.push(v);
            }
            let f = self.buoy.parts();
            for i in 0..n {
                per_dof[0][i].push(ys[i]);
                per_dof[1][i].push(ys[n + i]);
                per_dof[2][i].push(f.excitation[i]);
                per_dof[3][i].push(f.radiation[i]);
                per_dof[4][i].push(f.drag[i]);
            }
            let acc = &ys[self.acc..];
            work[0].push(acc[A_EXC]);
            work[1].push(acc[A_RAD]);
            work[2].push(acc[A_DRAG]);
            work[3].push(acc[A_FRIC] + acc[A_DAMP] + acc[A_GEN]);
        }
        self.mode_log = log;
        let series = keep.then(|| {
            let mut out = Series::default();
            let mut cols = cols.into_iter();
            let mut next = |out: &mut Series, name: &str| {
                if let Some(c) = cols.next() {
                    out.push(name, c);
                }
            };
            next(&mut out, COLS[0]);
            next(&mut out, COLS[1]);
            for (prefix, d) in ["q", "v", "f_exc", "f_rad", "f_drag"].iter().zip(per_dof) {
                for (name, c) in names.iter().zip(d) {
                    out.push(format!("{prefix}_{name}"), c);
                }
            }
            for name in &COLS[2..] {
                next(&mut out, name);
            }
            for (label, w) in ["w_exc", "w_rad", "w_drag", "w_pto"].iter().zip(work) {
                out.push(*label, w);
            }
            out
        });
        (stroke, tension, least, series)
    }
}
