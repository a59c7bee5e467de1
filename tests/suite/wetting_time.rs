//! The time a run's hull spends fully submerged or out of the water, its keel's re-entry
//! speed and the thesis PTO's wire extremes are the integrator's, not the output grid's:
//! against the closed form of a linear regular response, and unchanged when the grid
//! changes (issue 30).

use std::f64::consts::{PI, TAU};

use wecstudy::control::Strategy;
use wecstudy::simulation::Model;
use wecstudy::simulation::config::{DeviceConfig, DragConfig, PerDof, PtoConfig, SimulationConfig};
use wecstudy::waves::SeaState;

/// The built-in hull: 6 m of draft, 3 m of freeboard (docs/device.md).
const DRAFT_M: f64 = 6.0;
const FREEBOARD_M: f64 = 3.0;

fn no_drag() -> DeviceConfig {
    DeviceConfig {
        drag: DragConfig {
            cd: PerDof::default(),
            area_m2: PerDof::default(),
        },
        ..DeviceConfig::default()
    }
}

/// In a linear regular response the relative heave r = q₃ − η is R cos(ωt + φ), R the
/// wave amplitude times |RAO − 1|. Over whole periods it is below −L for the fraction
/// acos(L/R)/π of the time (and above L likewise), and it falls through L at the speed
/// R ω √(1 − (L/R)²). The run's amplitude matches the frequency-domain one to ~0.1 %
/// (tests/suite/simulation.rs), which moves the fractions by at most 1.1× that here
/// (d ln f / d ln R = (L/R) / (acos(L/R) √(1 − (L/R)²)) ≤ 1.1 at L/R ≤ 2/3): 0.5 % holds
/// it with room for the decayed transient, and an output-grid answer on a 0.5 s grid
/// misses by several per cent.
#[test]
fn time_submerged_and_out_of_the_water_match_the_closed_form_of_a_linear_regular_response() {
    let device = no_drag();
    let model = Model::load(&device).unwrap();
    let fd = model.frequency_domain().unwrap();
    let period = 6.0;
    let w = TAU / period;
    let b = 0.5 * fd.optimal_damping(w, 0.0).unwrap();
    let rel_per_m = (fd.heave_rao(w, b, 0.0).unwrap() - 1.0).norm();
    // R = 1.5 × the draft: out of the water a 0.27 share of the time, submerged 0.39
    let r_amp = 1.5 * DRAFT_M;
    let sea = SeaState::Regular {
        height: 2.0 * r_amp / rel_per_m,
        period,
    };
    let cfg = SimulationConfig {
        duration_s: 300.0,
        ramp_s: 20.0,
        transient_s: 150.0,
        output_dt_s: 0.5,
        ..Default::default()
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
    let window = (cfg.duration_s - cfg.transient_s).div_euclid(period) * period;
    let s = &r.summary;
    let expect_sub = window * (FREEBOARD_M / r_amp).acos() / PI;
    let expect_out = window * (DRAFT_M / r_amp).acos() / PI;
    let expect_speed = r_amp * w * (1.0 - (DRAFT_M / r_amp).powi(2)).sqrt();
    let speed = s.reentry_speed_m_per_s.unwrap();
    eprintln!(
        "H {:.3} m: submerged {:.4} s (closed form {expect_sub:.4}), out {:.4} s ({expect_out:.4}), \
         re-entry {speed:.5} m/s ({expect_speed:.5})",
        2.0 * r_amp / rel_per_m,
        s.submerged_time_s,
        s.emerged_time_s
    );
    for (what, got, want) in [
        ("submerged", s.submerged_time_s, expect_sub),
        ("out of the water", s.emerged_time_s, expect_out),
        ("re-entry speed", speed, expect_speed),
    ] {
        assert!(
            ((got - want) / want).abs() < 5e-3,
            "{what}: {got} against the closed form {want}"
        );
    }
}

/// The same run on an output grid 500× finer gives the same wetting times and re-entry
/// speed (to the bisection's 2⁻⁶⁰ of a step) and the same wire extremes to 1e-4 (a
/// step-end value misses a smooth peak by ½ (ω h/2)², < 1e-4 at the run's steps; before,
/// the 0.1 s grid missed the peak tension by 0.35 % and the submerged time by 7 %).
#[test]
fn wetting_times_and_wire_extremes_do_not_depend_on_the_output_grid() {
    let device = DeviceConfig {
        pto: PtoConfig::Thesis(Default::default()),
        ..DeviceConfig::default()
    };
    let model = Model::load(&device).unwrap();
    let sea = SeaState::Regular {
        height: 6.0,
        period: 8.0,
    };
    let run = |dt: f64| {
        let cfg = SimulationConfig {
            duration_s: 200.0,
            output_dt_s: dt,
            keep_series: false,
            ..Default::default()
        };
        model
            .simulate(&sea, &Strategy::default(), &cfg)
            .unwrap()
            .summary
    };
    let (coarse, fine) = (run(0.5), run(0.001));
    eprintln!(
        "0.5 s grid: submerged {} s, tension {} N, least taut {} N; 0.001 s: {} s, {} N, {} N",
        coarse.submerged_time_s,
        coarse.max_wire_tension_n.unwrap(),
        coarse.min_taut_tension_n.unwrap(),
        fine.submerged_time_s,
        fine.max_wire_tension_n.unwrap(),
        fine.min_taut_tension_n.unwrap()
    );
    assert!(
        coarse.submerged_time_s > 1.0,
        "the case must submerge the hull"
    );
    assert!((coarse.submerged_time_s - fine.submerged_time_s).abs() < 1e-9);
    assert!((coarse.emerged_time_s - fine.emerged_time_s).abs() < 1e-9);
    for (c, f) in [
        (coarse.max_wire_tension_n, fine.max_wire_tension_n),
        (coarse.min_taut_tension_n, fine.min_taut_tension_n),
        (Some(coarse.max_stroke_m), Some(fine.max_stroke_m)),
    ] {
        let (c, f) = (c.unwrap(), f.unwrap());
        assert!(
            ((c - f) / f).abs() < 1e-4,
            "{c} on a 0.5 s grid against {f}"
        );
    }
}
