//! Hydrodynamic database readers: WAMIT `.out` and numeric files, Capytaine NetCDF,
//! the physics of the shared hemisphere, and errors on malformed input.

use crate::common;
use crate::wamit_numeric::{Files, fe, load_err, synthetic, write};

use std::f64::consts::PI;
use std::path::Path;

use nalgebra::DMatrix;
use num_complex::Complex64;
use wecstudy::hydro::{Dof, HydroData, LoadOptions, wamit};

fn rho1000() -> LoadOptions {
    LoadOptions {
        rho: Some(1000.0),
        ..LoadOptions::default()
    }
}

fn sphere_dir(d: &Path) -> String {
    d.join("wamit/sphere_r5_h50").display().to_string()
}

/// max_ω |x(ω) − y(ω)| / max_ω |y(ω)| for one matrix element.
fn rel_series(x: &[DMatrix<f64>], y: &[DMatrix<f64>], i: usize, j: usize) -> f64 {
    let peak = y.iter().map(|m| m[(i, j)].abs()).fold(0.0, f64::max);
    x.iter()
        .zip(y)
        .map(|(a, b)| (a[(i, j)] - b[(i, j)]).abs())
        .fold(0.0, f64::max)
        / peak
}

#[test]
fn out_report_and_numeric_files_give_the_same_dimensional_coefficients() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let dir = sphere_dir(&d);
    let out = HydroData::load(&format!("{dir}/sphere.out"), &rho1000()).unwrap();
    let num = HydroData::load(&format!("{dir}/sphere.1"), &rho1000()).unwrap();
    assert_eq!(out.dofs, Dof::ALL.to_vec());
    assert_eq!(out.dofs, num.dofs);
    assert_eq!(out.omega.len(), 420);
    assert_eq!(num.omega.len(), 420);
    for (a, b) in out.omega.iter().zip(&num.omega) {
        assert!((a - b).abs() <= 1e-9 * b, "ω {a} vs {b}");
    }
    // Both print 7 significant digits of the same numbers: agreement to 1e-6 of each element's peak.
    for i in 0..6 {
        for j in 0..6 {
            assert!(
                rel_series(&out.added_mass, &num.added_mass, i, j) < 1e-6,
                "A{i}{j}"
            );
            assert!(
                rel_series(&out.damping, &num.damping, i, j) < 1e-6,
                "B{i}{j}"
            );
        }
    }
    // The .out rounds the excitation phase to whole degrees: |ΔX| ≤ |X| sin(0.5°) (+ print rounding).
    for (xo, xn) in out.excitation.iter().zip(&num.excitation) {
        for k in 0..6 {
            let tol =
                xn[k].norm() * (0.5f64.to_radians()).sin() * 1.0001 + 1e-6 * xn[k].norm() + 1e-9;
            assert!(
                (xo[k] - xn[k]).norm() <= tol,
                "X{k}: {} vs {}",
                xo[k],
                xn[k]
            );
        }
    }
    // The .out prints C to 5 significant digits.
    let k = out.dof_index(Dof::Heave).unwrap();
    let c_rel = (out.hydrostatic[(k, k)] - num.hydrostatic[(k, k)]).abs() / num.hydrostatic[(k, k)];
    assert!(c_rel < 1e-4, "C33 {c_rel}");
    let p = out.dof_index(Dof::Pitch).unwrap();
    assert!((out.hydrostatic[(p, p)] / num.hydrostatic[(p, p)] - 1.0).abs() < 1e-4);
    // A(0) and A∞ rows are read from both, not estimated.
    assert!(!out.added_mass_inf_estimated && !num.added_mass_inf_estimated);
    assert!((out.added_mass_inf[(k, k)] / num.added_mass_inf[(k, k)] - 1.0).abs() < 1e-6);
    assert!(
        (out.added_mass_zero.as_ref().unwrap()[(k, k)]
            / num.added_mass_zero.as_ref().unwrap()[(k, k)]
            - 1.0)
            .abs()
            < 1e-6
    );
    // g, ULEN and depth come from the report.
    assert_eq!(out.g, 9.81);
    assert_eq!(out.depth, Some(50.0));
    assert!((out.displaced_volume.unwrap() - 261.363).abs() < 1e-3);
}

#[test]
fn parse_numeric_on_strings_equals_reading_the_files() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let dir = sphere_dir(&d);
    let r = |e: &str| std::fs::read_to_string(format!("{dir}/sphere.{e}")).unwrap();
    let s = wamit::parse_numeric("sphere", &r("1"), &r("3"), &r("hst"), &rho1000()).unwrap();
    let f = wamit::read_numeric(&format!("{dir}/sphere"), &rho1000()).unwrap();
    assert_eq!(s.omega, f.omega);
    assert_eq!(s.added_mass, f.added_mass);
    assert_eq!(s.excitation, f.excitation);
    assert_eq!(s.hydrostatic, f.hydrostatic);
}

#[test]
fn wamit_and_capytaine_agree_to_within_what_two_bem_solvers_agree() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let w = HydroData::load(&format!("{}/sphere.1", sphere_dir(&d)), &rho1000()).unwrap();
    let c = HydroData::load(
        &d.join("capytaine/sphere_r5_h50/sphere_hydrodynamics.nc")
            .display()
            .to_string(),
        &LoadOptions::default(),
    )
    .unwrap();
    assert_eq!(c.rho, 1000.0);
    assert_eq!(c.depth, Some(50.0));
    // Capytaine failed at ω = 0.02, 0.04, 0.06 (all NaN): those are dropped and reported.
    assert_eq!(c.omega.len(), 417);
    assert!(
        c.checks
            .iter()
            .any(|k| k.name == "frequencies with data" && !k.passed)
    );
    // The WAMIT frequencies that Capytaine also has.
    let pairs: Vec<(usize, usize)> = c
        .omega
        .iter()
        .enumerate()
        .map(|(ci, wc)| {
            (
                ci,
                w.omega
                    .iter()
                    .position(|x| (x - wc).abs() < 1e-4)
                    .expect("common ω"),
            )
        })
        .collect();
    let sub = |ms: &[DMatrix<f64>], idx: &dyn Fn(&(usize, usize)) -> usize| -> Vec<DMatrix<f64>> {
        pairs.iter().map(|p| ms[idx(p)].clone()).collect()
    };
    let (wa, wb) = (sub(&w.added_mass, &|p| p.1), sub(&w.damping, &|p| p.1));
    let (ca, cb) = (sub(&c.added_mass, &|p| p.0), sub(&c.damping, &|p| p.0));
    // Measured: A ≤ 2.2 %, B ≤ 2.7 % of the element's peak (largest at ω = 8.4 rad/s, the top of
    // the range, where 2500 panels resolve the 0.9 m wavelength worst). No irregular frequencies:
    // WAMIT ran with IRR = 1, Capytaine with a lid. Tolerance 3.5 %: the measured spread plus margin.
    let (s, h, p) = (0, 2, 4);
    for (i, j) in [(s, s), (h, h), (p, p), (s, p), (p, s)] {
        let ea = rel_series(&ca, &wa, i, j);
        let eb = rel_series(&cb, &wb, i, j);
        eprintln!(
            "A{i}{j}: {:.2} %   B{i}{j}: {:.2} %",
            100.0 * ea,
            100.0 * eb
        );
        assert!(ea < 0.035, "A{i}{j} differs by {ea}");
        assert!(eb < 0.035, "B{i}{j} differs by {eb}");
    }
    // Excitation, complex (so the e^{−iωt} conjugation is tested): measured ≤ 1.2 % of peak.
    for k in [s, h, p] {
        let peak = w.excitation.iter().map(|x| x[k].norm()).fold(0.0, f64::max);
        let e = pairs
            .iter()
            .map(|&(ci, wi)| (c.excitation[ci][k] - w.excitation[wi][k]).norm())
            .fold(0.0, f64::max)
            / peak;
        eprintln!("X{k}: {:.2} %", 100.0 * e);
        assert!(e < 0.02, "X{k} differs by {e}");
    }
    // Hydrostatics: both integrate the same waterplane, measured 2e-6.
    assert!((c.hydrostatic[(h, h)] / w.hydrostatic[(h, h)] - 1.0).abs() < 1e-4);
    // Capytaine has no ω = ∞ row: A∞ is estimated, flagged, and near WAMIT's computed one (measured 1.4 %).
    assert!(c.added_mass_inf_estimated);
    let e_inf = (c.added_mass_inf[(h, h)] / w.added_mass_inf[(h, h)] - 1.0).abs();
    eprintln!("A33(∞) estimated vs WAMIT: {:.2} %", 100.0 * e_inf);
    assert!(e_inf < 0.025);
}

#[test]
fn hemisphere_heave_matches_known_physics() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let h = HydroData::load(&format!("{}/sphere.out", sphere_dir(&d)), &rho1000()).unwrap();
    let (rho, g, r) = (1000.0, 9.81, 5.0);
    let k = h.dof_index(Dof::Heave).unwrap();
    let v = 2.0 / 3.0 * PI * r * r * r;
    // 2500 flat panels with 100 on the waterline: the polygonal waterline loses
    // 1 − sin(2π/100)/(2π/100) ≈ 0.07 % of the area; tolerance 0.5 %.
    let c33 = rho * g * PI * r * r;
    assert!(
        (h.hydrostatic[(k, k)] / c33 - 1.0).abs() < 5e-3,
        "C33 {} vs {c33}",
        h.hydrostatic[(k, k)]
    );
    assert!((h.displaced_volume.unwrap() / v - 1.0).abs() < 5e-3);
    // Hulme (1982): A33(∞) = 0.5 ρ (2/3)π R³ for a floating hemisphere (infinite depth; the
    // bottom at 10 R changes it by O((R/h)³) = 1e-3). Tolerance 1 %: mesh and depth.
    let ratio = h.added_mass_inf[(k, k)] / (rho * v);
    eprintln!("A33(∞) / ρV = {ratio:.4}");
    assert!((ratio - 0.5).abs() < 0.005, "A33(∞)/ρV = {ratio}");
    // Heave natural period, eq. 2.59, with m = ρV: T = 2π √((ρV + A∞)/C33).
    let t = h.heave_natural_period(rho * v).unwrap();
    let t_ref = 2.0 * PI * ((rho * v * 1.5) / c33).sqrt();
    assert!((t / t_ref - 1.0).abs() < 5e-3, "T_N {t} vs {t_ref}");
}

#[test]
fn wrong_kind_of_file_is_a_clear_error() {
    let dir = common::temp_dir("hydro-kind");
    // A .3 file where the .1 should be.
    let f = synthetic();
    let stem = write(
        &dir,
        &Files {
            one: f.three.clone(),
            three: f.three.clone(),
            hst: f.hst.clone(),
        },
    );
    let e = load_err(&stem);
    assert!(
        e.contains("test.1:2:") && e.contains("not a WAMIT .1"),
        "{e}"
    );
    // Text that is not a WAMIT report.
    let out = dir.join("notes.out");
    std::fs::write(&out, "hello\nworld\n").unwrap();
    let e = load_err(&out.display().to_string());
    assert!(
        e.contains("notes.out") && e.contains("not a WAMIT .out"),
        "{e}"
    );
    // Text that is not NetCDF.
    let nc = dir.join("fake.nc");
    std::fs::write(&nc, "not netcdf").unwrap();
    let e = load_err(&nc.display().to_string());
    assert!(e.contains("fake.nc") && e.contains("not a NetCDF"), "{e}");
    // A file of no known kind.
    let csv = dir.join("table.csv");
    std::fs::write(&csv, "a,b\n").unwrap();
    let e = load_err(&csv.display().to_string());
    assert!(e.contains("table.csv") && e.contains("unknown kind"), "{e}");
    // A missing file.
    let e = load_err(&dir.join("absent.out").display().to_string());
    assert!(e.contains("absent.out"), "{e}");
}

#[test]
fn truncated_out_report_is_an_error_naming_the_file() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let text = std::fs::read_to_string(format!("{}/sphere.out", sphere_dir(&d))).unwrap();
    // Cut in the middle of a radiation table (line 5000 is inside a frequency block).
    let cut: String = text.lines().take(5000).collect::<Vec<_>>().join("\n");
    let dir = common::temp_dir("hydro-outtrunc");
    let p = dir.join("cut.out");
    std::fs::write(&p, cut).unwrap();
    let e = load_err(&p.display().to_string());
    assert!(e.contains("cut.out:"), "{e}");
}

#[test]
fn user_values_that_contradict_the_report_are_rejected() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let src = format!("{}/sphere.out", sphere_dir(&d));
    let e = HydroData::load(
        &src,
        &LoadOptions {
            g: Some(9.8),
            ..LoadOptions::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("`g`") && e.contains("9.81"), "{e}");
    let e = HydroData::load(
        &src,
        &LoadOptions {
            rho: Some(-1.0),
            ..LoadOptions::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("`rho`"), "{e}");
}

#[test]
fn cli_hydro_on_a_bad_file_exits_nonzero_with_the_message_and_no_panic() {
    let dir = common::temp_dir("hydro-cli");
    let mut f = synthetic();
    f.one = f.one.replacen("1.000000E+01", "ten", 1);
    let stem = write(&dir, &f);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_wecstudy"))
        .args(["hydro", &format!("{stem}.1")])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("test.1:") && err.contains("`ten` is not a number"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn cli_hydro_summarises_the_shared_sphere() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_wecstudy"))
        .args([
            "hydro",
            &format!("{}/sphere.out", sphere_dir(&d)),
            "--rho",
            "1000",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for want in [
        "420 from 0.0200 to 8.4000 rad/s",
        "C33",
        "A33(∞)",
        "heave T_N",
        "Checks:",
    ] {
        assert!(text.contains(want), "missing `{want}` in\n{text}");
    }
}

#[test]
fn capytaine_dataset_with_zero_and_infinite_frequency_two_modes_and_complex_last() {
    capytaine_case(false);
}

#[test]
fn capytaine_excitation_is_diffraction_plus_froude_krylov_when_not_stored() {
    capytaine_case(true);
}

/// Writes a small Capytaine-like dataset and reads it back; with `split`, the
/// excitation is stored as diffraction (¾) + Froude–Krylov (¼) instead.
fn capytaine_case(split: bool) {
    use netcdf3::{DataSet, DataType, FileWriter, Version};
    let dir = common::temp_dir(if split { "hydro-nc-split" } else { "hydro-nc" });
    let path = dir.join("two_modes.nc");
    let omegas = [0.0, 0.5, 1.0, 1.5, f64::INFINITY];
    let (nw, nd) = (omegas.len(), 2);
    // Element (radiating r, influenced i); deliberately asymmetric so the orientation is tested.
    let a = |k: usize, r: usize, i: usize| 1000.0 * (k + 1) as f64 + 10.0 * r as f64 + i as f64;
    let mut ds = DataSet::new();
    ds.add_fixed_dim("omega", nw).unwrap();
    ds.add_fixed_dim("radiating_dof", nd).unwrap();
    ds.add_fixed_dim("influenced_dof", nd).unwrap();
    ds.add_fixed_dim("wave_direction", 2).unwrap();
    ds.add_fixed_dim("complex", 2).unwrap();
    ds.add_fixed_dim("string5", 5).unwrap();
    ds.add_var_f64("omega", &["omega"]).unwrap();
    ds.add_var_f64("wave_direction", &["wave_direction"])
        .unwrap();
    ds.add_var("radiating_dof", &["radiating_dof", "string5"], DataType::U8)
        .unwrap();
    ds.add_var(
        "influenced_dof",
        &["influenced_dof", "string5"],
        DataType::U8,
    )
    .unwrap();
    ds.add_var_f64("added_mass", &["omega", "radiating_dof", "influenced_dof"])
        .unwrap();
    ds.add_var_f64(
        "radiation_damping",
        &["omega", "radiating_dof", "influenced_dof"],
    )
    .unwrap();
    let exc_names: &[&str] = if split {
        &["diffraction_force", "Froude_Krylov_force"]
    } else {
        &["excitation_force"]
    };
    for name in exc_names {
        ds.add_var_f64(
            name,
            &["omega", "wave_direction", "influenced_dof", "complex"],
        )
        .unwrap();
    }

    ds.add_var_f64(
        "hydrostatic_stiffness",
        &["influenced_dof", "radiating_dof"],
    )
    .unwrap();
    for s in ["rho", "g", "water_depth"] {
        ds.add_var_f64(s, &[] as &[&str]).unwrap();
    }
    let mut am = Vec::new();
    let mut bm = Vec::new();
    for k in 0..nw {
        for r in 0..nd {
            for i in 0..nd {
                am.push(a(k, r, i));
                bm.push(if k == 0 || k == nw - 1 {
                    0.0
                } else {
                    a(k, r, i) / 10.0
                });
            }
        }
    }
    let mut ex = Vec::new();
    for k in 0..nw {
        for d in 0..2 {
            for i in 0..nd {
                ex.push(100.0 * (k + d) as f64 + i as f64); // re
                ex.push(-(1.0 + d as f64 + i as f64)); // im, e^{−iωt}
            }
        }
    }
    let names: Vec<u8> = b"Heave".iter().chain(b"Pitch").copied().collect();
    let mut w = FileWriter::open(&path).unwrap();
    w.set_def(&ds, Version::Offset64Bit, 0).unwrap();
    w.write_var_f64("omega", &omegas).unwrap();
    w.write_var_f64("wave_direction", &[0.0, std::f64::consts::FRAC_PI_2])
        .unwrap();
    w.write_var_u8("radiating_dof", &names).unwrap();
    w.write_var_u8("influenced_dof", &names).unwrap();
    w.write_var_f64("added_mass", &am).unwrap();
    w.write_var_f64("radiation_damping", &bm).unwrap();
    if split {
        let d: Vec<f64> = ex.iter().map(|v| 0.75 * v).collect();
        let fk: Vec<f64> = ex.iter().map(|v| 0.25 * v).collect();
        w.write_var_f64("diffraction_force", &d).unwrap();
        w.write_var_f64("Froude_Krylov_force", &fk).unwrap();
    } else {
        w.write_var_f64("excitation_force", &ex).unwrap();
    }
    w.write_var_f64("hydrostatic_stiffness", &[5.0, 0.0, 0.0, 7.0])
        .unwrap();
    w.write_var_f64("rho", &[1025.0]).unwrap();
    w.write_var_f64("g", &[9.81]).unwrap();
    w.write_var_f64("water_depth", &[f64::INFINITY]).unwrap();
    w.close().unwrap();

    let src = path.display().to_string();
    let h = HydroData::load(
        &src,
        &LoadOptions {
            heading_deg: 90.0,
            ..LoadOptions::default()
        },
    )
    .unwrap();
    assert_eq!(h.dofs, vec![Dof::Heave, Dof::Pitch]);
    assert_eq!(h.omega, vec![0.5, 1.0, 1.5]);
    assert_eq!(h.depth, None);
    // Our (i, j) is the force on mode i from motion of mode j: Capytaine's [radiating j, influenced i].
    assert_eq!(h.added_mass[0][(0, 1)], a(1, 1, 0));
    assert_eq!(h.added_mass[0][(1, 0)], a(1, 0, 1));
    assert_eq!(h.added_mass_inf[(1, 1)], a(nw - 1, 1, 1));
    assert_eq!(h.added_mass_zero.as_ref().unwrap()[(0, 0)], a(0, 0, 0));
    assert!(!h.added_mass_inf_estimated);
    // Conjugated into e^{+iωt}, heading 90° = π/2 (index 1), ω = 0.5 (index 1).
    assert_eq!(
        h.excitation[0][1],
        Complex64::new(100.0 * 2.0 + 1.0, 1.0 + 1.0 + 1.0)
    );
    assert_eq!(h.hydrostatic[(1, 1)], 7.0);
    // ρ given and different from the file's: rejected, naming the field.
    let e = HydroData::load(
        &src,
        &LoadOptions {
            rho: Some(1000.0),
            ..LoadOptions::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("`rho`"), "{e}");
}

#[test]
fn ainf_estimate_recovers_an_exact_inverse_square_tail() {
    let omega: Vec<f64> = (1..=40).map(|k| 0.25 * k as f64).collect();
    let ms: Vec<DMatrix<f64>> = omega
        .iter()
        .map(|w| {
            DMatrix::from_row_slice(2, 2, &[5.0 + 3.0 / (w * w), 1.0, 1.0, 2.0 - 0.5 / (w * w)])
        })
        .collect();
    let (ainf, detail) = wecstudy::hydro::checks::estimate_added_mass_inf(&omega, &ms).unwrap();
    assert!(
        (ainf[(0, 0)] - 5.0).abs() < 1e-9
            && (ainf[(1, 1)] - 2.0).abs() < 1e-9
            && (ainf[(0, 1)] - 1.0).abs() < 1e-9
    );
    assert!(detail.contains("fitted over"), "{detail}");
    assert!(wecstudy::hydro::checks::estimate_added_mass_inf(&omega[..3], &ms[..3]).is_err());
}

#[test]
fn negative_damping_and_asymmetry_are_reported_not_hidden() {
    let dir = common::temp_dir("hydro-negb");
    let mut f = synthetic();
    // B̄33 at PER = 4 s made negative; Ā13 made very different from Ā31 at PER = 8 s.
    f.one = f
        .one
        .lines()
        .map(|l| {
            let t: Vec<&str> = l.split_whitespace().collect();
            if t.len() == 5 && t[0] == fe(4.0) && t[1] == "3" && t[2] == "3" {
                format!(" {} 3 3 {} {}", t[0], t[3], fe(-0.02))
            } else if t.len() == 5 && t[0] == fe(8.0) && t[1] == "1" && t[2] == "3" {
                format!(" {} 1 3 {} {}", t[0], fe(9.0), t[4])
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let stem = write(&dir, &f);
    let h = HydroData::load(&stem, &LoadOptions::default()).unwrap();
    let get = |n: &str| {
        h.checks
            .iter()
            .find(|c| c.name == n)
            .unwrap_or_else(|| panic!("no check {n}"))
    };
    let b = get("B diagonal non-negative");
    assert!(
        !b.passed && !b.fatal && b.detail.contains("heave") && b.detail.contains("1 negative"),
        "{}",
        b.detail
    );
    let a = get("A symmetric");
    assert!(
        !a.passed && a.detail.contains("surge–heave"),
        "{}",
        a.detail
    );
    // The clean synthetic data passes both (its made-up F̂ and B obey no Haskind relation).
    let clean = HydroData::load(
        &write(&common::temp_dir("hydro-clean"), &synthetic()),
        &LoadOptions::default(),
    )
    .unwrap();
    assert!(
        clean
            .checks
            .iter()
            .filter(|c| c.name != "frequencies for the radiation fit"
                && c.name != "Haskind relation, heave")
            .all(|c| c.passed),
        "{:?}",
        clean.checks
    );
}

/// A small `.out` report: heave only, infinite depth, ULEN = 2, two headings, ω = ∞ row.
fn synthetic_out() -> String {
    let mut s = String::from(
        " WAMIT  Version 7.2(x64)\n\n Gravity:     9.80665                Length scale:        2.00000\n \
         Water depth:        infinite\n\n Volumes (VOLX,VOLY,VOLZ):           3.0000      3.0000      3.0000\n \
         Hydrostatic and gravitational restoring coefficients:\n C(3,3),C(3,4),C(3,5):   4.0000      0.0000      0.0000\n \
         C(4,4),C(4,5),C(4,6):                1.0000      0.0000   0.0000\n        C(5,5),C(5,6):                             1.0000       0.0000\n\n",
    );
    s += " Wave period = zero                                 Wavenumber = infinite\n\n    ADDED-MASS COEFFICIENTS\n     I     J         A(I,J)\n\n     3     3   1.500000E+00\n\n";
    for per in [8.0, 4.0] {
        s += &format!(
            " ****\n\n Wave period (sec) =  {}        Wavenumber (kL) =  1.0E-01\n\n    ADDED-MASS AND DAMPING COEFFICIENTS\n     I     J         A(I,J)         B(I,J)\n\n     3     3   {}   {}\n\n\n",
            fe(per),
            fe(1.0 + per / 10.0),
            fe(0.5 / per)
        );
        s += "    DIFFRACTION EXCITING FORCES AND MOMENTS\n\n";
        for (beta, m) in [(0, 2.0), (90, 3.0)] {
            s += &format!(
                "  Wave Heading (deg) :     {beta}\n\n     I     Mod[Xh(I)]     Pha[Xh(I)]\n\n     3   {}             {}\n\n",
                fe(m * per),
                -45
            );
        }
    }
    s
}

#[test]
fn out_report_with_one_mode_infinite_depth_and_two_headings() {
    let dir = common::temp_dir("hydro-out");
    let p = dir.join("heave.out");
    std::fs::write(&p, synthetic_out()).unwrap();
    let src = p.display().to_string();
    let (rho, g, l) = (1025.0, 9.80665, 2.0f64);
    let h = HydroData::load(
        &src,
        &LoadOptions {
            heading_deg: 90.0,
            ..LoadOptions::default()
        },
    )
    .unwrap();
    assert_eq!(h.dofs, vec![Dof::Heave]);
    assert_eq!(h.depth, None);
    assert_eq!(h.g, g);
    assert_eq!(h.omega.len(), 2);
    assert!(
        (h.omega[0] - 2.0 * PI / 8.0).abs() < 1e-12 && (h.omega[1] - 2.0 * PI / 4.0).abs() < 1e-12
    );
    let rel = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-9;
    assert!(rel(h.added_mass[0][(0, 0)], 1.8 * rho * l.powi(3)));
    assert!(rel(
        h.damping[1][(0, 0)],
        0.125 * rho * (2.0 * PI / 4.0) * l.powi(3)
    ));
    assert!(rel(h.added_mass_inf[(0, 0)], 1.5 * rho * l.powi(3)));
    assert!(h.added_mass_zero.is_none());
    let x = Complex64::from_polar(3.0 * 8.0 * rho * g * l * l, (-45.0f64).to_radians());
    assert!((h.excitation[0][0] - x).norm() < 1e-9 * x.norm());
    assert!(rel(h.hydrostatic[(0, 0)], 4.0 * rho * g * l * l));
    assert!(rel(h.displaced_volume.unwrap(), 3.0 * l.powi(3)));
    // ULEN given by the user and different from the report's: rejected.
    let e = HydroData::load(
        &src,
        &LoadOptions {
            ulen: Some(1.0),
            ..LoadOptions::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("`ulen`"), "{e}");
}

#[test]
fn builtin_loads_the_embedded_buoy_and_an_unknown_builtin_is_named() {
    // The data is compiled in: a failure to load it is a failure of the test.
    let h = HydroData::builtin().expect("the built-in buoy is compiled in");
    let (rho, g, r) = (1025.0, 9.81, 4.0);
    assert_eq!((h.rho, h.g, h.depth), (rho, g, None));
    assert_eq!(h.dofs, vec![Dof::Surge, Dof::Heave, Dof::Pitch]);
    // The hull: a hemisphere of radius r under 2 m of submerged cylinder, pitch about
    // its centre of gravity 2.5 m below the waterline (tools/bem/README.md).
    let (h_cyl, z_g) = (2.0, -2.5);
    let (v_hemi, v_cyl) = (2.0 / 3.0 * PI * r * r * r, PI * r * r * h_cyl);
    let v = v_hemi + v_cyl;
    assert!((h.displaced_volume.unwrap() / v - 1.0).abs() < 1e-12);
    let k = h.dof_index(Dof::Heave).unwrap();
    let p = h.dof_index(Dof::Pitch).unwrap();
    // The meshed hull's hydrostatics within 2 % of the closed forms: C33 = ρgπr² and
    // the buoyancy moment about G, C55 = ρg (V (z_B − z_G) + π r⁴/4).
    assert!((h.hydrostatic[(k, k)] / (rho * g * PI * r * r) - 1.0).abs() < 0.02);
    let z_b = (v_hemi * (-h_cyl - 3.0 * r / 8.0) + v_cyl * (-h_cyl / 2.0)) / v;
    let c55 = rho * g * (v * (z_b - z_g) + PI * r.powi(4) / 4.0);
    assert!((h.hydrostatic[(p, p)] / c55 - 1.0).abs() < 0.02);
    // The mass model's rigid-body mass matrix comes with the data.
    let m = h.mass_matrix.as_ref().unwrap();
    assert_eq!((m[(k, k)], m[(p, p)]), (25_000.0, 3.57e5));
    assert!(h.checks.iter().all(|c| c.passed || !c.fatal));
    let e = HydroData::load("builtin:nope", &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("nope") && e.contains("corpower"), "{e}");
}

#[test]
fn haskind_excitation_is_read_when_there_is_no_diffraction_output() {
    // .out with Haskind tables only.
    let dir = common::temp_dir("hydro-haskind");
    let p = dir.join("hask.out");
    std::fs::write(
        &p,
        synthetic_out().replace("DIFFRACTION EXCITING", "HASKIND EXCITING"),
    )
    .unwrap();
    let a = HydroData::load(&p.display().to_string(), &LoadOptions::default()).unwrap();
    let q = dir.join("diff.out");
    std::fs::write(&q, synthetic_out()).unwrap();
    let b = HydroData::load(&q.display().to_string(), &LoadOptions::default()).unwrap();
    assert_eq!(a.excitation, b.excitation);
    // Numeric files with a .2 (Haskind) and no .3.
    let f = synthetic();
    let stem = write(&dir, &f);
    std::fs::rename(format!("{stem}.3"), format!("{stem}.2")).unwrap();
    let h2 = HydroData::load(&format!("{stem}.1"), &LoadOptions::default()).unwrap();
    let stem3 = write(&common::temp_dir("hydro-haskind3"), &f);
    let h3 = HydroData::load(&stem3, &LoadOptions::default()).unwrap();
    assert_eq!(h2.excitation, h3.excitation);
}
