//! The thesis PTO's drivetrain in large seas: the speed limit's brake holds every flywheel at
//! or below its maximum speed and books what it takes, a run whose flywheel runs away is
//! flagged as not settled, and the printed energy line sums to the work of the waves.

use std::process::Command;

use wecstudy::control::{Strategy, ThresholdRule};
use wecstudy::hydro::HydroData;
use wecstudy::pto::thesis::ThesisPtoConfig;
use wecstudy::simulation::config::{DeviceConfig, PtoConfig, SimulationConfig};
use wecstudy::simulation::{Model, Response};
use wecstudy::waves::SeaState;

const BIN: &str = env!("CARGO_BIN_EXE_wecstudy");

/// The built-in buoy, heave only, with the default thesis PTO and maximum speed `max_speed`
/// (`None`: the default, twice the rated speed).
fn model(max_speed: Option<f64>) -> Model {
    let mut pto = ThesisPtoConfig::default();
    pto.generator.max_speed_rad_s = max_speed;
    let dev = DeviceConfig {
        dofs: vec!["heave".into()],
        pto: PtoConfig::Thesis(pto),
        ..Default::default()
    };
    Model::new(&dev, &HydroData::builtin().unwrap()).unwrap()
}

fn latching() -> Strategy {
    Strategy::LatchThreshold {
        threshold_m: None,
        rule: ThresholdRule::Thesis,
        damping_n_s_per_m: None,
    }
}

/// H 8 m, T 9 s: both generators at rated power, the case whose flywheel ran away.
fn large_sea(model: &Model, keep_series: bool) -> Response {
    let sim = SimulationConfig {
        duration_s: 500.0,
        transient_s: 100.0,
        rtol: 3e-6,
        atol: 3e-7,
        keep_series,
        ..Default::default()
    };
    let sea = SeaState::Regular {
        height: 8.0,
        period: 9.0,
    };
    model.simulate(&sea, &latching(), &sim).unwrap()
}

#[test]
fn a_large_sea_keeps_every_flywheel_at_or_below_its_limit_and_the_brake_closes_the_balance() {
    let m = model(None);
    let limit = m.thesis.as_ref().unwrap().pto.converters[0]
        .generator
        .max_speed();
    assert_eq!(limit, 160.0);
    let r = large_sea(&m, true);
    let series = r.series.as_ref().unwrap();
    for name in ["flywheel_up_rad_s", "flywheel_down_rad_s"] {
        let top = series
            .column(name)
            .unwrap()
            .iter()
            .fold(0.0f64, |a, v| a.max(*v));
        eprintln!("{name}: at most {top} rad/s");
        // held exactly (its rate is zero while held): rounding only
        assert!(top <= limit * (1.0 + 1e-12), "{name} reached {top} rad/s");
    }
    let s = &r.summary;
    let held = s.time_at_speed_limit_s.unwrap();
    let curtailed = s.curtailed_energy_j.unwrap();
    let account = r.thesis.as_ref().unwrap().account;
    eprintln!(
        "held {held:.1} s, curtailed {:.1} MJ in the window ({:.1} MJ over the run), residual {:.2e}",
        curtailed / 1e6,
        account.curtailed / 1e6,
        s.energy_residual
    );
    assert!(held > 10.0, "the limit binds at H 8 m (held {held} s)");
    assert!(curtailed > 0.0 && account.curtailed >= curtailed);
    // The balance closes with the curtailed energy, to the integration's 1e-4 ...
    assert!(s.energy_residual < 1e-4, "residual {:e}", s.energy_residual);
    assert!(account.residual().abs() < 1e-4 * s.energy.pto);
    // ... and not without it (it is a large share of the PTO's energy here).
    assert!((account.residual() + account.curtailed).abs() > 0.1 * s.energy.pto);
    assert_eq!(s.settled, Some(true), "{:?}", s.power_halves_w);
}

#[test]
fn a_run_whose_flywheel_runs_away_is_flagged_as_not_settled() {
    // Without a speed limit the down flywheel gains speed for the whole run at H 8 m, T 9 s
    // while its generator draws a constant rated power: the halves' powers agree, the stored
    // energy does not stay put.
    let r = large_sea(&model(Some(f64::INFINITY)), false);
    let s = &r.summary;
    eprintln!(
        "halves {:?} W mechanical, {:?} W absorbed, stored drift {:?}",
        s.power_halves_w, s.absorbed_halves_w, s.stored_drift
    );
    assert_eq!(s.settled, Some(false));
    assert!(s.stored_drift.unwrap() > wecstudy::simulation::run::SETTLE_TOLERANCE);
    // the design wave settles, with and without the limit
    let sim = SimulationConfig {
        duration_s: 400.0,
        transient_s: 200.0,
        keep_series: false,
        ..Default::default()
    };
    let design = SeaState::Regular {
        height: 2.26,
        period: 8.0,
    };
    for speed in [None, Some(f64::INFINITY)] {
        let r = model(speed).simulate(&design, &latching(), &sim).unwrap();
        assert_eq!(r.summary.settled, Some(true), "{:?}", r.summary);
    }
}

/// The numbers after each `label` in `line` (the first after each).
fn number_after(line: &str, label: &str) -> f64 {
    let i = line
        .find(label)
        .unwrap_or_else(|| panic!("no {label} in {line}"));
    line[i + label.len()..]
        .split_whitespace()
        .next()
        .and_then(|w| w.trim_end_matches([';', ',', '(']).parse().ok())
        .unwrap_or_else(|| panic!("no number after {label} in {line}"))
}

#[test]
fn the_printed_energy_terms_sum_to_the_work_of_the_waves_within_the_residual() {
    // Without the limit H 8 m retightens the slack wire 88 times: 158 MJ of impact losses,
    // which the printed line left out.
    let study = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/studies/north_sea_thesis_pto.toml"
    );
    for limit in ["inf", "160.0"] {
        let out = Command::new(BIN)
            .args([
                "simulate",
                study,
                "--height",
                "8",
                "--period",
                "9",
                "--strategy",
                "latch_threshold",
                "--param",
                &format!("device.pto.generator.max_speed_rad_s={limit}"),
            ])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8_lossy(&out.stdout);
        let line = text
            .lines()
            .find(|l| l.starts_with("energy "))
            .unwrap_or_else(|| panic!("no energy line in {text}"));
        let split = text
            .lines()
            .find(|l| l.trim_start().starts_with("W_pto = "))
            .unwrap_or_else(|| panic!("no W_pto line in {text}"));
        eprintln!("{line}\n{split}");
        let n = |l: &str| number_after(line, l);
        let terms = ["ΔE", "W_rad", "W_drag", "W_pto", "W_impact", "of W_pto ("].map(n);
        let w_exc = n("W_exc");
        let sum: f64 = terms.iter().sum();
        // printed to 4–5 significant digits: each term rounds by at most 5e-5 of itself
        let rounding: f64 = 5e-5 * (w_exc + terms.iter().map(|t| t.abs()).sum::<f64>());
        assert!(
            (w_exc - sum).abs() <= rounding,
            "{w_exc} vs {sum} (± {rounding})"
        );
        let w_impact = terms[4];
        if limit == "inf" {
            assert!(w_impact > 100.0 * rounding, "W_impact {w_impact}");
        }
        // the PTO term's parts, as printed
        let m = |l: &str| number_after(split, l);
        let parts = m("shafts") + m("friction") + m("damping") + m("(curtailed)");
        assert!(
            (parts - terms[3]).abs() <= 5e-5 * (parts + terms[3]),
            "{parts} vs {}",
            terms[3]
        );
        let impacts = m("retightening") + m("latching");
        assert!((impacts - w_impact).abs() <= 5e-4 * w_impact.abs().max(1.0));
    }
}

/// Fig. 4.3 in the large wave shows the limit binding: time at the limit and curtailed energy
/// reported, the scaled flywheel speeds never past the limit line the figure draws, and the
/// brake's curve positive only where a flywheel sits at the limit.
#[test]
fn fig_4_3_in_a_large_wave_shows_the_flywheels_held_at_the_speed_limit() {
    use wecstudy::reproduce::{Context, Options, heave};
    let r = heave::fig_4_3_large(&Options { quick: false }, &Context::default()).unwrap();
    let d = &r.record;
    eprintln!("{}", r.headline);
    assert!(d.time_at_speed_limit_s > 1.0, "{}", r.headline);
    assert!(d.curtailed_energy_j > 1e6, "{}", r.headline);
    let limit = d.speed_limit;
    let fw: Vec<&Vec<f64>> = d.flywheels.iter().map(|(_, v)| v).collect();
    for (k, &p) in d.brake_kw.iter().enumerate() {
        let top = fw.iter().map(|v| v[k].abs()).fold(0.0, f64::max);
        assert!(
            top <= limit * (1.0 + 1e-9),
            "t {}: {top} m/s past {limit}",
            d.t[k]
        );
        assert!(p >= 0.0, "t {}: the brake gives {p} kW", d.t[k]);
        if p > 1.0 {
            assert!(
                top > limit * (1.0 - 1e-6),
                "t {}: braking below the limit",
                d.t[k]
            );
        }
    }
    assert!(
        r.headline.contains("settled") && !r.headline.contains("NOT"),
        "{}",
        r.headline
    );
}
