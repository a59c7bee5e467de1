//! The WAMIT `.out` report: its header (g, ULEN, depth, ρ, volumes, body names, hydrostatics)
//! and its added-mass/damping and exciting-force tables, parsed into the raw blocks
//! `assemble` dimensionalises.

use super::*;

/// The numbers after the last `:` or `=` of a report line.
pub(super) fn numbers_after(
    s: &str,
    sep: char,
    file: &str,
    line: usize,
    what: &str,
) -> Result<Vec<f64>> {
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
/// multi-body report (see [`crate::hydro::body`]); `None` for a single-body report.
pub fn read_out_body(path: &str, opts: &LoadOptions, body: Option<&str>) -> Result<HydroData> {
    let (name, text) = crate::hydro::read_named(path)?;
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
pub(super) fn header_line(raw: &mut Raw, s: &str, file: &str, line: usize) -> Result<bool> {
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
pub(super) fn block_period(s: &str, file: &str, line: usize) -> Result<f64> {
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
pub(super) fn radiation_row(
    raw: &mut Raw,
    per: Option<f64>,
    toks: &[&str],
    file: &str,
    line: usize,
) -> Result<()> {
    // Outside a period block B is expected, and the block's absence is the error below.
    let p = per.unwrap_or(f64::INFINITY);
    let (i, j, a, b) = radiation_values(toks, false, p, (file, line), "")?;
    let blk = raw
        .rad
        .last_mut()
        .ok_or_else(|| Error::parse(file, line, "a table row outside a period block"))?;
    blk.a.insert((i, j), a);
    if let Some(b) = b {
        blk.b.insert((i, j), b);
    }
    Ok(())
}

/// One `I Mod Pha` row of an excitation table, into the last block of `list`.
pub(super) fn excitation_row(
    list: &mut [ExcBlock],
    toks: &[&str],
    file: &str,
    line: usize,
) -> Result<()> {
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
    assemble(name, file, raw, opts, body).map(|(h, _)| h)
}
