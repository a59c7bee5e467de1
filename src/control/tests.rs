//! Unit tests of the controller: thresholds, release functions, strategy files.

use super::*;

fn ctx() -> ControlContext {
    ControlContext {
        wave_height_m: 2.0,
        wave_period_s: 8.0,
        natural_period_s: 2.7,
        pto_damping_n_s_per_m: 1e5,
    }
}

#[test]
fn thresholds_follow_2_60_and_the_timing_rule_and_agree_at_tn_equal_t() {
    let s = (std::f64::consts::PI * 2.7 / 16.0).sin();
    assert!((threshold_thesis(2.0, 8.0, 2.7) - (1.0 - s)).abs() < 1e-15);
    let c = (std::f64::consts::PI * 2.7 / 16.0).cos();
    assert!((threshold_timing(2.0, 8.0, 2.7) - c).abs() < 1e-15);
    assert!(threshold_thesis(2.0, 8.0, 8.0).abs() < 1e-15);
    assert!(threshold_timing(2.0, 8.0, 8.0).abs() < 1e-15);
    assert!((threshold_timing(2.0, 8.0, 0.0) - 1.0).abs() < 1e-15);
    assert!((threshold_thesis(2.0, 8.0, 0.0) - 1.0).abs() < 1e-15);
}

#[test]
fn threshold_release_is_signed_by_the_latch_side() {
    let c = Controller::new(&Strategy::default(), &ctx()).unwrap();
    let h = c.threshold().unwrap();
    let bottom = Latch {
        side: LatchSide::Bottom,
        since: 0.0,
        until: None,
    };
    let top = Latch {
        side: LatchSide::Top,
        ..bottom
    };
    assert!(c.release_switch(&bottom, 1.0, h - 0.01) < 0.0);
    assert!(c.release_switch(&bottom, 1.0, h + 0.01) > 0.0);
    assert!(c.release_switch(&top, 1.0, -h + 0.01) < 0.0);
    assert!(c.release_switch(&top, 1.0, -h - 0.01) > 0.0);
    // A latch whose release condition already holds is not taken.
    assert_eq!(c.on_velocity_zero(1.0, h + 0.1, true), None);
    assert!(c.on_velocity_zero(1.0, -0.5, true).is_some());
    assert_eq!(c.damping(), 1e5);
}

#[test]
fn duration_latch_releases_after_its_hold_time() {
    let s = Strategy::LatchDuration {
        duration_s: 2.5,
        damping_n_s_per_m: None,
    };
    let c = Controller::new(&s, &ctx()).unwrap();
    let l = c.on_velocity_zero(10.0, 0.3, false).unwrap();
    assert_eq!(l.side, LatchSide::Top);
    assert!(c.release_switch(&l, 12.4, 0.0) < 0.0 && c.release_switch(&l, 12.6, 0.0) > 0.0);
    assert_eq!(c.velocity_crossing(Some(LatchSide::Top)), Crossing::Rising);
    assert!(!c.declutches());
}

#[test]
fn a_switching_strategy_sets_its_engaged_damping_and_declutching_frees_for_its_duration() {
    let s = Strategy::DeclutchDuration {
        duration_s: 0.8,
        damping_n_s_per_m: Some(4e5),
    };
    let c = Controller::new(&s, &ctx()).unwrap();
    assert!(c.latches() && c.declutches());
    assert_eq!(c.damping(), 4e5);
    assert_eq!(c.duration(), Some(0.8));
    let l = c.on_velocity_zero(3.0, 0.0, true).unwrap();
    assert!(c.release_switch(&l, 3.7, 0.0) < 0.0 && c.release_switch(&l, 3.9, 0.0) > 0.0);
    // Without an override the PTO's own damping is used.
    let s = Strategy::LatchThreshold {
        threshold_m: Some(0.2),
        rule: ThresholdRule::Thesis,
        damping_n_s_per_m: None,
    };
    assert_eq!(Controller::new(&s, &ctx()).unwrap().damping(), 1e5);
    let s: Strategy = toml::from_str("kind = \"declutch_duration\"\nduration_s = 0.5").unwrap();
    assert_eq!(s.name(), "declutch_duration");
}

#[test]
fn linear_damping_overrides_the_pto_and_never_latches() {
    let c = Controller::new(
        &Strategy::LinearDamping {
            damping_n_s_per_m: 3e5,
        },
        &ctx(),
    )
    .unwrap();
    assert_eq!(c.damping(), 3e5);
    assert!(!c.latches());
    assert_eq!(c.on_velocity_zero(0.0, 0.0, true), None);
}

#[test]
fn strategies_parse_by_kind_and_refuse_bad_values() {
    let s: Strategy =
        toml::from_str("kind = \"latch_threshold\"\nrule = \"timing\"\nthreshold_m = 0.4").unwrap();
    assert_eq!(
        s,
        Strategy::LatchThreshold {
            threshold_m: Some(0.4),
            rule: ThresholdRule::Timing,
            damping_n_s_per_m: None,
        }
    );
    let s: Strategy = toml::from_str("kind = \"none\"").unwrap();
    assert_eq!(s, Strategy::None);
    assert!(toml::from_str::<Strategy>("kind = \"latch_duration\"\nduration = 1").is_err());
    let bad = Strategy::LatchDuration {
        duration_s: -1.0,
        damping_n_s_per_m: None,
    };
    let e = Controller::new(&bad, &ctx()).unwrap_err().to_string();
    assert!(e.contains("control.duration_s"), "{e}");
    let bad = Strategy::DeclutchDuration {
        duration_s: 1.0,
        damping_n_s_per_m: Some(-1.0),
    };
    let e = Controller::new(&bad, &ctx()).unwrap_err().to_string();
    assert!(e.contains("control.damping_n_s_per_m"), "{e}");
    assert!((classical_latch_duration(8.0, 2.7) - 2.65).abs() < 1e-12);
}
