//! Nonlinear hydrostatics and Froude–Krylov force on the hull's instantaneous wetted surface
//! (`device.hydrostatics = "nonlinear"`), held true against closed forms (the volume of the
//! built-in hemisphere + cylinder, Gauss's theorem for the submerged hull), against the linear
//! model where the motions are small, and by the energy balance where they are not.

use std::f64::consts::PI;

use wecstudy::control::{Strategy, ThresholdRule};
use wecstudy::geometry::froude_krylov::HullTransfer;
use wecstudy::geometry::profile::HullProfile;
use wecstudy::hydro::HydroData;
use wecstudy::pto::thesis::ThesisPtoConfig;
use wecstudy::simulation::Model;
use wecstudy::simulation::config::{DeviceConfig, PtoConfig, SimulationConfig};
use wecstudy::simulation::hull::Hydrostatics;
use wecstudy::waves::excitation::FroudeKrylovTransfer;
use wecstudy::waves::{SeaState, SpectrumShape};

const RHO_G: f64 = 1025.0 * 9.81;

fn device(h: Hydrostatics, thesis: bool) -> DeviceConfig {
    let mut d = DeviceConfig {
        hydrostatics: h,
        ..Default::default()
    };
    if thesis {
        d.pto = PtoConfig::Thesis(ThesisPtoConfig::default());
    }
    d
}

fn model(h: Hydrostatics, thesis: bool) -> Model {
    Model::load(&device(h, thesis)).expect("built-in buoy")
}

/// The volume of the built-in hull below height s, from the spherical-cap formula
/// π h² (3R − h)/3 and the cylinder, written independently of the code.
fn builtin_volume(s: f64) -> f64 {
    let (r, zc, top) = (4.0, -2.0, 3.0);
    let cap = |h: f64| PI * h * h * (3.0 * r - h) / 3.0;
    if s <= zc - r {
        0.0
    } else if s <= zc {
        cap(s - (zc - r))
    } else {
        cap(r) + PI * r * r * (s.min(top) - zc)
    }
}

#[test]
fn buoyancy_against_heave_offset_is_the_closed_form_volume_of_the_cylinder_and_hemisphere() {
    // From 4 m under (top 1 m below the surface) to 7 m up (keel 1 m above it), still water:
    // the body's force plus the equilibrium buoyancy is ρ g V(−q₃), to 1e-9.
    let m = model(Hydrostatics::Nonlinear, false);
    let v0 = builtin_volume(0.0);
    for i in 0..=110 {
        let q = -4.0 + 11.0 * i as f64 / 110.0;
        let mut f = [0.0];
        m.body.hydrostatic_force(&[q], &mut f);
        let exact = RHO_G * (builtin_volume(-q) - v0);
        assert!(
            (f[0] - exact).abs() <= 1e-9 * RHO_G * v0,
            "q3 = {q}: {} vs {exact}",
            f[0]
        );
    }
    // Out of the water nothing holds the buoy up; fully submerged, the whole hull does.
    let mut f = [0.0];
    m.body.hydrostatic_force(&[6.5], &mut f);
    assert!((f[0] + RHO_G * v0).abs() < 1e-6 * RHO_G * v0);
    m.body.hydrostatic_force(&[-3.5], &mut f);
    assert!((f[0] - RHO_G * (builtin_volume(3.0) - v0)).abs() < 1e-6 * RHO_G * v0);
}

#[test]
fn at_equilibrium_the_nonlinear_stiffness_equals_the_data_c33_within_half_a_percent() {
    let m = model(Hydrostatics::Nonlinear, false);
    let hydro = HydroData::builtin().unwrap();
    let c33 = hydro.hydrostatic[(1, 1)];
    let d = 1e-4;
    let (mut fp, mut fm) = ([0.0], [0.0]);
    m.body.hydrostatic_force(&[d], &mut fp);
    m.body.hydrostatic_force(&[-d], &mut fm);
    let k = -(fp[0] - fm[0]) / (2.0 * d);
    assert!((k / c33 - 1.0).abs() < 5e-3, "ρgA_wp = {k} vs C33 = {c33}");
}

#[test]
fn the_submerged_hulls_froude_krylov_force_is_the_volume_integral_of_the_pressure_gradient() {
    // Gauss: over the closed hull the force −∮ p n dS is −∫_V ∇p dV, and ∂/∂z of
    // e^{k(z−s)} J₀(kr) is k times itself, so G(s) = −k ∫ e^{k(z − s)} 2π r J₁(kr)/k dz (the
    // force is down under a crest, where the water accelerates down), an integral over the volume,
    // by a 20 000-point midpoint rule here against the code's surface integral.
    let hull = HullProfile::builtin();
    let t = HullTransfer::new(&hull, 2.0, 1025.0, 9.81, None).unwrap();
    let mut v = vec![0.0; 2 * t.heights().len()];
    for w in [0.4, 0.8, 1.3] {
        let k: f64 = w * w / 9.81;
        t.node_values(w, &mut v);
        for (m, &s) in t.heights().iter().enumerate() {
            if s <= hull.z_top() {
                continue;
            }
            let n = 20_000;
            let (a, b) = (hull.z_bottom(), hull.z_top());
            let mut g = 0.0;
            for i in 0..n {
                let z = a + (b - a) * (i as f64 + 0.5) / n as f64;
                let r = hull.area(z).sqrt() / PI.sqrt();
                g += (k * (z - s)).exp() * 2.0 * PI * r * libm::j1(k * r) * (b - a) / n as f64;
            }
            let expect = -RHO_G * g;
            assert!(
                (v[2 * m] - expect).abs() < 1e-6 * RHO_G * PI * 16.0,
                "ω {w} s {s}: {} vs {expect}",
                v[2 * m]
            );
        }
    }
}

/// Mean mechanical power of `strategy` in a regular wave (H, T) on the model.
fn regular_power(m: &Model, h: f64, t: f64, strategy: &Strategy) -> (f64, f64) {
    let cfg = SimulationConfig {
        duration_s: 400.0,
        ..SimulationConfig::default()
    };
    let r = m
        .simulate(
            &SeaState::Regular {
                height: h,
                period: t,
            },
            strategy,
            &cfg,
        )
        .unwrap();
    assert_eq!(r.summary.status, "finished");
    (r.summary.mean_power_mech_w, r.summary.energy_residual)
}

#[test]
fn in_small_waves_nonlinear_hydrostatics_give_the_linear_mean_power_within_0_1_percent() {
    // H = 0.2 m: the wetted surface barely moves, and the diffraction + nonlinear FK force is
    // the BEM excitation to second order in the wave slope. Both PTOs.
    let damper = Strategy::LinearDamping {
        damping_n_s_per_m: 2e5,
    };
    let latch = Strategy::LatchThreshold {
        threshold_m: None,
        rule: ThresholdRule::default(),
        damping_n_s_per_m: None,
    };
    for thesis in [false, true] {
        let (lin, nl) = (
            model(Hydrostatics::Linear, thesis),
            model(Hydrostatics::Nonlinear, thesis),
        );
        for t in [6.0, 8.0, 10.0] {
            for s in [&damper, &latch] {
                if thesis && matches!(s, Strategy::LinearDamping { .. }) {
                    continue; // the thesis PTO's damping is its generators'
                }
                let (pl, _) = regular_power(&lin, 0.2, t, s);
                let (pn, res) = regular_power(&nl, 0.2, t, s);
                assert!(
                    (pn / pl - 1.0).abs() < 1e-3,
                    "thesis {thesis} T {t} {s:?}: {pn} vs {pl} W"
                );
                assert!(res < 1e-4, "residual {res}");
            }
        }
    }
}

#[test]
fn large_motions_under_and_out_of_the_water_close_the_energy_balance_to_1e_4() {
    // H 8 m, T 9 s with a late release: the top goes under and the keel comes out.
    let latch = Strategy::LatchThreshold {
        threshold_m: Some(2.5),
        rule: ThresholdRule::default(),
        damping_n_s_per_m: None,
    };
    let cfg = SimulationConfig {
        duration_s: 400.0,
        ..SimulationConfig::default()
    };
    for thesis in [false, true] {
        let m = model(Hydrostatics::Nonlinear, thesis);
        // At the default tolerances, both PTOs: the surface force jumps where the water
        // reaches the flat top, and the wetting events restart the step there.
        let r = m
            .simulate(
                &SeaState::Regular {
                    height: 8.0,
                    period: 9.0,
                },
                &latch,
                &cfg,
            )
            .unwrap();
        let s = &r.summary;
        assert_eq!(s.status, "finished");
        assert_eq!(s.hydrostatics, "nonlinear");
        assert!(s.submerged_time_s > 10.0, "thesis {thesis}: {s:?}");
        assert!(
            s.energy_residual < 1e-4,
            "thesis {thesis}: {}",
            s.energy_residual
        );
    }
    // An irregular sea as well (the ideal PTO).
    let m = model(Hydrostatics::Nonlinear, false);
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 6.0, 9.0);
    let r = m.simulate(&sea, &latch, &cfg).unwrap();
    assert!(
        r.summary.energy_residual < 1e-4,
        "{}",
        r.summary.energy_residual
    );
    assert!(r.summary.submerged_time_s + r.summary.emerged_time_s > 1.0);
}

#[test]
fn a_record_and_a_body_of_different_hydrostatics_are_refused() {
    let (lin, nl) = (
        model(Hydrostatics::Linear, false),
        model(Hydrostatics::Nonlinear, false),
    );
    let cfg = SimulationConfig {
        duration_s: 150.0,
        ..SimulationConfig::default()
    };
    let comps = lin
        .components(
            &SeaState::Regular {
                height: 1.0,
                period: 8.0,
            },
            &cfg,
        )
        .unwrap()
        .components;
    let linear_record = std::sync::Arc::new(lin.excitation(&comps, &cfg).unwrap());
    let e = nl
        .simulate_excitation(&linear_record, 1.0, 8.0, Some(8.0), &Strategy::None, &cfg)
        .unwrap_err()
        .to_string();
    assert!(e.contains("device.hydrostatics"), "{e}");
    assert!(nl.froude_krylov.is_some() && lin.froude_krylov.is_none());
}

/// The built-in hull as a panel mesh: the hemisphere by `n_arc` points, the cylinder and the
/// top, revolved by `n_theta` panels.
fn builtin_mesh(n_arc: usize, n_theta: usize) -> wecstudy::geometry::mesh::Mesh {
    let mut pts: Vec<(f64, f64)> = (0..=n_arc)
        .map(|i| {
            let a = -PI / 2.0 + PI / 2.0 * i as f64 / n_arc as f64;
            (4.0 * a.cos(), -2.0 + 4.0 * a.sin())
        })
        .collect();
    pts[0].0 = 0.0;
    for i in 1..=10 {
        pts.push((4.0, -2.0 + 0.5 * i as f64));
    }
    pts.push((0.0, 3.0));
    wecstudy::geometry::mesh::Mesh::revolve(&pts, n_theta).unwrap()
}

#[test]
fn the_fast_axisymmetric_path_agrees_with_the_panel_integration_along_latched_runs() {
    // Along the trajectory of a fast-path run, the hydrostatic + FK heave force of the fast path
    // (the record's axis-clipped, ring-averaged integrals) against the reference panel
    // integration of the Wheeler-stretched pressure, spatially varying across the hull and
    // clipped per panel at the local surface: RMS difference ≤ 1 % of the force's range.
    use wecstudy::geometry::panel::{PanelIntegrator, Pose};
    use wecstudy::waves::Ramp;
    use wecstudy::waves::field::IncidentWave;
    let m = model(Hydrostatics::Nonlinear, false);
    let cfg = SimulationConfig {
        duration_s: 300.0,
        output_dt_s: 0.25,
        keep_series: true,
        ..SimulationConfig::default()
    };
    let mesh = builtin_mesh(48, 128);
    let v0 = mesh.volume();
    let mut panels = PanelIntegrator::new(mesh, 0.0);
    for (h, threshold) in [(2.26, None), (6.0, Some(2.0))] {
        let sea = SeaState::Regular {
            height: h,
            period: 8.0,
        };
        let latch = Strategy::LatchThreshold {
            threshold_m: threshold,
            rule: ThresholdRule::default(),
            damping_n_s_per_m: None,
        };
        let r = m.simulate(&sea, &latch, &cfg).unwrap();
        let s = r.series.as_ref().unwrap();
        let comps = m.components(&sea, &cfg).unwrap().components;
        let record = m.excitation(&comps, &cfg).unwrap();
        let wave = IncidentWave::new(
            &comps,
            0.0,
            None,
            1025.0,
            9.81,
            Ramp {
                duration: cfg.ramp_s,
            },
        )
        .unwrap();
        let (t, q, fe, fh) = (
            s.column("t").unwrap(),
            s.column("q_heave").unwrap(),
            s.column("f_exc_heave").unwrap(),
            s.column("f_hst_heave").unwrap(),
        );
        let (mut sq, mut n, mut lo, mut hi) = (0.0, 0, f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..t.len() {
            if t[i] < cfg.transient_s {
                continue;
            }
            let mut diffraction = [0.0];
            record.eval(t[i], &mut diffraction);
            let fast = fe[i] + fh[i] - diffraction[0];
            let pose = Pose {
                surge: 0.0,
                heave: q[i],
                pitch: 0.0,
            };
            let panel = panels.loads(&pose, &wave, t[i]).force[2] - RHO_G * v0;
            sq += (fast - panel).powi(2);
            n += 1;
            lo = lo.min(panel);
            hi = hi.max(panel);
        }
        let rms = (sq / n as f64).sqrt();
        println!(
            "H {h} m: fast vs panel heave force RMS {rms:.3e} N over a range of {:.3e} N ({:.3} %); top under {:.1} s",
            hi - lo,
            100.0 * rms / (hi - lo),
            r.summary.submerged_time_s
        );
        assert!(
            rms <= 0.01 * (hi - lo),
            "H {h}: RMS {rms} vs range {}",
            hi - lo
        );
    }
}

#[test]
fn the_one_pass_evaluation_is_the_excitation_and_the_fk_force_to_the_bit() {
    // The right-hand side's single grid search gives what the two separate calls give.
    let m = model(Hydrostatics::Nonlinear, false);
    let cfg = SimulationConfig {
        duration_s: 200.0,
        ..SimulationConfig::default()
    };
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 5.0, 9.0);
    let comps = m.components(&sea, &cfg).unwrap().components;
    let rec = m.excitation(&comps, &cfg).unwrap();
    for (t, q3) in [
        (0.0, 0.0),
        (7.3, 1.2),
        (55.5, -3.9),
        (120.0, 6.5),
        (199.9, 0.4),
    ] {
        // Whatever node interval the caller's hint holds (the right interval, another, one
        // past the end), the same force to the bit.
        for start in [0, 3, 7, 14, 40] {
            let (mut a, mut b) = ([0.0], [0.0]);
            let mut hint = start;
            let (eta, fk) = rec.eval_with_froude_krylov(t, q3, &mut a, &mut hint);
            let eta2 = rec.eval(t, &mut b);
            assert_eq!((eta, a), (eta2, b));
            assert_eq!(
                fk.to_bits(),
                rec.froude_krylov(t, eta2 - q3).to_bits(),
                "t {t}, hint {start}"
            );
        }
    }
}
