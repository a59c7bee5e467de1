//! The NEMOH and AQWA readers: the shared files load with the physics and sign
//! conventions the project uses, they are recognised by content, and malformed
//! copies (written to a temporary folder, never into the repository) give errors
//! naming the file and line.

use crate::common;

use std::f64::consts::FRAC_PI_2;
use std::path::{Path, PathBuf};

use wecstudy::hydro::{Dof, HydroData, LoadOptions};

fn load(p: &Path) -> wecstudy::Result<HydroData> {
    HydroData::load(&p.display().to_string(), &LoadOptions::default())
}

/// Copies a folder tree (a NEMOH run) into `to`.
fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let dst = to.join(e.file_name());
        if e.path().is_dir() {
            copy_tree(&e.path(), &dst);
        } else {
            std::fs::copy(e.path(), dst).unwrap();
        }
    }
}

/// A copy of a shared NEMOH run in a fresh temporary folder.
fn nemoh_copy(d: &Path, run: &str, test: &str) -> PathBuf {
    let dir = common::temp_dir(test).join("run");
    copy_tree(&d.join(run), &dir);
    dir
}

/// Rewrites one file with `f` applied to its text.
fn mutate(p: &Path, f: impl FnOnce(String) -> String) {
    let t = std::fs::read_to_string(p).unwrap();
    std::fs::write(p, f(t)).unwrap();
}

/// The error text of loading `p`, which must fail.
fn error_of(p: &Path) -> String {
    match load(p) {
        Ok(_) => panic!("{} loaded, but it is malformed", p.display()),
        Err(e) => e.to_string(),
    }
}

/// Asserts that `e` starts with `file:line:` (the file named as the reader was given it).
fn assert_at(e: &str, file: &Path, line: usize) {
    let want = format!("{}:{line}:", file.display());
    assert!(
        e.starts_with(&want),
        "expected `{want}` at the start of: {e}"
    );
}

#[test]
fn nemoh_sphere_heave_excitation_tends_to_the_hydrostatic_force_and_surge_leads_by_90_degrees() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let h = load(&d.join("nemoh/v2.3/sphere")).unwrap();
    assert_eq!(h.dofs, Dof::ALL.to_vec());
    assert_eq!((h.rho, h.g, h.depth), (1000.0, 9.81, Some(50.0)));
    assert_eq!(h.omega.len(), 420);
    let (k3, k1) = (
        h.dof_index(Dof::Heave).unwrap(),
        h.dof_index(Dof::Surge).unwrap(),
    );
    // ω → 0: F̂3 → ρ g A_wp (the wave lifts the body hydrostatically, in phase), and
    // the surge Froude–Krylov force i ρ g k ∫ e^{kz} dV leads the crest by 90° in e^{+iωt}.
    let c33 = h.hydrostatic[(k3, k3)];
    let f0 = &h.excitation[0];
    assert!(
        (f0[k3].norm() - c33).abs() < 1e-3 * c33,
        "{} vs C33 {c33}",
        f0[k3]
    );
    assert!(f0[k3].arg().abs() < 1e-3);
    assert!(
        (f0[k1].arg() - FRAC_PI_2).abs() < 1e-3,
        "surge phase {}",
        f0[k1].arg()
    );
    // C33 = ρ g A_wp with the file's waterplane area 78.488 m².
    assert!((c33 - 1000.0 * 9.81 * 78.48785).abs() < 1e-3 * c33);
    assert!((h.displaced_volume.unwrap() - 261.3639).abs() < 1e-3);
}

#[test]
fn nemoh_excitation_force_file_equals_diffraction_plus_froude_krylov() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let full = load(&d.join("nemoh/v2.3/cylinder")).unwrap();
    let dir = nemoh_copy(&d, "nemoh/v2.3/cylinder", "nemoh_sum");
    std::fs::remove_file(dir.join("Results/ExcitationForce.tec")).unwrap();
    let summed = load(&dir).unwrap();
    let peak = full
        .excitation
        .iter()
        .map(|v| v[2].norm())
        .fold(0.0, f64::max);
    for (a, b) in full.excitation.iter().zip(&summed.excitation) {
        for k in 0..6 {
            assert!((a[k] - b[k]).norm() < 1e-5 * peak, "{} vs {}", a[k], b[k]);
        }
    }
}

#[test]
fn nemoh_3_folder_with_lower_case_results_reads_like_nemoh_2() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let v2 = load(&d.join("nemoh/v2.3/cylinder")).unwrap();
    let v3 = load(&d.join("nemoh/v3.0.2/cylinder")).unwrap();
    let via_cal = load(&d.join("nemoh/v3.0.2/cylinder/Nemoh.cal")).unwrap();
    assert_eq!(v3.omega, via_cal.omega);
    assert_eq!(v3.omega.len(), 525);
    assert_eq!(v3.depth, Some(3.0));
    let k = v3.dof_index(Dof::Heave).unwrap();
    // Same mesh: the same stiffness and volume (A, B and F̂ differ by the Green
    // function NEMOH 3 rewrote: tests/suite/consistency.rs compares them).
    assert!(
        (v2.hydrostatic[(k, k)] - v3.hydrostatic[(k, k)]).abs() < 1e-6 * v2.hydrostatic[(k, k)]
    );
    let (a, b) = (v2.displaced_volume.unwrap(), v3.displaced_volume.unwrap());
    assert!((a - b).abs() < 1e-5 * a, "{a} vs {b}");
    assert_eq!(v2.omega.len(), v3.omega.len());
    // CA.dat / CM.dat repeat B and A of RadiationCoefficients.tec.
    let repeats: Vec<_> = v3
        .checks
        .iter()
        .filter(|c| c.name.contains("repeats"))
        .collect();
    assert_eq!(repeats.len(), 2);
    assert!(repeats.iter().all(|c| c.passed), "{repeats:?}");
    // A CA.dat row cut short is an error at its line.
    let dir = nemoh_copy(&d, "nemoh/v3.0.2/cylinder", "nemoh_ca");
    let ca = dir.join("results/CA.dat");
    mutate(&ca, |t| {
        let mut l: Vec<String> = t.lines().map(str::to_string).collect();
        let cut = l[4].rfind(' ').unwrap();
        l[4].truncate(cut);
        l.join("\n")
    });
    let e = error_of(&dir);
    assert_at(&e, &ca, 5);
    assert!(e.contains("missing DOF"), "{e}");
}

#[test]
fn aqwa_sphere_reads_si_values_with_the_phase_convention_of_wamit() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let h = load(&d.join("aqwa/sphere/sphere.AH1")).unwrap();
    assert_eq!((h.rho, h.g, h.depth), (1025.0, 9.807, Some(50.0)));
    assert_eq!(h.omega.len(), 50);
    assert_eq!(h.heading_deg, 0.0);
    let (k3, k1) = (
        h.dof_index(Dof::Heave).unwrap(),
        h.dof_index(Dof::Surge).unwrap(),
    );
    let c33 = h.hydrostatic[(k3, k3)];
    assert!((c33 - 7.8884e5).abs() < 1.0);
    let f0 = &h.excitation[0];
    assert!(
        (f0[k3].norm() - c33).abs() < 0.01 * c33,
        "{} vs {c33}",
        f0[k3]
    );
    assert!(
        (f0[k1].arg() - FRAC_PI_2).abs() < 0.01,
        "surge phase {}",
        f0[k1].arg()
    );
    assert!(!h.added_mass_inf_estimated, "A∞ is ADDEDMASS_HF");
    assert!(h.added_mass_zero.is_some());
    assert_eq!(h.displaced_volume, Some(260.56));
    // Waves from the other side (heading 180°): surge changes sign, heave does not.
    let back = HydroData::load(
        &d.join("aqwa/sphere/sphere.AH1").display().to_string(),
        &LoadOptions {
            heading_deg: 180.0,
            ..LoadOptions::default()
        },
    )
    .unwrap();
    assert!((back.excitation[0][k1].arg() + FRAC_PI_2).abs() < 0.01);
    assert!((back.excitation[0][k3] - f0[k3]).norm() < 1e-3 * c33);
}

#[test]
fn formats_are_recognised_by_content_not_by_name() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let dir = common::temp_dir("by_content");
    let ah1 = dir.join("database.txt");
    std::fs::copy(d.join("aqwa/cylinder/cylinder.AH1"), &ah1).unwrap();
    assert_eq!(load(&ah1).unwrap().omega.len(), 50);
    let run = nemoh_copy(&d, "nemoh/v2.3/sphere", "by_content_cal");
    let cal = run.join("run.cal");
    std::fs::rename(run.join("Nemoh.cal"), &cal).unwrap();
    assert_eq!(load(&cal).unwrap().omega.len(), 420);
    // A folder that is not a NEMOH run says what it expected.
    let e = error_of(&dir);
    assert!(e.contains("Nemoh.cal"), "{e}");
}

#[test]
fn malformed_nemoh_runs_give_errors_naming_the_file_and_line() {
    let Some(d) = common::shared_data() else {
        return;
    };
    // Truncated results: the zone that lost rows is named with its line.
    let dir = nemoh_copy(&d, "nemoh/v2.3/sphere", "nemoh_trunc");
    let rad = dir.join("Results/RadiationCoefficients.tec");
    mutate(&rad, |t| {
        t.lines().take(2000).collect::<Vec<_>>().join("\n")
    });
    let e = error_of(&dir);
    assert_at(&e, &rad, 1692);
    assert!(e.contains("I = 420") && e.contains("truncated"), "{e}");

    // A row cut short.
    let dir = nemoh_copy(&d, "nemoh/v2.3/sphere", "nemoh_short");
    let rad = dir.join("Results/RadiationCoefficients.tec");
    mutate(&rad, |t| {
        let mut l: Vec<String> = t.lines().map(str::to_string).collect();
        let cut = l[9].rfind(' ').unwrap();
        l[9].truncate(cut);
        l.join("\n")
    });
    let e = error_of(&dir);
    assert_at(&e, &rad, 10);
    assert!(e.contains("expected 13 columns"), "{e}");

    // A wrong units line: not a frequency at all, and a frequency in another unit.
    let dir = nemoh_copy(&d, "nemoh/v2.3/sphere", "nemoh_units");
    let rad = dir.join("Results/RadiationCoefficients.tec");
    mutate(&rad, |t| t.replacen("w (rad/s)", "k (1/m)", 1));
    let e = error_of(&dir);
    assert_at(&e, &rad, 1);
    assert!(e.contains("expected `w (rad/s)`"), "{e}");
    mutate(&rad, |t| t.replacen("k (1/m)", "f (Hz)", 1));
    let e = error_of(&dir);
    assert_at(&e, &dir.join("Nemoh.cal"), 27);
    assert!(e.contains("wrong frequency unit"), "{e}");

    // A missing DOF: yaw removed from Nemoh.cal's motions and forces.
    let dir = nemoh_copy(&d, "nemoh/v2.3/sphere", "nemoh_dof");
    let cal = dir.join("Nemoh.cal");
    mutate(&cal, |t| {
        t.lines()
            .filter(|l| !l.contains("! Yaw") && !l.contains("Moment force in z"))
            .map(|l| {
                if l.contains("Number of degrees of freedom") || l.contains("Number of resulting") {
                    l.replacen('6', "5", 1)
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n")
    });
    let e = error_of(&dir);
    let rad = dir.join("Results/RadiationCoefficients.tec");
    assert_at(&e, &rad, 1);
    assert!(e.contains("missing DOF"), "{e}");

    // A missing DOF in the results: the last zone removed.
    let dir = nemoh_copy(&d, "nemoh/v2.3/sphere", "nemoh_zone");
    let rad = dir.join("Results/RadiationCoefficients.tec");
    mutate(&rad, |t| {
        t.lines().take(2112).collect::<Vec<_>>().join("\n")
    });
    let e = error_of(&dir);
    assert_at(&e, &rad, 2112);
    assert!(e.contains("5 zone(s)") && e.contains("missing DOF"), "{e}");

    // Nemoh.cal: truncated, a word where ρ should be, two bodies.
    let dir = nemoh_copy(&d, "nemoh/v2.3/sphere", "nemoh_cal");
    let cal = dir.join("Nemoh.cal");
    let original = std::fs::read_to_string(&cal).unwrap();
    std::fs::write(
        &cal,
        original.lines().take(14).collect::<Vec<_>>().join("\n"),
    )
    .unwrap();
    let e = error_of(&dir);
    assert_at(&e, &cal, 15);
    std::fs::write(&cal, original.replacen("1000.000000", "water", 1)).unwrap();
    assert_at(&error_of(&dir), &cal, 2);
    std::fs::write(
        &cal,
        original.replacen(
            "1\t\t\t\t! Number of bodies",
            "2\t\t\t\t! Number of bodies",
            1,
        ),
    )
    .unwrap();
    // Two bodies announced, one described: where body 2's section should start.
    let e = error_of(&dir);
    assert_at(&e, &cal, 26);
    assert!(e.contains("--- Body 2"), "{e}");

    // KH.dat with a row cut short.
    std::fs::write(&cal, &original).unwrap();
    let kh = dir.join("Mesh/KH.dat");
    mutate(&kh, |t| {
        let mut l: Vec<String> = t.lines().map(str::to_string).collect();
        let cut = l[2].rfind(' ').unwrap();
        l[2].truncate(cut);
        l.join("\n")
    });
    let e = error_of(&dir);
    assert_at(&e, &kh, 3);
}

#[test]
fn malformed_aqwa_databases_give_errors_naming_the_file_and_line() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let dir = common::temp_dir("aqwa_bad");
    let original = std::fs::read_to_string(d.join("aqwa/sphere/sphere.AH1")).unwrap();
    let p = dir.join("sphere.AH1");
    let lines: Vec<&str> = original.lines().collect();

    // Truncated inside DAMPING (section at line 341).
    std::fs::write(&p, lines[..500].join("\n")).unwrap();
    let e = error_of(&p);
    assert_at(&e, &p, 341);
    assert!(e.contains("DAMPING") && e.contains("truncated"), "{e}");

    // A wrong header line: 51 frequencies announced, 50 given.
    std::fs::write(&p, original.replacen("  1  3  50", "  1  3  51", 1)).unwrap();
    let e = error_of(&p);
    assert_at(&e, &p, 6);
    assert!(e.contains("51 frequencies"), "{e}");

    // A missing DOF: one value removed from a row of an added-mass matrix (line 43).
    let mut m: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
    let cut = m[42].rfind(' ').unwrap();
    m[42].truncate(cut);
    std::fs::write(&p, m.join("\n")).unwrap();
    let e = error_of(&p);
    assert_at(&e, &p, 43);
    assert!(e.contains("missing DOF"), "{e}");

    // A header numbered 2 first (AQWA 2020 writes one per body, numbered from 1).
    std::fs::write(&p, original.replacen("  1  3  50", "  2  3  50", 1)).unwrap();
    let e = error_of(&p);
    assert_at(&e, &p, 6);
    assert!(e.contains("header of body 1 starts with 2"), "{e}");

    // Not an AQWA header at all: refused as an unknown kind, saying what is expected.
    std::fs::write(&p, lines[5..].join("\n")).unwrap();
    let e = error_of(&p);
    assert!(e.contains("AQWA .AH1") && e.contains("NEMOH"), "{e}");
}
