//! WAMIT readers: the `.out` report and the numeric files `.1` (added mass and
//! damping), `.3` (diffraction excitation; `.2`, Haskind, when no `.3` is given)
//! and `.hst` (hydrostatics), dimensionalised as in model.md section 2.
//!
//! ```no_run
//! use wecstudy::hydro::{wamit, LoadOptions};
//! # fn main() -> wecstudy::Result<()> {
//! let opts = LoadOptions { rho: Some(1025.0), ..LoadOptions::default() };
//! let from_report = wamit::read_out("sphere.out", &opts)?;
//! let from_numeric = wamit::read_numeric("sphere", &opts)?; // sphere.1, .3, .hst
//! # Ok(()) }
//! ```
//!
//! Non-dimensional forms (L = ULEN, k and m as in model.md section 2):
//! A = Ā ρ Lᵏ, B = B̄ ρ ω Lᵏ, X = X̄ ρ g Lᵐ, C = C̄ ρ g Lᵏ. PER = −1 is ω = 0 and
//! PER = 0 is ω = ∞; the other periods are in seconds. The numeric files state neither
//! ρ, g, ULEN nor the depth, and a `.out` report of WAMIT 6 no ρ: those come from
//! [`LoadOptions`], with ρ = 1025 kg/m³, g = 9.81 m/s², ULEN = 1 m by default. A `.out`
//! whose header states `Water density:` (WAMIT 7) is read at that ρ, and a different
//! `rho` given for it is an error, as for g and ULEN.
//! A single-body file (modes 1–6; fewer is fine) is read as it is; of a multi-body one (modes
//! 7–12 are the second body's, …) one body is read, chosen by name or number
//! ([`read_out_body`], [`read_numeric_body`], [`super::body`]).

use std::collections::BTreeMap;
use std::f64::consts::TAU;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::{Dof, HydroData, LoadOptions, checks};
use crate::{Error, Result};

/// Default water density when neither the file nor the user gives one, kg/m³.
pub const DEFAULT_RHO: f64 = 1025.0;
/// Default gravity when neither the file nor the user gives one, m/s².
pub const DEFAULT_G: f64 = 9.81;

/// One period's radiation block (non-dimensional), from a `.1` file or a `.out` section.
#[derive(Debug)]
struct RadBlock {
    per: f64,
    line: usize,
    a: BTreeMap<(usize, usize), f64>,
    b: BTreeMap<(usize, usize), f64>,
}

/// One period's and heading's excitation block (non-dimensional, e^{+iωt}).
#[derive(Debug)]
struct ExcBlock {
    per: f64,
    heading: f64,
    line: usize,
    x: BTreeMap<usize, Complex64>,
}

/// Everything read from one WAMIT dataset before dimensionalisation.
struct Raw {
    rad_file: String,
    exc_file: String,
    rad: Vec<RadBlock>,
    exc: Vec<ExcBlock>,
    hst: BTreeMap<(usize, usize), f64>,
    ulen: Option<f64>,
    g: Option<f64>,
    depth: Option<Option<f64>>,
    /// Displaced volume VOLZ per body (a `.out` lists one per body).
    volumes: Vec<f64>,
    /// Body names: the mesh files' stems of a `.out` (`N=  1     float.gdf`).
    names: Vec<String>,
    /// The body whose parameters the `.out` header is listing (1-based).
    cur_body: usize,
    /// `Water density:` of a `.out` header and its line (WAMIT 7 prints it beside the depth).
    rho: Option<(f64, usize)>,
}

/// Parses a number as WAMIT prints it (`1.0E+00`, also Fortran `1.0D+00`);
/// rejects NaN and infinities.
pub(super) fn num(tok: &str, file: &str, line: usize, what: &str) -> Result<f64> {
    let v: f64 = tok.replace(['D', 'd'], "E").parse().map_err(|_| {
        Error::parse(
            file,
            line,
            format!("`{tok}` is not a number (expected {what})"),
        )
    })?;
    if !v.is_finite() {
        return Err(Error::parse(
            file,
            line,
            format!("{what} is `{tok}`, not a finite number"),
        ));
    }
    Ok(v)
}

/// The highest mode number read: 6 modes each for up to 20 bodies (or generalized modes).
const MAX_MODE: usize = 120;

/// Parses a WAMIT mode number (1–6 for the first body, 7–12 for the second, …).
fn mode(tok: &str, file: &str, line: usize) -> Result<usize> {
    let m: usize = tok.parse().map_err(|_| {
        Error::parse(
            file,
            line,
            format!("`{tok}` is not a mode number (expected 1–6)"),
        )
    })?;
    if !(1..=MAX_MODE).contains(&m) {
        return Err(Error::parse(
            file,
            line,
            format!("mode {m}: WAMIT numbers modes from 1 (6 per body, at most {MAX_MODE})"),
        ));
    }
    Ok(m)
}

/// The data lines of a numeric file: (1-based line number, tokens), skipping a
/// non-numeric header on the first line and blank lines.
fn data_lines(text: &str) -> impl Iterator<Item = (usize, Vec<&str>)> {
    text.lines().enumerate().filter_map(|(k, l)| {
        let toks: Vec<&str> = l.split_whitespace().collect();
        if toks.is_empty() {
            return None;
        }
        let is_header = k == 0 && toks[0].replace(['D', 'd'], "E").parse::<f64>().is_err();
        (!is_header).then_some((k + 1, toks))
    })
}

/// Finds or creates the block for period `per`.
fn rad_block<'a>(
    blocks: &'a mut Vec<RadBlock>,
    index: &mut BTreeMap<u64, usize>,
    per: f64,
    line: usize,
) -> &'a mut RadBlock {
    let k = *index.entry(per.to_bits()).or_insert_with(|| {
        blocks.push(RadBlock {
            per,
            line,
            a: BTreeMap::new(),
            b: BTreeMap::new(),
        });
        blocks.len() - 1
    });
    &mut blocks[k]
}

/// Reads a `.1` file: `PER I J Ā B̄` (only `PER I J Ā` on the PER ≤ 0 rows).
fn parse_one(file: &str, text: &str) -> Result<Vec<RadBlock>> {
    let mut blocks = Vec::new();
    let mut index = BTreeMap::new();
    for (line, t) in data_lines(text) {
        let per = num(t[0], file, line, "the period PER")?;
        let want = if per <= 0.0 { 4 } else { 5 };
        if t.len() != want {
            return Err(Error::parse(
                file,
                line,
                format!(
                    "expected {want} columns (PER I J A{}), found {}: truncated line, or not a WAMIT .1 file",
                    if want == 5 { " B" } else { "" },
                    t.len()
                ),
            ));
        }
        let (i, j) = (mode(t[1], file, line)?, mode(t[2], file, line)?);
        let a = num(t[3], file, line, "added mass A(I,J)")?;
        let blk = rad_block(&mut blocks, &mut index, per, line);
        if blk.a.insert((i, j), a).is_some() {
            return Err(Error::parse(
                file,
                line,
                format!("A({i},{j}) at PER = {per} is given twice"),
            ));
        }
        if want == 5 {
            blk.b
                .insert((i, j), num(t[4], file, line, "damping B(I,J)")?);
        }
    }
    if blocks.is_empty() {
        return Err(Error::file(
            file,
            "no data lines: empty or not a WAMIT .1 file",
        ));
    }
    Ok(blocks)
}

/// Reads a `.3` (or `.2`) file: `PER BETA I |X̄| arg(X̄) Re(X̄) Im(X̄)`.
fn parse_three(file: &str, text: &str) -> Result<Vec<ExcBlock>> {
    let mut blocks: Vec<ExcBlock> = Vec::new();
    let mut index: BTreeMap<(u64, u64), usize> = BTreeMap::new();
    for (line, t) in data_lines(text) {
        if t.len() != 7 {
            return Err(Error::parse(
                file,
                line,
                format!(
                    "expected 7 columns (PER BETA I |X| arg(X) Re(X) Im(X)), found {}: truncated line, or not a WAMIT .2/.3 file",
                    t.len()
                ),
            ));
        }
        let per = num(t[0], file, line, "the period PER")?;
        let beta = num(t[1], file, line, "the heading BETA")?;
        let i = mode(t[2], file, line)?;
        let re = num(t[5], file, line, "Re(X)")?;
        let im = num(t[6], file, line, "Im(X)")?;
        num(t[3], file, line, "|X|")?;
        num(t[4], file, line, "arg(X)")?;
        let k = *index
            .entry((per.to_bits(), beta.to_bits()))
            .or_insert_with(|| {
                blocks.push(ExcBlock {
                    per,
                    heading: beta,
                    line,
                    x: BTreeMap::new(),
                });
                blocks.len() - 1
            });
        if blocks[k].x.insert(i, Complex64::new(re, im)).is_some() {
            return Err(Error::parse(
                file,
                line,
                format!("X({i}) at PER = {per}, BETA = {beta} is given twice"),
            ));
        }
    }
    if blocks.is_empty() {
        return Err(Error::file(
            file,
            "no data lines: empty or not a WAMIT .3 file",
        ));
    }
    Ok(blocks)
}

/// Reads a `.hst` file: `I J C̄`.
fn parse_hst(file: &str, text: &str) -> Result<BTreeMap<(usize, usize), f64>> {
    let mut c = BTreeMap::new();
    for (line, t) in data_lines(text) {
        if t.len() != 3 {
            return Err(Error::parse(
                file,
                line,
                format!(
                    "expected 3 columns (I J C), found {}: truncated line, or not a WAMIT .hst file",
                    t.len()
                ),
            ));
        }
        let (i, j) = (mode(t[0], file, line)?, mode(t[1], file, line)?);
        if c.insert((i, j), num(t[2], file, line, "C(I,J)")?).is_some() {
            return Err(Error::parse(
                file,
                line,
                format!("C({i},{j}) is given twice"),
            ));
        }
    }
    if c.is_empty() {
        return Err(Error::file(
            file,
            "no data lines: empty or not a WAMIT .hst file",
        ));
    }
    Ok(c)
}

/// Builds a [`HydroData`] from the contents of a `.1`, a `.3` (or `.2`) and a
/// `.hst` file; `name` is used for the dataset and as the stem of the file
/// names in error messages (`name.1`, `name.3`, `name.hst`).
///
/// ULEN, g and the depth are not in these files: they come from `opts`
/// (defaults ULEN = 1 m, g = 9.81 m/s², depth unknown → `None`), as does ρ
/// (default 1025 kg/m³). Checks ([`checks::run`]) are run.
pub fn parse_numeric(
    name: &str,
    one: &str,
    three: &str,
    hst: &str,
    opts: &LoadOptions,
) -> Result<HydroData> {
    parse_numeric_named(
        (name, name),
        (&format!("{name}.1"), one),
        (&format!("{name}.3"), three),
        (&format!("{name}.hst"), hst),
        opts,
        None,
        None,
    )
}

/// [`parse_numeric`] with the files' own names, the dataset's `(name, source)`, a HAMS
/// control file's reading of the first column and the body chosen.
fn parse_numeric_named(
    (name, source): (&str, &str),
    one: (&str, &str),
    three: (&str, &str),
    hst: (&str, &str),
    opts: &LoadOptions,
    hams: Option<&super::hams::Control>,
    body: Option<&str>,
) -> Result<HydroData> {
    opts.validate()?;
    let mut raw = Raw {
        rad_file: one.0.to_string(),
        exc_file: three.0.to_string(),
        rad: parse_one(one.0, one.1)?,
        exc: parse_three(three.0, three.1)?,
        hst: parse_hst(hst.0, hst.1)?,
        ulen: None,
        g: None,
        depth: None,
        volumes: Vec::new(),
        names: Vec::new(),
        cur_body: 1,
        rho: None,
    };
    for (f, text) in [one, three, hst] {
        ends_with_line_end(f, text)?;
    }
    if let Some(ctl) = hams {
        // HAMS's first column is what its control file says (see `hams`): periods from here on.
        let g = opts.g.unwrap_or(DEFAULT_G);
        for b in raw.rad.iter_mut() {
            b.per = ctl.period(b.per, g)?;
        }
        for b in raw.exc.iter_mut() {
            b.per = ctl.period(b.per, g)?;
        }
    }
    let mut modes: Vec<usize> = raw
        .rad
        .iter()
        .flat_map(|b| b.a.keys().map(|k| k.0))
        .collect();
    modes.sort_unstable();
    modes.dedup();
    hst_complete(hst.0, &raw.hst, &modes)?;
    assemble(name, source, raw, opts, body)
}

/// WAMIT ends every line of its numeric files with a line end: a file that stops inside a
/// line was cut short (a copy interrupted, a disk full), and its last number may be cut too —
/// `7.8487` of `7.848768E+01` still reads as a number.
fn ends_with_line_end(file: &str, text: &str) -> Result<()> {
    if text.is_empty() || text.ends_with('\n') {
        return Ok(());
    }
    Err(Error::parse(
        file,
        text.lines().count(),
        "the file ends inside this line (no line end): it was cut short, and the line's last \
         number may be cut too; copy the file again",
    ))
}

/// WAMIT writes a `.hst` row for every pair of the body's modes (zeros included): a missing
/// one means a truncated or edited file, not a zero stiffness.
fn hst_complete(file: &str, hst: &BTreeMap<(usize, usize), f64>, modes: &[usize]) -> Result<()> {
    let missing: Vec<String> = modes
        .iter()
        .flat_map(|&i| modes.iter().map(move |&j| (i, j)))
        .filter(|k| !hst.contains_key(k))
        .map(|(i, j)| format!("C({i},{j})"))
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    Err(Error::file(
        file,
        format!(
            "{} of the {} rows for the modes {modes:?} of the .1 file are missing ({}{}): \
             truncated or edited file",
            missing.len(),
            modes.len() * modes.len(),
            missing[..missing.len().min(6)].join(", "),
            if missing.len() > 6 { ", …" } else { "" }
        ),
    ))
}

/// Reads the numeric files of a WAMIT run given its stem (`dir/sphere`) or any of
/// its files (`dir/sphere.1`): `stem.1`, `stem.3` (or `stem.2` when there is no
/// `.3`) and `stem.hst`, and the Froude–Krylov part `stem.3fk` when it is there.
pub fn read_numeric(path: &str, opts: &LoadOptions) -> Result<HydroData> {
    read_numeric_body(path, opts, None)
}

/// [`read_numeric`] of one body (a name or 1-based number) of a multi-body run (see
/// [`super::body`]); `None` for a single-body run.
pub fn read_numeric_body(path: &str, opts: &LoadOptions, body: Option<&str>) -> Result<HydroData> {
    let p = std::path::Path::new(path);
    let stem = match p.extension().and_then(|e| e.to_str()) {
        Some("1" | "2" | "3" | "hst") => p.with_extension(""),
        _ => p.to_path_buf(),
    };
    let file = |ext: &str| format!("{}.{ext}", stem.display());
    let read = |f: &str| crate::input_file::read_text(f.as_ref());
    let f1 = file("1");
    let f3 = if std::path::Path::new(&file("3")).is_file()
        || !std::path::Path::new(&file("2")).is_file()
    {
        file("3")
    } else {
        file("2")
    };
    let fh = file("hst");
    let (t1, t3, th) = (read(&f1)?, read(&f3)?, read(&fh)?);
    let name = stem
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.to_string());
    let hams = super::hams::control_for(&stem)?;
    let mut opts = opts.clone();
    if let Some(ctl) = &hams {
        super::check_depth(opts.depth, ctl.depth, &ctl.file, ctl.depth_line)?;
        opts.depth = Some(ctl.depth.unwrap_or(f64::INFINITY));
    }
    let mut h = parse_numeric_named(
        (&name, &stem.display().to_string()),
        (&f1, &t1),
        (&f3, &t3),
        (&fh, &th),
        &opts,
        hams.as_ref(),
        body,
    )?;
    // The Froude–Krylov part beside the excitation, for a single body (its modes 1–6).
    let ffk = file("3fk");
    if body.is_none() && std::path::Path::new(&ffk).is_file() {
        let ulen = opts.ulen.unwrap_or(1.0);
        h.froude_krylov = Some(froude_krylov(&h, &ffk, &read(&ffk)?, ulen)?);
    }
    Ok(h)
}

/// A `.3fk` file (the `.3` layout) at the frequencies and heading of `h`, dimensional.
fn froude_krylov(
    h: &HydroData,
    file: &str,
    text: &str,
    ulen: f64,
) -> Result<Vec<DVector<Complex64>>> {
    let blocks = parse_three(file, text)?;
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(1.0);
    h.omega
        .iter()
        .map(|&w| {
            let per = TAU / w;
            let blk = blocks
                .iter()
                .find(|b| close(b.per, per) && close(b.heading, h.heading_deg))
                .ok_or_else(|| {
                    Error::file(
                        file,
                        format!(
                            "no Froude–Krylov force for PER = {per} s, heading {}° of the .3 file",
                            h.heading_deg
                        ),
                    )
                })?;
            let mut v = DVector::from_element(h.n_dofs(), Complex64::new(0.0, 0.0));
            for (r, d) in h.dofs.iter().enumerate() {
                let i = d.wamit();
                let x = blk.x.get(&i).ok_or_else(|| {
                    Error::parse(file, blk.line, format!("missing mode {i} at PER = {per} s"))
                })?;
                v[r] = x * (h.rho * h.g * ulen.powi(2 + rot(i)));
            }
            Ok(v)
        })
        .collect()
}

/// The numbers after the last `:` or `=` of a report line.
fn numbers_after(s: &str, sep: char, file: &str, line: usize, what: &str) -> Result<Vec<f64>> {
    let tail = s.rsplit(sep).next().unwrap_or("");
    tail.split_whitespace()
        .map(|t| num(t, file, line, what))
        .collect()
}

/// Reads a WAMIT `.out` report: the added-mass/damping tables, the diffraction
/// (or, failing that, Haskind) exciting forces, the hydrostatic coefficients,
/// g, ULEN, the depth, ρ where the header states it (`Water density:`) and the displaced
/// volume. Otherwise ρ comes from `opts` (default 1025 kg/m³).
pub fn read_out(path: &str, opts: &LoadOptions) -> Result<HydroData> {
    read_out_body(path, opts, None)
}

/// [`read_out`] of one body (a name — its mesh file's stem — or 1-based number) of a
/// multi-body report (see [`super::body`]); `None` for a single-body report.
pub fn read_out_body(path: &str, opts: &LoadOptions, body: Option<&str>) -> Result<HydroData> {
    let (name, text) = super::read_named(path)?;
    parse_out_body(&name, path, &text, opts, body)
}

/// What the `.out` reader is in the middle of.
#[derive(Clone, Copy, PartialEq)]
enum Table {
    None,
    Radiation,
    Excitation { diffraction: bool },
}

/// A line of the .out header (gravity and length scale, water depth, the body's volumes, the
/// hydrostatic coefficients) into `raw`; `false` when `s` is none of them.
fn header_line(raw: &mut Raw, s: &str, file: &str, line: usize) -> Result<bool> {
    if s.starts_with("Gravity:") {
        // " Gravity:     9.81000                Length scale:        1.00000"
        let mut it = s.split(':');
        let _ = it.next();
        let gtxt = it
            .next()
            .unwrap_or("")
            .split_whitespace()
            .next()
            .unwrap_or("");
        raw.g = Some(num(gtxt, file, line, "gravity")?);
        let ltxt = it
            .next()
            .unwrap_or("")
            .split_whitespace()
            .next()
            .unwrap_or("");
        raw.ulen = Some(num(ltxt, file, line, "the length scale ULEN")?);
        return Ok(true);
    }
    if let Some(v) = s.strip_prefix("Water depth:") {
        // " Water depth:        infinite       Water density:     1000.00000"
        let (v, density) = match v.split_once("Water density:") {
            Some((d, r)) => (d, Some(r)),
            None => (v, None),
        };
        if let Some(r) = density {
            let tok = r.split_whitespace().next().unwrap_or("");
            raw.rho = Some((num(tok, file, line, "the water density")?, line));
        }
        let v = v.trim();
        raw.depth = Some(if v.to_ascii_lowercase().starts_with("infinite") {
            None
        } else {
            Some(num(
                v.split_whitespace().next().unwrap_or(""),
                file,
                line,
                "the water depth",
            )?)
        });
        return Ok(true);
    }
    if let Some(rest) = s.strip_prefix("Body number: N=") {
        let k = rest.split_whitespace().next().unwrap_or("");
        raw.cur_body = k
            .parse()
            .map_err(|_| Error::parse(file, line, format!("`{k}` is not a body number")))?;
        return Ok(true);
    }
    if let Some(rest) = s.strip_prefix("N=") {
        // "N=  1     float.gdf": the mesh of each body, named in the header.
        let toks: Vec<&str> = rest.split_whitespace().collect();
        if let [_, mesh, ..] = toks.as_slice()
            && mesh.to_ascii_lowercase().ends_with(".gdf")
        {
            let stem = std::path::Path::new(mesh)
                .file_stem()
                .map_or(mesh.to_string(), |x| x.to_string_lossy().into_owned());
            raw.names.push(stem);
            return Ok(true);
        }
    }
    if s.starts_with("Volumes (VOLX,VOLY,VOLZ):") {
        let v = numbers_after(s, ':', file, line, "a volume")?;
        if v.len() != 3 {
            return Err(Error::parse(
                file,
                line,
                format!("expected 3 volumes, found {}", v.len()),
            ));
        }
        raw.volumes.push(v[2]);
        return Ok(true);
    }
    for (prefix, i, cols) in [
        ("C(3,3),C(3,4),C(3,5):", 3, &[3, 4, 5][..]),
        ("C(4,4),C(4,5),C(4,6):", 4, &[4, 5, 6][..]),
        ("C(5,5),C(5,6):", 5, &[5, 6][..]),
    ] {
        if let Some(rest) = s.strip_prefix(prefix) {
            let v = numbers_after(rest, ':', file, line, "a hydrostatic coefficient")?;
            // Each body lists its own C in its modes 1–6: here in WAMIT's global numbers.
            let o = 6 * (raw.cur_body.max(1) - 1);
            for (&j, c) in cols.iter().zip(v) {
                raw.hst.insert((i + o, j + o), c);
                raw.hst.insert((j + o, i + o), c);
            }
            return Ok(true);
        }
    }
    Ok(false)
}

/// The period (s) of a `Wave period = …` or `Wave frequency = …` line: −1 for an infinite
/// period (A(0)), 0 for a zero period (A∞).
fn block_period(s: &str, file: &str, line: usize) -> Result<f64> {
    let lower = s.to_ascii_lowercase();
    Ok(if lower.starts_with("wave period = infinite") {
        -1.0
    } else if lower.starts_with("wave period = zero") {
        0.0
    } else {
        let first = s
            .split('=')
            .nth(1)
            .unwrap_or("")
            .split_whitespace()
            .next()
            .unwrap_or("");
        let v = num(first, file, line, "the wave period or frequency")?;
        if v <= 0.0 {
            return Err(Error::parse(
                file,
                line,
                format!("a wave period/frequency of {v} must be > 0"),
            ));
        }
        if s.starts_with("Wave frequency") {
            TAU / v
        } else {
            v
        }
    })
}

/// One `I J A [B]` row of an added-mass and damping table, into the last period block.
fn radiation_row(
    raw: &mut Raw,
    per: Option<f64>,
    toks: &[&str],
    file: &str,
    line: usize,
) -> Result<()> {
    let p = per.unwrap_or(f64::NAN);
    let want = if p <= 0.0 { 3 } else { 4 };
    if toks.len() != want {
        return Err(Error::parse(
            file,
            line,
            format!(
                "expected {want} columns (I J A{}), found {}",
                if want == 4 { " B" } else { "" },
                toks.len()
            ),
        ));
    }
    let (i, j) = (mode(toks[0], file, line)?, mode(toks[1], file, line)?);
    let a = num(toks[2], file, line, "added mass A(I,J)")?;
    let blk = raw
        .rad
        .last_mut()
        .ok_or_else(|| Error::parse(file, line, "a table row outside a period block"))?;
    blk.a.insert((i, j), a);
    if want == 4 {
        blk.b
            .insert((i, j), num(toks[3], file, line, "damping B(I,J)")?);
    }
    Ok(())
}

/// One `I Mod Pha` row of an excitation table, into the last block of `list`.
fn excitation_row(list: &mut [ExcBlock], toks: &[&str], file: &str, line: usize) -> Result<()> {
    if toks.len() != 3 {
        return Err(Error::parse(
            file,
            line,
            format!("expected 3 columns (I Mod Pha), found {}", toks.len()),
        ));
    }
    let i = mode(toks[0], file, line)?;
    let m = num(toks[1], file, line, "the excitation modulus")?;
    let ph = num(toks[2], file, line, "the excitation phase")?;
    if let Some(b) = list.last_mut() {
        b.x.insert(i, Complex64::from_polar(m, ph.to_radians()));
    }
    Ok(())
}

/// Parses the text of a WAMIT `.out` report (see [`read_out`]); `file` names it in errors.
pub fn parse_out(name: &str, file: &str, text: &str, opts: &LoadOptions) -> Result<HydroData> {
    parse_out_body(name, file, text, opts, None)
}

/// [`parse_out`] of one body of a multi-body report (`None`: a single-body one).
pub fn parse_out_body(
    name: &str,
    file: &str,
    text: &str,
    opts: &LoadOptions,
    body: Option<&str>,
) -> Result<HydroData> {
    opts.validate()?;
    let mut raw = Raw {
        rad_file: file.to_string(),
        exc_file: file.to_string(),
        rad: Vec::new(),
        exc: Vec::new(),
        hst: BTreeMap::new(),
        ulen: None,
        g: None,
        depth: None,
        volumes: Vec::new(),
        names: Vec::new(),
        cur_body: 1,
        rho: None,
    };
    let mut per: Option<f64> = None;
    let mut table = Table::None;
    let mut heading: Option<(f64, usize)> = None;
    // Excitation blocks by kind for the current period: diffraction preferred over Haskind.
    let mut exc_diff: Vec<ExcBlock> = Vec::new();
    let mut exc_hask: Vec<ExcBlock> = Vec::new();
    let mut seen_wamit = false;
    let mut periods_seen = std::collections::BTreeSet::new();
    let flush = |raw: &mut Raw, d: &mut Vec<ExcBlock>, h: &mut Vec<ExcBlock>| {
        if d.is_empty() {
            raw.exc.append(h);
        } else {
            raw.exc.append(d);
            h.clear();
        }
    };
    for (k, l) in text.lines().enumerate() {
        let line = k + 1;
        let s = l.trim();
        if s.contains("WAMIT") {
            seen_wamit = true;
        }
        if header_line(&mut raw, s, file, line)? {
            continue;
        }
        if s.starts_with("Wave period") || s.starts_with("Wave frequency") {
            flush(&mut raw, &mut exc_diff, &mut exc_hask);
            table = Table::None;
            let p = block_period(s, file, line)?;
            if !periods_seen.insert(p.to_bits()) {
                return Err(Error::parse(
                    file,
                    line,
                    format!("the period {p} s appears twice"),
                ));
            }
            raw.rad.push(RadBlock {
                per: p,
                line,
                a: BTreeMap::new(),
                b: BTreeMap::new(),
            });
            per = Some(p);
            continue;
        }
        if s.starts_with("ADDED-MASS") {
            if per.is_none() {
                return Err(Error::parse(
                    file,
                    line,
                    "an added-mass table before any `Wave period` line",
                ));
            }
            table = Table::Radiation;
            continue;
        }
        if s.starts_with("DIFFRACTION EXCITING") || s.starts_with("HASKIND EXCITING") {
            table = Table::Excitation {
                diffraction: s.starts_with("DIFFRACTION"),
            };
            heading = None;
            continue;
        }
        if let Table::Excitation { diffraction } = table
            && let Some(rest) = s.strip_prefix("Wave Heading (deg) :")
        {
            let h = num(
                rest.split_whitespace().next().unwrap_or(""),
                file,
                line,
                "the wave heading",
            )?;
            heading = Some((h, line));
            let p = per.unwrap_or(f64::NAN);
            let blk = ExcBlock {
                per: p,
                heading: h,
                line,
                x: BTreeMap::new(),
            };
            if diffraction {
                exc_diff.push(blk)
            } else {
                exc_hask.push(blk)
            }
            continue;
        }
        let toks: Vec<&str> = s.split_whitespace().collect();
        let starts_with_int = toks.first().is_some_and(|t| t.parse::<usize>().is_ok());
        match table {
            Table::Radiation if starts_with_int => {
                radiation_row(&mut raw, per, &toks, file, line)?;
            }
            Table::Excitation { diffraction } if starts_with_int && heading.is_some() => {
                let list = if diffraction {
                    &mut exc_diff
                } else {
                    &mut exc_hask
                };
                excitation_row(list, &toks, file, line)?;
            }
            Table::Radiation | Table::Excitation { .. } => {
                // Column headers and blank lines inside a table are skipped; any
                // other text ends it.
                let header = s.is_empty() || s.starts_with('I') || s.starts_with("Wave Heading");
                if !header {
                    table = Table::None;
                }
            }
            Table::None => {}
        }
    }
    flush(&mut raw, &mut exc_diff, &mut exc_hask);
    if !seen_wamit || raw.rad.is_empty() {
        return Err(Error::file(
            file,
            "no `Wave period` blocks with added-mass tables: not a WAMIT .out report",
        ));
    }
    if raw.hst.is_empty() {
        return Err(Error::file(
            file,
            "no hydrostatic coefficients (`C(3,3),C(3,4),C(3,5):`): truncated or not a WAMIT .out report",
        ));
    }
    assemble(name, file, raw, opts, body)
}

/// 1 for a rotation, 0 for a translation (the extra power of L it carries).
fn rot(m: usize) -> i32 {
    i32::from(m >= 4)
}

/// Picks the value the user gave or the file's; errors when both exist and differ.
fn reconcile(
    user: Option<f64>,
    file_val: Option<f64>,
    default: f64,
    field: &str,
    file: &str,
) -> Result<f64> {
    match (user, file_val) {
        (Some(u), Some(f)) if (u - f).abs() > 1e-6 * f.abs().max(1.0) => Err(Error::invalid(
            field,
            format!(
                "{u} conflicts with {f} in {file}: the data were made non-dimensional with the file's value"
            ),
        )),
        (Some(u), _) => Ok(u),
        (None, Some(f)) => Ok(f),
        (None, None) => Ok(default),
    }
}

/// The depth: the report's wins; the user's fills in for the numeric files (which have none).
/// `file_depth` is `Some(None)` for an infinite depth in the report.
fn reconcile_depth(
    user: Option<f64>,
    file_depth: Option<Option<f64>>,
    file: &str,
) -> Result<Option<f64>> {
    Ok(match (user, file_depth) {
        (Some(u), Some(f)) => {
            let same = match f {
                Some(f) => (u - f).abs() <= 1e-6 * f,
                None => u.is_infinite(),
            };
            if !same {
                return Err(Error::invalid(
                    "depth",
                    format!("{u} m conflicts with the depth in {file} ({f:?} m)"),
                ));
            }
            f
        }
        (Some(u), None) => u.is_finite().then_some(u),
        (None, Some(f)) => f,
        (None, None) => None,
    })
}

/// The heading of the excitation blocks within 1e-6° of the requested one, modulo 360°.
fn choose_heading(raw: &Raw, want: f64) -> Result<f64> {
    let mut headings: Vec<f64> = raw.exc.iter().map(|b| b.heading).collect();
    headings.sort_by(f64::total_cmp);
    headings.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let same = |h: f64| {
        let d = (h - want).rem_euclid(360.0);
        d.min(360.0 - d) < 1e-6
    };
    let Some(&heading) = headings.iter().find(|&&h| same(h)) else {
        return Err(Error::invalid(
            "heading",
            format!(
                "{want}° is not in {} (headings there: {headings:?}°)",
                raw.exc_file
            ),
        ));
    };
    Ok(heading)
}

/// Dimensionalises and orders the raw blocks (model.md section 2).
fn assemble(
    name: &str,
    source: &str,
    raw: Raw,
    opts: &LoadOptions,
    body: Option<&str>,
) -> Result<HydroData> {
    let ulen = reconcile(opts.ulen, raw.ulen, 1.0, "ulen", &raw.rad_file)?;
    let g = reconcile(opts.g, raw.g, DEFAULT_G, "g", &raw.rad_file)?;
    let rho = match raw.rho {
        Some((r, line)) => super::file_value(opts.rho, r, "rho", &raw.rad_file, line)?,
        None => opts.rho.unwrap_or(DEFAULT_RHO),
    };
    let depth = reconcile_depth(opts.depth, raw.depth, &raw.rad_file)?;

    // Modes: every mode with a diagonal entry anywhere; of one body when there are several.
    let mut modes: Vec<usize> = raw
        .rad
        .iter()
        .flat_map(|b| b.a.keys().map(|&(i, _)| i))
        .collect();
    modes.sort_unstable();
    modes.dedup();
    let max_mode = modes.last().copied().unwrap_or(0);
    // A report lists its bodies; the numeric files only have mode numbers (6 per body).
    let listed = raw.names.len().max(raw.volumes.len());
    let count = if listed > 0 {
        listed
    } else {
        super::body::count_from_modes(max_mode)
    };
    let choice = super::body::choose(body, count, &raw.names, &raw.rad_file, max_mode, listed > 0)?;
    let offset = choice.as_ref().map_or(0, |c| c.offset());
    if let Some(c) = &choice {
        modes.retain(|&m| c.owns(m));
    }
    let dofs: Vec<Dof> = modes
        .iter()
        .filter_map(|&m| Dof::from_wamit(m - offset))
        .collect();
    let n = dofs.len();
    if n == 0 {
        return Err(Error::file(
            &raw.rad_file,
            format!("no modes of body {} in the data", offset / 6 + 1),
        ));
    }
    let rot = |m: usize| rot(m - offset);
    let scale_a = |i: usize, j: usize| rho * ulen.powi(3 + rot(i) + rot(j));

    let mat = |blk: &RadBlock,
               which: &BTreeMap<(usize, usize), f64>,
               what: &str,
               extra: f64|
     -> Result<DMatrix<f64>> {
        let mut m = DMatrix::zeros(n, n);
        for (r, &i) in modes.iter().enumerate() {
            if !which.contains_key(&(i, i)) {
                return Err(Error::parse(
                    &raw.rad_file,
                    blk.line,
                    format!(
                        "missing mode {i}: no {what}({i},{i}) in the block for PER = {} (truncated file?)",
                        blk.per
                    ),
                ));
            }
            for (c, &j) in modes.iter().enumerate() {
                m[(r, c)] = which.get(&(i, j)).copied().unwrap_or(0.0) * scale_a(i, j) * extra;
            }
        }
        Ok(m)
    };

    let mut a0 = None;
    let mut ainf = None;
    let mut freqs: Vec<(f64, &RadBlock)> = Vec::new();
    for blk in &raw.rad {
        if blk.per < 0.0 {
            a0 = Some(mat(blk, &blk.a, "A", 1.0)?);
        } else if blk.per == 0.0 {
            ainf = Some(mat(blk, &blk.a, "A", 1.0)?);
        } else {
            freqs.push((TAU / blk.per, blk));
        }
    }
    if freqs.is_empty() {
        return Err(Error::file(
            &raw.rad_file,
            "no finite wave periods (only PER = -1 / 0 rows)",
        ));
    }
    freqs.sort_by(|x, y| x.0.total_cmp(&y.0));
    for w in freqs.windows(2) {
        if w[1].0 - w[0].0 <= 1e-12 * w[1].0 {
            return Err(Error::parse(
                &raw.rad_file,
                w[1].1.line,
                format!("period {} s repeats an earlier one", w[1].1.per),
            ));
        }
    }

    let heading = choose_heading(&raw, opts.heading_deg)?;

    // The excitation blocks of the heading by period, for a lookup in O(log N) per period
    // (a scan per period made reading 100 000 periods take seconds).
    let exc_at: BTreeMap<u64, &ExcBlock> = raw
        .exc
        .iter()
        .filter(|e| e.heading == heading)
        .map(|e| (e.per.to_bits(), e))
        .collect();
    let find_exc = |per: f64| -> Option<&ExcBlock> {
        if let Some(e) = exc_at.get(&per.to_bits()) {
            return Some(e);
        }
        // Periods printed with other digits in the two files: the nearest within 1e-9.
        let key = |x: f64| x.to_bits();
        let lo = exc_at.range(..key(per)).next_back().map(|(_, e)| *e);
        let hi = exc_at.range(key(per)..).next().map(|(_, e)| *e);
        [lo, hi]
            .into_iter()
            .flatten()
            .find(|e| (e.per - per).abs() <= 1e-9 * per)
    };
    let finite_exc = exc_at.values().filter(|e| e.per > 0.0).count();
    if finite_exc != freqs.len() {
        return Err(Error::file(
            &raw.exc_file,
            format!(
                "{finite_exc} periods at heading {heading}°, but {} has {}: one of the files is \
                 truncated or they are of different runs",
                raw.rad_file,
                freqs.len()
            ),
        ));
    }
    let mut omega = Vec::with_capacity(freqs.len());
    let mut am = Vec::with_capacity(freqs.len());
    let mut bm = Vec::with_capacity(freqs.len());
    let mut ex = Vec::with_capacity(freqs.len());
    for &(w, blk) in &freqs {
        omega.push(w);
        am.push(mat(blk, &blk.a, "A", 1.0)?);
        bm.push(mat(blk, &blk.b, "B", w)?);
        let eb = find_exc(blk.per).ok_or_else(|| {
                Error::file(
                    &raw.exc_file,
                    format!(
                        "no excitation for PER = {} s, heading {heading}° (the period of line {} of {}): truncated or mismatched files?",
                        blk.per, blk.line, raw.rad_file
                    ),
                )
            })?;
        let mut v = DVector::from_element(n, Complex64::new(0.0, 0.0));
        for (r, &i) in modes.iter().enumerate() {
            let x = eb.x.get(&i).ok_or_else(|| {
                Error::parse(
                    &raw.exc_file,
                    eb.line,
                    format!(
                        "missing mode {i}: no excitation X({i}) for PER = {} s, heading {heading}°",
                        blk.per
                    ),
                )
            })?;
            v[r] = x * (rho * g * ulen.powi(2 + rot(i)));
        }
        ex.push(v);
    }

    let mut c = DMatrix::zeros(n, n);
    for (r, &i) in modes.iter().enumerate() {
        for (col, &j) in modes.iter().enumerate() {
            c[(r, col)] = raw.hst.get(&(i, j)).copied().unwrap_or(0.0)
                * rho
                * g
                * ulen.powi(2 + rot(i) + rot(j));
        }
    }

    let estimated = ainf.is_none();
    let (ainf, note) = match ainf {
        Some(m) => (m, None),
        None => {
            let (m, detail) = checks::estimate_added_mass_inf(&omega, &am)?;
            (m, Some(detail))
        }
    };
    let mut h = HydroData {
        name: name.to_string(),
        source: source.to_string(),
        rho,
        g,
        depth,
        dofs,
        omega,
        added_mass: am,
        damping: bm,
        excitation: ex,
        heading_deg: heading,
        added_mass_zero: a0,
        added_mass_inf: ainf,
        added_mass_inf_estimated: estimated,
        hydrostatic: c,
        displaced_volume: raw.volumes.get(offset / 6).map(|v| v * ulen.powi(3)),
        froude_krylov: None,
        mass_matrix: None,
        checks: Vec::new(),
    };
    if let Some(detail) = note {
        h.checks.push(checks::ainf_estimated_check(detail));
    }
    if let Some(c) = &choice {
        let mut b: BTreeMap<(usize, usize), Vec<f64>> = BTreeMap::new();
        for (_, blk) in &freqs {
            for (&k, &v) in &blk.b {
                b.entry(k).or_default().push(v);
            }
        }
        h.checks.push(super::Check {
            name: "one body of several".into(),
            passed: true,
            fatal: false,
            detail: super::body::dropped_detail(c, &b),
        });
    }
    h.checks.push(checks::rho_check(
        raw.rho
            .map(|(r, line)| format!("{r} kg/m³ at {}:{line}", raw.rad_file)),
        rho,
        opts.rho.is_some(),
    ));
    checks::run(&mut h)?;
    Ok(h)
}
