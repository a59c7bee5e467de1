//! The time-domain model against theory: the frequency-domain solution, the energy
//! balance, free decay against the linear eigenvalues, latching's event logic and
//! limits, and the tolerance study.

use crate::common;

use std::f64::consts::{PI, TAU};

use wecstudy::control::{Strategy, ThresholdRule, classical_latch_duration, threshold_thesis};
use wecstudy::hydro::{HydroData, LoadOptions};
use wecstudy::reproduce::tolerance_study::tolerance_study;
use wecstudy::simulation::Model;
use wecstudy::simulation::config::{
    DeviceConfig, DragConfig, FitOrder, IdealPtoConfig, PerDof, PtoConfig, SimulationConfig,
};
use wecstudy::waves::{SeaState, SpectrumShape, power_flux_regular};

fn no_drag(mut d: DeviceConfig) -> DeviceConfig {
    d.drag = DragConfig {
        cd: PerDof::default(),
        area_m2: PerDof::default(),
    };
    d
}

fn builtin_model() -> Model {
    Model::load(&no_drag(DeviceConfig::default())).expect("built-in buoy")
}

/// The shared WAMIT hemisphere (r = 5 m, 50 m depth) as a light buoy of 134 t (half its
/// displacement), radiation fitted with 12 states so that the fit's own error in the power
/// stays near 0.3 % (see the report of `regular_wave_damper_power_matches_…`).
fn hemisphere_model(drag: bool) -> Option<Model> {
    let dir = common::shared_data()?;
    let path = dir.join("wamit/sphere_r5_h50/sphere.out");
    let hydro = HydroData::load(path.to_str()?, &LoadOptions::default()).unwrap();
    let mut dev = DeviceConfig {
        hydro: path.display().to_string(),
        mass_kg: 134_000.0,
        ..Default::default()
    };
    dev.radiation.order = FitOrder::Fixed(12);
    if !drag {
        dev = no_drag(dev);
    }
    Some(Model::new(&dev, &hydro).unwrap())
}

fn with_damping(model: &Model, b: f64) -> Model {
    let mut m = model.clone();
    m.device.pto = PtoConfig::Ideal(IdealPtoConfig {
        damping_n_s_per_m: b,
        stiffness_n_per_m: 0.0,
    });
    m
}

/// Regular-wave runs with a linear damper: the time-domain mean power (whole periods after
/// the transient) against ½ B_pto ω² |F̂ a / (−ω²(m + A) + iω(B + B_pto) + C)|².
fn check_regular_power(model: &Model, periods: &[f64], label: &str) {
    let fd = model.frequency_domain().unwrap();
    let cfg = SimulationConfig {
        duration_s: 300.0,
        ramp_s: 20.0,
        transient_s: 150.0,
        ..Default::default()
    };
    for &t in periods {
        let w = TAU / t;
        let b_opt = fd.optimal_damping(w, 0.0).unwrap();
        for b in [b_opt, 0.3 * b_opt] {
            let sea = SeaState::Regular {
                height: 2.0,
                period: t,
            };
            let r = model
                .simulate(
                    &sea,
                    &Strategy::LinearDamping {
                        damping_n_s_per_m: b,
                    },
                    &cfg,
                )
                .unwrap();
            let p_fd = fd.power_regular(w, 1.0, b, 0.0).unwrap();
            let p_td = r.summary.mean_power_mech_w;
            let rel = (p_td - p_fd) / p_fd;
            eprintln!(
                "{label} T = {t} s, B = {b:.4e}: TD {p_td:.2} W, FD {p_fd:.2} W, rel {rel:+.2e}"
            );
            assert!(
                rel.abs() < 5e-3,
                "{label} T = {t} s, B = {b}: {p_td} W vs {p_fd} W"
            );
            assert_eq!(r.summary.status, "finished");
        }
    }
}

#[test]
fn regular_wave_damper_power_matches_the_frequency_domain_on_the_builtin_buoy() {
    check_regular_power(
        &builtin_model(),
        &[4.0, 5.0, 6.5, 8.0, 10.0, 12.0],
        "builtin",
    );
}

#[test]
fn regular_wave_damper_power_matches_the_frequency_domain_on_the_wamit_hemisphere() {
    let Some(model) = hemisphere_model(false) else {
        return;
    };
    check_regular_power(&model, &[4.0, 5.0, 6.5, 8.0, 10.0, 12.0], "hemisphere");
}

#[test]
fn irregular_sea_damper_power_matches_the_spectral_sum() {
    // JONSWAP γ = 3.3, Hs = 2 m, Te = 8 s; 7200 s record (seeds 1 and 2), averaged after 200 s.
    let Some(model) = hemisphere_model(false) else {
        return;
    };
    let fd = model.frequency_domain().unwrap();
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.0, 8.0);
    let b = fd.optimal_damping(TAU / 8.0, 0.0).unwrap();
    for seed in [1, 2] {
        let cfg = SimulationConfig {
            duration_s: 7200.0,
            transient_s: 200.0,
            seed,
            keep_series: false,
            ..Default::default()
        };
        let comps = model.components(&sea, &cfg).unwrap().components;
        let p_fd = fd
            .power_components(&comps.omega, &comps.amplitude, b, 0.0)
            .unwrap();
        let r = model
            .simulate(
                &sea,
                &Strategy::LinearDamping {
                    damping_n_s_per_m: b,
                },
                &cfg,
            )
            .unwrap();
        let rel = (r.summary.mean_power_mech_w - p_fd) / p_fd;
        eprintln!(
            "irregular seed {seed}: TD {:.1} W, FD {p_fd:.1} W, rel {rel:+.3e}, {} components",
            r.summary.mean_power_mech_w,
            comps.len()
        );
        assert!(
            rel.abs() < 0.03,
            "seed {seed}: {} W vs {p_fd} W",
            r.summary.mean_power_mech_w
        );
    }
}

fn check_energy_balance(model: &Model, cfg: &SimulationConfig, label: &str) {
    let reg = SeaState::Regular {
        height: 2.26,
        period: 8.0,
    };
    let irr = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.26, 8.0);
    let cases: Vec<(&str, &SeaState, Strategy)> = vec![
        (
            "damping regular",
            &reg,
            Strategy::LinearDamping {
                damping_n_s_per_m: 3e5,
            },
        ),
        ("none regular", &reg, Strategy::None),
        ("threshold regular", &reg, Strategy::default()),
        (
            "duration regular",
            &reg,
            Strategy::LatchDuration {
                duration_s: 2.5,
                damping_n_s_per_m: None,
            },
        ),
        ("threshold irregular", &irr, Strategy::default()),
        (
            "damping irregular",
            &irr,
            Strategy::LinearDamping {
                damping_n_s_per_m: 3e5,
            },
        ),
    ];
    for (name, sea, s) in cases {
        let r = model.simulate(sea, &s, cfg).unwrap();
        let e = r.summary.energy;
        eprintln!(
            "{label} {name}: residual {:.2e} (exc {:.4e} J, pto {:.4e} J, rad {:.4e} J, drag {:.4e} J, impulse {:.1e} J)",
            r.summary.energy_residual, e.excitation, e.pto, e.radiation, e.drag, e.impulse
        );
        assert!(r.summary.energy_residual < 1e-4, "{label} {name}: {e:?}");
        assert!(e.drag > 0.0 && e.pto > 0.0);
    }
}

/// W_exc = Δ(KE + PE) + W_rad + W_drag + W_pto (+ latch impulse) to 1e-4 of W_pto, at the
/// default tolerances. The residual is the integration error and scales with rtol: on the
/// built-in buoy (7 radiation states) it is ≈1–1.5e-5 at the default rtol 1e-5 and 1–2e-4 at
/// the thesis's 1e-4 — why the default is ten times the thesis's.
#[test]
fn every_run_closes_its_energy_balance_on_the_builtin_buoy() {
    let model = Model::load(&DeviceConfig::default()).unwrap(); // with drag
    let cfg = SimulationConfig {
        duration_s: 600.0,
        ..Default::default()
    };
    check_energy_balance(&model, &cfg, "builtin");
}

/// The residual is the integration error: it falls with rtol, by ≥ 5× per decade (DOPRI5's
/// global error goes as rtol^(4/5..1)), so it is not a modelling term left out.
#[test]
fn energy_balance_residual_falls_with_the_tolerance() {
    let model = Model::load(&DeviceConfig::default()).unwrap();
    let irr = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.26, 8.0);
    let res: Vec<f64> = [1e-4, 1e-5, 1e-6]
        .iter()
        .map(|&rtol| {
            let cfg = SimulationConfig {
                duration_s: 300.0,
                rtol,
                atol: rtol / 10.0,
                ..Default::default()
            };
            let r = model.simulate(&irr, &Strategy::default(), &cfg).unwrap();
            r.summary.energy_residual
        })
        .collect();
    eprintln!("residual at rtol 1e-4, 1e-5, 1e-6: {res:?}");
    assert!(res.windows(2).all(|w| w[1] < 0.2 * w[0]), "{res:?}");
}

/// The same on the WAMIT hemisphere.
#[test]
fn every_run_closes_its_energy_balance_on_the_wamit_hemisphere() {
    let Some(model) = hemisphere_model(true) else {
        return;
    };
    let cfg = SimulationConfig {
        duration_s: 600.0,
        ..Default::default()
    };
    check_energy_balance(&model, &cfg, "hemisphere");
}

#[test]
fn free_decay_period_and_damping_match_the_linear_eigenvalues() {
    let Some(model) = hemisphere_model(false) else {
        return;
    };
    let cfg = SimulationConfig {
        duration_s: 30.0,
        rtol: 1e-8,
        atol: 1e-9,
        output_dt_s: 0.001,
        ..Default::default()
    };
    let r = model.free_decay(0.5, &cfg).unwrap();
    let s = r.series.unwrap();
    let (t, q) = (s.column("t").unwrap(), s.column("q_heave").unwrap());
    // Successive maxima of heave (parabolic refinement).
    let mut peaks = Vec::new();
    for i in 1..q.len() - 1 {
        if q[i] > q[i - 1] && q[i] >= q[i + 1] && t[i] > 1.0 {
            let (a, b, c) = (q[i - 1], q[i], q[i + 1]);
            let d = 0.5 * (a - c) / (a - 2.0 * b + c);
            peaks.push((t[i] + d * (t[1] - t[0]), b - 0.25 * (a - c) * d));
        }
    }
    assert!(peaks.len() >= 4, "{} peaks", peaks.len());
    let (t0, q0) = peaks[1];
    let (t1, q1) = peaks[3];
    let period = (t1 - t0) / 2.0;
    let sigma = (q0 / q1).ln() / (t1 - t0);
    // The linear model's resonance: ω² (m + A(ω)) = C33, by fixed-point iteration on the data.
    let (m, c) = (model.body.mass[(0, 0)], model.body.stiffness[(0, 0)]);
    let mut wr = TAU / model.natural_period;
    for _ in 0..50 {
        wr = (c / (m + model.hydro.added_mass_at(wr).unwrap()[(0, 0)])).sqrt();
    }
    // The eigenvalue pair of the coupled body + radiation-state system nearest that resonance.
    let eig = model.linear_eigenvalues(0.0, 0.0).unwrap();
    let lam = eig
        .iter()
        .filter(|l| l.im > 0.0)
        .min_by(|a, b| (a.im - wr).abs().total_cmp(&(b.im - wr).abs()))
        .copied()
        .unwrap();
    let (p_lin, s_lin) = (TAU / lam.im, -lam.re);
    eprintln!(
        "free decay: period {period:.4} s (linear {p_lin:.4} s, T_N {:.4} s), decay {sigma:.4}/s (linear {s_lin:.4}/s)",
        model.natural_period
    );
    assert!((period - p_lin).abs() < 0.01 * p_lin);
    assert!((sigma - s_lin).abs() < 0.05 * s_lin);
}

fn latching_run(model: &Model, t: f64, s: Strategy) -> wecstudy::simulation::Response {
    let cfg = SimulationConfig {
        duration_s: 400.0,
        transient_s: 150.0,
        ..Default::default()
    };
    model
        .simulate(
            &SeaState::Regular {
                height: 2.0,
                period: t,
            },
            &s,
            &cfg,
        )
        .unwrap()
}

#[test]
fn latches_start_at_velocity_zeros_end_at_their_release_events_and_do_not_creep() {
    let model = with_damping(&builtin_model(), 3e5);
    let t = 8.0;
    let r = latching_run(&model, t, Strategy::default());
    let thr = threshold_thesis(2.0, t, model.natural_period);
    assert_eq!(r.summary.threshold_m, Some(thr));
    let s = r.series.as_ref().unwrap();
    let (ts, q, v, lat) = (
        s.column("t").unwrap(),
        s.column("q_heave").unwrap(),
        s.column("v_heave").unwrap(),
        s.column("latched").unwrap(),
    );
    let vpeak = r.summary.peak_velocity_m_per_s;
    assert!(r.latches.len() > 80, "{} latches", r.latches.len());
    let eta = |time: f64| {
        let i = ts.partition_point(|&x| x < time).min(ts.len() - 1);
        s.column("eta").unwrap()[i]
    };
    let _ = eta;
    let exc = model
        .components(
            &SeaState::Regular {
                height: 2.0,
                period: t,
            },
            &SimulationConfig::default(),
        )
        .unwrap();
    let a = exc.components.amplitude[0];
    let ramp = |time: f64| {
        if time < 20.0 {
            0.5 * (1.0 - (PI * time / 20.0).cos())
        } else {
            1.0
        }
    };
    for l in &r.latches {
        assert!(
            l.v3_at_latch.abs() < 1e-6 * vpeak,
            "latch at {} with q̇₃ = {}",
            l.start,
            l.v3_at_latch
        );
        let Some(end) = l.end else { continue };
        // The release is the located threshold crossing, on the right side.
        let eta_end = ramp(end) * a * (TAU / t * end).cos();
        let want = match l.side {
            wecstudy::control::LatchSide::Bottom => thr,
            wecstudy::control::LatchSide::Top => -thr,
        };
        assert!(
            (eta_end - want).abs() < 1e-4,
            "release at {end}: η = {eta_end}, threshold {want}"
        );
        for i in 0..ts.len() {
            if ts[i] > l.start && ts[i] < end {
                assert_eq!(lat[i], 1.0);
                assert_eq!(q[i], l.q3, "creep at {}", ts[i]);
                assert_eq!(v[i], 0.0);
            }
        }
    }
    assert!(r.summary.latched_fraction > 0.2 && r.summary.latched_fraction < 0.9);
}

#[test]
fn latching_power_stays_below_the_falnes_limit_and_beats_damping_at_long_periods() {
    let model = with_damping(&builtin_model(), 3e5);
    let fd = model.frequency_domain().unwrap();
    for t in [6.0, 8.0, 10.0] {
        let j = power_flux_regular(1025.0, 9.81, 2.0, t, None).unwrap();
        let lambda = 9.81 * t * t / TAU;
        let limit = j * lambda / TAU;
        for rule in [ThresholdRule::Thesis, ThresholdRule::Timing] {
            let r = latching_run(
                &model,
                t,
                Strategy::LatchThreshold {
                    threshold_m: None,
                    rule,
                    damping_n_s_per_m: None,
                },
            );
            let p = r.summary.mean_power_mech_w;
            let p_opt = fd
                .power_regular(TAU / t, 1.0, fd.optimal_damping(TAU / t, 0.0).unwrap(), 0.0)
                .unwrap();
            eprintln!(
                "T = {t} s {rule:?}: latching {p:.0} W, optimal damping {p_opt:.0} W, Falnes limit {limit:.0} W"
            );
            assert!(p > 0.0 && p < limit, "T = {t}: {p} W vs limit {limit} W");
            if t >= 8.0 {
                assert!(
                    p > p_opt,
                    "T = {t} s {rule:?}: latching {p} W ≤ optimal damping {p_opt} W"
                );
            }
        }
    }
}

/// The classical (T − T_N)/2 ignores the radiation memory and the PTO damping, so the
/// scan's best (0.25 s steps) is expected near it, not on it: within two scan steps.
#[test]
fn best_fixed_latch_duration_lies_near_the_classical_optimum() {
    let model = with_damping(&builtin_model(), 3e5);
    let t = 8.0;
    let classical = classical_latch_duration(t, model.natural_period);
    let mut best = (0.0, f64::NEG_INFINITY);
    let mut d = 0.0;
    while d <= 0.5 * t {
        let r = latching_run(
            &model,
            t,
            Strategy::LatchDuration {
                duration_s: d,
                damping_n_s_per_m: None,
            },
        );
        eprintln!("duration {d:.2} s: {:.0} W", r.summary.mean_power_mech_w);
        if r.summary.mean_power_mech_w > best.1 {
            best = (d, r.summary.mean_power_mech_w);
        }
        d += 0.25;
    }
    eprintln!(
        "best duration {:.2} s, classical (T − T_N)/2 = {classical:.2} s",
        best.0
    );
    assert!(
        (best.0 - classical).abs() <= 0.5,
        "best {} s vs {classical} s",
        best.0
    );
}

#[test]
fn velocity_error_falls_as_the_tolerance_tightens() {
    let Some(hemisphere) = hemisphere_model(false) else {
        return;
    };
    let model = with_damping(&hemisphere, 3e5);
    let base = SimulationConfig {
        duration_s: 200.0,
        transient_s: 50.0,
        output_dt_s: 0.05,
        ..Default::default()
    };
    let atols = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7];
    for (name, sea) in [
        (
            "regular",
            SeaState::Regular {
                height: 2.26,
                period: 8.0,
            },
        ),
        (
            "irregular",
            SeaState::irregular(SpectrumShape::jonswap(3.3), 2.26, 8.0),
        ),
    ] {
        let pts = tolerance_study(&base, &atols, 1e-10, |c| {
            model.simulate(&sea, &Strategy::default(), c)
        })
        .unwrap();
        for p in &pts {
            eprintln!(
                "{name} atol {:.0e}: rms error {:.3e} m/s (of {:.3} m/s), {:.4} s, {} steps, {} events",
                p.atol, p.rms_velocity_error, p.rms_velocity, p.wall_time_s, p.steps, p.events
            );
        }
        let e: Vec<f64> = pts.iter().map(|p| p.rms_velocity_error).collect();
        assert!(e[4] < 1e-6 * pts[4].rms_velocity, "{name}: {e:?}");
        // The error falls by a factor of ≥ 5 per decade of atol (DOPRI5: global error ∝
        // tol^(4/5..1)), in the irregular sea too.
        assert!(e.windows(2).all(|w| w[1] < 0.2 * w[0]), "{name}: {e:?}");
        // Every tolerance takes the same switching sequence. In this irregular record η
        // passes the release threshold at t ≈ 132.6 s by only 0.06 mm for 30 ms — inside
        // one step at atol ≥ 1e-5; the switch rates find it at every tolerance.
        assert!(
            pts.iter().all(|p| p.events == pts[0].events),
            "{name}: {pts:?}"
        );
    }
}

/// The ideal PTO has no tether: with surge or pitch the buoy would drift in surge (C11 = 0)
/// and be held in pitch by C55 alone, so such a device is refused, naming the field.
#[test]
fn the_ideal_pto_refuses_surge_and_pitch_naming_device_dofs() {
    for dofs in [vec!["surge", "heave"], vec!["heave", "pitch"]] {
        let dev = DeviceConfig {
            dofs: dofs.iter().map(|d| d.to_string()).collect(),
            ..Default::default()
        };
        let e = Model::load(&dev).unwrap_err().to_string();
        assert!(e.contains("device.dofs") && e.contains("tether"), "{e}");
    }
}

/// Surge + heave on the shared buoy machinery (built directly: a study refuses the ideal PTO
/// with surge): the latch holds heave exactly while surge keeps moving (the constraint
/// removes only heave), and the energy balance still closes.
#[test]
fn surge_and_heave_latch_holds_heave_only_and_balances_energy() {
    use std::sync::Arc;
    use wecstudy::control::{ControlContext, Controller};
    use wecstudy::radiation::{FitOptions, PairSelection, RadiationModel, fit};
    use wecstudy::simulation::buoy::Buoy;
    use wecstudy::simulation::{RunInfo, prepare_hydro, run_ideal};
    use wecstudy::waves::{Discretisation, Ramp, WaveExcitation};
    let dev = DeviceConfig {
        dofs: vec!["surge".into(), "heave".into()],
        ..Default::default()
    };
    let hydro = prepare_hydro(&dev, &HydroData::builtin().unwrap()).unwrap();
    let body = dev.body(&hydro).unwrap();
    assert_eq!(body.n_dofs(), 2);
    let rf = fit(
        &hydro,
        &FitOptions {
            pairs: PairSelection::Couplings { threshold: 0.01 },
            ..FitOptions::default()
        },
    )
    .unwrap();
    let cfg = SimulationConfig {
        duration_s: 300.0,
        rtol: 1e-5,
        atol: 1e-6,
        ..Default::default()
    };
    let (h, t) = (2.26, 8.0);
    let sea = SeaState::Regular {
        height: h,
        period: t,
    };
    let comps = sea
        .components(
            hydro.omega_range(),
            &Discretisation::new(cfg.duration_s, cfg.seed),
        )
        .unwrap();
    let exc = WaveExcitation::new(
        &comps.components,
        &hydro,
        cfg.duration_s,
        Ramp {
            duration: cfg.ramp_s,
        },
    )
    .unwrap();
    let h33 = body.inertia[(body.heave, body.heave)];
    let natural_period = TAU * (h33 / body.stiffness[(body.heave, body.heave)]).sqrt();
    let buoy = Buoy::new(body, Arc::new(RadiationModel::from_fit(&rf)), Arc::new(exc)).unwrap();
    let pto = IdealPtoConfig::default();
    let ctx = ControlContext {
        wave_height_m: h,
        wave_period_s: t,
        natural_period_s: natural_period,
        pto_damping_n_s_per_m: pto.damping_n_s_per_m,
    };
    let ctl = Controller::new(&Strategy::default(), &ctx).unwrap();
    let info = RunInfo {
        regular_period: Some(t),
        natural_period,
        wave_period_s: t,
    };
    let r = run_ideal(buoy, &pto, ctl, &cfg, info, &[0.0; 2], &[0.0; 2]).unwrap();
    assert_eq!(r.summary.status, "finished");
    let s = r.series.as_ref().unwrap();
    let (t, q3, v1) = (
        s.column("t").unwrap(),
        s.column("q_heave").unwrap(),
        s.column("v_surge").unwrap(),
    );
    let mut surge_moving = 0usize;
    for l in r.latches.iter().filter(|l| l.start > 100.0) {
        let Some(end) = l.end else { continue };
        for i in 0..t.len() {
            if t[i] > l.start && t[i] < end {
                assert_eq!(q3[i], l.q3, "heave crept at {}", t[i]);
                if v1[i].abs() > 1e-3 {
                    surge_moving += 1;
                }
            }
        }
    }
    assert!(
        surge_moving > 100,
        "surge should move while heave is held ({surge_moving} samples)"
    );
    eprintln!(
        "surge+heave: {:.1} kW, residual {:.2e}, {} latches",
        r.summary.mean_power_mech_w / 1e3,
        r.summary.energy_residual,
        r.latches.len()
    );
    assert!(r.summary.energy_residual < 1e-4, "{:?}", r.summary.energy);
}

/// Direct convolution (velocity sampled every 0.02 s at located events) instead of the
/// state-space fit gives the same damper power as the frequency domain.
#[test]
fn convolution_radiation_matches_the_frequency_domain() {
    let mut dev = no_drag(DeviceConfig::default());
    dev.radiation.method = wecstudy::simulation::config::RadiationMethod::Convolution;
    let model = Model::load(&dev).unwrap();
    assert!(model.convolution.is_some());
    let fd = model.frequency_domain().unwrap();
    let cfg = SimulationConfig {
        duration_s: 250.0,
        transient_s: 120.0,
        keep_series: false,
        ..Default::default()
    };
    for t in [5.0, 8.0, 11.0] {
        let w = TAU / t;
        let b = fd.optimal_damping(w, 0.0).unwrap();
        let r = model
            .simulate(
                &SeaState::Regular {
                    height: 2.0,
                    period: t,
                },
                &Strategy::LinearDamping {
                    damping_n_s_per_m: b,
                },
                &cfg,
            )
            .unwrap();
        let p_fd = fd.power_regular(w, 1.0, b, 0.0).unwrap();
        let rel = (r.summary.mean_power_mech_w - p_fd) / p_fd;
        eprintln!(
            "convolution T = {t} s: TD {:.1} W, FD {p_fd:.1} W, rel {rel:+.2e}, {} events, residual {:.1e}",
            r.summary.mean_power_mech_w, r.summary.events, r.summary.energy_residual
        );
        assert!(
            rel.abs() < 5e-3,
            "T = {t}: {} W vs {p_fd} W",
            r.summary.mean_power_mech_w
        );
    }
}

/// The built-in hull's default drag areas are its own projections: heave the waterplane π r²,
/// surge the submerged side view, a half-disc π r²/2 under 2 r × 2 m of cylinder (41.1 m²;
/// the hemisphere's ½ π r² alone was the previous, 4 m-draft hull's).
#[test]
fn the_builtin_drag_areas_are_the_hulls_projections() {
    use wecstudy::hydro::Dof;
    let h = HydroData::builtin().unwrap();
    let d = DragConfig::default();
    let (heave, _) = d.area(Dof::Heave, &h).unwrap();
    let (surge, from) = d.area(Dof::Surge, &h).unwrap();
    assert!((heave - 16.0 * PI).abs() < 1e-9, "{heave}");
    assert!(
        (surge - (8.0 * PI + 8.0 * 2.0)).abs() < 1e-9,
        "{surge} ({from})"
    );
    assert!((surge - 41.13).abs() < 0.01);
}

/// `device.radiation.method` is snake_case like every study-file value: `state_space` and
/// `convolution` read, the old `state-space` is refused naming the new spelling.
#[test]
fn the_radiation_method_is_snake_case_and_the_old_spelling_is_refused_by_name() {
    use wecstudy::simulation::config::{DeviceConfig, RadiationMethod};
    for (text, method) in [
        ("state_space", RadiationMethod::StateSpace),
        ("convolution", RadiationMethod::Convolution),
    ] {
        let dev: DeviceConfig =
            toml::from_str(&format!("[radiation]\nmethod = \"{text}\"")).unwrap();
        assert_eq!(dev.radiation.method, method);
    }
    let e = toml::from_str::<DeviceConfig>("[radiation]\nmethod = \"state-space\"")
        .unwrap_err()
        .to_string();
    assert!(e.contains("is spelled `state_space` now"), "{e}");
    let e = toml::from_str::<DeviceConfig>("[radiation]\nmethod = \"prony\"")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("expected one of state_space, convolution"),
        "{e}"
    );
}
