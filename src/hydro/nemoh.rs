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
//!   the number of bodies (one is read), the body's degrees of freedom and
//!   generalised forces (`1 nx ny nz x y z` a translation along n, `2 …` a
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
//!   when present, `Hydrostatics.dat` (`Displacement = V`, m³).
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

use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::wamit::num;
use super::{Dof, HydroData, LoadOptions, check_depth, checks, file_value, find_heading};
use crate::{Error, Result};

/// One degree of freedom (or generalised force) line of `Nemoh.cal`.
#[derive(Debug, Clone, PartialEq)]
struct CalDof {
    dof: Dof,
    /// The rotation point (x, y, z), m; unused for translations.
    point: [f64; 3],
    line: usize,
}

/// What is read from `Nemoh.cal`.
#[derive(Debug)]
struct Cal {
    rho: (f64, usize),
    g: (f64, usize),
    /// `None` for deep water (NEMOH's depth 0).
    depth: Option<f64>,
    depth_line: usize,
    dofs: Vec<CalDof>,
    /// Number of frequencies and the first and last as ω (rad/s), and the line.
    freqs: (usize, f64, f64, usize),
}

/// The numbers at the start of a line, before any `!` comment or text.
fn leading_numbers(s: &str) -> Vec<f64> {
    s.split('!')
        .next()
        .unwrap_or("")
        .split_whitespace()
        .map_while(|t| t.replace(['D', 'd'], "E").parse::<f64>().ok())
        .collect()
}

/// An angular frequency from a value in NEMOH's unit type 1 (rad/s), 2 (Hz) or 3 (s).
fn to_omega(v: f64, unit: FreqUnit) -> f64 {
    match unit {
        FreqUnit::RadPerSecond => v,
        FreqUnit::Hertz => std::f64::consts::TAU * v,
        FreqUnit::Period => std::f64::consts::TAU / v,
    }
}

/// The unit of a frequency column or of `Nemoh.cal`'s frequency line.
#[derive(Debug, Clone, Copy, PartialEq)]
enum FreqUnit {
    RadPerSecond,
    Hertz,
    Period,
}

/// Reads `Nemoh.cal` line by line: the positions of its lines are its format.
struct Cursor<'a> {
    file: &'a str,
    lines: Vec<&'a str>,
    /// Index of the next line to read.
    k: usize,
}

impl Cursor<'_> {
    /// The next line's leading numbers (at least `want`); `what` says what was expected.
    fn next(&mut self, want: usize, what: &str) -> Result<(Vec<f64>, usize)> {
        let line = self.k + 1;
        let s = self.lines.get(self.k).ok_or_else(|| {
            Error::parse(
                self.file,
                line,
                format!("the file ends where {what} was expected (truncated Nemoh.cal?)"),
            )
        })?;
        self.k += 1;
        let v = leading_numbers(s);
        if v.len() < want {
            return Err(Error::parse(
                self.file,
                line,
                format!(
                    "expected {what} ({want} number{}), found `{}`",
                    if want == 1 { "" } else { "s" },
                    s.trim()
                ),
            ));
        }
        Ok((v, line))
    }

    /// Skips a `--- <what>` header line, or errors.
    fn header(&mut self, what: &str) -> Result<()> {
        let line = self.k + 1;
        match self.lines.get(self.k) {
            Some(s) if s.trim_start().starts_with("---") => {
                self.k += 1;
                Ok(())
            }
            Some(s) => Err(Error::parse(
                self.file,
                line,
                format!(
                    "expected the `--- {what}` header of a Nemoh.cal, found `{}`",
                    s.trim()
                ),
            )),
            None => Err(Error::parse(
                self.file,
                line,
                format!("the file ends before `--- {what}` (truncated Nemoh.cal?)"),
            )),
        }
    }

    /// The list of degrees of freedom or of generalised forces of a body.
    fn dof_list(&mut self, what: &str) -> Result<Vec<CalDof>> {
        let file = self.file;
        let (v, l) = self.next(1, &format!("the number of {what}"))?;
        let n = v[0];
        if !((1.0..=6.0).contains(&n) && n.fract() == 0.0) {
            return Err(Error::parse(
                file,
                l,
                format!("{n} {what}: expected 1 to 6 for one rigid body"),
            ));
        }
        (0..n as usize)
            .map(|_| {
                let (v, l) = self.next(
                    7,
                    &format!(
                        "one of the {n} {what} (`1 nx ny nz x y z` translation or `2 …` rotation)"
                    ),
                )?;
                let axis = [v[1], v[2], v[3]];
                let a = match axis {
                    [x, y, z] if x == 1.0 && y == 0.0 && z == 0.0 => 0,
                    [x, y, z] if x == 0.0 && y == 1.0 && z == 0.0 => 1,
                    [x, y, z] if x == 0.0 && y == 0.0 && z == 1.0 => 2,
                    _ => {
                        return Err(Error::parse(
                            file,
                            l,
                            format!(
                                "direction {axis:?} is not a coordinate axis: only surge … yaw modes are read"
                            ),
                        ));
                    }
                };
                let dof = match v[0] {
                    1.0 => Dof::ALL[a],
                    2.0 => Dof::ALL[3 + a],
                    t => {
                        return Err(Error::parse(
                            file,
                            l,
                            format!("type {t}: expected 1 (translation) or 2 (rotation)"),
                        ));
                    }
                };
                Ok(CalDof {
                    dof,
                    point: [v[4], v[5], v[6]],
                    line: l,
                })
            })
            .collect()
    }
}

fn parse_cal(file: &str, text: &str) -> Result<Cal> {
    let mut cur = Cursor {
        file,
        lines: text.lines().collect(),
        k: 0,
    };
    cur.header("Environment")?;
    let positive = |v: f64, line: usize, what: &str| -> Result<f64> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(Error::parse(file, line, format!("{what} {v} must be > 0")))
        }
    };
    let (v, l) = cur.next(1, "the water density ρ in kg/m³")?;
    let rho = (positive(v[0], l, "the water density ρ")?, l);
    let (v, l) = cur.next(1, "gravity g in m/s²")?;
    let g = (positive(v[0], l, "gravity g")?, l);
    let (v, l) = cur.next(1, "the water depth in m (0 for deep water)")?;
    let depth = match v[0] {
        0.0 => None,
        d => Some(positive(d, l, "the water depth")?),
    };
    let depth_line = l;
    cur.next(2, "the wave measurement point XEFF YEFF")?;
    cur.header("Description of floating bodies")?;
    let (v, l) = cur.next(1, "the number of bodies")?;
    if v[0] != 1.0 {
        return Err(Error::parse(
            file,
            l,
            format!(
                "{} bodies: only single-body NEMOH runs are read (multi-body runs are not supported)",
                v[0]
            ),
        ));
    }
    cur.header("Body 1")?;
    cur.k += 1; // the mesh file's name
    cur.next(2, "the number of points and panels of the mesh")?;
    let dofs = cur.dof_list("degrees of freedom")?;
    let forces = cur.dof_list("generalised forces")?;
    if forces.len() != dofs.len()
        || forces
            .iter()
            .zip(&dofs)
            .any(|(f, d)| f.dof != d.dof || (d.dof.is_rotation() && f.point != d.point))
    {
        let at = forces.first().map_or(cur.k, |f| f.line);
        return Err(Error::parse(
            file,
            at,
            format!(
                "the generalised forces ({:?}) are not the forces of the degrees of freedom ({:?}, same rotation points): only such runs are read",
                forces.iter().map(|f| f.dof).collect::<Vec<_>>(),
                dofs.iter().map(|d| d.dof).collect::<Vec<_>>()
            ),
        ));
    }
    let mut sorted: Vec<Dof> = dofs.iter().map(|d| d.dof).collect();
    sorted.sort();
    sorted.dedup();
    if sorted.len() != dofs.len() {
        return Err(Error::parse(
            file,
            dofs[0].line,
            "a degree of freedom is listed twice",
        ));
    }
    let (v, _) = cur.next(1, "the number of lines of additional information")?;
    cur.k += v[0].max(0.0) as usize;
    cur.header("Load cases to be solved")?;
    let (v, l) = cur.next(
        3,
        "the frequency line (`N min max` in NEMOH 2, `type N min max` in NEMOH 3)",
    )?;
    let (unit, n, lo, hi) = if v.len() >= 4 {
        let unit = match v[0] {
            1.0 => FreqUnit::RadPerSecond,
            2.0 => FreqUnit::Hertz,
            3.0 => FreqUnit::Period,
            t => {
                return Err(Error::parse(
                    file,
                    l,
                    format!("frequency type {t}: expected 1 (rad/s), 2 (Hz) or 3 (s)"),
                ));
            }
        };
        (unit, v[1], v[2], v[3])
    } else {
        (FreqUnit::RadPerSecond, v[0], v[1], v[2])
    };
    if !(n >= 1.0 && n.fract() == 0.0 && lo > 0.0 && hi > 0.0) {
        return Err(Error::parse(
            file,
            l,
            format!("{n} frequencies from {lo} to {hi}: expected a count ≥ 1 and bounds > 0"),
        ));
    }
    let (w0, w1) = (to_omega(lo, unit), to_omega(hi, unit));
    Ok(Cal {
        rho,
        g,
        depth,
        depth_line,
        dofs,
        freqs: (n as usize, w0.min(w1), w0.max(w1), l),
    })
}

/// One zone of a Tecplot file: its title, `I =` count, line and data rows.
#[derive(Debug)]
struct Zone {
    title: String,
    line: usize,
    rows: Vec<(usize, Vec<f64>)>,
}

/// A NEMOH Tecplot (`.tec`) file: the frequency unit, the number of value
/// columns after the frequency, and its zones.
#[derive(Debug)]
struct Tec {
    unit: FreqUnit,
    columns: usize,
    zones: Vec<Zone>,
}

fn parse_tec(file: &str, text: &str) -> Result<Tec> {
    let mut names: Vec<String> = Vec::new();
    let mut seen_variables = false;
    let mut var_line = 0;
    let mut zones: Vec<(Zone, usize)> = Vec::new(); // (zone, declared I)
    let close = |z: &(Zone, usize)| -> Result<()> {
        if z.0.rows.len() != z.1 {
            return Err(Error::parse(
                file,
                z.0.line,
                format!(
                    "zone `{}` declares I = {} rows, found {} (truncated file?)",
                    z.0.title,
                    z.1,
                    z.0.rows.len()
                ),
            ));
        }
        Ok(())
    };
    for (k, l) in text.lines().enumerate() {
        let line = k + 1;
        let s = l.trim();
        if s.is_empty() {
            continue;
        }
        let lower = s.to_ascii_lowercase();
        if lower.starts_with("variables") {
            seen_variables = true;
            var_line = line;
        }
        if lower.starts_with("zone") {
            if !seen_variables {
                return Err(Error::parse(
                    file,
                    line,
                    "a zone before the `VARIABLES=` header: not a NEMOH .tec file",
                ));
            }
            if let Some(z) = zones.last() {
                close(z)?;
            }
            let title = s.split('"').nth(1).map(str::to_string).unwrap_or_default();
            let count = lower
                .split("i=")
                .nth(1)
                .and_then(|r| r.split(',').next())
                .and_then(|t| t.trim().parse::<usize>().ok())
                .ok_or_else(|| {
                    Error::parse(file, line, "a zone line without its row count `I=`")
                })?;
            zones.push((
                Zone {
                    title,
                    line,
                    rows: Vec::new(),
                },
                count,
            ));
            continue;
        }
        if zones.is_empty() {
            if !seen_variables {
                return Err(Error::parse(
                    file,
                    line,
                    format!(
                        "expected the Tecplot header `VARIABLES=\"w (rad/s)\"`, found `{s}`: not a NEMOH .tec file"
                    ),
                ));
            }
            // Column names, quoted, on the VARIABLES line and the lines after it.
            names.extend(
                s.split('"')
                    .skip(1)
                    .step_by(2)
                    .map(|n| n.trim().to_string()),
            );
            continue;
        }
        let values: Vec<f64> = s
            .split_whitespace()
            .map(|t| num(t, file, line, "a value of the table"))
            .collect::<Result<_>>()?;
        let want = names.len();
        if values.len() != want {
            return Err(Error::parse(
                file,
                line,
                format!(
                    "expected {want} columns ({} and {} values), found {}: truncated line?",
                    names.first().map_or("ω", |s| s.as_str()),
                    want.saturating_sub(1),
                    values.len()
                ),
            ));
        }
        if let Some(z) = zones.last_mut() {
            z.0.rows.push((line, values));
        }
    }
    let Some(last) = zones.last() else {
        return Err(Error::file(
            file,
            "no `Zone` in the file: empty or not a NEMOH .tec file",
        ));
    };
    close(last)?;
    // Every zone complete, yet cut inside its last number (`0.11` of `0.1194817E-04` still
    // reads): NEMOH writes each column at a fixed width, so a last number shorter than the
    // one above it, with no line end after it, was cut.
    if !text.ends_with('\n') {
        let mut rows = text.lines().rev().filter(|l| !l.trim().is_empty());
        let width = |l: &str| l.split_whitespace().last().map_or(0, str::len);
        if let (Some(last), Some(above)) = (rows.next(), rows.next())
            && width(last) < width(above)
        {
            return Err(Error::parse(
                file,
                text.lines().count(),
                "the file ends inside this line's last number (no line end, and it is shorter \
                 than the one above): it was cut short; copy the file again",
            ));
        }
    }
    let first = names
        .first()
        .map(|s| s.to_ascii_lowercase())
        .unwrap_or_default();
    let unit = if first.contains("rad/s") {
        FreqUnit::RadPerSecond
    } else if first.contains("hz") {
        FreqUnit::Hertz
    } else if first.contains("(s)") {
        FreqUnit::Period
    } else {
        return Err(Error::parse(
            file,
            var_line,
            format!(
                "the first variable `{}` is not a frequency: expected `w (rad/s)`, `f (Hz)` or `T (s)`",
                names.first().map_or("", |s| s.as_str())
            ),
        ));
    };
    Ok(Tec {
        unit,
        columns: names.len().saturating_sub(1),
        zones: zones.into_iter().map(|z| z.0).collect(),
    })
}

/// The angular frequencies of a zone, rad/s.
fn zone_omega(z: &Zone, unit: FreqUnit, file: &str) -> Result<Vec<f64>> {
    z.rows
        .iter()
        .map(|(line, r)| {
            let w = to_omega(r[0], unit);
            if w.is_finite() && w > 0.0 {
                Ok(w)
            } else {
                Err(Error::parse(
                    file,
                    *line,
                    format!("{} is not a frequency > 0", r[0]),
                ))
            }
        })
        .collect()
}

/// Errors unless `ws` are the frequencies `reference` (to the 7 digits NEMOH prints).
fn same_frequencies(ws: &[f64], reference: &[f64], z: &Zone, file: &str, of: &str) -> Result<()> {
    for (k, (w, r)) in ws.iter().zip(reference).enumerate() {
        if (w - r).abs() > 1e-5 * r.abs() {
            return Err(Error::parse(
                file,
                z.rows[k].0,
                format!("ω = {w} rad/s, but {r} rad/s in {of}: the files are of different runs"),
            ));
        }
    }
    Ok(())
}

/// The two integers of a title `Motion of body B in DoF J`.
fn motion_of(z: &Zone, file: &str) -> Result<(usize, usize)> {
    let lower = z.title.to_ascii_lowercase();
    let ints: Vec<usize> = lower
        .split(|c: char| !c.is_ascii_digit())
        .filter_map(|t| t.parse().ok())
        .collect();
    match (lower.starts_with("motion of body"), ints.as_slice()) {
        (true, [b, j]) => Ok((*b, *j)),
        _ => Err(Error::parse(
            file,
            z.line,
            format!(
                "zone `{}`: expected `Motion of body B in DoF J` (not a RadiationCoefficients.tec?)",
                z.title
            ),
        )),
    }
}

/// The heading of a title `… beta = 0.000 deg`, degrees.
fn beta_of(z: &Zone, file: &str) -> Result<f64> {
    z.title
        .split('=')
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|t| t.parse::<f64>().ok())
        .ok_or_else(|| {
            Error::parse(
                file,
                z.line,
                format!(
                    "zone `{}`: expected `… beta = <heading> deg` (not a NEMOH force file?)",
                    z.title
                ),
            )
        })
}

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

fn read_radiation(results: &Path, cal: &Cal, cal_file: &str) -> Result<Radiation> {
    let n = cal.dofs.len();
    let rad_path = results.join("RadiationCoefficients.tec");
    let rad_file = rad_path.display().to_string();
    let rad = parse_tec(&rad_file, &read_text(&rad_path)?)?;
    if rad.columns != 2 * n {
        return Err(Error::parse(
            &rad_file,
            1,
            format!(
                "{} value columns, expected A and B for each of the {n} forces of {cal_file}: a missing DOF, or not this run's file",
                rad.columns
            ),
        ));
    }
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
        if body != 1 {
            return Err(Error::parse(
                &rad_file,
                z.line,
                format!("body {body}: multi-body results are not supported"),
            ));
        }
        if !(1..=n).contains(&j) || std::mem::replace(&mut seen[j - 1], true) {
            return Err(Error::parse(
                &rad_file,
                z.line,
                format!("DoF {j}: expected each of 1…{n} once (the DOFs of {cal_file})"),
            ));
        }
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
        let f = p.display().to_string();
        let tec = parse_tec(&f, &read_text(p)?)?;
        if tec.columns != 2 * n {
            return Err(Error::parse(
                &f,
                1,
                format!(
                    "{} value columns, expected |F| and arg F for each of the {n} forces of {cal_file}: a missing DOF?",
                    tec.columns
                ),
            ));
        }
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
    let results = subfolder(&dir, &["Results", "results"], "results")?;
    let mesh = subfolder(&dir, &["Mesh", "mesh"], "mesh")?;
    let n = cal.dofs.len();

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
            let blocks = parse_per_frequency(&f, &read_text(&p)?, n)?;
            notes.push(repeat_check(name, what, &blocks, &omega_file, tec, &f)?);
        }
    }

    let (x, heading, fk) = read_excitation(&results, n, &omega_file, &rad_file, &cal_file, opts)?;
    // Hydrostatics: KH.dat is 6×6 whatever the DOFs.
    let kh_path = mesh.join("KH.dat");
    let kh_file = kh_path.display().to_string();
    let kh = parse_kh(&kh_file, &read_text(&kh_path)?)?;
    let hs_path = mesh.join("Hydrostatics.dat");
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

    // Sort the DOFs into WAMIT order and the frequencies ascending.
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| cal.dofs[i].dof);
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
    let dofs: Vec<Dof> = order.iter().map(|&i| cal.dofs[i].dof).collect();
    let hydrostatic = DMatrix::from_fn(n, n, |r, c| kh[(dofs[r].wamit() - 1, dofs[c].wamit() - 1)]);

    let (ainf, detail) = checks::estimate_added_mass_inf(&omega, &added)?;
    notes.insert(0, checks::ainf_estimated_check(detail));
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
fn parse_per_frequency(file: &str, text: &str, n: usize) -> Result<Vec<(f64, DMatrix<f64>)>> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let count = match lines.next() {
        Some((_, l)) if l.to_ascii_lowercase().contains("frequenc") => {
            let t = l.rsplit(':').next().unwrap_or("").trim();
            t.parse::<usize>().map_err(|_| {
                Error::parse(file, 1, format!("`{t}` is not a number of frequencies"))
            })?
        }
        _ => {
            return Err(Error::parse(
                file,
                1,
                "expected `Nb de frequency : N` (not a NEMOH 3 CA.dat/CM.dat?)",
            ));
        }
    };
    let mut out = Vec::with_capacity(count);
    for _ in 0..count {
        let (k, l) = lines.next().ok_or_else(|| {
            Error::file(
                file,
                format!(
                    "ends after {} of {count} frequencies (truncated?)",
                    out.len()
                ),
            )
        })?;
        let w = num(l.trim(), file, k + 1, "a frequency in rad/s")?;
        let mut m = DMatrix::zeros(n, n);
        for r in 0..n {
            let (k, l) = lines.next().ok_or_else(|| {
                Error::file(
                    file,
                    format!("ends inside the matrix at ω = {w} (truncated?)"),
                )
            })?;
            let v: Vec<f64> = l
                .split_whitespace()
                .map(|t| num(t, file, k + 1, "a coefficient"))
                .collect::<Result<_>>()?;
            if v.len() != n {
                return Err(Error::parse(
                    file,
                    k + 1,
                    format!(
                        "expected {n} values (one per DOF), found {}: a missing DOF?",
                        v.len()
                    ),
                ));
            }
            for (c, x) in v.into_iter().enumerate() {
                m[(r, c)] = x;
            }
        }
        out.push((w, m));
    }
    Ok(out)
}

/// The check that `CA.dat`/`CM.dat` (row = radiating DOF, 6 digits) repeat the
/// `.tec` values `tec` (element (i, j): force i, motion j) at the same frequencies.
fn repeat_check(
    name: &str,
    what: &str,
    blocks: &[(f64, DMatrix<f64>)],
    omega: &[f64],
    tec: &[DMatrix<f64>],
    file: &str,
) -> Result<super::Check> {
    if blocks.len() != omega.len() {
        return Err(Error::file(
            file,
            format!(
                "{} frequencies, but {} in RadiationCoefficients.tec: files of different runs",
                blocks.len(),
                omega.len()
            ),
        ));
    }
    let n = tec.first().map_or(0, |m| m.nrows());
    let peak = tec
        .iter()
        .flat_map(|m| (0..n).map(move |k| m[(k, k)].abs()))
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let mut worst = (0.0f64, 0.0f64);
    for ((w, m), (t, w_tec)) in blocks.iter().zip(tec.iter().zip(omega)) {
        // CA.dat prints ω with 4 decimals.
        if (w - w_tec).abs() > 1e-4 + 1e-4 * w_tec {
            return Err(Error::file(
                file,
                format!(
                    "ω = {w} where RadiationCoefficients.tec has {w_tec}: files of different runs"
                ),
            ));
        }
        let d = (m.transpose() - t).abs().max() / peak;
        if d > worst.0 {
            worst = (d, *w_tec);
        }
    }
    // 6 significant digits: a rounding of 5e-7 of each value, far below 1e-5 of the peak.
    Ok(super::Check {
        name: format!("{name} repeats {what} of RadiationCoefficients.tec"),
        passed: worst.0 <= 1e-5,
        fatal: false,
        detail: format!(
            "largest difference {:.1e} of the largest diagonal {what} (at ω = {:.3} rad/s; tolerance 1e-5, the file's 6 digits)",
            worst.0, worst.1
        ),
    })
}

/// `KH.dat`: six lines of six numbers (N/m, N, N·m per m or rad).
fn parse_kh(file: &str, text: &str) -> Result<DMatrix<f64>> {
    let mut m = DMatrix::zeros(6, 6);
    let mut r = 0;
    for (k, l) in text.lines().enumerate() {
        let line = k + 1;
        if l.trim().is_empty() {
            continue;
        }
        if r == 6 {
            return Err(Error::parse(
                file,
                line,
                "more than 6 rows: a multi-body KH.dat is not supported",
            ));
        }
        let v: Vec<f64> = l
            .split_whitespace()
            .map(|t| num(t, file, line, "a hydrostatic stiffness"))
            .collect::<Result<_>>()?;
        if v.len() != 6 {
            return Err(Error::parse(
                file,
                line,
                format!(
                    "expected 6 numbers (a row of the 6×6 stiffness), found {}",
                    v.len()
                ),
            ));
        }
        for (c, x) in v.into_iter().enumerate() {
            m[(r, c)] = x;
        }
        r += 1;
    }
    if r != 6 {
        return Err(Error::file(
            file,
            format!("{r} row(s), expected the 6 rows of the 6×6 stiffness (truncated?)"),
        ));
    }
    Ok(m)
}

/// The `Displacement = V` line of `Hydrostatics.dat`, m³.
fn parse_displacement(file: &str, text: &str) -> Result<f64> {
    for (k, l) in text.lines().enumerate() {
        if let Some(rest) = l.trim().strip_prefix("Displacement")
            && let Some(v) = rest.split('=').nth(1)
        {
            let v = num(v.trim(), file, k + 1, "the displaced volume in m³")?;
            if v <= 0.0 {
                return Err(Error::parse(
                    file,
                    k + 1,
                    format!("a displaced volume of {v} m³ must be > 0"),
                ));
            }
            return Ok(v);
        }
    }
    Err(Error::file(
        file,
        "no `Displacement = …` line: not a NEMOH Hydrostatics.dat?",
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    const CAL: &str = "--- Environment ---\n1000.0 ! RHO\n9.81 ! G\n0. ! DEPTH\n0. 0. ! XEFF YEFF\n--- Description of floating bodies ---\n1 ! Number of bodies\n--- Body 1 ---\nmesh.dat\n10 5\n2\n1 0. 0. 1. 0. 0. 0.\n2 0. 1. 0. 0. 0. -1.\n2\n1 0. 0. 1. 0. 0. 0.\n2 0. 1. 0. 0. 0. -1.\n0\n--- Load cases to be solved ---\n1 2 0.5 1.0 ! type N min max\n1 0. 0.\n";

    #[test]
    fn cal_gives_environment_dofs_and_frequencies_of_nemoh_3() {
        let c = parse_cal("Nemoh.cal", CAL).unwrap();
        assert_eq!(c.rho.0, 1000.0);
        assert_eq!(c.depth, None, "depth 0 is deep water");
        let d: Vec<Dof> = c.dofs.iter().map(|d| d.dof).collect();
        assert_eq!(d, vec![Dof::Heave, Dof::Pitch]);
        assert_eq!(c.dofs[1].point, [0.0, 0.0, -1.0]);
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
    fn a_second_body_is_refused_at_its_line() {
        let t = CAL.replace("1 ! Number of bodies", "2 ! Number of bodies");
        let e = parse_cal("Nemoh.cal", &t).unwrap_err().to_string();
        assert!(
            e.starts_with("Nemoh.cal:7:") && e.contains("multi-body"),
            "{e}"
        );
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
