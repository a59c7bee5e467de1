//! ANSYS AQWA `.AH1` hydrodynamic databases (AQWA-LINE), read into SI values in
//! the e^{+iωt} convention.
//!
//! ```no_run
//! use wecstudy::hydro::{aqwa, LoadOptions};
//! # fn main() -> wecstudy::Result<()> {
//! let h = aqwa::read("cylinder.AH1", &LoadOptions::default())?;
//! println!("ρ = {} kg/m³, g = {} m/s² from the file", h.rho, h.g);
//! # Ok(()) }
//! ```
//!
//! The file: `*` comment lines; a header `NB NH NF`, the NH wave headings
//! (degrees) and the NF frequencies (rad/s); then keyword sections, each
//! followed by its rows:
//!
//! | section | rows (per body / body pair / frequency / heading) | read as |
//! | --- | --- | --- |
//! | `GENERAL` | `1 depth ρ g …` (AQWA ≥ 18.2, whose header mentions LHFR; before: `depth ρ g …`) | m, kg/m³, m/s² |
//! | `COG` | `1 x y z` | the reference point of the rotations, m |
//! | `DISPLACEMENT` | `1 V` | displaced volume, m³ |
//! | `MASS`, `HYDSTIFFNESS` | `1` then a 6×6 matrix, six values a row | kg (kg·m²), N/m (N·m/rad) |
//! | `ADDEDMASS`, `DAMPING` | `1 1 k` then the 6×6 matrix at frequency k | kg …, kg/s … |
//! | `ADDEDMASS_LF`, `ADDEDMASS_HF` | `1 1` then a 6×6 matrix | A(0.001 rad/s) as A(0), A(100 rad/s) as A∞ |
//! | `FORCERAO` | `1 h k` and six moduli, then a row of six phases | N/m (N·m/m), degrees |
//!
//! Other sections (`DRAFT`, `COB`, `DAMPING_LF`, `FIDD`, `FARFIELD`, …) are not
//! needed and are skipped. AQWA's values are dimensional with the ρ and g of
//! `GENERAL` (a `--rho`/`--g` that differs is an error); the forces are per
//! metre of wave amplitude; the rotations and moments are about the COG. The
//! excitation phase is a lag in degrees relative to the incident wave at the
//! COG, F(t) = |F| cos(ωt − φ) for a crest there at t = 0, so ours is
//! |F| e^{−iφ}; a COG off the z axis (where the wave at the COG is not the wave
//! at the origin) is refused rather than shifted. Headings are as WAMIT's (0°:
//! waves travelling along +x). Everything needed is in the `.AH1`: the `.LIS`
//! listing is not read. Only single-body databases are read.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::wamit::num;
use super::{Dof, HydroData, LoadOptions, check_depth, checks, file_value, find_heading};
use crate::{Error, Result};

/// A keyword section: its name, line and numeric rows (line, values).
struct Section {
    name: String,
    line: usize,
    rows: Rows,
}

/// True when `head` (the start of a text file) looks like an AQWA `.AH1`.
pub fn looks_like_ah1(head: &str) -> bool {
    head.starts_with('*') && head.lines().take(5).any(|l| l.contains("AQWA"))
}

/// Numeric rows: (1-based line, values).
type Rows = Vec<(usize, Vec<f64>)>;

/// Whether the `*` header mentions LHFR (AQWA ≥ 18.2), the header rows, and the
/// keyword sections of an `.AH1` text.
fn split(file: &str, text: &str) -> Result<(bool, Rows, Vec<Section>)> {
    let mut lhfr = false;
    let mut header = Vec::new();
    let mut sections: Vec<Section> = Vec::new();
    for (k, l) in text.lines().enumerate() {
        let line = k + 1;
        let s = l.trim();
        if s.is_empty() {
            continue;
        }
        if s.starts_with('*') {
            lhfr |= s.contains("LHFR");
            continue;
        }
        if s.starts_with(|c: char| c.is_ascii_alphabetic()) {
            sections.push(Section {
                name: s.split_whitespace().next().unwrap_or("").to_string(),
                line,
                rows: Vec::new(),
            });
            continue;
        }
        let v: Vec<f64> = s
            .split_whitespace()
            .map(|t| num(t, file, line, "a number"))
            .collect::<Result<_>>()?;
        match sections.last_mut() {
            Some(sec) => sec.rows.push((line, v)),
            None => header.push((line, v)),
        }
    }
    Ok((lhfr, header, sections))
}

fn section<'a>(secs: &'a [Section], name: &str, file: &str) -> Result<&'a Section> {
    secs.iter().find(|s| s.name == name).ok_or_else(|| {
        Error::file(
            file,
            format!("no `{name}` section: truncated, or not an AQWA .AH1 database"),
        )
    })
}

/// The row `k` of a section, with at least `want` values.
fn row<'a>(sec: &'a Section, k: usize, want: usize, what: &str, file: &str) -> Result<&'a [f64]> {
    let (line, v) = sec.rows.get(k).ok_or_else(|| {
        Error::parse(
            file,
            sec.line,
            format!(
                "`{}` ends after {} row(s) where {what} was expected (truncated file?)",
                sec.name,
                sec.rows.len()
            ),
        )
    })?;
    if v.len() != want {
        return Err(Error::parse(
            file,
            *line,
            format!(
                "expected {want} numbers ({what}), found {}: truncated line, or a missing DOF?",
                v.len()
            ),
        ));
    }
    Ok(v)
}

/// The 6×6 matrix in rows `k0 … k0+5` of a section; the first row starts with `prefix` indices.
fn matrix6(sec: &Section, k0: usize, prefix: usize, file: &str) -> Result<DMatrix<f64>> {
    let mut m = DMatrix::zeros(6, 6);
    for r in 0..6 {
        let (want, skip) = if r == 0 { (prefix + 6, prefix) } else { (6, 0) };
        let what = format!("row {} of a 6×6 matrix", r + 1);
        let v = row(sec, k0 + r, want, &what, file)?;
        for c in 0..6 {
            m[(r, c)] = v[skip + c];
        }
    }
    Ok(m)
}

/// Errors unless a section's body index (the first `n` values of row `k`) is body 1.
fn body_one(sec: &Section, k: usize, n: usize, file: &str) -> Result<()> {
    let (line, v) = &sec.rows[k];
    if v.iter().take(n).any(|&b| b != 1.0) {
        return Err(Error::parse(
            file,
            *line,
            format!(
                "body {:?} in `{}`: only single-body databases are read",
                &v[..n.min(v.len())],
                sec.name
            ),
        ));
    }
    Ok(())
}

/// One 6×6 matrix per frequency from `ADDEDMASS` or `DAMPING` (`1 1 k` rows).
fn per_frequency(secs: &[Section], name: &str, nf: usize, file: &str) -> Result<Vec<DMatrix<f64>>> {
    let sec = section(secs, name, file)?;
    if sec.rows.len() != 6 * nf {
        return Err(Error::parse(
            file,
            sec.line,
            format!(
                "`{name}` has {} rows, expected 6 for each of the {nf} frequencies (truncated, or a missing DOF?)",
                sec.rows.len()
            ),
        ));
    }
    let mut out = vec![None; nf];
    for f in 0..nf {
        let k0 = 6 * f;
        let first = row(
            sec,
            k0,
            9,
            "`1 1 k` and the first row of a 6×6 matrix",
            file,
        )?;
        body_one(sec, k0, 2, file)?;
        let k = first[2];
        let line = sec.rows[k0].0;
        if !(k >= 1.0 && k <= nf as f64 && k.fract() == 0.0) {
            return Err(Error::parse(
                file,
                line,
                format!("frequency number {k}: expected 1…{nf}"),
            ));
        }
        let slot = &mut out[k as usize - 1];
        if slot.is_some() {
            return Err(Error::parse(
                file,
                line,
                format!("frequency {k} is given twice in `{name}`"),
            ));
        }
        *slot = Some(matrix6(sec, k0, 3, file)?);
    }
    Ok(out.into_iter().flatten().collect())
}

/// Reads an AQWA `.AH1` database (see the module docs). `opts.rho` and `opts.g`,
/// when given, must agree with the file's, as must `opts.depth`.
pub fn read(path: &str, opts: &LoadOptions) -> Result<HydroData> {
    let (name, text) = super::read_named(path)?;
    parse(&name, path, &text, opts)
}

/// The header `NB NH NF headings frequencies`: the headings (°) and the frequencies
/// (rad/s, increasing), of a single body.
fn parse_header(file: &str, header: &Rows) -> Result<(Vec<f64>, Vec<f64>)> {
    let head_line = header.first().map_or(1, |h| h.0);
    let toks: Vec<f64> = header.iter().flat_map(|(_, v)| v.iter().copied()).collect();
    let count = |i: usize, what: &str| -> Result<usize> {
        match toks.get(i) {
            Some(&v) if v >= 1.0 && v.fract() == 0.0 => Ok(v as usize),
            _ => Err(Error::parse(
                file,
                head_line,
                format!(
                    "expected {what} (an integer ≥ 1) in the header `NB NH NF headings frequencies`"
                ),
            )),
        }
    };
    let nb = count(0, "the number of bodies NB")?;
    if nb != 1 {
        return Err(Error::parse(
            file,
            head_line,
            format!("{nb} bodies: only single-body AQWA databases are read"),
        ));
    }
    let nh = count(1, "the number of headings NH")?;
    let nf = count(2, "the number of frequencies NF")?;
    if toks.len() != 3 + nh + nf {
        return Err(Error::parse(
            file,
            head_line,
            format!(
                "the header has {} numbers, expected 3 + {nh} headings + {nf} frequencies (truncated?)",
                toks.len()
            ),
        ));
    }
    let headings = toks[3..3 + nh].to_vec();
    let omega = toks[3 + nh..].to_vec();
    if let Some(w) = omega
        .windows(2)
        .find(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
    {
        return Err(Error::parse(
            file,
            head_line,
            format!(
                "the frequencies are not increasing ({} then {} rad/s)",
                w[0], w[1]
            ),
        ));
    }
    if omega[0].is_nan() || omega[0] <= 0.0 {
        return Err(Error::parse(
            file,
            head_line,
            format!("a frequency of {} rad/s must be > 0", omega[0]),
        ));
    }
    Ok((headings, omega))
}

/// The excitation at heading number `hi` (0-based) from `FORCERAO`, one vector per frequency.
fn excitation_at(
    secs: &[Section],
    hi: usize,
    headings: &[f64],
    nf: usize,
    file: &str,
) -> Result<Vec<DVector<Complex64>>> {
    let force = section(secs, "FORCERAO", file)?;
    let mut excitation = vec![None; nf];
    for p in 0..force.rows.len() / 2 {
        let first = row(force, 2 * p, 9, "`1 h k` and six moduli", file)?;
        body_one(force, 2 * p, 1, file)?;
        if first[1] != (hi + 1) as f64 {
            continue;
        }
        let k = first[2];
        let line = force.rows[2 * p].0;
        if !(k >= 1.0 && k <= nf as f64 && k.fract() == 0.0) {
            return Err(Error::parse(
                file,
                line,
                format!("frequency number {k}: expected 1…{nf}"),
            ));
        }
        let phase = row(force, 2 * p + 1, 6, "six phases in degrees", file)?;
        // A lag φ in degrees: F(t) = |F| cos(ωt − φ) = Re[|F| e^{−iφ} e^{iωt}].
        let x = DVector::from_fn(6, |i, _| {
            Complex64::from_polar(first[3 + i], -phase[i].to_radians())
        });
        if excitation[k as usize - 1].replace(x).is_some() {
            return Err(Error::parse(
                file,
                line,
                format!("frequency {k} of heading {} is given twice", hi + 1),
            ));
        }
    }
    if force.rows.len() % 2 == 1 {
        let _ = row(force, force.rows.len(), 6, "six phases in degrees", file)?;
    }
    let missing: Vec<usize> = (0..nf).filter(|&k| excitation[k].is_none()).collect();
    if !missing.is_empty() {
        return Err(Error::parse(
            file,
            force.line,
            format!(
                "`FORCERAO` lacks heading {} ({}°) at frequency number(s) {:?} (truncated file?)",
                hi + 1,
                headings[hi],
                missing.iter().map(|k| k + 1).collect::<Vec<_>>()
            ),
        ));
    }
    Ok(excitation.into_iter().flatten().collect())
}

/// Parses the text of an `.AH1` (see [`read`]); `file` names it in errors.
pub fn parse(name: &str, file: &str, text: &str, opts: &LoadOptions) -> Result<HydroData> {
    opts.validate()?;
    if !looks_like_ah1(text) {
        return Err(Error::parse(
            file,
            1,
            "expected the `*` header of an AQWA .AH1 naming AQWA-LINE",
        ));
    }
    let (lhfr, header, secs) = split(file, text)?;
    let (headings, omega) = parse_header(file, &header)?;
    let nf = omega.len();

    let general = section(&secs, "GENERAL", file)?;
    let skip = usize::from(lhfr);
    let g_row = row(
        general,
        0,
        general.rows.first().map_or(0, |r| r.1.len()).max(skip + 3),
        "depth, ρ and g",
        file,
    )?;
    let g_line = general.rows[0].0;
    let (depth_f, rho_f, g_f) = (g_row[skip], g_row[skip + 1], g_row[skip + 2]);
    for (v, what) in [
        (depth_f, "water depth"),
        (rho_f, "density"),
        (g_f, "gravity"),
    ] {
        if v.is_nan() || v <= 0.0 {
            return Err(Error::parse(
                file,
                g_line,
                format!("the {what} {v} must be > 0"),
            ));
        }
    }
    let rho = file_value(opts.rho, rho_f, "rho", file, g_line)?;
    let g = file_value(opts.g, g_f, "g", file, g_line)?;
    check_depth(opts.depth, Some(depth_f), file, g_line)?;

    let cog = section(&secs, "COG", file)?;
    let c = row(cog, 0, 4, "`1 x y z`", file)?;
    if c[1].abs() > 1e-9 || c[2].abs() > 1e-9 {
        return Err(Error::parse(
            file,
            cog.rows[0].0,
            format!(
                "the COG is at (x, y) = ({}, {}) m: AQWA's excitation phases are relative to the wave there, and shifting them to the origin is not supported",
                c[1], c[2]
            ),
        ));
    }
    let disp = section(&secs, "DISPLACEMENT", file)?;
    let volume = row(disp, 0, 2, "`1 V`", file)?[1];
    let mass = {
        let s = section(&secs, "MASS", file)?;
        body_one(s, 0, 1, file)?;
        matrix6(s, 0, 1, file)?
    };
    let stiffness = {
        let s = section(&secs, "HYDSTIFFNESS", file)?;
        body_one(s, 0, 1, file)?;
        matrix6(s, 0, 1, file)?
    };
    let added = per_frequency(&secs, "ADDEDMASS", nf, file)?;
    let damping = per_frequency(&secs, "DAMPING", nf, file)?;
    let limit = |name: &str| -> Result<Option<DMatrix<f64>>> {
        match secs.iter().find(|s| s.name == name) {
            Some(s) => {
                body_one(s, 0, 2, file)?;
                Ok(Some(matrix6(s, 0, 2, file)?))
            }
            None => Ok(None),
        }
    };
    let a0 = limit("ADDEDMASS_LF")?;
    let a_hf = limit("ADDEDMASS_HF")?;

    let hi = find_heading(&headings, opts.heading_deg, file)?;
    let excitation = excitation_at(&secs, hi, &headings, nf, file)?;

    let mut notes = Vec::new();
    let (ainf, estimated) = match a_hf {
        Some(m) => (m, false),
        None => {
            let (m, detail) = checks::estimate_added_mass_inf(&omega, &added)?;
            notes.push(checks::ainf_estimated_check(detail));
            (m, true)
        }
    };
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
        added_mass_zero: a0,
        added_mass_inf: ainf,
        added_mass_inf_estimated: estimated,
        hydrostatic: stiffness,
        displaced_volume: Some(volume),
        froude_krylov: None,
        mass_matrix: Some(mass),
        checks: notes,
    };
    checks::run(&mut h)?;
    Ok(h)
}
