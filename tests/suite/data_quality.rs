//! Data quality on load and before a radiation fit: the Haskind relation of heave, damping
//! that is not physical, and fits too poor to stand for the data.

use crate::common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use wecstudy::hydro::{Dof, HydroData, LoadOptions, checks};
use wecstudy::radiation::{FitOptions, MIN_R2, fit};

fn haskind(h: &HydroData) -> &wecstudy::hydro::Check {
    h.checks
        .iter()
        .find(|c| c.name == "Haskind relation, heave")
        .expect("the Haskind check is run on load")
}

/// The worst |B₃₃ − B₃₃ᴴ| / max B₃₃ over the frequencies where B₃₃ ≥ 0.
fn haskind_deviation(h: &HydroData) -> f64 {
    let k = h.dof_index(Dof::Heave).unwrap();
    let hk = checks::haskind_heave_damping(h, k);
    let peak = h.damping.iter().map(|m| m[(k, k)]).fold(0.0, f64::max);
    h.damping
        .iter()
        .zip(&hk)
        .filter(|(m, _)| m[(k, k)] >= 0.0)
        .map(|(m, b)| (m[(k, k)] - b).abs() / peak)
        .fold(0.0, f64::max)
}

#[test]
fn haskind_relation_holds_on_the_wamit_sphere_at_50_m_and_the_deep_water_builtin_buoy() {
    let b = HydroData::builtin().unwrap();
    assert_eq!(b.depth, Some(f64::INFINITY).filter(|d| d.is_finite()));
    let mut cases = vec![("builtin (deep water)", b)];
    if let Some(d) = common::shared_data() {
        let s = d.join("wamit/sphere_r5_h50");
        let out = HydroData::load(
            &s.join("sphere.out").display().to_string(),
            &Default::default(),
        )
        .unwrap();
        assert_eq!(out.depth, Some(50.0));
        cases.push(("WAMIT sphere .out (50 m)", out));
        let numeric = HydroData::load(
            &s.join("sphere.1").display().to_string(),
            &LoadOptions {
                depth: Some(50.0),
                ..Default::default()
            },
        )
        .unwrap();
        cases.push(("WAMIT sphere .1 with --depth 50", numeric));
        let capy = HydroData::load(
            &d.join("capytaine/sphere_r5_h50/sphere_hydrodynamics.nc")
                .display()
                .to_string(),
            &Default::default(),
        )
        .unwrap();
        cases.push(("Capytaine sphere (50 m)", capy));
    }
    for (what, h) in &cases {
        let c = haskind(h);
        let dev = haskind_deviation(h);
        eprintln!("{what}: {:.3} % — {}", 100.0 * dev, c.detail);
        assert!(
            c.passed && dev <= checks::HASKIND_TOL,
            "{what}: {}",
            c.detail
        );
        assert!(c.detail.contains("at ω = "), "{what}: {}", c.detail);
    }
}

#[test]
fn haskind_check_fails_on_scaled_damping_and_on_the_wrong_depth() {
    let mut h = HydroData::builtin().unwrap();
    let k = h.dof_index(Dof::Heave).unwrap();
    for m in &mut h.damping {
        m[(k, k)] *= 1.1; // 10 % too much damping
    }
    h.checks.clear();
    checks::run(&mut h).unwrap();
    let c = haskind(&h);
    assert!(!c.passed && !c.fatal, "{}", c.detail);
    let Some(d) = common::shared_data() else {
        return;
    };
    // The 50-m sphere read from numeric files (which carry no depth) as deep water.
    let deep = HydroData::load(
        &d.join("wamit/sphere_r5_h50/sphere.1").display().to_string(),
        &Default::default(),
    )
    .unwrap();
    assert_eq!(deep.depth, None);
    assert!(!haskind(&deep).passed, "{}", haskind(&deep).detail);
}

/// The shared sphere's numeric files copied to `dir` with B₃₃ negated at the periods where
/// `negate(index of the period)` holds; returns the `.1` path.
fn negated_sphere(d: &Path, dir: &Path, negate: impl Fn(usize) -> bool) -> String {
    let s = d.join("wamit/sphere_r5_h50");
    for ext in ["3", "hst"] {
        std::fs::copy(
            s.join(format!("sphere.{ext}")),
            dir.join(format!("sphere.{ext}")),
        )
        .unwrap();
    }
    let one = std::fs::read_to_string(s.join("sphere.1")).unwrap();
    let mut periods: Vec<String> = Vec::new();
    let lines: Vec<String> = one
        .lines()
        .map(|l| {
            let t: Vec<&str> = l.split_whitespace().collect();
            if t.len() == 5 && t[1] == "3" && t[2] == "3" {
                if !periods.iter().any(|p| p == t[0]) {
                    periods.push(t[0].to_string());
                }
                if negate(periods.len() - 1) {
                    let b: f64 = t[4].parse().unwrap();
                    return format!(" {} 3 3 {} {:.6E}", t[0], t[3], -b);
                }
            }
            l.to_string()
        })
        .collect();
    assert!(periods.len() > 400);
    let p = dir.join("sphere.1");
    std::fs::write(&p, lines.join("\n") + "\n").unwrap();
    p.display().to_string()
}

/// Runs the CLI with a time limit: (exit success, stderr); a run past the limit is a failure.
fn run_limited(args: &[&str], limit: Duration) -> (bool, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_wecstudy"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    loop {
        if let Some(st) = child.try_wait().unwrap() {
            let mut err = String::new();
            std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
            return (st.success(), err);
        }
        if t0.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "`wecstudy {}` still running after {limit:?}",
                args.join(" ")
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn negative_damping_everywhere_is_refused_by_fit_and_simulate_without_hanging() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let dir = common::temp_dir("quality-negb-all");
    let one = negated_sphere(&d, &dir, |_| true);
    let h = HydroData::load(&one, &Default::default())
        .unwrap()
        .select_dofs(&[Dof::Heave])
        .unwrap();
    let e = fit(&h, &FitOptions::default()).unwrap_err().to_string();
    assert!(e.contains("/sphere: ") && e.contains("not physical"), "{e}");
    // The CLI paths that fit, each under a limit far above a normal fit's time.
    let (ok, err) = run_limited(&["fit", &one], Duration::from_secs(120));
    assert!(
        !ok && err.contains("/sphere: ") && err.contains("not physical"),
        "{err}"
    );
    let study = dir.join("neg.toml");
    std::fs::write(
        &study,
        format!(
            "[study]\nname = \"neg\"\noutput_dir = \"{}\"\ncharacteristic_width_m = 10.0\n[device]\nhydro = \"{one}\"\nmass_kg = 1.0e5\n[waves]\nseeds = [1]\n[[grid]]\nname = \"r\"\nkind = \"regular\"\nheight_m = [1.0]\nperiod_s = [8.0]\n[[strategy]]\nname = \"none\"\nkind = \"none\"\n",
            dir.display()
        ),
    )
    .unwrap();
    let (ok, err) = run_limited(
        &[
            "simulate",
            &study.display().to_string(),
            "--height",
            "1",
            "--period",
            "8",
        ],
        Duration::from_secs(120),
    );
    assert!(!ok && err.contains("not physical"), "{err}");
}

#[test]
fn negative_damping_at_most_frequencies_is_refused_not_fitted_with_a_certificate() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let dir = common::temp_dir("quality-negb-most");
    // 80 % of the periods negated: what used to give R² −0.002 and "passivity: certified".
    let one = negated_sphere(&d, &dir, |k| k % 5 != 0);
    let h = HydroData::load(&one, &Default::default())
        .unwrap()
        .select_dofs(&[Dof::Heave])
        .unwrap();
    for order in [None, Some(2)] {
        let e = fit(
            &h,
            &FitOptions {
                order,
                ..FitOptions::default()
            },
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("/sphere: ") && e.contains("not physical"), "{e}");
    }
}

#[test]
fn a_fit_below_the_r2_floor_is_an_error_not_a_model() {
    // Positive damping that no kernel of 2 states can follow: B alternating between its
    // peak and a tenth of it, from one frequency to the next.
    let mut h = HydroData::builtin()
        .unwrap()
        .select_dofs(&[Dof::Heave])
        .unwrap();
    let peak = h.damping.iter().map(|m| m[(0, 0)]).fold(0.0, f64::max);
    for (i, m) in h.damping.iter_mut().enumerate() {
        m[(0, 0)] = if i % 2 == 0 { peak } else { 0.1 * peak };
    }
    let e = fit(
        &h,
        &FitOptions {
            order: Some(2),
            ..FitOptions::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("below the floor") && e.contains(&MIN_R2.to_string()),
        "{e}"
    );
    // The real data at the same order is above it.
    let good = HydroData::builtin()
        .unwrap()
        .select_dofs(&[Dof::Heave])
        .unwrap();
    let f = fit(
        &good,
        &FitOptions {
            order: Some(2),
            ..FitOptions::default()
        },
    )
    .unwrap();
    assert!(f.pairs[0].r2_b >= MIN_R2);
}

#[test]
fn default_drag_areas_are_the_waterplane_of_the_users_body_not_the_builtin_hull() {
    use wecstudy::simulation::config::DeviceConfig;
    let Some(d) = common::shared_data() else {
        return;
    };
    let src = d
        .join("wamit/sphere_r5_h50/sphere.out")
        .display()
        .to_string();
    let h = HydroData::load(&src, &Default::default()).unwrap();
    let dev = DeviceConfig {
        hydro: src.clone(),
        ..DeviceConfig::default()
    };
    // A hemisphere of radius 5 m: waterplane π·25 m² (C33/(ρg) reproduces it to the mesh).
    let (s, from) = dev.drag.area(Dof::Heave, &h).unwrap();
    assert!(
        (s / (std::f64::consts::PI * 25.0) - 1.0).abs() < 0.01,
        "{s}"
    );
    assert!(from.contains("C33"), "{from}");
    let line = dev
        .drag
        .describe(&h.select_dofs(&[Dof::Heave]).unwrap())
        .unwrap();
    assert!(
        line.contains("heave C_D 0.2") && line.contains("C33"),
        "{line}"
    );
    // The built-in hull's own areas are not used for another body.
    let builtin = HydroData::builtin().unwrap();
    let (sb, _) = dev.drag.area(Dof::Heave, &builtin).unwrap();
    assert!((sb - std::f64::consts::PI * 16.0).abs() < 1e-9);
    assert!((s - sb).abs() > 20.0);
    // Surge: the hemisphere's submerged half-disc π·25/2, said to be an assumption.
    let (ss, from) = dev.drag.area(Dof::Surge, &h).unwrap();
    assert!(
        (ss / s - 0.5).abs() < 1e-12 && from.contains("hemisphere"),
        "{from}"
    );
}
