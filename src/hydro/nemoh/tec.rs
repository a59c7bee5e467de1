//! NEMOH's Tecplot results (`.tec`): zones, the frequency column's unit, which motion or
//! heading a zone is.

use super::*;

/// One zone of a Tecplot file: its title, `I =` count, line and data rows.
#[derive(Debug)]
pub(super) struct Zone {
    pub(super) title: String,
    pub(super) line: usize,
    pub(super) rows: Vec<(usize, Vec<f64>)>,
}

/// A NEMOH Tecplot (`.tec`) file: the frequency unit, the number of value
/// columns after the frequency, and its zones.
#[derive(Debug)]
pub(super) struct Tec {
    pub(super) unit: FreqUnit,
    pub(super) columns: usize,
    pub(super) zones: Vec<Zone>,
}

pub(super) fn parse_tec(file: &str, text: &str) -> Result<Tec> {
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
pub(super) fn zone_omega(z: &Zone, unit: FreqUnit, file: &str) -> Result<Vec<f64>> {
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
pub(super) fn same_frequencies(
    ws: &[f64],
    reference: &[f64],
    z: &Zone,
    file: &str,
    of: &str,
) -> Result<()> {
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
pub(super) fn motion_of(z: &Zone, file: &str) -> Result<(usize, usize)> {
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
pub(super) fn beta_of(z: &Zone, file: &str) -> Result<f64> {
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
