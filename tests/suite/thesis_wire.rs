//! The thesis PTO's wire in pitching seas: the design wave converges with the tolerance, a wire
//! that slackens re-tightens with the energy balance closed, the wire never pushes, and the
//! mechanical power does not depend on the static pretension (against the wire's own work);
//! the data, the wave flux and the anchor share one water depth.

use wecstudy::bench::pto::synthetic_buoy;
use wecstudy::pto::thesis::ThesisPtoConfig;
use wecstudy::simulation::Model;
use wecstudy::simulation::config::{DeviceConfig, PtoConfig, SimulationConfig};
use wecstudy::simulation::thesis_pto::ThesisDevice;
use wecstudy::waves::{SeaState, SpectrumShape};

use super::thesis_wec::{detail, latching, regular, run, thesis};

/// Surge + heave + pitch with the thesis PTO in the design wave (H 2.26 m, T 8 s), 600 s:
/// the run converges: with the default hull's latch holding, the wire stays taut and the power
/// is the same to < 1 % from rtol 1e-5 to 1e-8 (the history: docs/model.md section 11).
#[test]
fn the_pitching_design_wave_converges_with_the_tolerance_and_balances_energy() {
    let dev: DeviceConfig = toml::from_str(
        "dofs = [\"surge\", \"heave\", \"pitch\"]\nmass_kg = 25000.0\n[pto]\nkind = \"thesis\"\n",
    )
    .unwrap();
    let model = Model::load(&dev).unwrap();
    let run = |rtol: f64| {
        let sim = SimulationConfig {
            duration_s: 600.0,
            transient_s: 200.0,
            rtol,
            atol: rtol / 10.0,
            keep_series: false,
            ..Default::default()
        };
        let r = model.simulate(&regular(), &latching(), &sim).unwrap();
        let s = r.summary;
        eprintln!(
            "pitching thesis PTO at rtol {rtol:e}: {:.3} kW electrical, residual {:.2e}, slack {:.2} %",
            s.mean_power_elec_w.unwrap() / 1e3,
            s.energy_residual,
            100.0 * s.slack_fraction.unwrap_or(0.0)
        );
        assert_eq!(s.status, "finished");
        assert!(
            s.energy_residual < 1e-4,
            "rtol {rtol:e}: {:e}",
            s.energy_residual
        );
        s
    };
    let (coarse, fine) = (run(1e-5), run(1e-8));
    let (p0, p1) = (
        coarse.mean_power_elec_w.unwrap(),
        fine.mean_power_elec_w.unwrap(),
    );
    assert!((p0 - p1).abs() < 0.01 * p1, "{p0} W vs {p1} W");
    assert_eq!(
        coarse.slack_fraction,
        Some(0.0),
        "the latch must hold the wire"
    );
}

/// Surge + heave + pitch in an extreme sea (Hs 8 m, Te 7 s), 400 s: the wire slackens, also
/// while latched. The latch holds the span at velocity level, so the held oscillator and the
/// wire's length drift apart by the integration error (3.5e-5 m): the slack gap is measured
/// from the length at slackening, and a latch that makes the tension negative slackens at
/// once, so every retightening fires and the balance closes (docs/model.md section 11).
#[test]
fn a_wire_slackening_in_an_extreme_pitching_sea_retightens_and_balances_energy() {
    let dev: DeviceConfig = toml::from_str(
        "dofs = [\"surge\", \"heave\", \"pitch\"]\nmass_kg = 25000.0\n[pto]\nkind = \"thesis\"\n",
    )
    .unwrap();
    let model = Model::load(&dev).unwrap();
    let sim = SimulationConfig {
        duration_s: 400.0,
        keep_series: false,
        ..Default::default()
    };
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 8.0, 7.0);
    let r = model.simulate(&sea, &latching(), &sim).unwrap();
    let s = &r.summary;
    eprintln!(
        "extreme pitching sea: {:.1} kW, residual {:.2e}, slack {:.1} %, {} impacts",
        s.mean_power_mech_w / 1e3,
        s.energy_residual,
        100.0 * s.slack_fraction.unwrap_or(0.0),
        s.retightenings.unwrap_or(0)
    );
    assert_eq!(s.status, "finished");
    assert!(s.slack_fraction.unwrap() > 0.0, "the wire must slacken");
    assert!(s.retightenings.unwrap() > 0, "and retighten");
    assert!(s.energy_residual < 1e-4, "{:e}", s.energy_residual);
}

/// A wire can only pull. In an extreme sea (Hs 8 m, Te 7 s) the latch sometimes holds the
/// oscillator while the buoy falls: the wire must go slack then (docs/model.md section 11).
#[test]
fn the_wire_never_pushes() {
    let dev: DeviceConfig =
        toml::from_str("dofs = [\"heave\"]\nmass_kg = 25000.0\n[pto]\nkind = \"thesis\"\n")
            .unwrap();
    let model = Model::load(&dev).unwrap();
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 8.0, 7.0);
    let sim = SimulationConfig {
        duration_s: 400.0,
        output_dt_s: 0.01,
        ..Default::default()
    };
    let r = model.simulate(&sea, &latching(), &sim).unwrap();
    let s = r.series.as_ref().unwrap();
    let (tension, taut) = (
        s.column("wire_tension").unwrap(),
        s.column("wire_taut").unwrap(),
    );
    let taut_samples = taut.iter().filter(|&&f| f > 0.5).count();
    let slack_samples = taut.len() - taut_samples;
    let min = tension
        .iter()
        .zip(taut)
        .filter(|(_, f)| **f > 0.5)
        .map(|(t, _)| *t)
        .fold(f64::INFINITY, f64::min);
    eprintln!("taut {taut_samples}, slack {slack_samples} samples; least taut tension {min:.1} N");
    assert!(slack_samples > 100, "this sea must slacken the wire");
    // The tension is located to zero at slackening: allow the root-finding's few newtons.
    assert!(min > -10.0, "the wire pushed with {min} N");
    assert!(r.summary.energy_residual < 1e-4, "{:?}", r.summary.energy);
}

/// The built-in hull with the default thesis PTO in heave, its pretension T0 = (ρV − m_b) g
/// scaled by `t0_scale` through the displaced volume (nothing else of the buoy uses V), and the
/// upper reservoir sized so that the gas spring's stiffness at equilibrium is the default's.
fn builtin_device_with_pretension(t0_scale: f64) -> Model {
    let mut hydro = wecstudy::hydro::HydroData::builtin().unwrap();
    let dev = DeviceConfig {
        dofs: vec!["heave".into()],
        ..Default::default()
    };
    let reference = ThesisDevice::new(&hydro, &dev, &ThesisPtoConfig::default()).unwrap();
    let (rho, g) = (hydro.rho, hydro.g);
    hydro.displaced_volume = Some((t0_scale * reference.pto.pretension / g + dev.mass_kg) / rho);
    let mut pto = ThesisPtoConfig::default();
    let trial = ThesisDevice::new(&hydro, &dev, &pto).unwrap();
    // k = γ A² (p_l/V_l + p_u/V_u) at x = 0: hold p_u/V_u by scaling the upper volume at
    // equilibrium with its pressure.
    let (g0, g1) = (reference.pto.gas, trial.pto.gas);
    let (pu0, pu1) = (g0.pressures(0.0).1, g1.pressures(0.0).1);
    let stroke_volume = g0.area * g0.l_stroke;
    pto.v0_upper_m3 = (g0.v0_upper - stroke_volume) * pu1 / pu0 + stroke_volume;
    let model = Model::new(
        &DeviceConfig {
            pto: PtoConfig::Thesis(pto),
            ..dev
        },
        &hydro,
    )
    .unwrap();
    let d = thesis(&model);
    let (k0, k1) = (g0.stiffness(0.0), d.pto.gas.stiffness(0.0));
    assert!((k1 / k0 - 1.0).abs() < 1e-9, "gas stiffness {k1} vs {k0}");
    assert!((d.pto.pretension / reference.pto.pretension - t0_scale).abs() < 1e-12);
    model
}

/// Over a periodic steady state (a regular wave, whole periods after the transient) the
/// energy delivered into the PTO — generator shafts, friction, the PTO's impact losses and
/// what the speed limit's brake curtails — is the wire's dynamic work ∫(T − T0) ẋ_osc plus
/// its impulsive work at the retightenings: the PTO's stored energy (gas, oscillator,
/// flywheels) returns each period. H 6 m without the speed limit slackens the wire at the top
/// latches, so the impulsive part is exercised; with it (the default) the brake holds the
/// flywheel at 160 rad/s and the wire stays taut, so the curtailed part is.
#[test]
fn test_consistency_of_mechanical_power_with_the_wires_dynamic_work_over_a_periodic_state() {
    let limited = builtin_device_with_pretension(1.0);
    let mut unlimited_pto = ThesisPtoConfig::default();
    unlimited_pto.generator.max_speed_rad_s = Some(f64::INFINITY);
    let unlimited = Model::new(
        &DeviceConfig {
            dofs: vec!["heave".into()],
            pto: PtoConfig::Thesis(unlimited_pto),
            ..Default::default()
        },
        &wecstudy::hydro::HydroData::builtin().unwrap(),
    )
    .unwrap();
    let sim = SimulationConfig {
        duration_s: 600.0,
        transient_s: 300.0,
        keep_series: false,
        ..Default::default()
    };
    for (h, dev, name) in [
        (2.26, &limited, "limited"),
        (6.0, &unlimited, "unlimited"),
        (6.0, &limited, "limited"),
    ] {
        let sea = SeaState::Regular {
            height: h,
            period: 8.0,
        };
        let r = run(dev, &sea, &latching(), &sim);
        let (s, d) = (&r.summary, detail(&r));
        let window = s.window_end_s - s.window_start_s;
        let curtailed = s.curtailed_energy_j.unwrap() / window;
        let (mech, wire) = (s.mean_power_mech_w, d.mean_power_wire_dynamic_w);
        let retightenings = s.retightenings.unwrap();
        eprintln!(
            "H {h} m {name}: mech {mech:.1} W + curtailed {curtailed:.1} W, wire dynamic \
             {wire:.1} W, slack {:.4}, {retightenings} retightenings (wire's own loss {:.0} J), \
             residual {:.2e}",
            s.slack_fraction.unwrap(),
            d.account.wire_impacts,
            s.energy_residual
        );
        assert!(s.energy_residual < 1e-4, "{:e}", s.energy_residual);
        match (h > 5.0, name) {
            (true, "unlimited") => {
                assert!(retightenings > 10 && d.account.wire_impacts > 0.0 && curtailed == 0.0)
            }
            (true, _) => assert!(curtailed > 0.1 * mech, "{curtailed} W curtailed"),
            _ => assert_eq!(curtailed, 0.0),
        }
        // The two differ by the PTO's stored energy over the window, zero on a periodic orbit:
        // what is left is integration error, held to the balance's 1e-4 (measured 5e-6).
        assert!(
            (mech + curtailed - wire).abs() < 1e-4 * (mech + curtailed),
            "H {h} m: mech {mech} W + curtailed {curtailed} W vs wire {wire} W"
        );
        // The generator shafts take most of it (friction the rest), the curve 92 % of that.
        assert!(d.mean_power_gen_w < mech && s.mean_power_elec_w.unwrap() < d.mean_power_gen_w);
    }
}

/// The mechanical power does not contain the static pretension: in a short irregular record,
/// where ∫T ẋ_osc would carry T0 Δx_osc (±1–7 % of the power), T0 ± 10 % with the gas spring's
/// stiffness held changes it only through what T0 does to the dynamics, the gas spring's
/// nonlinearity (its pressure/volume ratio is held, not its curvature).
#[test]
fn the_mechanical_power_does_not_depend_on_the_static_pretension() {
    let sim = SimulationConfig {
        duration_s: 300.0,
        transient_s: 50.0,
        keep_series: false,
        ..Default::default()
    };
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.26, 8.0);
    let p = |t0: f64| {
        let r = run(&builtin_device_with_pretension(t0), &sea, &latching(), &sim);
        eprintln!(
            "T0 ×{t0}: mech {:.1} W, wire dynamic {:.1} W, slack {:?}",
            r.summary.mean_power_mech_w,
            detail(&r).mean_power_wire_dynamic_w,
            r.summary.slack_fraction
        );
        assert_eq!(r.summary.slack_fraction, Some(0.0));
        r.summary.mean_power_mech_w
    };
    let (p0, lo, hi) = (p(1.0), p(0.9), p(1.1));
    for x in [lo, hi] {
        assert!((x / p0 - 1.0).abs() < 1e-3, "{x} W vs {p0} W");
    }
}

/// One water depth: finite-depth data fix the anchor (an explicit other depth is an error
/// naming `device.pto.depth_m`); deep-water data with a finite anchor are flagged, with the
/// period beyond which the anchor's sea floor is felt, √(4π h/g) (8.0 s at 50 m).
#[test]
fn the_data_the_wave_flux_and_the_anchor_share_one_water_depth() {
    let mut hydro = synthetic_buoy();
    hydro.depth = Some(40.0);
    let dev = DeviceConfig {
        dofs: vec!["heave".into()],
        ..Default::default()
    };
    let at = |depth_m: Option<f64>| {
        let pto = ThesisPtoConfig {
            depth_m,
            ..Default::default()
        };
        ThesisDevice::new(&hydro, &dev, &pto)
    };
    let d = at(None).unwrap();
    assert_eq!((d.pto.depth, d.depth_warning.clone()), (40.0, None));
    assert!(at(Some(40.0)).is_ok());
    let e = at(Some(60.0)).unwrap_err().to_string();
    assert!(e.contains("device.pto.depth_m") && e.contains("40"), "{e}");

    let builtin = wecstudy::hydro::HydroData::builtin().unwrap();
    assert_eq!(builtin.depth, None);
    let d = ThesisDevice::new(&builtin, &dev, &ThesisPtoConfig::default()).unwrap();
    assert_eq!(d.pto.depth, wecstudy::pto::thesis::DEFAULT_DEPTH_M);
    let w = d.depth_warning.expect("deep-water data, 50 m anchor");
    assert!(w.contains("8.0 s"), "{w}");
    let model = wecstudy::simulation::Model::load(
        &toml::from_str::<DeviceConfig>("[pto]\nkind = \"thesis\"\n").unwrap(),
    )
    .unwrap();
    assert_eq!(model.warnings(), vec![w]);
}
