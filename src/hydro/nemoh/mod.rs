//! NEMOH 2.x and 3.x output folders: `Nemoh.cal`, the Tecplot results and the
//! mesh-folder hydrostatics, read into SI values in the e^{+iωt} convention.
//!
//! ```no_run
//! use wecstudy::hydro::{nemoh, LoadOptions};
//! # fn main() -> wecstudy::Result<()> {
//! let h = nemoh::read("runs/sphere", &LoadOptions::default())?; // or "runs/sphere/Nemoh.cal"
//! println!("ρ = {} kg/m³ from Nemoh.cal, {} frequencies", h.rho, h.omega.len());
//! # Ok(()) }
//! ```
//!
//! Read, from the folder holding `Nemoh.cal`:
//! - `Nemoh.cal`: ρ (line 2), g (line 3), the depth (line 4, 0 for deep water),
//!   the bodies (one is read: the only one, or the one chosen, [`read_body`]), each body's
//!   degrees of freedom and generalised forces (`1 nx ny nz x y z` a translation along n, `2 …` a
//!   rotation about the axis n through (x, y, z)), and the frequency line
//!   (NEMOH 2: `N min max` in rad/s; NEMOH 3: `type N min max`, type 1 rad/s,
//!   2 Hz, 3 s), used to check the results are of this run.
//! - `Results/` (NEMOH 3: `results/`): `RadiationCoefficients.tec` (one zone per
//!   radiating DOF j, columns ω then A(i, j), B(i, j) per force i) and
//!   `ExcitationForce.tec`, or else `DiffractionForce.tec` + `FKForce.tec`
//!   summed (one zone per heading, columns ω then |F|, arg F per force).
//!   The frequency column's unit is read from the `VARIABLES` header
//!   (`w (rad/s)`, `f (Hz)` or `T (s)`).
//! - `Mesh/` (NEMOH 3: `mesh/`): `KH.dat` (the 6×6 hydrostatic stiffness) and,
//!   when present, `Hydrostatics.dat` (`Displacement = V`, m³); of body k of several,
//!   `KH_<k−1>.dat` and `Hydrostatics_<k−1>.dat`.
//!
//! Conventions (model.md section 2): NEMOH's values are dimensional (kg, kg/s,
//! N/m, N per metre of wave amplitude, moments in N·m, angles in rad) with the ρ
//! and g of `Nemoh.cal`, so a `--rho`/`--g` that differs from the file's is an
//! error. NEMOH's time factor is e^{−iωt}: its excitation phase is negated
//! (the complex value conjugated) into ours; A and B are real and unchanged.
//! Rotations are about the point given in `Nemoh.cal`. NEMOH gives no A(0) nor
//! A∞: A∞ is estimated ([`super::checks::estimate_added_mass_inf`]).
//! `CA.dat`/`CM.dat` (NEMOH 3's damping and added mass per frequency, six digits),
//! when present, must repeat `RadiationCoefficients.tec`: a check on load says
//! whether they do (a malformed one is an error).

mod cal;
mod side_files;
mod tec;

use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::wamit::num;
use super::{Dof, HydroData, LoadOptions, check_depth, checks, file_value, find_heading};
use crate::{Error, Result};
use cal::*;
use side_files::*;
use tec::*;

/// One degree of freedom (or generalised force) line of `Nemoh.cal`.
/// The folder of a NEMOH run, from the folder or its `Nemoh.cal`.
fn run_folder(path: &str) -> PathBuf {
    let p = Path::new(path);
    if p.is_dir() {
        p.to_path_buf()
    } else {
        p.parent()
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
    }
}

/// The first of `names` that is a folder inside `dir`.
fn subfolder(dir: &Path, names: &[&str], what: &str) -> Result<PathBuf> {
    names
        .iter()
        .map(|n| dir.join(n))
        .find(|p| p.is_dir())
        .ok_or_else(|| {
            Error::file(
                dir.display(),
                format!(
                    "no {what} folder (`{}`) in the NEMOH run folder",
                    names.join("` or `")
                ),
            )
        })
}

fn read_text(p: &Path) -> Result<String> {
    crate::input_file::read_text(p)
}

/// True when `head` (the start of a text file) looks like a `Nemoh.cal`.
pub fn looks_like_cal(head: &str) -> bool {
    let first = head.lines().next().unwrap_or("").trim_start();
    first.starts_with("---") && first.to_ascii_lowercase().contains("environment")
}

/// Radiation coefficients of RadiationCoefficients.tec (zone j: the motion of the j-th DOF
/// of Nemoh.cal), in the file's DOF and frequency order, checked against Nemoh.cal's
/// frequencies.
struct Radiation {
    file: String,
    omega: Vec<f64>,
    added_mass: Vec<DMatrix<f64>>,
    damping: Vec<DMatrix<f64>>,
}

/// A Tecplot file of `path` with a pair of value columns (`what.0`) per force of the `n` of
/// `cal_file`, with its name; else an error saying a DOF is missing (then `what.1`).
fn read_pairs(
    path: &Path,
    n: usize,
    what: (&str, &str),
    cal_file: &str,
) -> Result<(String, tec::Tec)> {
    let file = path.display().to_string();
    let t = parse_tec(&file, &read_text(path)?)?;
    if t.columns != 2 * n {
        return Err(Error::parse(
            &file,
            1,
            format!(
                "{} value columns, expected {} for each of the {n} forces of {cal_file}: a missing DOF{}",
                t.columns, what.0, what.1
            ),
        ));
    }
    Ok((file, t))
}

fn read_radiation(results: &Path, cal: &Cal, cal_file: &str) -> Result<Radiation> {
    // Every body's DOFs in the file's order: body k's start at offsets[k − 1].
    let offsets: Vec<usize> = cal
        .bodies
        .iter()
        .scan(0, |o, b| {
            let at = *o;
            *o += b.dofs.len();
            Some(at)
        })
        .collect();
    let n: usize = cal.bodies.iter().map(|b| b.dofs.len()).sum();
    let rad_path = results.join("RadiationCoefficients.tec");
    let (rad_file, rad) = read_pairs(
        &rad_path,
        n,
        ("A and B", ", or not this run's file"),
        cal_file,
    )?;
    if rad.zones.len() != n {
        let end = rad
            .zones
            .last()
            .and_then(|z| z.rows.last())
            .map_or(1, |r| r.0);
        return Err(Error::parse(
            &rad_file,
            end,
            format!(
                "the file ends after {} zone(s), expected one per degree of freedom of {cal_file} ({n}): a missing DOF?",
                rad.zones.len()
            ),
        ));
    }
    let omega_file = zone_omega(&rad.zones[0], rad.unit, &rad_file)?;
    let (n_cal, lo, hi, cal_line) = cal.freqs;
    let (flo, fhi) = omega_file
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &w| (a.min(w), b.max(w)));
    if omega_file.len() != n_cal || (flo - lo).abs() > 1e-4 * lo || (fhi - hi).abs() > 1e-4 * hi {
        return Err(Error::parse(
            cal_file,
            cal_line,
            format!(
                "{n_cal} frequencies from {lo:.6} to {hi:.6} rad/s here, but {} from {flo:.6} to {fhi:.6} rad/s in {rad_file}: results of another run, or a wrong frequency unit",
                omega_file.len()
            ),
        ));
    }
    let nw = omega_file.len();
    let mut a = vec![DMatrix::zeros(n, n); nw];
    let mut b = vec![DMatrix::zeros(n, n); nw];
    let mut seen = vec![false; n];
    for z in &rad.zones {
        let (body, j) = motion_of(z, &rad_file)?;
        let Some(nb) = body.checked_sub(1).and_then(|b| cal.bodies.get(b)) else {
            return Err(Error::parse(
                &rad_file,
                z.line,
                format!(
                    "body {body}, but {cal_file} lists {} bod{}: not this run's file",
                    cal.bodies.len(),
                    if cal.bodies.len() == 1 { "y" } else { "ies" }
                ),
            ));
        };
        let nj = nb.dofs.len();
        if !(1..=nj).contains(&j) || std::mem::replace(&mut seen[offsets[body - 1] + j - 1], true) {
            return Err(Error::parse(
                &rad_file,
                z.line,
                format!(
                    "DoF {j} of body {body}: expected each of 1…{nj} once (the DOFs of body {body} in {cal_file})"
                ),
            ));
        }
        let j = offsets[body - 1] + j;
        same_frequencies(
            &zone_omega(z, rad.unit, &rad_file)?,
            &omega_file,
            z,
            &rad_file,
            "the first zone",
        )?;
        for (k, (_, r)) in z.rows.iter().enumerate() {
            for i in 0..n {
                a[k][(i, j - 1)] = r[1 + 2 * i];
                b[k][(i, j - 1)] = r[2 + 2 * i];
            }
        }
    }

    Ok(Radiation {
        file: rad_file,
        omega: omega_file,
        added_mass: a,
        damping: b,
    })
}

/// The excitation at the requested heading (ExcitationForce.tec, else diffraction +
/// Froude–Krylov), in the file's DOF and frequency order (checked against the radiation
/// file's frequencies `omega_file` of `rad_file`), the heading found (°), and the
/// Froude–Krylov part alone when `FKForce.tec` is there.
type Excitation = (
    Vec<DVector<Complex64>>,
    f64,
    Option<Vec<DVector<Complex64>>>,
);
fn read_excitation(
    results: &Path,
    n: usize,
    omega_file: &[f64],
    rad_file: &str,
    cal_file: &str,
    opts: &LoadOptions,
) -> Result<Excitation> {
    let (x, heading) = read_forces(results, n, omega_file, rad_file, cal_file, opts, None)?;
    let fk_path = results.join("FKForce.tec");
    let fk = if fk_path.is_file() {
        let only = Some(fk_path.as_path());
        Some(read_forces(results, n, omega_file, rad_file, cal_file, opts, only)?.0)
    } else {
        None
    };
    Ok((x, heading, fk))
}

/// The sum of the force files (`only`, else ExcitationForce.tec, else diffraction +
/// Froude–Krylov) at the requested heading, and the heading found.
fn read_forces(
    results: &Path,
    n: usize,
    omega_file: &[f64],
    rad_file: &str,
    cal_file: &str,
    opts: &LoadOptions,
    only: Option<&Path>,
) -> Result<(Vec<DVector<Complex64>>, f64)> {
    let nw = omega_file.len();
    let exc_path = results.join("ExcitationForce.tec");
    let parts: Vec<PathBuf> = if let Some(p) = only {
        vec![p.to_path_buf()]
    } else if exc_path.is_file() {
        vec![exc_path]
    } else {
        vec![
            results.join("DiffractionForce.tec"),
            results.join("FKForce.tec"),
        ]
    };
    let mut x = vec![DVector::from_element(n, Complex64::new(0.0, 0.0)); nw];
    let mut heading = opts.heading_deg;
    for p in &parts {
        if !p.is_file() {
            return Err(Error::file(
                results.display(),
                "neither `ExcitationForce.tec` nor `DiffractionForce.tec` + `FKForce.tec`",
            ));
        }
        let (f, tec) = read_pairs(p, n, ("|F| and arg F", "?"), cal_file)?;
        let betas: Vec<f64> = tec
            .zones
            .iter()
            .map(|z| beta_of(z, &f))
            .collect::<Result<_>>()?;
        let zi = find_heading(&betas, opts.heading_deg, &f)?;
        heading = betas[zi];
        let z = &tec.zones[zi];
        same_frequencies(&zone_omega(z, tec.unit, &f)?, omega_file, z, &f, rad_file)?;
        for (k, (_, r)) in z.rows.iter().enumerate() {
            for i in 0..n {
                // e^{−iωt} → e^{+iωt}: the phase changes sign.
                x[k][i] += Complex64::from_polar(r[1 + 2 * i], -r[2 + 2 * i]);
            }
        }
    }

    Ok((x, heading))
}

/// Reads a NEMOH run (see the module docs) from its folder or its `Nemoh.cal`.
/// `opts.rho` and `opts.g`, when given, must agree with `Nemoh.cal` (the results
/// are dimensional), as must `opts.depth`.
pub fn read(path: &str, opts: &LoadOptions) -> Result<HydroData> {
    read_body(path, opts, None)
}

/// [`read`] of one body (the stem of its mesh file in `Nemoh.cal`, or its 1-based number)
/// of a multi-body run, the others held fixed and the couplings to them dropped (said in a
/// check, [`super::body`]); `None` for a single-body run. Body k's hydrostatics are the mesh
/// folder's `KH_<k−1>.dat` and `Hydrostatics_<k−1>.dat` (NEMOH's names for several bodies).
pub fn read_body(path: &str, opts: &LoadOptions, body: Option<&str>) -> Result<HydroData> {
    opts.validate()?;
    let dir = run_folder(path);
    let cal_path = if Path::new(path).is_file() {
        PathBuf::from(path)
    } else {
        dir.join("Nemoh.cal")
    };
    if !cal_path.is_file() {
        return Err(Error::file(
            path,
            "not a NEMOH run folder: expected a `Nemoh.cal` in it (and `Results/`, `Mesh/` beside)",
        ));
    }
    let cal_file = cal_path.display().to_string();
    let cal = parse_cal(&cal_file, &read_text(&cal_path)?)?;
    let nb = cal.bodies.len();
    let names: Vec<String> = cal.bodies.iter().map(|b| b.name.clone()).collect();
    let choice = super::body::choose(body, nb, &names, &cal_file, 6 * nb, true)?;
    let results = subfolder(&dir, &["Results", "results"], "results")?;
    let mesh = subfolder(&dir, &["Mesh", "mesh"], "mesh")?;
    // Every body's DOFs, in the order of the results' rows and columns.
    let all: Vec<(usize, &CalDof)> = cal
        .bodies
        .iter()
        .enumerate()
        .flat_map(|(k, b)| b.dofs.iter().map(move |d| (k + 1, d)))
        .collect();
    let n_all = all.len();

    let Radiation {
        file: rad_file,
        omega: omega_file,
        added_mass: a,
        damping: b,
    } = read_radiation(&results, &cal, &cal_file)?;
    let nw = omega_file.len();
    // NEMOH 3 repeats A and B in CM.dat and CA.dat: a check that both say the same.
    let mut notes = vec![];
    for (name, what, tec) in [("CM.dat", "A", &a), ("CA.dat", "B", &b)] {
        let p = results.join(name);
        if p.is_file() {
            let f = p.display().to_string();
            let blocks = parse_per_frequency(&f, &read_text(&p)?, n_all)?;
            notes.push(repeat_check(name, what, &blocks, &omega_file, tec, &f)?);
        }
    }

    let (x, heading, fk) =
        read_excitation(&results, n_all, &omega_file, &rad_file, &cal_file, opts)?;
    // The body read: the only one, or the one chosen.
    let number = choice.as_ref().map_or(1, |c| c.number);
    let suffix = if nb == 1 {
        String::new()
    } else {
        format!("_{}", number - 1)
    };
    // Hydrostatics: KH.dat (KH_<k−1>.dat of body k of several) is 6×6 whatever the DOFs.
    let kh_path = mesh.join(format!("KH{suffix}.dat"));
    let kh_file = kh_path.display().to_string();
    let kh = parse_kh(&kh_file, &read_text(&kh_path)?)?;
    let hs_path = mesh.join(format!("Hydrostatics{suffix}.dat"));
    let volume = if hs_path.is_file() {
        Some(parse_displacement(
            &hs_path.display().to_string(),
            &read_text(&hs_path)?,
        )?)
    } else {
        None
    };

    let rho = file_value(opts.rho, cal.rho.0, "rho", &cal_file, cal.rho.1)?;
    let g = file_value(opts.g, cal.g.0, "g", &cal_file, cal.g.1)?;
    check_depth(opts.depth, cal.depth, &cal_file, cal.depth_line)?;

    // The body's DOFs in WAMIT order (positions in the results), the frequencies ascending.
    let mut order: Vec<usize> = (0..n_all).filter(|&i| all[i].0 == number).collect();
    order.sort_by_key(|&i| all[i].1.dof);
    let n = order.len();
    let mut rows: Vec<usize> = (0..nw).collect();
    rows.sort_by(|&p, &q| omega_file[p].total_cmp(&omega_file[q]));
    let omega: Vec<f64> = rows.iter().map(|&k| omega_file[k]).collect();
    if let Some(w) = omega.windows(2).find(|w| w[1] <= w[0]) {
        return Err(Error::file(
            &rad_file,
            format!("the frequency {} rad/s is given twice", w[0]),
        ));
    }
    let perm = |m: &DMatrix<f64>| DMatrix::from_fn(n, n, |r, c| m[(order[r], order[c])]);
    let added: Vec<DMatrix<f64>> = rows.iter().map(|&k| perm(&a[k])).collect();
    let damping: Vec<DMatrix<f64>> = rows.iter().map(|&k| perm(&b[k])).collect();
    let sorted = |x: &[DVector<Complex64>]| -> Vec<DVector<Complex64>> {
        rows.iter()
            .map(|&k| DVector::from_fn(n, |r, _| x[k][order[r]]))
            .collect()
    };
    let excitation = sorted(&x);
    let froude_krylov = fk.as_deref().map(sorted);
    let dofs: Vec<Dof> = order.iter().map(|&i| all[i].1.dof).collect();
    let hydrostatic = DMatrix::from_fn(n, n, |r, c| kh[(dofs[r].wamit() - 1, dofs[c].wamit() - 1)]);

    let (ainf, detail) = checks::estimate_added_mass_inf(&omega, &added)?;
    notes.insert(0, checks::ainf_estimated_check(detail));
    if let Some(c) = &choice {
        // Modes numbered as WAMIT's, 6 per body, for the size of the couplings dropped.
        let modes: Vec<usize> = all
            .iter()
            .map(|(k, d)| super::body::mode_number(*k, d.dof))
            .collect();
        notes.push(super::body::dropped_check(c, &modes, &b));
    }
    let name = dir
        .canonicalize()
        .ok()
        .and_then(|d| d.file_name().map(|s| s.to_string_lossy().into_owned()))
        .unwrap_or_else(|| path.to_string());
    let mut h = HydroData {
        name,
        source: path.to_string(),
        rho,
        g,
        depth: cal.depth,
        dofs,
        omega,
        added_mass: added,
        damping,
        excitation,
        froude_krylov,
        heading_deg: heading,
        added_mass_zero: None,
        added_mass_inf: ainf,
        added_mass_inf_estimated: true,
        hydrostatic,
        displaced_volume: volume,
        mass_matrix: None,
        checks: notes,
    };
    checks::run(&mut h)?;
    Ok(h)
}

/// NEMOH 3's `CA.dat` / `CM.dat`: a `Nb de frequency : N` line, then per frequency
/// a line with ω (rad/s) and n rows of n values, row r the radiating DOF r.
#[cfg(test)]
mod tests {
    use super::*;

    const CAL: &str = "--- Environment ---\n1000.0 ! RHO\n9.81 ! G\n0. ! DEPTH\n0. 0. ! XEFF YEFF\n--- Description of floating bodies ---\n1 ! Number of bodies\n--- Body 1 ---\nmesh.dat\n10 5\n2\n1 0. 0. 1. 0. 0. 0.\n2 0. 1. 0. 0. 0. -1.\n2\n1 0. 0. 1. 0. 0. 0.\n2 0. 1. 0. 0. 0. -1.\n0\n--- Load cases to be solved ---\n1 2 0.5 1.0 ! type N min max\n1 0. 0.\n";

    #[test]
    fn cal_gives_environment_dofs_and_frequencies_of_nemoh_3() {
        let c = parse_cal("Nemoh.cal", CAL).unwrap();
        assert_eq!(c.rho.0, 1000.0);
        assert_eq!(c.depth, None, "depth 0 is deep water");
        let d: Vec<Dof> = c.bodies[0].dofs.iter().map(|d| d.dof).collect();
        assert_eq!(d, vec![Dof::Heave, Dof::Pitch]);
        assert_eq!(c.bodies[0].dofs[1].point, [0.0, 0.0, -1.0]);
        assert_eq!(c.freqs.0, 2);
    }

    #[test]
    fn a_period_frequency_line_is_turned_into_rad_per_second() {
        let t = CAL.replace("1 2 0.5 1.0", "3 2 4.0 8.0");
        let c = parse_cal("Nemoh.cal", &t).unwrap();
        assert!((c.freqs.1 - std::f64::consts::TAU / 8.0).abs() < 1e-12);
        assert!((c.freqs.2 - std::f64::consts::TAU / 4.0).abs() < 1e-12);
    }

    #[test]
    fn a_second_body_the_file_does_not_describe_is_an_error_at_the_line_where_it_should_be() {
        let t = CAL.replace("1 ! Number of bodies", "2 ! Number of bodies");
        let e = parse_cal("Nemoh.cal", &t).unwrap_err().to_string();
        assert!(
            e.starts_with("Nemoh.cal:18:") && e.contains("--- Body 2"),
            "{e}"
        );
    }

    #[test]
    fn two_bodies_are_read_with_their_mesh_names_and_dofs() {
        let body1 = "--- Body 1 ---\nmesh.dat\n10 5\n2\n1 0. 0. 1. 0. 0. 0.\n2 0. 1. 0. 0. 0. -1.\n2\n1 0. 0. 1. 0. 0. 0.\n2 0. 1. 0. 0. 0. -1.\n0\n";
        let body2 = "--- Body 2 ---\nspar.dat ! Name of mesh file\n10 5\n1\n1 0. 0. 1. 0. 0. 0.\n1\n1 0. 0. 1. 0. 0. 0.\n0\n";
        let t = CAL
            .replace("1 ! Number of bodies", "2 ! Number of bodies")
            .replace(body1, &format!("{body1}{body2}"));
        let c = parse_cal("Nemoh.cal", &t).unwrap();
        let names: Vec<&str> = c.bodies.iter().map(|b| b.name.as_str()).collect();
        assert_eq!(names, ["mesh", "spar"]);
        assert_eq!(c.bodies[1].dofs.len(), 1);
        assert_eq!(c.bodies[1].dofs[0].dof, Dof::Heave);
        assert_eq!(c.freqs.0, 2);
    }

    #[test]
    fn a_tec_header_names_its_frequency_unit() {
        let t = "VARIABLES=\"T (s)\"\n\"A\" \"B\"\nZone t=\"Motion of body 1 in DoF 1\",I= 1,F=POINT\n 8.0 1.0 2.0\n";
        let tec = parse_tec("x.tec", t).unwrap();
        assert_eq!(tec.unit, FreqUnit::Period);
        assert_eq!(tec.columns, 2);
        let e = parse_tec("x.tec", &t.replace("T (s)", "k (1/m)"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("x.tec:1:") && e.contains("w (rad/s)"), "{e}");
    }
}
