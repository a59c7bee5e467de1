//! The hybrid model assembled: buoy ([`buoy`]), radiation states, excitation, PTO
//! ([`ideal`]) and control in one state vector, integrated with located events,
//! returning a [`Response`] (summary numbers and time series, [`response`]).
//! [`frequency_domain`] is the linear reference; [`config`] the run's settings.
//!
//! ```
//! use wecstudy::simulation::config::{DeviceConfig, SimulationConfig};
//! let (dev, sim) = (DeviceConfig::default(), SimulationConfig::default());
//! assert!(dev.validate().is_ok() && sim.validate().is_ok());
//! ```

pub mod bound;
pub mod buoy;
pub mod case;
pub mod config;
pub mod drag;
pub mod fit_check;
pub mod frequency_domain;
pub mod hull;
pub mod ideal;
pub mod layout;
pub mod model;
pub mod planned;
pub mod response;
pub mod run;
pub mod thesis_device;
pub mod thesis_planned;
pub mod thesis_pto;
pub mod thesis_response;
pub mod wetting_clock;

pub use config::{DeviceConfig, IdealPtoConfig, PtoConfig, SimulationConfig};
pub use model::Model;
pub use response::{EnergyBalance, Series, Summary};

use crate::control::Controller;
use crate::hydro::HydroData;
use crate::pto::ideal::IdealPto;
use crate::{Error, Result};
use buoy::{Buoy, Excitation};
use ideal::{IdealSystem, LatchInterval, W_DRAG, W_EXC, W_PTO, W_RAD};
use layout::StateLayout;
use response::Recorder;

/// The database reduced to the device's DOFs, with its ρ and g overrides applied
/// (A, B, A∞ scale with ρ; C and F̂exc with ρ g).
pub fn prepare_hydro(device: &DeviceConfig, hydro: &HydroData) -> Result<HydroData> {
    let dofs = device.dof_list()?;
    let mut h = hydro.select_dofs(&dofs)?;
    let rho = device.rho.unwrap_or(h.rho);
    let g = device.g.unwrap_or(h.g);
    if rho != h.rho || g != h.g {
        let sm = rho / h.rho;
        let sf = rho * g / (h.rho * h.g);
        for m in h.added_mass.iter_mut().chain(h.damping.iter_mut()) {
            *m *= sm;
        }
        h.added_mass_inf *= sm;
        if let Some(a0) = h.added_mass_zero.as_mut() {
            *a0 *= sm;
        }
        h.hydrostatic *= sf;
        for f in h.excitation.iter_mut() {
            *f *= num_complex::Complex64::new(sf, 0.0);
        }
        h.rho = rho;
        h.g = g;
    }
    Ok(h)
}

/// Still water: no excitation, η = 0 (free-decay tests and the buoy's own dynamics).
#[derive(Debug, Clone, Copy, Default)]
pub struct Calm;

impl Excitation for Calm {
    fn eval(&self, _t: f64, force: &mut [f64]) -> f64 {
        force.fill(0.0);
        0.0
    }
    fn elevation(&self, _t: f64) -> f64 {
        0.0
    }
    fn elevation_rate(&self, _t: f64) -> f64 {
        0.0
    }
}

/// The result of one run.
#[derive(Debug, Clone)]
pub struct Response {
    /// The numbers (always filled, also for a run that ended early: see `summary.status`).
    pub summary: Summary,
    /// The time series, when [`SimulationConfig::keep_series`] is set.
    pub series: Option<Series>,
    /// Every latch, with its located start and release times.
    pub latches: Vec<LatchInterval>,
    /// The integration's outcome.
    pub outcome: crate::integrator::Outcome,
    /// The thesis PTO's own quantities (`None` for the ideal PTO).
    pub thesis: Option<thesis_response::ThesisDetail>,
}

/// The averaging window of a run: from `transient_s` to the end, cut to whole wave
/// periods when `period` is given (regular waves).
pub fn averaging_window(config: &SimulationConfig, period: Option<f64>) -> Result<(f64, f64)> {
    let a = config.transient_s;
    let mut b = config.duration_s;
    if let Some(t) = period {
        let n = ((b - a) / t + 1e-9).floor();
        if n < 1.0 {
            return Err(Error::invalid(
                "simulation.duration_s",
                format!("{b} s leaves less than one {t} s wave period after the {a} s transient"),
            ));
        }
        b = a + n * t;
    }
    Ok((a, b))
}

/// What a run needs to know about the sea beyond its excitation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunInfo {
    /// Wave period for whole-period averaging (regular waves), s.
    pub regular_period: Option<f64>,
    /// Heave natural period of the buoy [2.59], s (reported).
    pub natural_period: f64,
    /// The wave period the controller was resolved with (T, or Te of an irregular sea), s:
    /// bounds the step while latching by threshold ([`run::PtoSystem::latched_step_bound`]).
    pub wave_period_s: f64,
}

/// Runs the buoy with the ideal PTO under `controller`, from displacements `q0` and
/// velocities `v0`, through the one run driver [`run::run`], and summarises it (see [`Summary`]).
pub fn run_ideal(
    buoy: Buoy,
    pto: &IdealPtoConfig,
    controller: Controller,
    config: &SimulationConfig,
    info: RunInfo,
    q0: &[f64],
    v0: &[f64],
) -> Result<Response> {
    run_ideal_planned(buoy, pto, controller, None, config, info, q0, v0)
}

/// [`run_ideal`] with the release planner of a planned controller (predictive latching,
/// the bound; see [`planned`]).
#[allow(clippy::too_many_arguments)]
pub fn run_ideal_planned(
    buoy: Buoy,
    pto: &IdealPtoConfig,
    controller: Controller,
    planner: Option<crate::control::predictive::Planner>,
    config: &SimulationConfig,
    info: RunInfo,
    q0: &[f64],
    v0: &[f64],
) -> Result<Response> {
    pto.validate()?;
    let n = buoy.n_dofs();
    if q0.len() != n || v0.len() != n {
        return Err(Error::invalid(
            "initial state",
            format!("{n} displacements and velocities expected"),
        ));
    }
    let mut sys = IdealSystem::new(
        buoy,
        IdealPto::new(pto.damping_n_s_per_m, pto.stiffness_n_per_m),
        controller,
    )
    .with_planner(planner);
    let y = sys.initial_state(q0, v0);
    run::run(sys, y, config, info)
}

impl run::PtoSystem for IdealSystem {
    fn layout(&self) -> StateLayout {
        let b = self.buoy();
        StateLayout::new(b.n_dofs(), b.heave(), b.dim() - 2 * b.n_dofs(), 0, 4)
    }
    fn body(&self) -> &crate::body::Body {
        self.buoy().body()
    }
    fn elevation(&self, t: f64) -> f64 {
        self.buoy().excitation().elevation(t)
    }
    fn surface(&self) -> std::sync::Arc<dyn buoy::Excitation> {
        self.buoy().excitation().clone()
    }
    fn controller(&self) -> &Controller {
        IdealSystem::controller(self)
    }
    fn latches(&self) -> &[LatchInterval] {
        IdealSystem::latches(self)
    }
    fn report(&mut self, run: &run::RunRecord) -> Result<run::PtoReport> {
        let e0 = self.energy_offset();
        let (wa, wb) = run.window;
        let (ya, yb) = run.window_states;
        let y = run.y_end;
        let mean_power = if wb > wa {
            (yb[e0 + W_PTO] - ya[e0 + W_PTO]) / (wb - wa)
        } else {
            f64::NAN
        };
        let mut energy = EnergyBalance {
            excitation: y[e0 + W_EXC],
            stored_change: self.stored_energy(y) - self.stored_energy(run.y0),
            radiation: y[e0 + W_RAD],
            drag: y[e0 + W_DRAG],
            pto: y[e0 + W_PTO],
            impulse: self.impulse_energy,
            residual: 0.0,
        };
        energy.residual = energy.excitation
            - (energy.stored_change + energy.radiation + energy.drag + energy.pto + energy.impulse);
        let series = run.keep_series.then(|| {
            let latches = self.latches().to_vec();
            ideal_series(self, run.recorder, &latches)
        });
        Ok(run::PtoReport {
            mean_power_mech_w: mean_power,
            mean_power_elec_w: Some(mean_power),
            energy,
            pto_damping_n_s_per_m: self.pto().damping,
            series,
            power_halves_w: run::half_means(run, e0 + W_PTO),
            absorbed_halves_w: run::half_means(run, e0 + W_EXC),
            stored_drift: run::relative_drift(
                self.stored_energy(ya),
                self.stored_energy(yb),
                yb[e0 + W_EXC] - ya[e0 + W_EXC],
            ),
            ..Default::default()
        })
    }
}

/// Whether `t` falls inside one of the (time-ordered) latches.
pub fn is_latched(latches: &[LatchInterval], t: f64) -> bool {
    let i = latches.partition_point(|l| l.start <= t);
    i > 0 && latches[i - 1].end.is_none_or(|e| t < e)
}

/// The time series of a run with the ideal PTO: t, η, q and q̇ per DOF, every force per
/// DOF, the PTO and latch forces on heave, the latched flag, the PTO power and the
/// cumulative energies.
fn ideal_series(sys: &mut IdealSystem, rec: &Recorder, latches: &[LatchInterval]) -> Series {
    let n = sys.buoy().n_dofs();
    let h = sys.buoy().heave();
    let d = sys.buoy().dim();
    let names: Vec<String> = sys
        .buoy()
        .body()
        .dofs
        .iter()
        .map(|d| d.name().to_string())
        .collect();
    let m = rec.len();
    let mut cols: Vec<Vec<f64>> = vec![Vec::with_capacity(m); 2 + 6 * n + 8];
    let mut ext = vec![0.0; n];
    let mut dy = vec![0.0; d];
    for i in 0..m {
        let t = rec.times[i];
        let y = rec.state(i);
        let held = is_latched(latches, t);
        ext.fill(0.0);
        ext[h] = sys.pto_force(y);
        let r = sys.buoy_mut().rhs(t, &y[..d], &mut dy, &ext, held);
        let p = sys.buoy().parts();
        cols[0].push(t);
        cols[1].push(r.eta);
        for k in 0..n {
            cols[2 + k].push(y[k]);
            cols[2 + n + k].push(y[n + k]);
            cols[2 + 2 * n + k].push(p.excitation[k]);
            cols[2 + 3 * n + k].push(p.hydrostatic[k]);
            cols[2 + 4 * n + k].push(p.radiation[k]);
            cols[2 + 5 * n + k].push(p.drag[k]);
        }
        let b = 2 + 6 * n;
        cols[b].push(ext[h]);
        cols[b + 1].push(if held { r.constraint } else { 0.0 });
        cols[b + 2].push(if held { 1.0 } else { 0.0 });
        cols[b + 3].push(if held { 0.0 } else { sys.pto().power(y[n + h]) });
        for (j, w) in [W_EXC, W_RAD, W_DRAG, W_PTO].into_iter().enumerate() {
            cols[b + 4 + j].push(y[d + w]);
        }
    }
    let mut names_out = vec!["t".to_string(), "eta".to_string()];
    for prefix in ["q", "v", "f_exc", "f_hst", "f_rad", "f_drag"] {
        for nm in &names {
            names_out.push(format!("{prefix}_{nm}"));
        }
    }
    for s in [
        "f_pto_heave",
        "f_latch_heave",
        "latched",
        "p_pto",
        "w_exc",
        "w_rad",
        "w_drag",
        "w_pto",
    ] {
        names_out.push(s.to_string());
    }
    Series {
        columns: names_out.into_iter().zip(cols).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::Body;
    use crate::control::{ControlContext, Strategy};
    use crate::hydro::Dof;
    use buoy::RadiationForce;
    use nalgebra::DMatrix;
    use num_complex::Complex64;
    use std::sync::Arc;

    /// ż = −α z + β q̇, µ = −γ z: K̂(ω) = γβ / (iω + α).
    struct OnePole(f64, f64, f64);
    impl RadiationForce for OnePole {
        fn n_states(&self) -> usize {
            1
        }
        fn derivatives(&self, z: &[f64], v: &[f64], dz: &mut [f64]) {
            dz[0] = -self.0 * z[0] + self.1 * v[0];
        }
        fn force(&self, z: &[f64], _v: &[f64], f: &mut [f64]) {
            f[0] = -self.2 * z[0];
        }
    }

    /// F cos(ω t) with a cosine ramp; η = a cos(ω t) with the same ramp.
    struct Cosine(f64, f64, f64, f64);
    impl Excitation for Cosine {
        fn eval(&self, t: f64, f: &mut [f64]) -> f64 {
            let r = if t < self.3 {
                0.5 * (1.0 - (std::f64::consts::PI * t / self.3).cos())
            } else {
                1.0
            };
            f[0] = r * self.0 * (self.1 * t).cos();
            r * self.2 * (self.1 * t).cos()
        }
        fn elevation(&self, t: f64) -> f64 {
            let mut f = [0.0];
            self.eval(t, &mut f)
        }
        fn elevation_rate(&self, t: f64) -> f64 {
            let (r, dr) = if t < self.3 {
                let w = std::f64::consts::PI / self.3;
                (0.5 * (1.0 - (w * t).cos()), 0.5 * w * (w * t).sin())
            } else {
                (1.0, 0.0)
            };
            self.2 * (dr * (self.1 * t).cos() - r * self.1 * (self.1 * t).sin())
        }
    }

    fn buoy(w: f64) -> Buoy {
        let one = |x| DMatrix::from_element(1, 1, x);
        let body = Body::from_parts(
            vec![Dof::Heave],
            one(25e3),
            one(60e3),
            one(5e5),
            vec![0.0],
            4.0,
            5.0,
        )
        .unwrap();
        Buoy::new(
            body,
            Arc::new(OnePole(2.0, 1.0, 1e5)),
            Arc::new(Cosine(3e5, w, 1.0, 20.0)),
        )
        .unwrap()
    }

    #[test]
    fn damped_run_matches_the_analytic_one_pole_frequency_response() {
        let w = std::f64::consts::TAU / 7.0;
        let b = 2e5;
        let ctx = ControlContext {
            wave_height_m: 2.0,
            wave_period_s: 7.0,
            natural_period_s: 2.6,
            pto_damping_n_s_per_m: b,
        };
        let ctl = Controller::new(&Strategy::None, &ctx).unwrap();
        let cfg = SimulationConfig {
            duration_s: 300.0,
            transient_s: 100.0,
            rtol: 1e-8,
            atol: 1e-8,
            ..Default::default()
        };
        let info = RunInfo {
            regular_period: Some(7.0),
            natural_period: 2.6,
            wave_period_s: 7.0,
        };
        let pto = IdealPtoConfig {
            damping_n_s_per_m: b,
            stiffness_n_per_m: 0.0,
        };
        let r = run_ideal(buoy(w), &pto, ctl, &cfg, info, &[0.0], &[0.0]).unwrap();
        let kh = Complex64::new(1e5, 0.0) / Complex64::new(2.0, w);
        let z = Complex64::new(0.0, w * 85e3) + kh + Complex64::new(0.0, -5e5 / w) + b;
        let p = 0.5 * b * (3e5 / z.norm()).powi(2);
        let rel = (r.summary.mean_power_mech_w - p).abs() / p;
        assert!(
            rel < 1e-3,
            "time domain {} W, analytic {p} W",
            r.summary.mean_power_mech_w
        );
        assert!(r.summary.energy_residual < 1e-6, "{:?}", r.summary.energy);
    }

    #[test]
    fn latched_heave_does_not_creep_and_latches_start_at_velocity_zeros() {
        let w = std::f64::consts::TAU / 9.0;
        let ctx = ControlContext {
            wave_height_m: 2.0,
            wave_period_s: 9.0,
            natural_period_s: 2.6,
            pto_damping_n_s_per_m: 2e5,
        };
        let ctl = Controller::new(
            &Strategy::LatchDuration {
                duration_s: 3.0,
                damping_n_s_per_m: None,
            },
            &ctx,
        )
        .unwrap();
        let cfg = SimulationConfig {
            duration_s: 200.0,
            transient_s: 50.0,
            ..Default::default()
        };
        let info = RunInfo {
            regular_period: Some(9.0),
            natural_period: 2.6,
            wave_period_s: 9.0,
        };
        let r = run_ideal(
            buoy(w),
            &IdealPtoConfig::default(),
            ctl,
            &cfg,
            info,
            &[0.0],
            &[0.0],
        )
        .unwrap();
        assert!(r.latches.len() > 20, "{} latches", r.latches.len());
        let s = r.series.unwrap();
        let (t, q, lat) = (
            s.column("t").unwrap(),
            s.column("q_heave").unwrap(),
            s.column("latched").unwrap(),
        );
        for l in &r.latches[..r.latches.len() - 1] {
            let e = l.end.unwrap();
            assert!((e - l.start - 3.0).abs() < 1e-8, "latch {} → {e}", l.start);
            for i in 0..t.len() {
                if t[i] > l.start && t[i] < e {
                    assert_eq!(lat[i], 1.0);
                    assert_eq!(q[i], l.q3, "creep at t = {}", t[i]);
                }
            }
        }
        assert!(r.summary.energy_residual < 1e-3, "{:?}", r.summary.energy);
    }
}
