//! The panel evaluation of nonlinear hydrostatics and Froude–Krylov force in surge + heave and
//! in pitch (`device.dofs`, `device.hull.evaluation = "panel"`, the thesis PTO, whose taut wire
//! restores surge and pitch): force and moment about the data's reference point from the
//! pressure on the hull's wetted part at its instantaneous pose. Held true against the data's
//! hydrostatic matrix at equilibrium, against the linear model in small waves, by the energy
//! balance in a large wave, and by the fast path's refusal of pitch naming what runs.
//!
//! Cost: the panel path integrates the pressure over every wet triangle at every right-hand
//! side (two passes, still water and wave, off heave alone), so the runs are short regular
//! records on the 64-sector mesh.

use std::sync::Arc;

use wecstudy::control::{Strategy, ThresholdRule};
use wecstudy::hydro::Dof;
use wecstudy::pto::thesis::ThesisPtoConfig;
use wecstudy::simulation::buoy::Buoy;
use wecstudy::simulation::config::{DeviceConfig, PtoConfig, SimulationConfig};
use wecstudy::simulation::hull::{Evaluation, HullConfig, Hydrostatics};
use wecstudy::simulation::{Calm, Model};
use wecstudy::waves::SeaState;

pub(crate) fn device(dofs: &[&str], h: Hydrostatics, sectors: usize) -> DeviceConfig {
    DeviceConfig {
        dofs: dofs.iter().map(|d| d.to_string()).collect(),
        hydrostatics: h,
        hull: match h {
            Hydrostatics::Linear => HullConfig::default(),
            Hydrostatics::Nonlinear => HullConfig {
                evaluation: Some(Evaluation::Panel),
                sectors: Some(sectors),
                ..Default::default()
            },
        },
        pto: PtoConfig::Thesis(ThesisPtoConfig::default()),
        ..Default::default()
    }
}

pub(crate) fn latch() -> Strategy {
    Strategy::LatchThreshold {
        threshold_m: None,
        rule: ThresholdRule::default(),
        damping_n_s_per_m: None,
    }
}

#[test]
fn at_equilibrium_the_panel_stiffness_in_surge_heave_and_pitch_is_the_datas_hydrostatic_matrix() {
    // −∂F/∂q of the still-water loads at rest, by central differences through the buoy's
    // right-hand side: C33 = ρ g A_wp and C55 = ρ g (I_wp + V (z_B − z_ref)) about the centre
    // of gravity, the data's reference point; surge has none and nothing couples in the plane
    // (the hull is axisymmetric). The 96-sector polygon is short of the circle's area by
    // (2π/96)²/6 = 0.07 % and of its I_wp by twice that: within the 0.5 %.
    let m = Model::load(&device(
        &["surge", "heave", "pitch"],
        Hydrostatics::Nonlinear,
        96,
    ))
    .unwrap();
    let mut buoy = Buoy::new(m.body.clone(), m.radiation.clone(), Arc::new(Calm)).unwrap();
    let n = buoy.n_dofs();
    let mut y = vec![0.0; buoy.dim()];
    let c_data = &m.hydro.hydrostatic;
    let scale = c_data[(1, 1)];
    for j in 0..n {
        let d = if m.body.dofs[j] == Dof::Pitch {
            1e-4
        } else {
            1e-3
        };
        let mut f = [vec![0.0; n], vec![0.0; n]];
        for (side, sign) in [(0, 1.0), (1, -1.0)] {
            y[j] = sign * d;
            buoy.loads_heave(0.0, &y, 0.0, None);
            f[side].copy_from_slice(&buoy.parts().hydrostatic[..n]);
        }
        y[j] = 0.0;
        for i in 0..n {
            let c = -(f[0][i] - f[1][i]) / (2.0 * d);
            let want = c_data[(i, j)];
            println!(
                "C{}{}: panel {c:.6e}, data {want:.6e}",
                m.body.dofs[i].wamit(),
                m.body.dofs[j].wamit()
            );
            if want.abs() > 1e-3 * scale {
                assert!((c / want - 1.0).abs() < 5e-3, "C[{i},{j}] {c} vs {want}");
            } else {
                assert!(c.abs() < 1e-3 * scale, "C[{i},{j}] {c} vs {want}");
            }
        }
    }
}

/// Mean mechanical power and energy residual of phase control in a regular wave, and the
/// half range of each DOF's motion over the averaging window (the model's DOF order).
pub(crate) fn power(m: &Model, h: f64, t: f64, duration: f64) -> (f64, f64, Vec<f64>) {
    let cfg = SimulationConfig {
        duration_s: duration,
        transient_s: duration - 5.0 * t,
        ..SimulationConfig::default()
    };
    let r = m
        .simulate(
            &SeaState::Regular {
                height: h,
                period: t,
            },
            &latch(),
            &cfg,
        )
        .unwrap();
    assert_eq!(r.summary.status, "finished");
    let s = r.series.as_ref().unwrap();
    let t_col = s.column("t").unwrap();
    let i0 = t_col.iter().position(|&x| x >= cfg.transient_s).unwrap();
    let amplitudes = m
        .body
        .dofs
        .iter()
        .map(|d| {
            let q = &s.column(&format!("q_{}", d.name())).unwrap()[i0..];
            let (lo, hi) = q
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                    (l.min(x), h.max(x))
                });
            0.5 * (hi - lo)
        })
        .collect();
    (
        r.summary.mean_power_mech_w,
        r.summary.energy_residual,
        amplitudes,
    )
}

#[test]
fn in_small_waves_the_panel_path_in_surge_heave_and_pitch_gives_the_linear_mean_power() {
    // H 0.2 m: the wetted surface barely moves and diffraction + nonlinear FK sum back to the
    // BEM excitation in every DOF to second order in the wave slope; what is left is the
    // polygon's stiffness shortfall (64 sectors: 0.16 % of C33, 0.3 % of C55's waterplane part).
    for dofs in [&["surge", "heave"][..], &["surge", "heave", "pitch"]] {
        let lin = Model::load(&device(dofs, Hydrostatics::Linear, 0)).unwrap();
        let nl = Model::load(&device(dofs, Hydrostatics::Nonlinear, 64)).unwrap();
        let t = 8.0;
        let (pl, _, al) = power(&lin, 0.2, t, 120.0);
        let (pn, res, an) = power(&nl, 0.2, t, 120.0);
        println!(
            "{dofs:?}, H 0.2 m T {t} s: linear {pl:.2} W, panel {pn:.2} W ({:+.4} %), residual {res:.1e}; \
             motion half ranges linear {al:.5?}, panel {an:.5?}",
            100.0 * (pn / pl - 1.0)
        );
        assert!((pn / pl - 1.0).abs() < 1e-3, "{dofs:?}: {pn} vs {pl} W");
        assert!(res < 1e-4, "{dofs:?}: residual {res}");
        // Each DOF's motion too (surge and pitch carry little of the power): within 1 %,
        // ten times the stiffness shortfall.
        for (k, (a, b)) in al.iter().zip(&an).enumerate() {
            assert!((b / a - 1.0).abs() < 1e-2, "{dofs:?} DOF {k}: {b} vs {a}");
        }
    }
}

#[test]
fn in_a_large_wave_the_pitching_panel_run_closes_its_energy_balance() {
    // H 6 m T 8 s with phase control: the top goes under and the keel comes out, the hull
    // pitches; the still-water loads are booked with their potential over the full pose and
    // the rest with the waves' work, so the balance closes as every run's must.
    let nl = Model::load(&device(
        &["surge", "heave", "pitch"],
        Hydrostatics::Nonlinear,
        48,
    ))
    .unwrap();
    let lin = Model::load(&device(
        &["surge", "heave", "pitch"],
        Hydrostatics::Linear,
        0,
    ))
    .unwrap();
    let (pn, res, an) = power(&nl, 6.0, 8.0, 100.0);
    let (pl, _, al) = power(&lin, 6.0, 8.0, 100.0);
    println!(
        "surge, heave, pitch, H 6 m T 8 s: panel {pn:.0} W, linear {pl:.0} W, residual {res:.1e}; \
         motion half ranges panel {an:.4?}, linear {al:.4?}"
    );
    assert!(res < 1e-4, "residual {res}");
    assert!(pn > 0.0);
}

#[test]
fn the_fast_evaluation_refuses_pitch_naming_the_panel_evaluation() {
    // Surge + heave runs fast (nonlinear_fast_surge.rs); a pitching hull tilts, which the
    // tables in s alone do not model ([NL-9]).
    let mut dev = device(&["surge", "heave", "pitch"], Hydrostatics::Nonlinear, 64);
    dev.hull = HullConfig::default();
    let e = Model::load(&dev).unwrap_err().to_string();
    assert!(
        e.contains("device.hydrostatics") && e.contains("evaluation = \"panel\""),
        "{e}"
    );
}
