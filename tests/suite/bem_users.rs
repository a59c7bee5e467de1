//! BEM data as users have it (issue 25): no silent misreads (ρ of a WAMIT 7 report, the first
//! column of HAMS's output), a radiation fit checked where it is used, one body out of
//! several, headings, a frequency cut-off, a body without heave restoring.

use std::path::{Path, PathBuf};

use wecstudy::control::Strategy;
use wecstudy::hydro::{Dof, HydroData, LoadOptions, checks};
use wecstudy::radiation::{FitOptions, fit};
use wecstudy::simulation::config::{DeviceConfig, DragConfig, PerDof, SimulationConfig};
use wecstudy::simulation::frequency_domain::FrequencyDomain;
use wecstudy::simulation::{Model, fit_check, prepare_hydro};
use wecstudy::waves::SeaState;

use crate::common::{shared_data, temp_dir};

const CORPOWER_1: &str = include_str!("../../src/hydro/builtin/corpower.1");
const CORPOWER_3: &str = include_str!("../../src/hydro/builtin/corpower.3");
const CORPOWER_HST: &str = include_str!("../../src/hydro/builtin/corpower.hst");

fn no_drag() -> DragConfig {
    DragConfig {
        cd: PerDof::default(),
        area_m2: PerDof::default(),
    }
}

/// A heave-only device on `source` with the displaced mass (or the data's mass matrix).
fn device_on(source: &str, h: &HydroData) -> DeviceConfig {
    let k = h.dof_index(Dof::Heave).expect("heave");
    let m = h
        .displaced_volume
        .map(|v| h.rho * v)
        .or(h.mass_matrix.as_ref().map(|m| m[(k, k)]))
        .expect("a mass");
    DeviceConfig {
        hydro: source.to_string(),
        mass_kg: m,
        drag: no_drag(),
        ..Default::default()
    }
}

// ---------------------------------------------------------------- silent misreads

#[test]
fn a_wamit_report_stating_water_density_1000_is_read_at_1000() {
    let Some(dir) = shared_data() else { return };
    let src = dir
        .join("wamit/monopile/monopile.out")
        .display()
        .to_string();
    let h = HydroData::load(&src, &LoadOptions::default()).unwrap();
    assert_eq!(h.rho, 1000.0, "read at {} kg/m³", h.rho);
    assert_eq!(h.g, 9.80665);
    let stated = h
        .checks
        .iter()
        .find(|c| c.name == checks::RHO_FROM_SOURCE)
        .expect("the check naming where ρ came from");
    assert!(
        stated.detail.contains("monopile.out:240"),
        "{}",
        stated.detail
    );
    assert!(!h.checks.iter().any(|c| c.name == checks::RHO_ASSUMED));
    // A ρ that contradicts the report is refused, naming the field and the line.
    let e = HydroData::load(
        &src,
        &LoadOptions {
            rho: Some(1025.0),
            ..LoadOptions::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("rho") && e.contains(":240"), "{e}");
    // What `wecstudy hydro` prints: the density, not "not in the source".
    let s = wecstudy::cli::hydro::summary(&h, Some(1e6), false).unwrap();
    assert!(s.contains("water density   1000 kg/m³\n"), "{s}");
}

#[test]
fn a_wamit_report_without_a_density_says_it_was_assumed() {
    let Some(dir) = shared_data() else { return };
    let src = dir
        .join("wamit/sphere_r5_h50/sphere.out")
        .display()
        .to_string();
    let h = HydroData::load(&src, &LoadOptions::default()).unwrap();
    assert_eq!(h.rho, 1025.0);
    assert!(h.checks.iter().any(|c| c.name == checks::RHO_ASSUMED));
}

#[test]
fn hams_wave_number_output_is_read_as_wave_numbers_by_its_control_file() {
    let Some(dir) = shared_data() else { return };
    let stem = dir.join("hams/hywind_spar/Output/Wamit_format/Buoy");
    let h = HydroData::load(&stem.display().to_string(), &LoadOptions::default()).unwrap();
    // Output_frequency_type 2, Waterdepth −1: k = 0.75 and 1.5 rad/m in deep water, ω = √(g k).
    let want = [(9.81f64 * 0.75).sqrt(), (9.81f64 * 1.5).sqrt()];
    assert_eq!(h.omega.len(), 2);
    for (w, x) in h.omega.iter().zip(want) {
        assert!((w - x).abs() < 1e-9 * x, "ω = {w} rad/s, expected {x}");
    }
    assert_eq!(h.depth, None, "Waterdepth -1 is deep water");
    // The Haskind relation, which flagged the misread at 853 %, now holds to its tolerance.
    let hk = h
        .checks
        .iter()
        .find(|c| c.name == "Haskind relation, heave")
        .expect("Haskind check");
    assert!(hk.passed, "{}", hk.detail);
    // The same files without their control file cannot be told apart: refused.
    let tmp = temp_dir("hams-no-control").join("Output/Wamit_format");
    std::fs::create_dir_all(&tmp).unwrap();
    for ext in ["1", "3", "hst"] {
        std::fs::copy(stem.with_extension(ext), tmp.join(format!("Buoy.{ext}"))).unwrap();
    }
    let e = HydroData::load(
        &tmp.join("Buoy").display().to_string(),
        &LoadOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("ControlFile.in") && e.contains("Output_frequency_type"),
        "{e}"
    );
}

// ---------------------------------------------------------------- the fit where it is used

/// The regular-wave power of the optimal damper at ω, time domain (through the fit) and
/// frequency domain (on the data), W per (1 m amplitude)².
fn td_and_fd(model: &Model, w: f64) -> (f64, f64) {
    let fd = model.frequency_domain().unwrap();
    let b = fd.optimal_damping(w, 0.0).unwrap();
    let p_fd = fd.power_regular(w, 0.05, b, 0.0).unwrap();
    let t = std::f64::consts::TAU / w;
    let cfg = SimulationConfig {
        duration_s: 60.0 * t + 200.0,
        transient_s: 200.0,
        ramp_s: 20.0,
        rtol: 1e-7,
        atol: 1e-9,
        keep_series: false,
        ..Default::default()
    };
    let r = model
        .simulate(
            &SeaState::Regular {
                height: 0.1,
                period: t,
            },
            &Strategy::LinearDamping {
                damping_n_s_per_m: b,
            },
            &cfg,
        )
        .unwrap();
    (r.summary.mean_power_mech_w, p_fd)
}

#[test]
fn the_lightly_damped_coer_float_is_fitted_within_tolerance_where_it_runs() {
    let Some(dir) = shared_data() else { return };
    let src = dir.join("nemoh/v2.3/coer_comp").display().to_string();
    let h = HydroData::load(&src, &LoadOptions::default()).unwrap();
    let dev = device_on(&src, &h);
    let hh = prepare_hydro(&dev, &h).unwrap();
    let body = dev.body(&hh).unwrap();
    let wn = (body.stiffness[(0, 0)] / body.inertia[(0, 0)]).sqrt();
    // The default fit, R² ≥ 0.9999, is off at the resonance by more than the tolerance: the
    // case of the issue (the check catches it).
    let plain = fit(&hh, &FitOptions::default()).unwrap();
    let c0 = fit_check::check(&body, &hh, &plain, (0.6 * wn, 1.6 * wn), 0.0, 0.01).unwrap();
    assert!(!c0.passed(), "{}", c0.describe());
    // A model checked on that band is refitted until within 1 %, and what a time-domain run
    // absorbs at 0.6, 1 and 1.6 ω_N is then within 1 % (+ integration error) of the
    // frequency-domain power on the data.
    let model = Model::new(
        &DeviceConfig {
            radiation: wecstudy::simulation::config::RadiationConfig {
                check_band_rad_s: Some([0.6 * wn, 1.6 * wn]),
                ..Default::default()
            },
            ..dev.clone()
        },
        &h,
    )
    .unwrap();
    let c = &model.fit_check;
    assert!(c.passed(), "{}", c.describe());
    assert!(model.warnings().is_empty(), "{:?}", model.warnings());
    for s in [0.6, 1.0, 1.6] {
        let (td, fd) = td_and_fd(&model, s * wn);
        let err = td / fd - 1.0;
        let predicted = c
            .points
            .iter()
            .min_by(|a, b| {
                (a.omega - s * wn)
                    .abs()
                    .total_cmp(&(b.omega - s * wn).abs())
            })
            .unwrap();
        assert!(
            err.abs() < 0.012,
            "{s} ω_N: time domain {td:.4e} W, frequency domain {fd:.4e} W ({:+.2} %)",
            100.0 * err
        );
        // The check predicts the run: its error at that frequency is the run's, to the
        // integration error.
        assert!(
            (err - predicted.power_error).abs() < 0.003,
            "{s} ω_N: run {:+.3} %, check {:+.3} % at {:.4} rad/s",
            100.0 * err,
            100.0 * predicted.power_error,
            predicted.omega
        );
    }
}

#[test]
fn a_fixed_order_that_misses_the_band_is_warned_naming_frequency_and_error() {
    let Some(dir) = shared_data() else { return };
    let src = dir.join("nemoh/v2.3/coer_comp").display().to_string();
    let h = HydroData::load(&src, &LoadOptions::default()).unwrap();
    let mut dev = device_on(&src, &h);
    dev.radiation.order = wecstudy::simulation::config::FitOrder::Fixed(2);
    let model = Model::new(&dev, &h).unwrap();
    let c = &model.fit_check;
    assert!(!c.passed(), "{}", c.describe());
    let w = model.warnings();
    let text = w.join("\n");
    assert!(
        text.contains(&format!("{:.4} rad/s", c.worst.omega))
            && text.contains(&format!("{:+.2} %", 100.0 * c.worst.power_error)),
        "{text}"
    );
    // And the run shows the error the warning names (within the integration error).
    let (td, fd) = td_and_fd(&model, c.worst.omega);
    let err = td / fd - 1.0;
    assert!(
        (err - c.worst.power_error).abs() < 0.01 * c.worst.power_error.abs().max(0.3),
        "run {:+.2} %, warned {:+.2} %",
        100.0 * err,
        100.0 * c.worst.power_error
    );
}

/// The built-in buoy's files with B₃₃ made negative (−10 % of its peak) at the two highest
/// frequencies, as an irregular frequency does: in a temporary folder, stem returned.
fn builtin_with_negative_damping_at_the_top() -> PathBuf {
    let dir = temp_dir("negative-top");
    let lines: Vec<&str> = CORPOWER_1.lines().collect();
    let per_of = |l: &str| {
        l.split_whitespace()
            .next()
            .and_then(|t| t.parse::<f64>().ok())
    };
    let mut pers: Vec<f64> = lines
        .iter()
        .filter_map(|l| per_of(l))
        .filter(|p| *p > 0.0)
        .collect();
    pers.sort_by(f64::total_cmp);
    pers.dedup();
    let top = [pers[0], pers[1]];
    let peak = lines
        .iter()
        .filter_map(|l| {
            let t: Vec<&str> = l.split_whitespace().collect();
            (t.len() == 5 && t[1] == "3" && t[2] == "3").then(|| t[4].parse::<f64>().unwrap())
        })
        .fold(0.0, f64::max);
    let out: Vec<String> = lines
        .iter()
        .map(|l| {
            let t: Vec<&str> = l.split_whitespace().collect();
            if t.len() == 5 && t[1] == "3" && t[2] == "3" && top.contains(&per_of(l).unwrap()) {
                format!("{} 3 3 {} {:e}", t[0], t[3], -0.1 * peak)
            } else {
                l.to_string()
            }
        })
        .collect();
    std::fs::write(dir.join("buoy.1"), out.join("\n") + "\n").unwrap();
    std::fs::write(dir.join("buoy.3"), CORPOWER_3).unwrap();
    std::fs::write(dir.join("buoy.hst"), CORPOWER_HST).unwrap();
    dir.join("buoy")
}

#[test]
fn a_cut_off_fits_data_whose_top_frequencies_are_not_physical() {
    let stem = builtin_with_negative_damping_at_the_top()
        .display()
        .to_string();
    let h = HydroData::load(&stem, &LoadOptions::default()).unwrap();
    let heave = h.select_dofs(&[Dof::Heave]).unwrap();
    let e = fit(&heave, &FitOptions::default()).unwrap_err().to_string();
    assert!(e.contains("negative"), "{e}");
    let n = heave.omega.len();
    let cut = 0.5 * (heave.omega[n - 3] + heave.omega[n - 2]);
    let rf = fit(
        &heave,
        &FitOptions {
            omega_max: Some(cut),
            ..FitOptions::default()
        },
    )
    .unwrap();
    let p = &rf.pairs[0];
    assert_eq!(p.data.omega.len(), n - 2);
    assert!(p.r2_b.min(p.r2_a) >= 0.9999, "R² {} {}", p.r2_a, p.r2_b);
    // The same through the device's setting, and the model runs within its power check.
    let mut dev = DeviceConfig {
        hydro: stem,
        ..DeviceConfig::default()
    };
    dev.radiation.omega_max_rad_s = Some(cut);
    let model = Model::load(&dev).unwrap();
    assert!(model.fit_check.passed(), "{}", model.fit_check.describe());
    // Past the data: refused, naming the field.
    dev.radiation.omega_max_rad_s = Some(heave.omega[1]);
    let e = Model::load(&dev).unwrap_err().to_string();
    assert!(e.contains("omega_max"), "{e}");
}

#[test]
fn irregular_frequency_spikes_are_named_in_the_check() {
    // The built-in buoy with one interior spike of B₃₃ (+60 % of its peak) inside the band.
    let dir = temp_dir("spike");
    let peak = CORPOWER_1
        .lines()
        .filter_map(|l| {
            let t: Vec<&str> = l.split_whitespace().collect();
            (t.len() == 5 && t[1] == "3" && t[2] == "3").then(|| t[4].parse::<f64>().unwrap())
        })
        .fold(0.0, f64::max);
    let pers: Vec<f64> = {
        let mut p: Vec<f64> = CORPOWER_1
            .lines()
            .filter_map(|l| l.split_whitespace().next()?.parse::<f64>().ok())
            .filter(|p| *p > 0.0)
            .collect();
        p.sort_by(f64::total_cmp);
        p.dedup();
        p
    };
    let h0 = HydroData::builtin().unwrap();
    let tn = h0.heave_natural_period(25_000.0).unwrap();
    // The data period nearest 0.8 T_N (inside the 0.5–2 ω_N band).
    let spike_per = *pers
        .iter()
        .min_by(|a, b| (*a - 0.8 * tn).abs().total_cmp(&(*b - 0.8 * tn).abs()))
        .unwrap();
    let out: Vec<String> = CORPOWER_1
        .lines()
        .map(|l| {
            let t: Vec<&str> = l.split_whitespace().collect();
            if t.len() == 5
                && t[1] == "3"
                && t[2] == "3"
                && t[0].parse::<f64>().ok() == Some(spike_per)
            {
                let b: f64 = t[4].parse().unwrap();
                format!("{} 3 3 {} {:e}", t[0], t[3], b + 0.6 * peak)
            } else {
                l.to_string()
            }
        })
        .collect();
    std::fs::write(dir.join("b.1"), out.join("\n") + "\n").unwrap();
    std::fs::write(dir.join("b.3"), CORPOWER_3).unwrap();
    std::fs::write(dir.join("b.hst"), CORPOWER_HST).unwrap();
    let model = Model::load(&DeviceConfig {
        hydro: dir.join("b").display().to_string(),
        ..DeviceConfig::default()
    })
    .unwrap();
    let c = &model.fit_check;
    let w = std::f64::consts::TAU / spike_per;
    assert!(
        c.spikes.iter().any(|s| (s - w).abs() < 1e-9 * w),
        "{}",
        c.describe()
    );
    assert!(c.describe().contains("irregular-frequency spike"));
}

#[test]
fn fit_prints_the_power_check_of_the_coer_float_within_tolerance() {
    let Some(dir) = shared_data() else { return };
    let src = dir.join("nemoh/v2.3/coer_comp").display().to_string();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_wecstudy"))
        .args(["fit", &src, "--rho", "1000"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let line = text
        .lines()
        .find(|l| l.starts_with("power check"))
        .unwrap_or_else(|| panic!("no power check in:\n{text}"));
    // "optimal-damper power error +0.75 % at …": within the 1 % default tolerance.
    let pct: f64 = line
        .split("power error ")
        .nth(1)
        .and_then(|r| r.split(" %").next())
        .and_then(|x| x.trim().parse().ok())
        .unwrap_or_else(|| panic!("{line}"));
    assert!(pct.abs() <= 1.0, "{line}");
    assert!(!text.contains("warning"), "{text}");
    // A ρ that contradicts NEMOH's 1000 is refused (the run's ρ is the file's).
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_wecstudy"))
        .args(["fit", &src, "--rho", "1025"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("rho"));
}

#[test]
fn a_study_whose_fit_misses_its_cells_says_which_in_its_summary() {
    use wecstudy::study::sweep::CellEvaluator;
    let Some(dir) = shared_data() else { return };
    let src = dir.join("nemoh/v2.3/coer_comp").display().to_string();
    let tmp = temp_dir("study-fit-note");
    let file = tmp.join("coer.toml");
    // The thesis's 2 states, fixed: off at the float's resonance (ρV = 26.8 kg, T_N = 2.25 s).
    std::fs::write(
        &file,
        format!(
            r#"[study]
name = "coer"
output_dir = "{out}"
characteristic_width_m = 2.2

[device]
hydro = "{src}"
mass_kg = 26.81777
[device.radiation]
order = 2
[device.pto]
kind = "ideal"

[waves]
seeds = [1]

[[grid]]
name = "reg"
kind = "regular"
height_m = [0.1]
period_s = [2.25, 3.5]

[[strategy]]
name = "linear_damping"
kind = "linear_damping"
tune = {{ lower = 1.0, upper = 1.0e4, max_evaluations = 10, tolerance = 0.02 }}
"#,
            out = tmp.display(),
            src = src
        ),
    )
    .unwrap();
    let study = wecstudy::study::Study::load(&file).unwrap();
    let ev = wecstudy::study::evaluator::SimulationEvaluator::new(&study).unwrap();
    let c = &ev.model().fit_check;
    assert!(!c.passed(), "{}", c.describe());
    let note = ev.radiation_fit_note(&study).unwrap();
    assert!(note.starts_with("**warning**"), "{note}");
    assert!(note.contains("grid `reg`, T = 2.25 s"), "{note}");
}

// ---------------------------------------------------------------- one body of several

/// The WAMIT hemisphere's numeric files doubled into a two-body run with no coupling: body 2
/// a copy of body 1 (modes 7–12), every coupling zero.
fn two_uncoupled_spheres(dir: &Path) -> PathBuf {
    let sd = dir.to_path_buf();
    let shared = shared_data().expect("checked by the caller");
    let src = shared.join("wamit/sphere_r5_h50/sphere");
    let out = temp_dir("two-spheres");
    let read = |ext: &str| std::fs::read_to_string(src.with_extension(ext)).unwrap();
    let shift = |t: &str, k: usize| -> String {
        let v: usize = t.parse().unwrap();
        (v + k).to_string()
    };
    let mut one = String::new();
    for l in read("1").lines() {
        one.push_str(l);
        one.push('\n');
        let t: Vec<&str> = l.split_whitespace().collect();
        if t.len() >= 4 && t[1].parse::<usize>().is_ok() {
            let mut u: Vec<String> = t.iter().map(|s| s.to_string()).collect();
            u[1] = shift(t[1], 6);
            u[2] = shift(t[2], 6);
            one.push_str(&u.join(" "));
            one.push('\n');
        }
    }
    let mut three = String::new();
    for l in read("3").lines() {
        three.push_str(l);
        three.push('\n');
        let t: Vec<&str> = l.split_whitespace().collect();
        if t.len() == 7 {
            let mut u: Vec<String> = t.iter().map(|s| s.to_string()).collect();
            u[2] = shift(t[2], 6);
            three.push_str(&u.join(" "));
            three.push('\n');
        }
    }
    let mut c = std::collections::BTreeMap::new();
    for l in read("hst").lines() {
        let t: Vec<&str> = l.split_whitespace().collect();
        if t.len() == 3 && t[0].parse::<usize>().is_ok() {
            let (i, j): (usize, usize) = (t[0].parse().unwrap(), t[1].parse().unwrap());
            c.insert((i, j), t[2].to_string());
            c.insert((i + 6, j + 6), t[2].to_string());
        }
    }
    let mut hst = String::new();
    for i in 1..=12 {
        for j in 1..=12 {
            let v = c.get(&(i, j)).cloned().unwrap_or("0.0".into());
            hst.push_str(&format!("{i} {j} {v}\n"));
        }
    }
    std::fs::write(out.join("two.1"), one).unwrap();
    std::fs::write(out.join("two.3"), three).unwrap();
    std::fs::write(out.join("two.hst"), hst).unwrap();
    let _ = sd;
    out.join("two")
}

#[test]
fn one_body_of_an_uncoupled_two_body_run_is_that_body_alone() {
    let Some(dir) = shared_data() else { return };
    let single = HydroData::load(
        &dir.join("wamit/sphere_r5_h50/sphere").display().to_string(),
        &LoadOptions::default(),
    )
    .unwrap();
    let stem = two_uncoupled_spheres(&dir).display().to_string();
    let e = HydroData::load(&stem, &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("2 bodies") && e.contains("device.body"), "{e}");
    for b in ["1", "2"] {
        let h = HydroData::load_body(&stem, &LoadOptions::default(), Some(b)).unwrap();
        assert_eq!(h.dofs, single.dofs);
        assert_eq!(h.omega, single.omega);
        for k in 0..h.omega.len() {
            assert_eq!(h.added_mass[k], single.added_mass[k], "A at ω index {k}");
            assert_eq!(h.damping[k], single.damping[k], "B at ω index {k}");
            assert_eq!(h.excitation[k], single.excitation[k], "F at ω index {k}");
        }
        assert_eq!(h.hydrostatic, single.hydrostatic);
        assert_eq!(h.added_mass_inf, single.added_mass_inf);
        let note = h
            .checks
            .iter()
            .find(|c| c.name == "one body of several")
            .expect("the dropped coupling said");
        assert!(
            note.detail.contains(&format!("body {b} of 2"))
                && note.detail.contains("no damping couples them"),
            "{}",
            note.detail
        );
    }
    let e = HydroData::load_body(&stem, &LoadOptions::default(), Some("3"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("device.body"), "{e}");
}

/// Element (i, j) of a WAMIT `.1` file at period `per` (Ā, B̄).
fn dot1(text: &str, per: f64, i: usize, j: usize) -> (f64, f64) {
    for l in text.lines() {
        let t: Vec<&str> = l.split_whitespace().collect();
        if t.len() == 5
            && t[0].parse::<f64>().ok() == Some(per)
            && t[1] == i.to_string()
            && t[2] == j.to_string()
        {
            return (t[3].parse().unwrap(), t[4].parse().unwrap());
        }
    }
    panic!("no ({i}, {j}) at PER = {per}");
}

#[test]
fn the_rm3_float_and_spar_are_read_one_at_a_time_by_name_or_number() {
    let Some(dir) = shared_data() else { return };
    let out = dir.join("wamit/rm3/rm3.out").display().to_string();
    let e = HydroData::load(&out, &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("2 bodies") && e.contains("`float`") && e.contains("`spar`"),
        "{e}"
    );
    let one = std::fs::read_to_string(dir.join("wamit/rm3/rm3.1")).unwrap();
    let rho = 1025.0;
    for (name, number, offset, volume) in [("float", "1", 0, 725.834), ("spar", "2", 6, 886.691)] {
        let by_name = HydroData::load_body(&out, &LoadOptions::default(), Some(name)).unwrap();
        let by_number = HydroData::load_body(&out, &LoadOptions::default(), Some(number)).unwrap();
        assert_eq!(by_name.damping, by_number.damping);
        assert_eq!(by_name.dofs.len(), 6);
        assert_eq!(by_name.displaced_volume, Some(volume));
        let numeric = HydroData::load_body(
            &dir.join("wamit/rm3/rm3").display().to_string(),
            &LoadOptions::default(),
            Some(number),
        )
        .unwrap();
        // Heave of this body: the .1 file's (3 + offset, 3 + offset), dimensionalised.
        let k = by_name.dof_index(Dof::Heave).unwrap();
        let w = numeric.omega[numeric.omega.len() / 2];
        let per = std::f64::consts::TAU / w;
        let per_txt: f64 = format!("{per:.6E}").parse().unwrap();
        let (a, b) = dot1(&one, per_txt, 3 + offset, 3 + offset);
        let kk = numeric.omega.len() / 2;
        let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
        assert!(rel(numeric.added_mass[kk][(k, k)], rho * a) < 1e-6);
        assert!(rel(numeric.damping[kk][(k, k)], rho * w * b) < 1e-6);
        // The report and the numeric files agree on the body's hydrostatics.
        assert!(rel(numeric.hydrostatic[(k, k)], by_name.hydrostatic[(k, k)]) < 1e-3);
        let note = by_name
            .checks
            .iter()
            .find(|c| c.name == "one body of several")
            .unwrap();
        assert!(
            note.detail.contains(&format!("`{name}` of 2")),
            "{}",
            note.detail
        );
    }
}

// ---------------------------------------------------------------- headings

/// The built-in buoy with a second heading, 30°, whose excitation is 0.8 times the 0° one
/// with a phase of 0.5 rad: in a temporary folder, stem returned.
fn builtin_with_a_second_heading() -> PathBuf {
    let dir = temp_dir("heading");
    let mut three = String::new();
    for l in CORPOWER_3.lines() {
        three.push_str(l);
        three.push('\n');
    }
    for l in CORPOWER_3.lines().skip(1) {
        let t: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
        let x =
            num_complex::Complex64::new(t[5], t[6]) * num_complex::Complex64::from_polar(0.8, 0.5);
        three.push_str(&format!(
            "{:e} 30.0 {} {:e} {:e} {:e} {:e}\n",
            t[0],
            t[2] as usize,
            x.norm(),
            x.arg().to_degrees(),
            x.re,
            x.im
        ));
    }
    std::fs::write(dir.join("b.1"), CORPOWER_1).unwrap();
    std::fs::write(dir.join("b.3"), three).unwrap();
    std::fs::write(dir.join("b.hst"), CORPOWER_HST).unwrap();
    dir.join("b")
}

#[test]
fn a_run_at_heading_30_matches_the_frequency_domain_solution_at_30() {
    let stem = builtin_with_a_second_heading().display().to_string();
    let dev = |heading_deg: f64| DeviceConfig {
        hydro: stem.clone(),
        heading_deg,
        drag: no_drag(),
        ..DeviceConfig::default()
    };
    let m30 = Model::load(&dev(30.0)).unwrap();
    let m0 = Model::load(&dev(0.0)).unwrap();
    assert_eq!(m30.hydro.heading_deg, 30.0);
    let w = std::f64::consts::TAU / 7.0;
    let (td30, fd30) = td_and_fd(&m30, w);
    let (td0, _) = td_and_fd(&m0, w);
    assert!(
        (td30 / fd30 - 1.0).abs() < 2e-3,
        "heading 30°: time domain {td30:.5e} W, frequency domain {fd30:.5e} W"
    );
    // The 30° excitation is 0.8 times the 0° one: 0.64 times the power.
    assert!((td30 / td0 - 0.64).abs() < 2e-3, "ratio {}", td30 / td0);
    // A heading the data do not have is refused, listing those they have.
    let e = Model::load(&dev(45.0)).unwrap_err().to_string();
    assert!(e.contains("45") && e.contains("30"), "{e}");
    // The FD model built on the same data and heading agrees with the model's own.
    let fd = FrequencyDomain::new(&dev(30.0), &m30.hydro).unwrap();
    let b = fd.optimal_damping(w, 0.0).unwrap();
    assert!((fd.power_regular(w, 0.05, b, 0.0).unwrap() / fd30 - 1.0).abs() < 1e-12);
}

// ---------------------------------------------------------------- a body without restoring

#[test]
fn hydro_prints_the_summary_of_a_body_without_heave_restoring() {
    let mut h = HydroData::builtin().unwrap();
    let k = h.dof_index(Dof::Heave).unwrap();
    h.hydrostatic[(k, k)] = 0.0;
    let s = wecstudy::cli::hydro::summary(&h, None, false).unwrap();
    assert!(s.contains("heave T_N       n/a"), "{s}");
    assert!(s.contains("Checks:"), "{s}");
}
