//! The thesis PTO's impulsive mode changes (thesis section 3.3): the wire slackening and
//! retightening (a plastic impact), a flywheel's clutch catching, the latch and its
//! settling — each a map of the state at an event of [`super::ThesisSystem`], with the
//! losses booked in the energy accumulators so that the balance closes. Called from its
//! `on_event`; the module docs of [`crate::simulation::thesis_pto`] give the switching
//! functions that fire them.
//!
//! ```no_run
//! use wecstudy::control::Strategy;
//! use wecstudy::simulation::{Model, config::{DeviceConfig, SimulationConfig}};
//! use wecstudy::waves::SeaState;
//! # fn main() -> wecstudy::Result<()> {
//! // A latched run of the thesis PTO goes through these events; their losses are reported.
//! let device: DeviceConfig = toml::from_str("[pto]\nkind = \"thesis\"\n").unwrap();
//! let sea = SeaState::Regular { height: 2.26, period: 8.0 };
//! let r = Model::load(&device)?.simulate(&sea, &Strategy::default(), &SimulationConfig::default())?;
//! println!("energy balance residual {:.1e}", r.summary.energy_residual);
//! # Ok(()) }
//! ```

use super::*;

impl ThesisSystem<'_> {
    /// The same system with the release planner of a planned controller (predictive
    /// latching, the bound; [`crate::simulation::thesis_planned`]): asked at each latch.
    pub fn with_planner(mut self, planner: Option<crate::control::predictive::Planner>) -> Self {
        self.planner = planner.map(Box::new);
        self
    }

    /// The planner, if any (its decision count).
    pub fn planner(&self) -> Option<&crate::control::predictive::Planner> {
        self.planner.as_deref()
    }

    /// Makes the oscillator's state copies match the geometry while taut.
    pub(super) fn sync_taut(&self, y: &mut [f64]) {
        if self.mode.taut && !self.mode.latched {
            let n = self.n;
            let wk = self.dev.pto.wire.kinematics(&y[..n], &y[n..2 * n]);
            y[self.x] = wk.length - self.dev.pto.wire.rest_length();
            y[self.xd] = wk.rate;
        }
    }

    /// Makes an engaged flywheel's speed state match the oscillator's exactly, ξ̇ⱼ = s ẋ u/r
    /// (their integrated copies drift apart by the integration error, ~1e-6 rad/s, which at a
    /// release would start the engage switch past its crossing).
    pub(super) fn sync_engaged(&self, y: &mut [f64]) {
        if self.mode.latched || !self.dev.pto.flywheels {
            return;
        }
        for j in 0..2 {
            // a held flywheel's speed is exactly its limit (its rate is zero)
            if self.mode.engaged[j] && !self.mode.limited[j] {
                y[self.fw[j]] = self.dev.pto.converters[j].engaged_speed(y[self.xd]);
            }
        }
    }

    /// Applies the generalised impulse −M⁻¹ w I to the buoy's velocity.
    pub(super) fn kick_buoy(&self, y: &mut [f64], w: &[f64; 3], impulse: f64) {
        let n = self.n;
        let minv = self.buoy.inertia_inverse();
        for i in 0..n {
            let mut dv = 0.0;
            for j in 0..n {
                dv -= minv[i * n + j] * w[j] * impulse;
            }
            y[n + i] += dv;
        }
    }

    /// A free converter `j` catches the oscillator (plastic clutch impact).
    pub(super) fn engage(&mut self, j: usize, y: &mut [f64]) {
        let n = self.n;
        let conv = self.dev.pto.converters[j];
        let r = conv.drivetrain.ratio();
        let s = conv.direction.sign();
        let m_fw = conv.drivetrain.reflected_mass();
        let wk = self.dev.pto.wire.kinematics(&y[..n], &y[n..2 * n]);
        let beta = quad(self.buoy.inertia_inverse(), n, &wk.w, &wk.w);
        let taut = self.mode.taut;
        let m_tot = self.dev.pto.m_osc + if taut { 1.0 / beta } else { 0.0 };
        let u_o = s * y[self.xd];
        let u = (m_tot * u_o + m_fw * y[self.fw[j]] / r) / (m_tot + m_fw);
        let dx = s * (u - u_o);
        if taut {
            self.kick_buoy(y, &wk.w, -dx / beta);
        }
        y[self.xd] += dx;
        y[self.fw[j]] = r * u;
        self.mode.engaged[j] = true;
        self.sync_taut(y);
    }

    /// The taut wire goes slack: the oscillator is left at the wire's end, so the slack gap
    /// starts at zero.
    pub(super) fn slacken(&mut self, y: &mut [f64]) {
        self.sync_taut(y);
        // While latched the span is held at velocity level, so the held x and the wire's
        // length drift apart by the integration error (3.5e-5 m measured in a pitching run,
        // far above GAP_EPS_M). The wire is taut up to this instant, so that drift is its
        // zero: the gap is measured from it, or it starts already closed and its retightening
        // never fires. (x itself stays put: a latched oscillator does not move.)
        let n = self.n;
        let wk = self.dev.pto.wire.kinematics(&y[..n], &y[n..2 * n]);
        self.gap_offset = self.dev.pto.wire.slack_gap(y[self.x], wk.length);
        self.mode.taut = false;
    }

    /// The slack wire retightens: a plastic impact along it.
    pub(super) fn retighten(&mut self, y: &mut [f64]) {
        let n = self.n;
        let wk = self.dev.pto.wire.kinematics(&y[..n], &y[n..2 * n]);
        let beta = quad(self.buoy.inertia_inverse(), n, &wk.w, &wk.w);
        // The impulse pulls the oscillator up: a down converter's flywheel overruns and lets go.
        self.mode.engaged[1] = false;
        self.mode.limited[1] = false;
        let inv_m = if self.mode.latched {
            0.0
        } else {
            1.0 / self.dev.pto.effective_mass(self.mode.engaged)
        };
        let (imp, loss) = plastic_impact(wk.rate, y[self.xd], beta, inv_m);
        self.event_wire_loss += loss;
        self.kick_buoy(y, &wk.w, imp);
        if !self.mode.latched {
            y[self.xd] += imp * inv_m;
            if self.mode.engaged[0] {
                y[self.fw[0]] = self.dev.pto.converters[0].engaged_speed(y[self.xd]);
            }
        }
        self.mode.taut = true;
        self.gap_offset = 0.0;
        self.sync_taut(y);
        if !self.mode.latched && self.dev.pto.flywheels && !self.mode.engaged[0] {
            let c = self.dev.pto.converters[0];
            if c.engage_function(y[self.xd], y[self.fw[0]]) > 0.0 {
                self.engage(0, y);
            }
        }
    }

    /// One pass of the checks that end an event (see [`HybridSystem::on_event`]); true when
    /// it changed the mode.
    pub(super) fn settle(&mut self, t: f64, y: &mut [f64]) -> bool {
        let slack_wire = self.dev.pto.wire_model == WireModel::Slack;
        // A taut wire whose tension the new mode makes negative (e.g. a latch that holds the
        // oscillator while the buoy falls) is slack now.
        if self.mode.taut && slack_wire && self.eval(t, y, self.mode, None).acc.tension < 0.0 {
            self.slacken(y);
            self.event_log.push((t, "wire slack"));
            return true;
        }
        // A slack wire at its full length whose oscillator pulls on it (e.g. released while
        // the wire had only just slackened) is taut now: the gap would leave zero downwards at
        // once, a crossing no sign change can show. While latched the span's rate is only the
        // integration's drift (the latch holds it), so the tension alone decides.
        if !self.mode.taut && slack_wire {
            let n = self.n;
            let wk = self.dev.pto.wire.kinematics(&y[..n], &y[n..2 * n]);
            let gap = self.dev.pto.wire.slack_gap(y[self.x], wk.length) - self.gap_offset;
            if gap <= GAP_TOL_M {
                let v_rel = if self.mode.latched {
                    0.0
                } else {
                    wk.rate - y[self.xd]
                };
                let pulls = v_rel > 1e-9 || {
                    let trial = Mode {
                        taut: true,
                        ..self.mode
                    };
                    v_rel > -1e-9 && self.eval(t, y, trial, None).acc.tension > 0.0
                };
                if pulls {
                    self.retighten(y);
                    self.event_log.push((t, "wire taut (impact)"));
                    return true;
                }
            }
        }
        // A flywheel at its speed limit is held there by the brake, and let go when the brake
        // would have to drive it (see `limit::settle_limit`).
        if self.settle_limit(t, y) {
            return true;
        }
        // An engaged converter whose clutch the new mode loads backwards (the flywheel would
        // drive the oscillator) is free now; a free one whose flywheel the oscillator has
        // already caught (e.g. a flywheel at rest when a latch lets go with the span moving)
        // engages now, and lets go again on the next pass if it at once overruns.
        if self.dev.pto.flywheels && !self.mode.latched {
            let torque = self.eval(t, y, self.mode, None).acc.clutch_torque;
            for j in 0..2 {
                if self.mode.engaged[j] && torque[j] < 0.0 {
                    self.mode.engaged[j] = false;
                    self.mode.limited[j] = false;
                    return true;
                }
            }
            for j in 0..2 {
                let c = self.dev.pto.converters[j];
                if !self.mode.engaged[j]
                    && c.engage_function(y[self.xd], y[self.fw[j]].max(0.0)) > ENGAGE_EPS_RAD_S
                {
                    self.engage(j, y);
                    return true;
                }
            }
        }
        false
    }

    pub(super) fn latch_now(&mut self, t: f64, y: &mut [f64], rising: bool) -> bool {
        let eta = self.buoy.elevation(t);
        let Some(mut l) = self.ctl.on_velocity_zero(t, eta, rising) else {
            return false;
        };
        // A planned controller's release time comes from its planner, at the latch: the
        // same latch and release events as every latching strategy (one path); a hold
        // shorter than the planner's least is no latch.
        if let Some(p) = self.planner.as_deref_mut() {
            match crate::simulation::planned::plan_release(p, &self.ctl, &self.buoy, t, y, l) {
                Some(planned) => l = planned,
                None => return false,
            }
        }
        let n = self.n;
        if self.mode.taut {
            // hold the span exactly: remove the (tiny, root-finding-sized) rate along the wire
            let wk = self.dev.pto.wire.kinematics(&y[..n], &y[n..2 * n]);
            let beta = quad(self.buoy.inertia_inverse(), n, &wk.w, &wk.w);
            let (imp, _) = plastic_impact(wk.rate, 0.0, beta, 0.0);
            self.kick_buoy(y, &wk.w, imp);
            y[self.x] = wk.length - self.dev.pto.wire.rest_length();
        }
        y[self.xd] = 0.0;
        self.mode.latched = true;
        self.mode.engaged = [false, false];
        self.mode.limited = [false, false];
        self.latch = Some(l);
        // The PTO's work as the series' w_pto (friction, damping, generators).
        let a = self.acc;
        self.latches.push(LatchInterval {
            side: l.side,
            start: t,
            end: None,
            q3: y[self.dev.heave],
            v3_at_latch: y[n + self.dev.heave],
            w_pto: y[a + A_FRIC] + y[a + A_DAMP] + y[a + A_GEN],
        });
        true
    }
}
