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
//! The file: `*` comment lines; a header per body b, `b NH NF`, the NH wave headings
//! (degrees) and the NF frequencies (rad/s) (AQWA 2020 repeats it for each body of a
//! multi-body run); then keyword sections, each followed by its rows:
//!
//! | section | rows (per body b / body pair b c / frequency k / heading h) | read as |
//! | --- | --- | --- |
//! | `GENERAL` | `b depth ρ g …` (AQWA ≥ 18.2, whose header mentions LHFR; before: `depth ρ g …`) | m, kg/m³, m/s² |
//! | `COG` | `b x y z` | the reference point of the rotations, m |
//! | `DISPLACEMENT` | `b V` | displaced volume, m³ |
//! | `MASS`, `HYDSTIFFNESS` | `b` then a 6×6 matrix, six values a row | kg (kg·m²), N/m (N·m/rad) |
//! | `ADDEDMASS`, `DAMPING` | `b c k` then the 6×6 matrix at frequency k (force on b, motion of c) | kg …, kg/s … |
//! | `ADDEDMASS_LF`, `ADDEDMASS_HF` | `b c` then a 6×6 matrix | A(0.001 rad/s) as A(0), A(100 rad/s) as A∞ |
//! | `FORCERAO` | `b h k` and six moduli, then a row of six phases | N/m (N·m/m), degrees |
//!
//! Other sections (`DRAFT`, `COB`, `DAMPING_LF`, `FIDD`, `FARFIELD`, …) are not
//! needed and are skipped. AQWA's values are dimensional with the ρ and g of
//! `GENERAL` (a `--rho`/`--g` that differs is an error); the forces are per
//! metre of wave amplitude; the rotations and moments are about the COG. The
//! excitation phase is a lag in degrees relative to the incident wave at the
//! COG, F(t) = |F| cos(ωt − φ) for a crest there at t = 0, so ours is
//! |F| e^{−iφ}. A COG off the z axis (as the RM3 spar's, at (−0.001, 0.001) m) places the
//! body there: its data refer to the wave at its COG, which is then the wave of a run, and a
//! check says so (`cog_check`). Headings are as WAMIT's (0°:
//! waves travelling along +x). Everything needed is in the `.AH1`; a run's `.LIS` listing
//! alone is read by [`super::aqwa_lis`] (its excitation to 3 digits). Of a multi-body database one body is read, chosen by name (`body<b>`:
//! the `.AH1` names none) or number, the others held fixed ([`read_body`], [`super::body`]).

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

/// The body numbers (the first `n` values of row `k` of a section, e.g. `b c k` of
/// `ADDEDMASS`), each an integer from 1 to `nb`.
fn bodies_of(sec: &Section, k: usize, n: usize, nb: usize, file: &str) -> Result<Vec<usize>> {
    let (line, v) = &sec.rows[k];
    v.iter()
        .take(n)
        .map(|&b| {
            if b >= 1.0 && b <= nb as f64 && b.fract() == 0.0 {
                Ok(b as usize)
            } else {
                Err(Error::parse(
                    file,
                    *line,
                    format!(
                        "body {b} in `{}`: the header lists {nb} bod{}",
                        sec.name,
                        if nb == 1 { "y" } else { "ies" }
                    ),
                ))
            }
        })
        .collect()
}

/// The 6×6 matrices of a section, one after `b` (`MASS`) or `b c` (`ADDEDMASS_LF`) per body
/// or body pair, placed into one 6nb×6nb matrix (the off-diagonal blocks zero where absent).
fn matrices(sec: &Section, prefix: usize, nb: usize, file: &str) -> Result<DMatrix<f64>> {
    let mut m = DMatrix::zeros(6 * nb, 6 * nb);
    let mut own = vec![false; nb];
    for k0 in (0..sec.rows.len().max(1)).step_by(6) {
        let block = matrix6(sec, k0, prefix, file)?;
        let b = bodies_of(sec, k0, prefix, nb, file)?;
        let (r, c) = (b[0] - 1, b.get(1).copied().unwrap_or(b[0]) - 1);
        own[r] |= r == c;
        m.view_mut((6 * r, 6 * c), (6, 6)).copy_from(&block);
    }
    if let Some(b) = own.iter().position(|&seen| !seen) {
        return Err(Error::parse(
            file,
            sec.line,
            format!(
                "`{}` has no matrix of body {} (truncated file?)",
                sec.name,
                b + 1
            ),
        ));
    }
    Ok(m)
}

/// One 6nb×6nb matrix per frequency from `ADDEDMASS` or `DAMPING` (`b c k` rows).
fn per_frequency(
    secs: &[Section],
    name: &str,
    nf: usize,
    nb: usize,
    file: &str,
) -> Result<Vec<DMatrix<f64>>> {
    let sec = section(secs, name, file)?;
    let blocks = nf * nb * nb;
    if sec.rows.len() != 6 * blocks {
        return Err(Error::parse(
            file,
            sec.line,
            format!(
                "`{name}` has {} rows, expected 6 for each of the {nf} frequencies{} (truncated, or a missing DOF?)",
                sec.rows.len(),
                if nb == 1 {
                    String::new()
                } else {
                    format!(" and {} body pairs", nb * nb)
                }
            ),
        ));
    }
    let mut out = vec![DMatrix::zeros(6 * nb, 6 * nb); nf];
    let mut seen = vec![false; blocks];
    for p in 0..blocks {
        let k0 = 6 * p;
        let first = row(
            sec,
            k0,
            9,
            "`b c k` and the first row of a 6×6 matrix",
            file,
        )?;
        let b = bodies_of(sec, k0, 2, nb, file)?;
        let k = first[2];
        let line = sec.rows[k0].0;
        if !(k >= 1.0 && k <= nf as f64 && k.fract() == 0.0) {
            return Err(Error::parse(
                file,
                line,
                format!("frequency number {k}: expected 1…{nf}"),
            ));
        }
        let k = k as usize - 1;
        if std::mem::replace(&mut seen[(k * nb + b[0] - 1) * nb + b[1] - 1], true) {
            return Err(Error::parse(
                file,
                line,
                format!(
                    "frequency {} of bodies {} {} is given twice in `{name}`",
                    k + 1,
                    b[0],
                    b[1]
                ),
            ));
        }
        out[k]
            .view_mut((6 * (b[0] - 1), 6 * (b[1] - 1)), (6, 6))
            .copy_from(&matrix6(sec, k0, 3, file)?);
    }
    Ok(out)
}

/// Reads an AQWA `.AH1` database (see the module docs). `opts.rho` and `opts.g`,
/// when given, must agree with the file's, as must `opts.depth`.
pub fn read(path: &str, opts: &LoadOptions) -> Result<HydroData> {
    read_body(path, opts, None)
}

/// [`read`] of one body (`body<b>` or the number b) of a multi-body database, the others
/// held fixed and the couplings to them dropped (said in a check); `None` for a single body.
pub fn read_body(path: &str, opts: &LoadOptions, body: Option<&str>) -> Result<HydroData> {
    let (name, text) = super::read_named(path)?;
    parse_body(&name, path, &text, opts, body)
}

/// The header, `b NH NF headings frequencies` for each body b = 1, 2, … (AQWA writes one
/// per body, all alike): the number of bodies, the headings (°) and the frequencies (rad/s,
/// increasing).
fn parse_header(file: &str, header: &Rows) -> Result<(usize, Vec<f64>, Vec<f64>)> {
    let head_line = header.first().map_or(1, |h| h.0);
    let toks: Vec<(usize, f64)> = header
        .iter()
        .flat_map(|(l, v)| v.iter().map(move |&x| (*l, x)))
        .collect();
    let mut blocks: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
    let mut at = 0;
    while at < toks.len() {
        let b = blocks.len() + 1;
        let line = toks[at].0;
        let count = |i: usize, what: &str| -> Result<usize> {
            match toks.get(at + i) {
                Some(&(_, v)) if v >= 1.0 && v.fract() == 0.0 && v <= MAX_COUNT => Ok(v as usize),
                _ => Err(Error::parse(
                    file,
                    toks.get(at + i).map_or(line, |t| t.0),
                    format!(
                        "expected {what} (an integer from 1 to {MAX_COUNT}) in the header `b NH NF headings frequencies` of body {b}"
                    ),
                )),
            }
        };
        if toks[at].1 != b as f64 {
            return Err(Error::parse(
                file,
                line,
                format!(
                    "the header of body {b} starts with {}: AQWA numbers the bodies' headers 1, 2, … in order",
                    toks[at].1
                ),
            ));
        }
        let nh = count(1, "the number of headings NH")?;
        let nf = count(2, "the number of frequencies NF")?;
        let end = at + 3 + nh + nf;
        if end > toks.len() {
            return Err(Error::parse(
                file,
                line,
                format!(
                    "the header of body {b} has {} numbers, expected 3 + {nh} headings + {nf} frequencies (truncated?)",
                    toks.len() - at
                ),
            ));
        }
        let v: Vec<f64> = toks[at + 3..end].iter().map(|t| t.1).collect();
        let (headings, omega) = (v[..nh].to_vec(), v[nh..].to_vec());
        if let Some((h0, w0)) = blocks.first()
            && (h0 != &headings || w0 != &omega)
        {
            return Err(Error::parse(
                file,
                line,
                format!(
                    "the header of body {b} lists other headings or frequencies than body 1's: not one AQWA run"
                ),
            ));
        }
        blocks.push((headings, omega));
        at = end;
    }
    let nb = blocks.len();
    let Some((headings, omega)) = blocks.into_iter().next() else {
        return Err(Error::parse(
            file,
            head_line,
            "no header `1 NH NF headings frequencies` before the first section",
        ));
    };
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
    Ok((nb, headings, omega))
}

/// The largest count of headings or frequencies a header may declare (a typo of 1e9 must
/// not size an allocation).
const MAX_COUNT: f64 = 100_000.0;

/// The excitation of body `body` (of `nb`) at heading number `hi` (0-based) from
/// `FORCERAO`, one vector per frequency.
fn excitation_at(
    secs: &[Section],
    (body, nb): (usize, usize),
    hi: usize,
    headings: &[f64],
    nf: usize,
    file: &str,
) -> Result<Vec<DVector<Complex64>>> {
    let force = section(secs, "FORCERAO", file)?;
    let mut excitation = vec![None; nf];
    for p in 0..force.rows.len() / 2 {
        let first = row(force, 2 * p, 9, "`b h k` and six moduli", file)?;
        if bodies_of(force, 2 * p, 1, nb, file)?[0] != body || first[1] != (hi + 1) as f64 {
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
                "`FORCERAO` lacks heading {} ({}°) of body {body} at frequency number(s) {:?} (truncated file?)",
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
    parse_body(name, file, text, opts, None)
}

/// What reading body `b`, whose COG is at (`x`, `y`) m in AQWA's fixed axes, assumes: the
/// body is placed at its COG. AQWA refers every phase to the wave crest at the COG of the
/// structure (and the moments and rotations to the COG), so the data are the body's own,
/// whatever its (x, y): the heave A, B and F̂ of a body do not depend on where it is, only
/// the phase against a wave at another point would, and the model's wave is the wave at the
/// body. Two bodies' relative position is lost, which one body alone (the others held fixed,
/// their scattering in its data) never needs.
fn cog_check(b: usize, x: f64, y: f64) -> super::Check {
    super::Check {
        name: "COG off the global axis".into(),
        passed: true,
        fatal: false,
        detail: format!(
            "the COG of body {b} is at (x, y) = ({x}, {y}) m in AQWA's fixed axes: the body is \
             placed at its COG (AQWA's excitation phases are relative to the wave crest at the \
             COG, its moments about the COG), so the waves of a run are the waves there"
        ),
    }
}

/// The row of body `b` in a per-body section (`COG`, `DISPLACEMENT`), with `want` values.
fn body_row<'a>(
    sec: &'a Section,
    (b, nb): (usize, usize),
    want: usize,
    what: &str,
    file: &str,
) -> Result<&'a [f64]> {
    for k in 0..sec.rows.len() {
        if bodies_of(sec, k, 1, nb, file)?[0] == b {
            return row(sec, k, want, what, file);
        }
    }
    Err(Error::parse(
        file,
        sec.line,
        format!("`{}` has no row for body {b} (truncated file?)", sec.name),
    ))
}

/// [`parse`] of one body of a multi-body database (see [`read_body`]).
pub fn parse_body(
    name: &str,
    file: &str,
    text: &str,
    opts: &LoadOptions,
    body: Option<&str>,
) -> Result<HydroData> {
    opts.validate()?;
    if !looks_like_ah1(text) {
        return Err(Error::parse(
            file,
            1,
            "expected the `*` header of an AQWA .AH1 naming AQWA-LINE",
        ));
    }
    let (lhfr, header, secs) = split(file, text)?;
    let (nb, headings, omega) = parse_header(file, &header)?;
    let nf = omega.len();
    // The `.AH1` names no body: `body1`, `body2`, … as the listing of the choice says.
    let names: Vec<String> = (1..=nb).map(|b| format!("body{b}")).collect();
    let choice = super::body::choose(body, nb, &names, file, 6 * nb, true)?;
    let b = choice.as_ref().map_or(1, |c| c.number);
    let own = |m: &DMatrix<f64>| m.view((6 * (b - 1), 6 * (b - 1)), (6, 6)).into_owned();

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
    let c = body_row(cog, (b, nb), 4, "`b x y z`", file)?;
    let off_axis = (c[1] != 0.0 || c[2] != 0.0).then(|| cog_check(b, c[1], c[2]));
    let disp = section(&secs, "DISPLACEMENT", file)?;
    let volume = body_row(disp, (b, nb), 2, "`b V`", file)?[1];
    let mass = own(&matrices(section(&secs, "MASS", file)?, 1, nb, file)?);
    let stiffness = own(&matrices(
        section(&secs, "HYDSTIFFNESS", file)?,
        1,
        nb,
        file,
    )?);
    let added_all = per_frequency(&secs, "ADDEDMASS", nf, nb, file)?;
    let damping_all = per_frequency(&secs, "DAMPING", nf, nb, file)?;
    let limit = |name: &str| -> Result<Option<DMatrix<f64>>> {
        match secs.iter().find(|s| s.name == name) {
            Some(s) => Ok(Some(own(&matrices(s, 2, nb, file)?))),
            None => Ok(None),
        }
    };
    let a0 = limit("ADDEDMASS_LF")?;
    let a_hf = limit("ADDEDMASS_HF")?;

    let hi = find_heading(&headings, opts.heading_deg, file)?;
    let excitation = excitation_at(&secs, (b, nb), hi, &headings, nf, file)?;

    let mut notes = Vec::new();
    let added: Vec<DMatrix<f64>> = added_all.iter().map(own).collect();
    let damping: Vec<DMatrix<f64>> = damping_all.iter().map(own).collect();
    let (ainf, estimated) = match a_hf {
        Some(m) => (m, false),
        None => {
            let (m, detail) = checks::estimate_added_mass_inf(&omega, &added)?;
            notes.push(checks::ainf_estimated_check(detail));
            (m, true)
        }
    };
    if let Some(c) = &choice {
        let modes: Vec<usize> = (1..=6 * nb).collect();
        notes.push(super::body::dropped_check(c, &modes, &damping_all));
    }
    notes.extend(off_axis);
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
