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

//!
//! The numeric files are parsed in `numeric.rs`, the report in `out.rs`; both end in one
//! dimensionalisation, `assemble`, here.

mod numeric;
mod out;

pub use numeric::{parse_numeric, read_numeric, read_numeric_body};
pub use out::{parse_out, parse_out_body, read_out, read_out_body};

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

/// The `I J A [B]` values of a radiation row (`.1` and `.out` tables), after a period
/// column when `with_period`: the modes, A and, at a finite period (`per` > 0), B. A row of
/// the wrong length is an error at (file, line) naming the columns, then `hint`.
fn radiation_values(
    toks: &[&str],
    with_period: bool,
    per: f64,
    (file, line): (&str, usize),
    hint: &str,
) -> Result<(usize, usize, f64, Option<f64>)> {
    let lead = usize::from(with_period);
    let finite = per > 0.0;
    let want = lead + if finite { 4 } else { 3 };
    if toks.len() != want {
        return Err(Error::parse(
            file,
            line,
            format!(
                "expected {want} columns ({}I J A{}), found {}{hint}",
                if with_period { "PER " } else { "" },
                if finite { " B" } else { "" },
                toks.len()
            ),
        ));
    }
    let t = &toks[lead..];
    let (i, j) = (mode(t[0], file, line)?, mode(t[1], file, line)?);
    let a = num(t[2], file, line, "added mass A(I,J)")?;
    let b = match finite {
        true => Some(num(t[3], file, line, "damping B(I,J)")?),
        false => None,
    };
    Ok((i, j, a, b))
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

/// Dimensionalises and orders the raw blocks (model.md section 2); also 6(b − 1) for the body
/// b read (0 for a single body), which its files' other mode numbers are offset by.
fn assemble(
    name: &str,
    source: &str,
    raw: Raw,
    opts: &LoadOptions,
    body: Option<&str>,
) -> Result<(HydroData, usize)> {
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
    Ok((h, offset))
}
