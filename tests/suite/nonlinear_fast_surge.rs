//! The fast evaluation of nonlinear hydrostatics and Froude–Krylov force in surge + heave
//! (`device.dofs = ["surge", "heave"]`, `device.hull.evaluation = "fast"`, the thesis PTO,
//! whose taut wire restores surge): the per-component sums with each component's phase at the
//! body's surge and the surge force's slope term [NL-3, NL-5, NL-8, NL-11], the surge
//! diffraction force split from the same geometry [NL-6]. Held true against the panel
//! evaluation (the reference) along the same trajectory in the design wave, in H 6 m and in
//! an irregular sea, against the linear model in small waves, and by the energy balance of
//! every run. The mean power of fast and panel runs is printed here and held in
//! `nonlinear_fast_surge_power.rs`.
//!
//! Cost: the panel runs integrate the pressure over every wet triangle at every right-hand
//! side, so they are short regular records on the 48-sector mesh (the coarsest the 1 % check
//! against the data accepts), and the irregular comparison is on the force alone, sampled.

use std::sync::Arc;

use wecstudy::simulation::buoy::Buoy;
use wecstudy::simulation::config::{DeviceConfig, SimulationConfig};
use wecstudy::simulation::hull::{HullConfig, Hydrostatics};
use wecstudy::simulation::{Model, Response};
use wecstudy::waves::{SeaState, SpectrumShape};

use super::nonlinear_panel::rms_share;
use super::nonlinear_panel_dofs::{device, latch};

const DOFS: [&str; 2] = ["surge", "heave"];

/// The surge + heave device: linear, fast (the built-in hull's profile) or panel (`sectors`).
fn surge_heave(h: Hydrostatics, sectors: Option<usize>) -> DeviceConfig {
    let mut d = device(&DOFS, h, sectors.unwrap_or(48));
    if sectors.is_none() {
        d.hull = HullConfig::default();
    }
    d
}

/// A regular-wave run of phase control, `duration` s, averaged over the last 5 periods.
fn run(m: &Model, h: f64, t: f64, duration: f64) -> (Response, SimulationConfig) {
    let cfg = SimulationConfig {
        duration_s: duration,
        transient_s: duration - 5.0 * t,
        ..SimulationConfig::default()
    };
    let sea = SeaState::Regular {
        height: h,
        period: t,
    };
    let r = m.simulate(&sea, &latch(), &cfg).unwrap();
    assert_eq!(r.summary.status, "finished");
    (r, cfg)
}

/// The water's force in surge and in heave apart from radiation and drag (still water, the
/// wave's pressure on the wetted surface, diffraction), by `m`'s evaluation at the poses
/// (surge `x`, heave `z`) at times `t`, on the record of `sea` with `cfg`.
fn plane_force(
    m: &Model,
    sea: &SeaState,
    cfg: &SimulationConfig,
    t: &[f64],
    x: &[f64],
    z: &[f64],
) -> [Vec<f64>; 2] {
    let comps = m.components(sea, cfg).unwrap().components;
    let exc = Arc::new(m.excitation(&comps, cfg).unwrap());
    let mut buoy = Buoy::new(m.body.clone(), m.radiation.clone(), exc).unwrap();
    let mut y = vec![0.0; buoy.dim()];
    let (mut fx, mut fz) = (Vec::new(), Vec::new());
    for i in 0..t.len() {
        y[0] = x[i];
        y[1] = z[i];
        buoy.loads_heave(t[i], &y, 0.0, None);
        let p = buoy.parts();
        fx.push(p.excitation[0] + p.hydrostatic[0]);
        fz.push(p.excitation[1] + p.hydrostatic[1]);
    }
    [fx, fz]
}

/// Half the range of `q` from index `i0`.
fn half_range(q: &[f64], i0: usize) -> f64 {
    let (lo, hi) = q[i0..]
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    0.5 * (hi - lo)
}

#[test]
fn fast_and_panel_evaluations_agree_in_surge_and_heave_in_the_design_wave_and_in_6_m_with_phase_control()
 {
    // The fast path sums each component's pressure at the phase it has on the displaced axis
    // (exact in X) with the surface across the hull at its value there; the panel path takes
    // the local surface on an inscribed polygon. In heave alone they agree to 0.09 % (design
    // wave) and 0.37 % (6 m) of the force range at 48 sectors (nonlinear_panel.rs); here both
    // DOFs' forces along the fast run's trajectory (surge half range ~8 m in 6 m, where a
    // first-order treatment of X would be 12 % off) are held to the 1 % of their range;
    // the fast surge force carries the slope term [NL-11] that stretches its pressure to the
    // local surface across the hull, as the panel path does.
    // The mean power is printed here and held in nonlinear_fast_surge_power.rs.
    let fast = Model::load(&surge_heave(Hydrostatics::Nonlinear, None)).unwrap();
    let panel = Model::load(&surge_heave(Hydrostatics::Nonlinear, Some(48))).unwrap();
    for h in [2.26, 6.0] {
        let (rf, cfg) = run(&fast, h, 8.0, 100.0);
        let (rp, _) = run(&panel, h, 8.0, 100.0);
        let s = rf.series.as_ref().unwrap();
        let (t, x, z) = (
            s.column("t").unwrap(),
            s.column("q_surge").unwrap(),
            s.column("q_heave").unwrap(),
        );
        let i0 = t.iter().position(|&v| v >= cfg.transient_s).unwrap();
        let sea = SeaState::Regular {
            height: h,
            period: 8.0,
        };
        let ff = plane_force(&fast, &sea, &cfg, t, x, z);
        let fp = plane_force(&panel, &sea, &cfg, t, x, z);
        let (dx, dz) = (rms_share(&ff[0], &fp[0], i0), rms_share(&ff[1], &fp[1], i0));
        let (pf, pp) = (rf.summary.mean_power_mech_w, rp.summary.mean_power_mech_w);
        let sp = rp.series.as_ref().unwrap();
        let j0 = sp
            .column("t")
            .unwrap()
            .iter()
            .position(|&v| v >= cfg.transient_s)
            .unwrap();
        println!(
            "surge + heave, H {h} m T 8 s, phase control: mean power fast {:.2} kW, panel (48 sectors) {:.2} kW ({:+.3} %); \
             force RMS difference surge {:.3} %, heave {:.3} % of the range; half ranges surge {:.3} / {:.3} m, heave {:.3} / {:.3} m; \
             energy residual fast {:.1e}, panel {:.1e}; wall fast {:.2} s, panel {:.1} s",
            pf / 1e3,
            pp / 1e3,
            100.0 * (pp / pf - 1.0),
            100.0 * dx,
            100.0 * dz,
            half_range(x, i0),
            half_range(sp.column("q_surge").unwrap(), j0),
            half_range(z, i0),
            half_range(sp.column("q_heave").unwrap(), j0),
            rf.summary.energy_residual,
            rp.summary.energy_residual,
            rf.summary.wall_time_s,
            rp.summary.wall_time_s,
        );
        assert_eq!(rf.summary.hydrostatics_evaluation, Some("fast"));
        assert_eq!(rp.summary.hydrostatics_evaluation, Some("panel"));
        // Without the slope term [NL-11] (the pressure stretched to the surface on the axis,
        // not the local one: a k a effect on the J₁ harmonic) surge was 2.09 % of the range
        // in H 6 m and 0.79 % in the design wave.
        assert!(dx <= 0.01, "H {h}: surge force difference {dx}");
        assert!(dz <= 0.01, "H {h}: heave force difference {dz}");
        assert!(
            rf.summary.energy_residual < 1e-4,
            "H {h}: residual {}",
            rf.summary.energy_residual
        );
    }
}

#[test]
fn in_small_waves_the_fast_surge_heave_run_gives_the_linear_mean_power_and_motions() {
    // Small waves: diffraction + the nonlinear FK force sum back to the BEM excitation in
    // surge and heave (the split is from the same geometry as the FK force, [NL-6]), and the
    // profile's stiffness is the data's C33 to 0.018 %. What is left is second order: the
    // surge X shifts each component's phase by k X [NL-8], which the linear model leaves out
    // (and the panel path has too). Measured at T 8 s: H 0.2 m −0.117 % in power (−0.033 %
    // with the FK force taken at X = 0), H 0.1 m a third of it (−0.039 %; the panel path converges
    // to the same, nonlinear_fast_surge_power.rs). So the 0.1 % in power
    // and 1 % in each DOF's motion are held at H 0.1 m, T 6, 8 and 10 s; at rtol 1e-6, where
    // the power has converged (the default 1e-5 is within 1.1e-5 of it at H 0.2 m,
    // nonlinear_fast_surge_power.rs).
    let lin = Model::load(&surge_heave(Hydrostatics::Linear, None)).unwrap();
    let fast = Model::load(&surge_heave(Hydrostatics::Nonlinear, None)).unwrap();
    for t in [6.0, 8.0, 10.0] {
        let cfg = SimulationConfig {
            duration_s: 120.0,
            transient_s: 120.0 - 5.0 * t,
            rtol: 1e-6,
            ..SimulationConfig::default()
        };
        let sea = SeaState::Regular {
            height: 0.1,
            period: t,
        };
        let rl = lin.simulate(&sea, &latch(), &cfg).unwrap();
        let rf = fast.simulate(&sea, &latch(), &cfg).unwrap();
        let (pl, pf) = (rl.summary.mean_power_mech_w, rf.summary.mean_power_mech_w);
        let i0 = |r: &Response| {
            let s = r.series.as_ref().unwrap();
            s.column("t")
                .unwrap()
                .iter()
                .position(|&v| v >= cfg.transient_s)
                .unwrap()
        };
        let ranges = |r: &Response| {
            let s = r.series.as_ref().unwrap();
            DOFS.map(|d| half_range(s.column(&format!("q_{d}")).unwrap(), i0(r)))
        };
        let (al, af) = (ranges(&rl), ranges(&rf));
        println!(
            "surge + heave, H 0.1 m T {t} s: linear {pl:.2} W, fast {pf:.2} W ({:+.4} %), residual {:.1e}; \
             half ranges linear {al:.5?}, fast {af:.5?}",
            100.0 * (pf / pl - 1.0),
            rf.summary.energy_residual
        );
        assert_eq!(rf.summary.hydrostatics_evaluation, Some("fast"));
        assert!((pf / pl - 1.0).abs() < 1e-3, "T {t}: {pf} vs {pl} W");
        for k in 0..2 {
            assert!(
                (af[k] / al[k] - 1.0).abs() < 1e-2,
                "T {t}, {}: {} vs {} m",
                DOFS[k],
                af[k],
                al[k]
            );
        }
        assert!(rf.summary.energy_residual < 1e-4);
    }
}

#[test]
fn in_an_irregular_sea_the_fast_surge_heave_force_follows_the_panel_path_with_every_components_phase()
 {
    // A 200 s JONSWAP record (Hs 3 m, Te 8 s, 90 components): each component reaches the
    // surging hull with its own phase k X, which no single shift of the summed signals gives.
    // Along the fast run's trajectory the two evaluations' forces in surge and heave agree to
    // 1 % of their range (sampled every 0.5 s over the last 100 s: the panel path costs
    // O(panels × components) per force); and the fast run closes its energy balance.
    let fast = Model::load(&surge_heave(Hydrostatics::Nonlinear, None)).unwrap();
    let panel = Model::load(&surge_heave(Hydrostatics::Nonlinear, Some(48))).unwrap();
    let cfg = SimulationConfig {
        duration_s: 200.0,
        transient_s: 100.0,
        seed: 3,
        ..SimulationConfig::default()
    };
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 3.0, 8.0);
    let r = fast.simulate(&sea, &latch(), &cfg).unwrap();
    assert_eq!(r.summary.status, "finished");
    let n_comp = fast.components(&sea, &cfg).unwrap().components.len();
    let s = r.series.as_ref().unwrap();
    let (t, x, z) = (
        s.column("t").unwrap(),
        s.column("q_surge").unwrap(),
        s.column("q_heave").unwrap(),
    );
    // Every 0.5 s from 100 s.
    let dt = t[1] - t[0];
    let every = ((0.5 / dt).round() as usize).max(1);
    let pick: Vec<usize> = (0..t.len())
        .filter(|&i| t[i] >= 100.0 && i % every == 0)
        .collect();
    let sample = |v: &[f64]| pick.iter().map(|&i| v[i]).collect::<Vec<_>>();
    let (ts, xs, zs) = (sample(t), sample(x), sample(z));
    let ff = plane_force(&fast, &sea, &cfg, &ts, &xs, &zs);
    let fp = plane_force(&panel, &sea, &cfg, &ts, &xs, &zs);
    let (dx, dz) = (rms_share(&ff[0], &fp[0], 0), rms_share(&ff[1], &fp[1], 0));
    println!(
        "surge + heave, irregular Hs 3 m Te 8 s, {n_comp} components, {} samples: force RMS difference \
         surge {:.3} %, heave {:.3} % of the range; surge half range {:.2} m, heave {:.2} m; \
         mean power {:.2} kW, residual {:.1e}, wall {:.2} s",
        ts.len(),
        100.0 * dx,
        100.0 * dz,
        half_range(x, pick[0]),
        half_range(z, pick[0]),
        r.summary.mean_power_mech_w / 1e3,
        r.summary.energy_residual,
        r.summary.wall_time_s
    );
    assert!(n_comp >= 50, "{n_comp} components");
    assert!(dx <= 0.01, "surge force difference {dx}");
    assert!(dz <= 0.01, "heave force difference {dz}");
    assert!(r.summary.energy_residual < 1e-4);
}
