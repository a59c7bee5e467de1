//! WAMIT's numeric files on a small synthetic dataset (modes 1, 3, 5; two headings): the
//! dimensionalisation, the order of modes and periods, the heading chosen, the A∞ estimate, and
//! the errors on truncated, non-numeric, NaN and missing-mode files, each naming file and line.

use crate::common;

use std::f64::consts::PI;
use std::path::Path;

use num_complex::Complex64;
use wecstudy::hydro::{Dof, HydroData, LoadOptions};
// ---- a small synthetic WAMIT dataset: modes 1, 3, 5; two headings; periods in ascending order ----

const PERIODS: [f64; 22] = [
    2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 6.5, 7.0, 7.5, 8.0, 9.0, 10.0, 11.0, 12.0, 14.0,
    16.0, 20.0, 25.0, 30.0,
];
const MODES: [usize; 3] = [1, 3, 5];

fn abar(i: usize, j: usize, per: f64) -> f64 {
    if i == j {
        10.0 * i as f64 + per / 10.0
    } else if i + j == 6 {
        0.5
    } else {
        0.0
    }
}
fn bbar(i: usize, j: usize, per: f64) -> f64 {
    if i == j {
        (1.0 + i as f64) / (per * per) + 0.01
    } else {
        0.0
    }
}

/// A number as WAMIT prints it: `5.000000E+00`.
pub(crate) fn fe(x: f64) -> String {
    let s = format!("{x:.6E}");
    let (m, e) = s.split_once('E').unwrap();
    let e: i32 = e.parse().unwrap();
    format!("{m}E{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
}

pub(crate) struct Files {
    pub(crate) one: String,
    pub(crate) three: String,
    pub(crate) hst: String,
}

pub(crate) fn synthetic() -> Files {
    let mut one = String::from(" WAMIT Numeric Output -- Filename  test.1\n");
    for per in [-1.0, 0.0] {
        for i in MODES {
            for j in MODES {
                one += &format!(
                    " {:>13} {i:5} {j:5} {:>13}\n",
                    fe(per),
                    fe(abar(i, j, 1.0 + per))
                );
            }
        }
    }
    for per in PERIODS {
        for i in MODES {
            for j in MODES {
                one += &format!(
                    " {:>13} {i:5} {j:5} {:>13} {:>13}\n",
                    fe(per),
                    fe(abar(i, j, per)),
                    fe(bbar(i, j, per))
                );
            }
        }
    }
    let mut three = String::from(" WAMIT Numeric Output -- Filename  test.3\n");
    for per in PERIODS {
        for beta in [0.0, 90.0] {
            for i in MODES {
                let x = Complex64::from_polar(i as f64 + beta / 90.0, per / 10.0);
                three += &format!(
                    " {:>13} {:>13} {i:5} {:>13} {:>13} {:>13} {:>13}\n",
                    fe(per),
                    fe(beta),
                    fe(x.norm()),
                    fe(x.arg().to_degrees()),
                    fe(x.re),
                    fe(x.im)
                );
            }
        }
    }
    let mut hst = String::from(" WAMIT -- Force Output File -- test.hst\n");
    for i in MODES {
        for j in MODES {
            let c = if i == j && i == 3 {
                3.0
            } else if i == j && i == 5 {
                7.0
            } else {
                0.0
            };
            hst += &format!(" {i:5} {j:5} {:>13}\n", fe(c));
        }
    }
    Files { one, three, hst }
}

/// Writes the files, each ending with a line end as WAMIT's do (the tests' edits join lines
/// with `\n`; a file that stops inside a line is refused as cut short).
pub(crate) fn write(dir: &Path, f: &Files) -> String {
    let ended = |t: &str| {
        if t.ends_with('\n') {
            t.to_string()
        } else {
            format!("{t}\n")
        }
    };
    std::fs::write(dir.join("test.1"), ended(&f.one)).unwrap();
    std::fs::write(dir.join("test.3"), ended(&f.three)).unwrap();
    std::fs::write(dir.join("test.hst"), ended(&f.hst)).unwrap();
    dir.join("test").display().to_string()
}

#[test]
fn numeric_files_with_three_modes_are_dimensionalised_ordered_and_heading_selected() {
    let dir = common::temp_dir("hydro-synthetic");
    let stem = write(&dir, &synthetic());
    let (rho, g, l) = (1025.0, 9.81, 2.0);
    let opts = LoadOptions {
        rho: Some(rho),
        ulen: Some(l),
        ..LoadOptions::default()
    };
    let h = HydroData::load(&format!("{stem}.1"), &opts).unwrap();
    assert_eq!(h.dofs, vec![Dof::Surge, Dof::Heave, Dof::Pitch]);
    // ω ascending although the periods were written ascending.
    assert!(h.omega.windows(2).all(|w| w[1] > w[0]));
    assert!((h.omega[0] - 2.0 * PI / 30.0).abs() < 1e-12);
    let last = h.omega.len() - 1;
    let per = 2.0;
    // A = Ā ρ L^k: k = 3 (surge–surge), 4 (surge–pitch), 5 (pitch–pitch).
    let rel = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-6;
    assert!(rel(
        h.added_mass[last][(0, 0)],
        abar(1, 1, per) * rho * l.powi(3)
    ));
    assert!(rel(
        h.added_mass[last][(0, 2)],
        abar(1, 5, per) * rho * l.powi(4)
    ));
    assert!(rel(
        h.added_mass[last][(2, 2)],
        abar(5, 5, per) * rho * l.powi(5)
    ));
    // B = B̄ ρ ω L^k.
    assert!(rel(
        h.damping[last][(1, 1)],
        bbar(3, 3, per) * rho * (2.0 * PI / per) * l.powi(3)
    ));
    // X = X̄ ρ g L^m: m = 2 forces, 3 moments; heading 0.
    let x = Complex64::from_polar(3.0, per / 10.0) * rho * g * l * l;
    assert!((h.excitation[last][1] - x).norm() < 1e-6 * x.norm());
    let m = Complex64::from_polar(5.0, per / 10.0) * rho * g * l.powi(3);
    assert!((h.excitation[last][2] - m).norm() < 1e-6 * m.norm());
    // C = C̄ ρ g L^k: k = 2 heave, 4 pitch.
    assert!(rel(h.hydrostatic[(1, 1)], 3.0 * rho * g * l * l));
    assert!(rel(h.hydrostatic[(2, 2)], 7.0 * rho * g * l.powi(4)));
    // PER = 0 is A∞, PER = −1 is A(0).
    assert!(rel(
        h.added_mass_inf[(1, 1)],
        abar(3, 3, 1.0) * rho * l.powi(3)
    ));
    assert!(rel(
        h.added_mass_zero.as_ref().unwrap()[(1, 1)],
        abar(3, 3, 0.0) * rho * l.powi(3)
    ));
    assert!(!h.added_mass_inf_estimated);

    // Another heading.
    let h90 = HydroData::load(
        &stem,
        &LoadOptions {
            heading_deg: 90.0,
            ..opts.clone()
        },
    )
    .unwrap();
    let x90 = Complex64::from_polar(4.0, per / 10.0) * rho * g * l * l;
    assert!((h90.excitation[last][1] - x90).norm() < 1e-6 * x90.norm());
    assert_eq!(h90.heading_deg, 90.0);
    let e = HydroData::load(
        &stem,
        &LoadOptions {
            heading_deg: 45.0,
            ..opts
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("heading") && e.contains("45"), "{e}");
}

#[test]
fn missing_ainf_row_is_estimated_and_flagged() {
    let dir = common::temp_dir("hydro-noinf");
    let mut f = synthetic();
    f.one = f
        .one
        .lines()
        .filter(|l| !l.trim_start().starts_with("0.000000E+00"))
        .collect::<Vec<_>>()
        .join("\n");
    let stem = write(&dir, &f);
    let h = HydroData::load(&stem, &LoadOptions::default()).unwrap();
    assert!(h.added_mass_inf_estimated);
    assert!(
        h.checks
            .iter()
            .any(|c| c.name.starts_with("A∞") && !c.passed)
    );
    // Ā33 = 30 + PER/10 = 30 + (2π/ω)/10 is not of the form A∞ + α/ω², but near ω_max
    // the fit's A∞ lies between 30·ρ and A at the highest ω.
    let k = h.dof_index(Dof::Heave).unwrap();
    let top = h.added_mass.last().unwrap()[(k, k)];
    assert!(h.added_mass_inf[(k, k)] <= top * 1.0001 && h.added_mass_inf[(k, k)] >= 29.0 * 1025.0);
}

pub(crate) fn load_err(stem: &str) -> String {
    match HydroData::load(stem, &LoadOptions::default()) {
        Ok(_) => panic!("{stem} loaded although malformed"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn truncated_numeric_file_is_an_error_naming_file_and_line() {
    let dir = common::temp_dir("hydro-trunc");
    let mut f = synthetic();
    let keep = f.one.len() - 20; // cuts the last line in the middle
    f.one.truncate(keep);
    let stem = write(&dir, &f);
    let n_lines = f.one.lines().count();
    let e = load_err(&stem);
    assert!(e.contains(&format!("test.1:{n_lines}:")), "{e}");
}

#[test]
fn non_number_is_an_error_naming_file_and_line() {
    let dir = common::temp_dir("hydro-nonnum");
    let mut f = synthetic();
    let mut lines: Vec<String> = f.hst.lines().map(String::from).collect();
    lines[4] = lines[4].replace("0.000000E+00", "0.0000x0E+00");
    f.hst = lines.join("\n");
    let stem = write(&dir, &f);
    let e = load_err(&stem);
    assert!(
        e.contains("test.hst:5:") && e.contains("not a number"),
        "{e}"
    );
}

#[test]
fn nan_is_an_error_naming_file_and_line() {
    let dir = common::temp_dir("hydro-nan");
    let mut f = synthetic();
    let mut lines: Vec<String> = f.three.lines().map(String::from).collect();
    let mut t: Vec<String> = lines[7].split_whitespace().map(String::from).collect();
    t[5] = "NaN".into();
    lines[7] = t.join("  ");
    f.three = lines.join("\n");
    let stem = write(&dir, &f);
    let e = load_err(&stem);
    assert!(e.contains("test.3:8:") && e.contains("finite"), "{e}");
}

#[test]
fn missing_mode_is_an_error_naming_file_and_line() {
    let dir = common::temp_dir("hydro-missing");
    let mut f = synthetic();
    // Drop heave (mode 3) at PER = 5 s, heading 0, from the .3 file.
    let lines: Vec<&str> = f.three.lines().collect();
    let first_5s = lines
        .iter()
        .position(|l| l.trim_start().starts_with("5.000000E+00"))
        .unwrap();
    f.three = lines
        .iter()
        .filter(|l| {
            let t: Vec<&str> = l.split_whitespace().collect();
            !(t.len() == 7 && t[0] == "5.000000E+00" && t[1] == "0.000000E+00" && t[2] == "3")
        })
        .copied()
        .collect::<Vec<_>>()
        .join("\n");
    let stem = write(&dir, &f);
    let e = load_err(&stem);
    assert!(
        e.contains(&format!("test.3:{}:", first_5s + 1)) && e.contains("missing mode 3"),
        "{e}"
    );

    // And a mode missing from one period of the .1 file.
    let mut f = synthetic();
    let lines: Vec<&str> = f.one.lines().collect();
    let first = lines
        .iter()
        .position(|l| l.trim_start().starts_with("6.000000E+00"))
        .unwrap();
    f.one = lines
        .iter()
        .filter(|l| {
            let t: Vec<&str> = l.split_whitespace().collect();
            !(t[0] == "6.000000E+00" && t[1] == "5" && t[2] == "5")
        })
        .copied()
        .collect::<Vec<_>>()
        .join("\n");
    let stem = write(&dir, &f);
    let e = load_err(&stem);
    assert!(
        e.contains(&format!("test.1:{}:", first + 1)) && e.contains("missing mode 5"),
        "{e}"
    );
}
