//! The WAMIT numeric files: `.1` (radiation), `.3`/`.2` (excitation), `.3fk` (its
//! Froude–Krylov part) and `.hst`, parsed into the raw blocks `assemble` dimensionalises.

use super::*;

pub(super) fn rad_block<'a>(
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
pub(super) fn parse_one(file: &str, text: &str) -> Result<Vec<RadBlock>> {
    let mut blocks = Vec::new();
    let mut index = BTreeMap::new();
    for (line, t) in data_lines(text) {
        let per = num(t[0], file, line, "the period PER")?;
        let hint = ": truncated line, or not a WAMIT .1 file";
        let (i, j, a, b) = radiation_values(&t, true, per, (file, line), hint)?;
        let blk = rad_block(&mut blocks, &mut index, per, line);
        if blk.a.insert((i, j), a).is_some() {
            return Err(Error::parse(
                file,
                line,
                format!("A({i},{j}) at PER = {per} is given twice"),
            ));
        }
        if let Some(b) = b {
            blk.b.insert((i, j), b);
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
pub(super) fn parse_three(file: &str, text: &str) -> Result<Vec<ExcBlock>> {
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
pub(super) fn parse_hst(file: &str, text: &str) -> Result<BTreeMap<(usize, usize), f64>> {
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
    .map(|(h, _)| h)
}

/// [`parse_numeric`] with the files' own names, the dataset's `(name, source)`, a HAMS
/// control file's reading of the first column and the body chosen; also the offset of that
/// body's mode numbers (`assemble`'s).
pub(super) fn parse_numeric_named(
    (name, source): (&str, &str),
    one: (&str, &str),
    three: (&str, &str),
    hst: (&str, &str),
    opts: &LoadOptions,
    hams: Option<&crate::hydro::hams::Control>,
    body: Option<&str>,
) -> Result<(HydroData, usize)> {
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
pub(super) fn ends_with_line_end(file: &str, text: &str) -> Result<()> {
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
pub(super) fn hst_complete(
    file: &str,
    hst: &BTreeMap<(usize, usize), f64>,
    modes: &[usize],
) -> Result<()> {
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
/// [`crate::hydro::body`]); `None` for a single-body run.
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
    let hams = crate::hydro::hams::control_for(&stem)?;
    let mut opts = opts.clone();
    if let Some(ctl) = &hams {
        crate::hydro::check_depth(opts.depth, ctl.depth, &ctl.file, ctl.depth_line)?;
        opts.depth = Some(ctl.depth.unwrap_or(f64::INFINITY));
    }
    let (mut h, offset) = parse_numeric_named(
        (&name, &stem.display().to_string()),
        (&f1, &t1),
        (&f3, &t3),
        (&fh, &th),
        &opts,
        hams.as_ref(),
        body,
    )?;
    // The Froude–Krylov part beside the excitation: the body's modes (offset + 1 … offset + 6).
    let ffk = file("3fk");
    if std::path::Path::new(&ffk).is_file() {
        let ulen = opts.ulen.unwrap_or(1.0);
        h.froude_krylov = Some(froude_krylov(&h, &ffk, &read(&ffk)?, ulen, offset)?);
    }
    Ok(h)
}

/// A `.3fk` file (the `.3` layout) at the frequencies and heading of `h`, dimensional: the
/// modes of `h` are the file's `offset + 1 …` (`offset` 6(b − 1) for body b of several).
pub(super) fn froude_krylov(
    h: &HydroData,
    file: &str,
    text: &str,
    ulen: f64,
    offset: usize,
) -> Result<Vec<DVector<Complex64>>> {
    let blocks = parse_three(file, text)?;
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(1.0);
    // The period printed with 6 digits (RM3's `.3fk` has 314.159 for the `.1` file's 314.1593):
    // the nearest of the heading's within 1e-5.
    let near = |p: f64, per: f64| (p - per).abs() <= 1e-5 * per;
    h.omega
        .iter()
        .map(|&w| {
            let per = TAU / w;
            let blk = blocks
                .iter()
                .filter(|b| near(b.per, per) && close(b.heading, h.heading_deg))
                .min_by(|a, b| (a.per - per).abs().total_cmp(&(b.per - per).abs()))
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
                let i = d.wamit() + offset;
                let x = blk.x.get(&i).ok_or_else(|| {
                    Error::parse(file, blk.line, format!("missing mode {i} at PER = {per} s"))
                })?;
                v[r] = x * (h.rho * h.g * ulen.powi(2 + rot(d.wamit())));
            }
            Ok(v)
        })
        .collect()
}
