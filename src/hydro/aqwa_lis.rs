//! ANSYS AQWA-LINE `.LIS` listings: the hydrodynamic data of a one-structure run read from
//! the tables it prints, for a user who kept the listing and not the `.AH1` database.
//!
//! ```no_run
//! use wecstudy::hydro::{aqwa_lis, LoadOptions};
//! # fn main() -> wecstudy::Result<()> {
//! let h = aqwa_lis::read("cylinder.LIS", &LoadOptions::default())?;
//! println!("{} frequencies, C33 = {:.4e} N/m", h.omega.len(), h.hydrostatic[(2, 2)]);
//! # Ok(()) }
//! ```
//!
//! What is read, in the listing's SI units and conventions (those of the `.AH1`,
//! [`super::aqwa`]: about the COG, excitation phases lags relative to the wave crest at
//! the COG, so F̂ = |F| e^{−iφ}):
//!
//! | listing table | read as |
//! | --- | --- |
//! | `G L O B A L   P A R A M E T E R S`: water depth, density, gravity | m, kg/m³, m/s² |
//! | `M A S S   A N D   I N E R T I A`: the `T O T A L` mass and the inertia matrix | kg, kg·m² |
//! | `MESH BASED DISPLACEMENT` | displaced volume, m³ |
//! | `STIFFNESS MATRIX` (natural frequencies section) | hydrostatic stiffness |
//! | per `WAVE PERIOD = … WAVE FREQUENCY = …`: `ADDED  MASS`, `DAMPING` | A(ω), B(ω) |
//! | `FROUDE KRYLOV + DIFFRACTION FORCES-VARIATION WITH WAVE PERIOD/FREQUENCY`, per direction | F̂(ω) |
//!
//! The listing prints A and B to 5 significant digits, as the `.AH1`, but the excitation to
//! 3 (the `.AH1`: 5): where both exist, the `.AH1` is the better source. ω is taken from the
//! printed frequency or period, whichever has more digits. A listing holds no A(∞): it is
//! estimated from the highest frequencies, and said so (as for an `.AH1` without LHFR). A
//! listing of several structures is refused: read one body of the run's `.AH1`.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::{Dof, HydroData, LoadOptions, check_depth, checks, file_value, find_heading};
use crate::{Error, Result};

/// The row labels of a printed 6×6 matrix, in order.
const ROWS: [&str; 6] = ["X", "Y", "Z", "RX", "RY", "RZ"];

/// True when the start of a text file looks like an AQWA listing.
pub fn looks_like_lis(head: &str) -> bool {
    let up = head.to_ascii_uppercase();
    up.contains("AQWA") && !head.starts_with('*')
}

/// Reads an AQWA `.LIS` listing (see the module docs).
pub fn read(path: &str, opts: &LoadOptions) -> Result<HydroData> {
    let text = std::fs::read(path)
        .map_err(|e| Error::file(path, format!("cannot read: {e}")))
        .map(|b| String::from_utf8_lossy(&b).into_owned())?;
    let name = std::path::Path::new(path)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("aqwa")
        .to_string();
    parse(&name, path, &text, opts)
}

/// The numbers of `s` (tokens that parse as finite numbers).
fn numbers(s: &str) -> Vec<f64> {
    s.split_whitespace()
        .filter_map(|t| t.parse::<f64>().ok())
        .filter(|v| v.is_finite())
        .collect()
}

/// The number after the last `=` of `s`.
fn value_after_eq(s: &str) -> Option<f64> {
    s.rsplit_once('=')
        .and_then(|(_, v)| numbers(v).first().copied())
}

/// The first line (index) from `from` containing `key`.
fn find(lines: &[&str], from: usize, key: &str) -> Option<usize> {
    (from..lines.len()).find(|&k| lines[k].contains(key))
}

/// The value after `=` on the first line containing `key`, or an error naming it.
fn keyed(lines: &[&str], key: &str, what: &str, file: &str) -> Result<(f64, usize)> {
    let k = find(lines, 0, key).ok_or_else(|| {
        Error::file(
            file,
            format!("no `{key}` line ({what}): not an AQWA-LINE listing, or truncated"),
        )
    })?;
    let v = value_after_eq(lines[k])
        .ok_or_else(|| Error::parse(file, k + 1, format!("no number after `=` for {what}")))?;
    Ok((v, k + 1))
}

/// The 6×6 matrix printed after line `from`: the next six rows labelled X … RZ, six numbers
/// each (blank lines between them), within 12 lines; `title` names it in errors.
fn matrix_after(lines: &[&str], from: usize, title: &str, file: &str) -> Result<DMatrix<f64>> {
    let mut m = DMatrix::zeros(6, 6);
    let mut k = from + 1;
    for (r, label) in ROWS.iter().enumerate() {
        let start = k;
        loop {
            let Some(l) = lines.get(k) else {
                return Err(Error::parse(
                    file,
                    from + 1,
                    format!("`{title}` ends before its row {label} (truncated file?)"),
                ));
            };
            k += 1;
            let v = numbers(l);
            // The column heading `X Y Z RX RY RZ` starts with a label too, without numbers.
            if l.split_whitespace().next() == Some(*label) && !v.is_empty() {
                if v.len() != 6 {
                    return Err(Error::parse(
                        file,
                        k,
                        format!(
                            "`{title}` row {label}: expected 6 numbers, found {}",
                            v.len()
                        ),
                    ));
                }
                for (c, x) in v.into_iter().enumerate() {
                    m[(r, c)] = x;
                }
                break;
            }
            if k - start > 12 {
                return Err(Error::parse(
                    file,
                    from + 1,
                    format!("`{title}` has no row {label}"),
                ));
            }
        }
    }
    Ok(m)
}

/// The excitation tables (`FROUDE KRYLOV + DIFFRACTION`): per direction (degrees) the rows
/// (line, period, frequency, 12 values) in print order.
type ForceRows = Vec<(usize, f64, f64, [f64; 12])>;

fn force_tables(lines: &[&str], file: &str) -> Result<Vec<(f64, ForceRows)>> {
    const KEY: &str = "FROUDE KRYLOV + DIFFRACTION FORCES-VARIATION WITH WAVE PERIOD";
    let mut tables: Vec<(f64, ForceRows)> = Vec::new();
    let mut k = 0;
    while let Some(t) = find(lines, k, KEY) {
        // Past the column headings: the rows start at the first line of ≥ 14 numbers.
        k = t + 1;
        while k < lines.len() && numbers(lines[k]).len() < 14 {
            if k - t > 10 {
                return Err(Error::parse(
                    file,
                    t + 1,
                    "an excitation table without rows",
                ));
            }
            k += 1;
        }
        while let Some(l) = lines.get(k) {
            let v = numbers(l);
            let vals = match v.len() {
                15 => {
                    tables.push((v[2], Vec::new()));
                    [&v[..2], &v[3..]].concat()
                }
                14 => v,
                _ => break,
            };
            let Some(last) = tables.last_mut() else {
                return Err(Error::parse(
                    file,
                    k + 1,
                    "an excitation row before its wave direction",
                ));
            };
            let mut x = [0.0; 12];
            x.copy_from_slice(&vals[2..]);
            last.1.push((k + 1, vals[0], vals[1], x));
            k += 1;
        }
    }
    Ok(tables)
}

/// ω from a printed period and frequency: the one with more significant digits (the
/// listing prints the period to 3 decimals, the frequency to 4).
fn omega_of(period: f64, freq: f64) -> f64 {
    if 5e-5 / freq < 5e-4 / period {
        freq
    } else {
        std::f64::consts::TAU / period
    }
}

/// Parses the text of a `.LIS` (see [`read`]); `file` names it in errors.
pub fn parse(name: &str, file: &str, text: &str, opts: &LoadOptions) -> Result<HydroData> {
    opts.validate()?;
    let lines: Vec<&str> = text.lines().collect();
    if !lines
        .iter()
        .take(80)
        .any(|l| l.to_ascii_uppercase().contains("AQWA"))
    {
        return Err(Error::parse(
            file,
            1,
            "expected an AQWA-LINE listing (no `Aqwa` in its first lines)",
        ));
    }
    // One structure: `F O R   S T R U C T U R E   N` headings of any other N refuse it.
    let structure = |l: &str| {
        l.split_once("S T R U C T U R E")
            .and_then(|(_, r)| r.split_whitespace().next())
            .and_then(|t| t.parse::<usize>().ok())
    };
    if let Some(k) = lines
        .iter()
        .position(|l| structure(l).is_some_and(|n| n != 1))
    {
        return Err(Error::parse(
            file,
            k + 1,
            "a listing of several structures: read one body of the run's .AH1 instead (device.body)",
        ));
    }
    let (depth_f, dl) = keyed(&lines, "WATER  DEPTH", "the water depth", file)?;
    let (rho_f, rl) = keyed(&lines, "DENSITY  OF  WATER", "the density", file)?;
    let (g_f, gl) = keyed(&lines, "ACCELERATION  DUE  TO GRAVITY", "gravity", file)?;
    for (v, what, l) in [
        (depth_f, "water depth", dl),
        (rho_f, "density", rl),
        (g_f, "gravity", gl),
    ] {
        if v <= 0.0 {
            return Err(Error::parse(file, l, format!("the {what} {v} must be > 0")));
        }
    }
    let rho = file_value(opts.rho, rho_f, "rho", file, rl)?;
    let g = file_value(opts.g, g_f, "g", file, gl)?;
    check_depth(opts.depth, Some(depth_f), file, dl)?;

    let (volume, _) = keyed(
        &lines,
        "MESH BASED DISPLACEMENT",
        "the displaced volume",
        file,
    )?;
    let mass_matrix = mass(&lines, file)?;
    let s = find(&lines, 0, "STIFFNESS MATRIX").ok_or_else(|| {
        Error::file(
            file,
            "no `STIFFNESS MATRIX` (hydrostatics): truncated listing?",
        )
    })?;
    let stiffness = matrix_after(&lines, s, "STIFFNESS MATRIX", file)?;

    // The per-frequency blocks: `WAVE PERIOD = p   WAVE FREQUENCY = f`, then A and B.
    let (mut omega, mut added, mut damping) = (Vec::new(), Vec::new(), Vec::new());
    let mut k = 0;
    while let Some(p) = find(&lines, k, "WAVE PERIOD =") {
        let l = lines[p];
        let (Some(per), Some(fr)) = (
            l.split("WAVE FREQUENCY").next().and_then(value_after_eq),
            value_after_eq(l),
        ) else {
            return Err(Error::parse(
                file,
                p + 1,
                "expected `WAVE PERIOD = p   WAVE FREQUENCY = f`",
            ));
        };
        let a = find(&lines, p, "ADDED  MASS")
            .filter(|&a| a < p + 8)
            .ok_or_else(|| Error::parse(file, p + 1, "no `ADDED  MASS` after this wave period"))?;
        added.push(matrix_after(&lines, a, "ADDED  MASS", file)?);
        let d = find(&lines, a, "DAMPING")
            .filter(|&d| d < a + 24)
            .ok_or_else(|| Error::parse(file, a + 1, "no `DAMPING` after this added mass"))?;
        damping.push(matrix_after(&lines, d, "DAMPING", file)?);
        omega.push(omega_of(per, fr));
        k = d + 1;
    }
    if omega.is_empty() {
        return Err(Error::file(
            file,
            "no `WAVE PERIOD = …` blocks of added mass and damping: not an AQWA-LINE listing, or a run without them",
        ));
    }

    let tables = force_tables(&lines, file)?;
    let headings: Vec<f64> = tables.iter().map(|t| t.0).collect();
    if headings.is_empty() {
        return Err(Error::file(
            file,
            "no `FROUDE KRYLOV + DIFFRACTION FORCES` table (the excitation)",
        ));
    }
    let hi = find_heading(&headings, opts.heading_deg, file)?;
    let rows = &tables[hi].1;
    if rows.len() != omega.len() {
        return Err(Error::parse(
            file,
            rows.first().map_or(1, |r| r.0),
            format!(
                "the excitation at {}° has {} frequencies, the added mass and damping {}",
                headings[hi],
                rows.len(),
                omega.len()
            ),
        ));
    }
    let mut excitation = Vec::with_capacity(rows.len());
    for (k, (line, per, fr, v)) in rows.iter().enumerate() {
        let w = omega_of(*per, *fr);
        if (w - omega[k]).abs() > 2e-3 * omega[k] {
            return Err(Error::parse(
                file,
                *line,
                format!(
                    "excitation row at ω = {w} rad/s where the added mass has {} rad/s",
                    omega[k]
                ),
            ));
        }
        excitation.push(DVector::from_iterator(
            6,
            (0..6).map(|d| Complex64::from_polar(v[2 * d], -v[2 * d + 1].to_radians())),
        ));
    }

    let mut notes = Vec::new();
    let (ainf, detail) = checks::estimate_added_mass_inf(&omega, &added)?;
    notes.push(checks::ainf_estimated_check(detail));
    let mut h = HydroData {
        name: name.to_string(),
        source: file.to_string(),
        rho,
        g,
        depth: Some(depth_f),
        dofs: Dof::ALL.to_vec(),
        omega,
        added_mass: added,
        damping,
        excitation,
        heading_deg: headings[hi],
        added_mass_zero: None,
        added_mass_inf: ainf,
        added_mass_inf_estimated: true,
        hydrostatic: stiffness,
        displaced_volume: Some(volume),
        froude_krylov: None,
        mass_matrix: Some(mass_matrix),
        checks: notes,
    };
    checks::run(&mut h)?;
    Ok(h)
}

/// The mass matrix of the `M A S S   A N D   I N E R T I A` section: the `T O T A L` mass on
/// the translations, the printed inertia matrix (about the COG) on the rotations.
fn mass(lines: &[&str], file: &str) -> Result<DMatrix<f64>> {
    let sec = find(lines, 0, "M A S S   A N D   I N E R T I A")
        .ok_or_else(|| Error::file(file, "no `M A S S   A N D   I N E R T I A` section"))?;
    let t = find(lines, sec, "T O T A L")
        .filter(|&t| t < sec + 40)
        .ok_or_else(|| Error::parse(file, sec + 1, "no `T O T A L` mass row"))?;
    let v = numbers(lines[t]);
    if v.len() < 2 {
        return Err(Error::parse(
            file,
            t + 1,
            "expected the element count, mass and weight",
        ));
    }
    let m = v[v.len() - 2];
    let i = find(lines, t, "INERTIA MATRIX")
        .filter(|&i| i < t + 20)
        .ok_or_else(|| Error::parse(file, t + 1, "no `INERTIA MATRIX` after the total mass"))?;
    let mut rows = Vec::new();
    for (k, l) in lines.iter().enumerate().skip(i) {
        let v = numbers(l);
        if v.len() == 3 {
            rows.push(v);
        }
        if rows.len() == 3 || k > i + 8 {
            break;
        }
    }
    if rows.len() != 3 {
        return Err(Error::parse(
            file,
            i + 1,
            "the inertia matrix has not 3 rows of 3",
        ));
    }
    let mut mm = DMatrix::zeros(6, 6);
    for d in 0..3 {
        mm[(d, d)] = m;
        for c in 0..3 {
            mm[(3 + d, 3 + c)] = rows[d][c];
        }
    }
    Ok(mm)
}
