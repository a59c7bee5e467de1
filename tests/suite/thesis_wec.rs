//! The whole WEC with the thesis PTO (src/simulation/thesis_pto.rs): static equilibrium, energy
//! balance, clutch and latch events, the thesis's figure 4.6 case, the reduction to the ideal
//! linear PTO, convergence in surge–heave–pitch.

// On a synthetic buoy whose radiation is exactly a 2-state system, so that the state-space fit
// is not what is tested.

use wecstudy::bench::pto::synthetic_buoy;
use wecstudy::control::Strategy;
use wecstudy::hydro::HydroData;
use wecstudy::pto::thesis::{ThesisPtoConfig, WireModel};
use wecstudy::simulation::config::{DeviceConfig, DragConfig, PerDof, PtoConfig, SimulationConfig};
use wecstudy::simulation::thesis_pto::{ThesisDetail, ThesisDevice};
use wecstudy::simulation::{Model, Response};
use wecstudy::waves::{SeaState, SpectrumShape};

// The buoy: `wecstudy::bench::pto::synthetic_buoy` (r = 4 m hemisphere-like, 2-state radiation
// per DOF, Haskind excitation), shared with the benchmark.

/// The synthetic buoy with the thesis PTO `pto` over `dofs`, as a `Model` (the one way every
/// PTO kind is run).
pub(crate) fn device(dofs: &[&str], pto: &ThesisPtoConfig, drag: bool) -> Model {
    let mut dev = DeviceConfig {
        dofs: dofs.iter().map(|s| s.to_string()).collect(),
        pto: PtoConfig::Thesis(pto.clone()),
        ..Default::default()
    };
    if !drag {
        dev.drag = DragConfig {
            cd: PerDof::default(),
            area_m2: PerDof::default(),
        };
    }
    Model::new(&dev, &synthetic_buoy()).unwrap()
}

/// The assembled thesis PTO device of a thesis-PTO model.
pub(crate) fn thesis(model: &Model) -> &ThesisDevice {
    model.thesis.as_deref().expect("a thesis-PTO model")
}

pub(crate) fn run(
    model: &Model,
    sea: &SeaState,
    strategy: &Strategy,
    sim: &SimulationConfig,
) -> Response {
    model.simulate(sea, strategy, sim).unwrap()
}

/// The thesis PTO's own part of a run.
pub(crate) fn detail(r: &Response) -> &ThesisDetail {
    r.thesis.as_ref().expect("a thesis-PTO run")
}

/// Column `name` of a run's series.
fn col<'a>(r: &'a Response, name: &str) -> &'a [f64] {
    r.series
        .as_ref()
        .and_then(|s| s.column(name))
        .unwrap_or_else(|| panic!("no column {name}"))
}

pub(crate) fn regular() -> SeaState {
    SeaState::Regular {
        height: 2.26,
        period: 8.0,
    }
}

#[test]
fn static_equilibrium_holds_at_rest_to_a_millimetre() {
    // A calm sea (a 1 pm wave): the balanced gas spring keeps buoy and oscillator at rest.
    let dev = device(&["surge", "heave"], &ThesisPtoConfig::default(), true);
    let sea = SeaState::Regular {
        height: 1e-12,
        period: 8.0,
    };
    let sim = SimulationConfig {
        duration_s: 200.0,
        transient_s: 20.0,
        ..Default::default()
    };
    let r = run(&dev, &sea, &Strategy::None, &sim);
    let max_heave = col(&r, "q_heave")
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let max_x = col(&r, "x_osc").iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(
        max_heave < 1e-3 && max_x < 1e-3,
        "heave {max_heave} m, oscillator {max_x} m"
    );
    let t0 = thesis(&dev).pto.pretension;
    let t_err = col(&r, "wire_tension")
        .iter()
        .fold(0.0f64, |m, v| m.max((v - t0).abs()));
    assert!(t_err < 1e-3 * t0, "tension off the pretension by {t_err} N");
}

pub(crate) fn latching() -> Strategy {
    Strategy::LatchThreshold {
        threshold_m: None,
        rule: wecstudy::control::ThresholdRule::Thesis,
        damping_n_s_per_m: None,
    }
}

#[test]
fn energy_balance_closes_with_the_full_pto_latching_in_an_irregular_sea() {
    // Excitation work = Δ(stored) + radiated + drag + friction + generators + impacts, at
    // the default tolerances (the residual is their integration error).
    let dev = device(&["surge", "heave"], &ThesisPtoConfig::default(), true);
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.26, 8.0);
    let sim = SimulationConfig {
        duration_s: 400.0,
        transient_s: 50.0,
        keep_series: false,
        ..Default::default()
    };
    let r = run(&dev, &sea, &latching(), &sim);
    let e = detail(&r).account;
    eprintln!("{e:#?}\n{:#?}", r.summary);
    assert!(
        r.summary.latched_fraction > 0.05,
        "the run must actually latch"
    );
    assert!(
        e.generator > 0.02 * e.excitation,
        "the generators must take a real share"
    );
    assert!(
        e.impacts > 0.0 && r.summary.slack_fraction.unwrap() > 0.0,
        "the wire must slacken and retighten"
    );
    let rel = e.residual().abs() / e.excitation;
    assert!(
        rel < 1e-4,
        "energy residual {:.3e} J = {rel:.3e} of the excitation work {:.3e} J",
        e.residual(),
        e.excitation
    );
}

#[test]
fn a_flywheel_never_drives_the_oscillator_and_each_clutch_change_is_an_event() {
    let dev = device(&["heave"], &ThesisPtoConfig::default(), true);
    let sim = SimulationConfig {
        duration_s: 120.0,
        transient_s: 30.0,
        output_dt_s: 0.01,
        ..Default::default()
    };
    for strategy in [latching(), Strategy::None] {
        let r = run(&dev, &regular(), &strategy, &sim);
        let events = &detail(&r).events;
        let (t, x_osc_dot) = (col(&r, "t"), col(&r, "v_osc"));
        let (engaged_up, engaged_down) = (col(&r, "clutch_up"), col(&r, "clutch_down"));
        let (torque_up, torque_down) = (col(&r, "clutch_torque_up"), col(&r, "clutch_torque_down"));
        let (flywheel_up, flywheel_down) =
            (col(&r, "flywheel_up_rad_s"), col(&r, "flywheel_down_rad_s"));
        let ratio = thesis(&dev).pto.converters[0].drivetrain.ratio();
        let mut engagements = 0;
        for k in 0..t.len() {
            for (j, (engaged, torque, speed, sign)) in [
                (engaged_up[k] > 0.5, torque_up[k], flywheel_up[k], 1.0),
                (
                    engaged_down[k] > 0.5,
                    torque_down[k],
                    flywheel_down[k],
                    -1.0,
                ),
            ]
            .into_iter()
            .enumerate()
            {
                let driven = sign * x_osc_dot[k] * ratio;
                if engaged {
                    // the clutch only ever pushes the flywheel (power pinion → flywheel ≥ 0)
                    assert!(
                        torque * speed >= -1.0,
                        "t = {}: converter {j} drives the oscillator ({} W)",
                        t[k],
                        torque * speed
                    );
                    assert!(
                        (speed - driven).abs() < 1e-3 * (1.0 + speed),
                        "t = {}: engaged but slipping",
                        t[k]
                    );
                } else {
                    // a free flywheel is never overtaken by the pinion (else it would have engaged)
                    assert!(
                        driven <= speed + 1e-3 * (1.0 + speed),
                        "t = {}: converter {j} overtaken while free ({driven} > {speed} rad/s; events {:?})",
                        t[k],
                        events
                            .iter()
                            .filter(|e| (e.0 - t[k]).abs() < 0.05)
                            .collect::<Vec<_>>()
                    );
                }
                // a free flywheel decays towards 0 (T_gen(ω ≤ 0) = 0): only an atol-sized undershoot
                assert!(speed >= -1e-3, "flywheel {j} reversed: {speed} rad/s");
            }
            if k > 0 {
                for (now, before, name) in [
                    (engaged_up[k], engaged_up[k - 1], "clutch up"),
                    (engaged_down[k], engaged_down[k - 1], "clutch down"),
                ] {
                    if now != before {
                        engagements += 1;
                        let hit = events.iter().any(|(te, what)| {
                            *te > t[k - 1] - 1e-12 && *te <= t[k] + 1e-12 && what.starts_with(name)
                        });
                        assert!(
                            hit,
                            "{name} changed between {} and {} s without an event",
                            t[k - 1],
                            t[k]
                        );
                    }
                }
            }
        }
        assert!(
            engagements > 10,
            "{}: only {engagements} clutch changes",
            strategy.name()
        );
    }
}

#[test]
fn the_latched_oscillator_does_not_creep() {
    let dev = device(&["surge", "heave"], &ThesisPtoConfig::default(), true);
    let sim = SimulationConfig {
        duration_s: 120.0,
        transient_s: 30.0,
        output_dt_s: 0.01,
        ..Default::default()
    };
    let r = run(&dev, &regular(), &latching(), &sim);
    let (latched, x_osc, x_osc_dot) = (col(&r, "latched"), col(&r, "x_osc"), col(&r, "v_osc"));
    let mut held = None;
    let mut worst = 0.0f64;
    let mut worst_speed = 0.0f64;
    let mut latched_samples = 0;
    for k in 0..latched.len() {
        if latched[k] > 0.5 {
            latched_samples += 1;
            let x0 = *held.get_or_insert(x_osc[k]);
            worst = worst.max((x_osc[k] - x0).abs());
            worst_speed = worst_speed.max(x_osc_dot[k].abs());
        } else {
            held = None;
        }
    }
    assert!(
        latched_samples > 1000,
        "only {latched_samples} latched samples"
    );
    assert_eq!(worst, 0.0, "the latched oscillator crept by {worst} m");
    assert_eq!(worst_speed, 0.0);
}

/// The thesis's figure 4.6 case on the built-in buoy: H = 2.26 m, T = 8 s, with and without
/// phase control. The thesis reports 170 kW vs 9 kW electrical, heave amplitude 1.6 vs 0.8 m,
/// peak velocity 3.2 vs 0.8 m/s; the numbers here are printed for the report.
#[test]
fn thesis_case_phase_control_raises_power_amplitude_and_velocity() {
    // The built-in data are compiled in: failing to load them is a failure, not a skip.
    let hydro = HydroData::builtin().expect("the built-in buoy loads");
    let dev = Model::new(
        &DeviceConfig {
            pto: PtoConfig::Thesis(ThesisPtoConfig::default()),
            ..Default::default()
        },
        &hydro,
    )
    .unwrap();
    let sim = SimulationConfig {
        duration_s: 400.0,
        transient_s: 200.0,
        keep_series: false,
        ..Default::default()
    };
    let with = run(&dev, &regular(), &latching(), &sim);
    let without = run(&dev, &regular(), &Strategy::None, &sim);
    eprintln!(
        "hydro: {}; T_N = {:.2} s",
        hydro.source,
        thesis(&dev).natural_period_s
    );
    for (name, r) in [("phase control", &with), ("no control", &without)] {
        let s = &r.summary;
        eprintln!(
            "{name:>14}: P_elec {:7.1} kW  P_mech {:7.1} kW  P_abs {:7.1} kW  amplitude {:.2} m  peak velocity {:.2} m/s  stroke {:.2} m  T_max {:.0} kN  slack {:.3}  latched {:.3}  thr {:?}",
            s.mean_power_elec_w.unwrap() / 1e3,
            s.mean_power_mech_w / 1e3,
            detail(r).mean_power_absorbed_w / 1e3,
            s.heave_amplitude_m,
            s.peak_velocity_m_per_s,
            s.max_stroke_m,
            s.max_wire_tension_n.unwrap() / 1e3,
            s.slack_fraction.unwrap(),
            s.latched_fraction,
            s.threshold_m
        );
    }
    let (with, without) = (with.summary, without.summary);
    assert!(with.mean_power_elec_w.unwrap() > 2.0 * without.mean_power_elec_w.unwrap());
    assert!(with.peak_velocity_m_per_s > without.peak_velocity_m_per_s);
}

/// Adapters so that the core's `Buoy` can run on the same radiation model and excitation.
struct Rad(wecstudy::radiation::RadiationModel);
impl wecstudy::simulation::buoy::RadiationForce for Rad {
    fn n_states(&self) -> usize {
        self.0.n_states()
    }
    fn derivatives(&self, z: &[f64], qdot: &[f64], dz: &mut [f64]) {
        self.0.derivatives(z, qdot, dz)
    }
    fn force(&self, z: &[f64], qdot: &[f64], f: &mut [f64]) {
        self.0.force(z, qdot, f)
    }
}
struct Exc(wecstudy::waves::WaveExcitation);
impl wecstudy::simulation::buoy::Excitation for Exc {
    fn eval(&self, t: f64, force: &mut [f64]) -> f64 {
        self.0.eval(t, force)
    }
    fn elevation(&self, t: f64) -> f64 {
        self.0.elevation(t)
    }
    fn elevation_rate(&self, t: f64) -> f64 {
        self.0.elevation_rate(t)
    }
}

#[test]
fn without_flywheels_taut_wire_and_massless_oscillator_it_is_the_ideal_linear_pto() {
    use std::sync::Arc;
    use wecstudy::control::{ControlContext, Controller};
    use wecstudy::simulation::{IdealPtoConfig, RunInfo, run_ideal};
    let damping = 2.0e5;
    // Huge reservoirs: the gas spring is a constant force (the pretension) plus a tiny stiffness.
    let pto_cfg = ThesisPtoConfig {
        m_osc_kg: 0.0,
        wire: WireModel::AlwaysTaut,
        friction_n_s_per_m: 0.0,
        v0_lower_m3: 1e5,
        v0_upper_m3: 1e5,
        ..Default::default()
    };
    let model = device(&["heave"], &pto_cfg, true);
    let dev = thesis(&model);
    let k_gas = dev.pto.gas.stiffness(0.0);
    let sim = SimulationConfig {
        duration_s: 300.0,
        transient_s: 100.0,
        rtol: 1e-8,
        atol: 1e-9,
        ..Default::default()
    };
    let sea = SeaState::Regular {
        height: 2.0,
        period: 7.0,
    };
    let strategy = Strategy::LinearDamping {
        damping_n_s_per_m: damping,
    };
    let thesis_run = run(&model, &sea, &strategy, &sim);
    let p_thesis = detail(&thesis_run).mean_power_damping_w;
    let thesis = thesis_run.summary;

    // The core's ideal PTO on the same buoy, radiation and excitation: damper + the gas stiffness.
    let dcfg = DeviceConfig {
        dofs: vec!["heave".into()],
        ..Default::default()
    };
    let body = dcfg.body(&dev.hydro).unwrap();
    let exc = model
        .excitation(&model.components(&sea, &sim).unwrap().components, &sim)
        .unwrap();
    let buoy = wecstudy::simulation::buoy::Buoy::new(
        body,
        Arc::new(Rad((*dev.radiation).clone())),
        Arc::new(Exc(exc)),
    )
    .unwrap();
    let ctx = ControlContext {
        wave_height_m: 2.0,
        wave_period_s: 7.0,
        natural_period_s: dev.natural_period_s,
        pto_damping_n_s_per_m: damping,
    };
    let ctl = Controller::new(&strategy, &ctx).unwrap();
    let ideal_cfg = IdealPtoConfig {
        damping_n_s_per_m: damping,
        stiffness_n_per_m: k_gas,
    };
    let info = RunInfo {
        regular_period: Some(7.0),
        natural_period: dev.natural_period_s,
        wave_period_s: 7.0,
    };
    let ideal = run_ideal(buoy, &ideal_cfg, ctl, &sim, info, &[0.0], &[0.0])
        .unwrap()
        .summary;
    // Both average over the same whole-period window after the transient.
    let p_ideal = ideal.mean_power_mech_w;
    eprintln!(
        "ideal {p_ideal:.1} W amp {:.5} m; thesis {p_thesis:.1} W amp {:.5} m (k_gas {k_gas:.1} N/m)",
        ideal.heave_amplitude_m, thesis.heave_amplitude_m
    );
    // Extremes are read from 0.1 s samples and step ends: A(1 − cos(ωΔt/2)) ≈ 7e-4 relative at
    // T = 7 s.
    assert!((thesis.heave_amplitude_m / ideal.heave_amplitude_m - 1.0).abs() < 1e-3);
    // Powers come from integrated work at the same whole-period window: far inside 0.1 %.
    assert!(
        (p_thesis / p_ideal - 1.0).abs() < 1e-4,
        "thesis {p_thesis} W vs ideal {p_ideal} W"
    );
}

#[test]
fn a_thesis_pto_table_runs_through_the_core_response() {
    let dev: DeviceConfig =
        toml::from_str("dofs = [\"heave\"]\n[pto]\nkind = \"thesis\"\nm_osc_kg = 1500.0\n")
            .unwrap();
    dev.validate().unwrap();
    assert!(toml::from_str::<DeviceConfig>("[pto]\nkind = \"thesis\"\nmosc_kg = 1.0\n").is_err());
    let bad: DeviceConfig =
        toml::from_str("[pto]\nkind = \"thesis\"\ngear_ratio = -1.0\n").unwrap();
    let e = bad.validate().unwrap_err().to_string();
    assert!(e.contains("device.pto.gear_ratio"), "{e}");
    let sim = SimulationConfig {
        duration_s: 200.0,
        transient_s: 50.0,
        ..Default::default()
    };
    let r = Model::new(&dev, &synthetic_buoy())
        .unwrap()
        .simulate(&regular(), &latching(), &sim)
        .unwrap();
    let s = &r.summary;
    eprintln!("{s:#?}");
    assert_eq!(s.status, "finished");
    assert!(s.max_wire_tension_n.unwrap() > 0.0 && s.slack_fraction.is_some());
    assert!(s.latches > 10 && s.mean_power_elec_w.is_some_and(|p| p > 0.0));
    // At the default tolerances the balance closes to the validation's 1e-4 here too.
    assert!(s.energy_residual < 1e-4, "{:?}", s.energy);
    let series = r.series.unwrap();
    // The same motion, force and energy columns as the ideal PTO's series.
    for c in [
        "v_heave",
        "f_exc_heave",
        "f_rad_heave",
        "f_drag_heave",
        "w_exc",
        "w_rad",
        "w_drag",
        "w_pto",
    ] {
        assert!(series.column(c).is_some(), "missing column {c}");
    }
    // The accumulated work ends where the run's energy account does (sampled at t_end).
    let (t, w_exc) = (series.column("t").unwrap(), series.column("w_exc").unwrap());
    assert!(
        (t[t.len() - 1] - sim.duration_s).abs() < 1e-9,
        "last sample at {}",
        t[t.len() - 1]
    );
    let last = w_exc[w_exc.len() - 1];
    assert!(
        (last - s.energy.excitation).abs() <= 1e-9 * s.energy.excitation.abs(),
        "{last} vs {}",
        s.energy.excitation
    );
    for c in [
        "t",
        "q_heave",
        "x_osc",
        "flywheel_up_rad_s",
        "wire_tension",
        "clutch_up",
        "wire_taut",
        "p_elec",
    ] {
        assert!(series.column(c).is_some(), "missing column {c}");
    }
}

/// The linear-damping baseline runs with the flywheels off: its power is mechanical [3.13]
/// and no electrical power is reported for it (not a zero), so a study cannot tune or
/// compare it on an electrical objective by mistake.
#[test]
fn the_linear_damping_baseline_reports_no_electrical_power() {
    let dev: DeviceConfig =
        toml::from_str("dofs = [\"heave\"]\n[pto]\nkind = \"thesis\"\n").unwrap();
    let sim = SimulationConfig {
        duration_s: 200.0,
        transient_s: 50.0,
        keep_series: false,
        ..Default::default()
    };
    let damping = Strategy::LinearDamping {
        damping_n_s_per_m: 2e5,
    };
    let r = Model::new(&dev, &synthetic_buoy())
        .unwrap()
        .simulate(&regular(), &damping, &sim)
        .unwrap();
    assert!(r.summary.mean_power_mech_w > 0.0);
    assert_eq!(r.summary.mean_power_elec_w, None);
    let latch = Model::new(&dev, &synthetic_buoy())
        .unwrap()
        .simulate(&regular(), &latching(), &sim)
        .unwrap();
    assert!(latch.summary.mean_power_elec_w.is_some_and(|p| p > 0.0));
}

/// After every event each wire and clutch switch starts on its own side of its crossing
/// (a switch started past it would never fire, and a run with one is refused): in the design
/// wave, an extreme heaving sea, and an extreme pitching one, from rest (flywheels at rest: a
/// latch that lets go with the span moving must engage the converter it already drives).
#[test]
fn no_switch_is_left_past_its_crossing_after_an_event() {
    let builtin = wecstudy::hydro::HydroData::builtin().unwrap();
    let sim = SimulationConfig {
        duration_s: 300.0,
        keep_series: false,
        ..Default::default()
    };
    let extreme = SeaState::irregular(SpectrumShape::jonswap(3.3), 8.0, 7.0);
    for (dofs, sea) in [
        (vec!["heave"], regular()),
        (vec!["heave"], extreme.clone()),
        (vec!["surge", "heave", "pitch"], regular()),
        (vec!["surge", "heave", "pitch"], extreme.clone()),
    ] {
        let dev = DeviceConfig {
            dofs: dofs.iter().map(|d| d.to_string()).collect(),
            pto: PtoConfig::Thesis(ThesisPtoConfig::default()),
            ..Default::default()
        };
        let model = Model::new(&dev, &builtin).unwrap();
        let r = model
            .simulate(&sea, &latching(), &sim)
            .unwrap_or_else(|e| panic!("{dofs:?}: {e}"));
        eprintln!(
            "{dofs:?}: {} events, {:?} retightenings",
            r.summary.events, r.summary.retightenings
        );
        assert!(r.summary.energy_residual < 1e-4);
    }
}

/// A pitching run has no rule of its own: at rtol 1e-2 the design wave, uncontrolled (latching
/// would bound the step at `MAX_LATCHED_STEP_S` and so converge anyway), is reported with a
/// balance that does not close to the 1e-4 every run is held to, so `simulate` warns and a
/// sweep flags its cell, as for any PTO and DOFs.
#[test]
fn an_unconverged_pitching_run_is_flagged_by_its_energy_balance_as_every_run_is() {
    use wecstudy::simulation::response::energy_balance_closes;
    let builtin = wecstudy::hydro::HydroData::builtin().unwrap();
    let mut dev = DeviceConfig {
        dofs: vec!["surge".into(), "heave".into(), "pitch".into()],
        pto: PtoConfig::Thesis(ThesisPtoConfig::default()),
        ..Default::default()
    };
    // The R² fit as it stands (no refit for the power check): this holds the integrator's
    // flag, on a model whose loose-tolerance run is known not to converge.
    dev.radiation.power_tolerance = 1.0;
    let model = Model::new(&dev, &builtin).unwrap();
    let sim = |rtol: f64| SimulationConfig {
        duration_s: 300.0,
        rtol,
        atol: rtol / 10.0,
        keep_series: false,
        ..Default::default()
    };
    let loose = run(&model, &regular(), &Strategy::None, &sim(1e-2)).summary;
    let tight = run(&model, &regular(), &Strategy::None, &sim(1e-5)).summary;
    eprintln!(
        "pitching, no control: residual {:.1e} at rtol 1e-2, {:.1e} at 1e-5",
        loose.energy_residual, tight.energy_residual
    );
    assert_eq!(loose.status, "finished");
    assert!(!energy_balance_closes(loose.energy_residual));
    assert!(energy_balance_closes(tight.energy_residual));
}

/// A ρ and g override and a surge–heave–pitch coupled fit reach the thesis PTO the way they
/// reach every PTO: `ThesisDevice::new` and `Model` (ideal PTO in heave, thesis PTO in all
/// three DOFs) hold the same A∞, A(ω), B(ω), C, F̂exc(ω), the same body (mass model, drag) and
/// the same radiation model, and the
/// override scales them (A, B, A∞ by ρ; C, F̂ by ρg), so the pretension and the hydrostatics
/// see one fluid.
#[test]
fn test_consistency_of_the_hydrodynamics_and_radiation_model_across_pto_kinds() {
    use wecstudy::simulation::IdealPtoConfig;
    let builtin = HydroData::builtin().unwrap();
    let (rho, g) = (1000.0, 9.78);
    let sm = rho / builtin.rho;
    let sf = rho * g / (builtin.rho * builtin.g);
    for (dofs, pto_kind) in [
        (vec!["heave"], "ideal"),
        (vec!["surge", "heave", "pitch"], "thesis"),
    ] {
        let dev = DeviceConfig {
            dofs: dofs.iter().map(|d| d.to_string()).collect(),
            rho: Some(rho),
            g: Some(g),
            pto: if pto_kind == "ideal" {
                PtoConfig::Ideal(IdealPtoConfig::default())
            } else {
                PtoConfig::Thesis(ThesisPtoConfig::default())
            },
            ..Default::default()
        };
        let model = Model::new(&dev, &builtin).unwrap();
        let thesis = ThesisDevice::new(&builtin, &dev, &ThesisPtoConfig::default()).unwrap();
        let (a, b) = (&model.hydro, &thesis.hydro);
        assert_eq!((a.rho, a.g), (rho, g), "{dofs:?}");
        assert_eq!((b.rho, b.g), (rho, g), "{dofs:?}");
        assert_eq!(a.added_mass_inf, b.added_mass_inf, "{dofs:?}");
        assert_eq!(a.added_mass, b.added_mass, "{dofs:?}");
        assert_eq!(a.damping, b.damping, "{dofs:?}");
        assert_eq!(a.hydrostatic, b.hydrostatic, "{dofs:?}");
        assert_eq!(a.excitation, b.excitation, "{dofs:?}");
        assert_eq!(model.radiation, thesis.radiation, "{dofs:?}");
        if let Some(t) = &model.thesis {
            assert_eq!(t.radiation, thesis.radiation, "{dofs:?}");
            assert_eq!(t.pto.pretension, thesis.pto.pretension, "{dofs:?}");
            // one mass model: the thesis PTO's buoy is the model's body (M, A∞, C and drag)
            assert_eq!(t.body.inertia, model.body.inertia, "{dofs:?}");
            assert_eq!(t.body.stiffness, model.body.stiffness, "{dofs:?}");
            assert_eq!(t.body.drag, model.body.drag, "{dofs:?}");
        }
        // ... and the override did scale the data (heave's entries against the file's).
        let h = b.require_dof(wecstudy::hydro::Dof::Heave).unwrap();
        let h0 = builtin.require_dof(wecstudy::hydro::Dof::Heave).unwrap();
        let rel = |x: f64, y: f64| ((x - y) / y).abs();
        assert!(
            rel(
                b.added_mass_inf[(h, h)],
                sm * builtin.added_mass_inf[(h0, h0)]
            ) < 1e-12
        );
        assert!(rel(b.hydrostatic[(h, h)], sf * builtin.hydrostatic[(h0, h0)]) < 1e-12);
        assert!(
            rel(
                b.excitation[10][h].norm(),
                sf * builtin.excitation[10][h0].norm()
            ) < 1e-12
        );
        // In surge–heave–pitch the surge–pitch coupling is fitted (three diagonal pairs and
        // one coupled), and the equal radiation models above say both paths carry it.
        if dofs.len() == 3 {
            assert_eq!(model.fit.pairs.len(), 4, "{dofs:?}");
        }
    }
}

/// The default tolerances close the energy balance where it is hardest: the linear-damping
/// baseline in the smallest sea of the north-sea grid (Hs 0.5 m, Te 4 s, 900 s, three seeds),
/// whose states are so small that the absolute tolerance sets the step. With either PTO the
/// residual stays below the limit every run is held to (4.1e-5 thesis, 2.7e-5 ideal; at the
/// former default atol 1e-6 they reached 1.7e-4 and 1.1e-4).
#[test]
fn the_smallest_north_sea_seas_linear_damping_closes_its_energy_balance_at_the_default_tolerances()
{
    use wecstudy::simulation::IdealPtoConfig;
    use wecstudy::simulation::response::ENERGY_RESIDUAL_LIMIT;
    let builtin = HydroData::builtin().unwrap();
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 0.5, 4.0);
    let damping = Strategy::LinearDamping {
        damping_n_s_per_m: 3.0e5,
    };
    for (name, pto) in [
        ("ideal", PtoConfig::Ideal(IdealPtoConfig::default())),
        ("thesis", PtoConfig::Thesis(ThesisPtoConfig::default())),
    ] {
        let dev = DeviceConfig {
            pto,
            ..Default::default()
        };
        let model = Model::new(&dev, &builtin).unwrap();
        for seed in 1..=3 {
            let sim = SimulationConfig {
                duration_s: 900.0,
                seed,
                keep_series: false,
                ..Default::default()
            };
            let s = run(&model, &sea, &damping, &sim).summary;
            eprintln!(
                "{name} PTO, seed {seed}: {:.3} kW, residual {:.2e}",
                s.mean_power_mech_w / 1e3,
                s.energy_residual
            );
            assert_eq!(s.status, "finished");
            assert!(s.mean_power_mech_w > 0.0);
            assert!(
                s.energy_residual < ENERGY_RESIDUAL_LIMIT,
                "{name} PTO, seed {seed}: {:.2e}",
                s.energy_residual
            );
        }
    }
}

/// Event location evaluates one switching function at a time (`HybridSystem::switch`),
/// reading only what that function needs (positions and velocities for a latch, a release or
/// a clutch catching up; the accelerations for the taut wire's tension and an engaged
/// clutch's torque). Each must be the same function as the full evaluation gives
/// (`switches`), to the bit, in every mode, or an event would be located on another function.
#[test]
fn test_consistency_of_each_switch_alone_with_all_switches_at_once() {
    use std::sync::Arc;
    use wecstudy::control::{ControlContext, Controller};
    use wecstudy::integrator::HybridSystem;
    use wecstudy::pto::thesis::oscillator::Mode;
    use wecstudy::simulation::thesis_pto::ThesisSystem;
    for dofs in [&["heave"][..], &["surge", "heave"]] {
        let model = device(dofs, &ThesisPtoConfig::default(), true);
        let sim = SimulationConfig::default();
        let comps = model.components(&regular(), &sim).unwrap().components;
        let exc = Arc::new(model.excitation(&comps, &sim).unwrap());
        let ctx = ControlContext {
            wave_height_m: 2.26,
            wave_period_s: 8.0,
            natural_period_s: model.natural_period,
            pto_damping_n_s_per_m: 0.0,
        };
        let ctl = Controller::new(&latching(), &ctx).unwrap();
        let mut sys = ThesisSystem::new(thesis(&model), &exc, ctl, 0.0).unwrap();
        let d = sys.dim();
        let n = sys.n_switches();
        let (mut all, mut scratch) = (vec![f64::NAN; n], vec![f64::NAN; n]);
        let mut compared = 0;
        for (i, t) in [3.0, 47.1, 120.6].into_iter().enumerate() {
            let y: Vec<f64> = (0..d)
                .map(|k| 0.3 * ((i * d + k) as f64 * 0.61).sin())
                .collect();
            for taut in [true, false] {
                for latched in [true, false] {
                    // the last two: a flywheel held at its speed limit
                    for (engaged, limited) in [
                        ([false, false], [false, false]),
                        ([true, false], [false, false]),
                        ([false, true], [false, false]),
                        ([true, false], [true, false]),
                        ([false, true], [false, true]),
                    ] {
                        sys.mode = Mode {
                            taut,
                            latched,
                            engaged,
                            limited,
                        };
                        sys.switches(t, &y, &mut all);
                        for (k, g) in all.iter().enumerate() {
                            let alone = sys.switch(k, t, &y, &mut scratch);
                            assert_eq!(
                                alone.to_bits(),
                                g.to_bits(),
                                "{dofs:?} t = {t}, {:?}, switch {k}: {alone} alone, {g} with all",
                                sys.mode
                            );
                            compared += 1;
                        }
                    }
                }
            }
        }
        assert_eq!(compared, 3 * 20 * n);
    }
}
