//! The files beside the results: NEMOH 3's `CA.dat`/`CM.dat` (checked against the `.tec`)
//! and the mesh folder's `KH.dat` and `Hydrostatics.dat`.

use super::*;

pub(super) fn parse_per_frequency(
    file: &str,
    text: &str,
    n: usize,
) -> Result<Vec<(f64, DMatrix<f64>)>> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let count = match lines.next() {
        // NEMOH 3 writes `Nb de frequency : N`, NEMOH 2 `Nb de periode : N` (of frequencies).
        Some((_, l))
            if ["frequenc", "period"]
                .iter()
                .any(|w| l.to_ascii_lowercase().contains(w)) =>
        {
            let t = l.rsplit(':').next().unwrap_or("").trim();
            t.parse::<usize>().map_err(|_| {
                Error::parse(file, 1, format!("`{t}` is not a number of frequencies"))
            })?
        }
        _ => {
            return Err(Error::parse(
                file,
                1,
                "expected `Nb de frequency : N` (not a NEMOH CA.dat/CM.dat?)",
            ));
        }
    };
    let mut out = Vec::with_capacity(count.min(crate::hydro::MAX_FREQUENCIES));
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
            // A row of n values, on one line (NEMOH 3) or wrapped six to a line (NEMOH 2).
            let mut v: Vec<f64> = Vec::with_capacity(n);
            while v.len() < n {
                let (k, l) = lines.next().ok_or_else(|| {
                    Error::file(
                        file,
                        format!("ends inside the matrix at ω = {w} (truncated?)"),
                    )
                })?;
                for t in l.split_whitespace() {
                    v.push(num(t, file, k + 1, "a coefficient")?);
                }
                if v.len() > n || (v.len() < n && !v.len().is_multiple_of(6)) {
                    return Err(Error::parse(
                        file,
                        k + 1,
                        format!(
                            "expected {n} values (one per DOF), found {}: a missing DOF?",
                            v.len()
                        ),
                    ));
                }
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
pub(super) fn repeat_check(
    name: &str,
    what: &str,
    blocks: &[(f64, DMatrix<f64>)],
    omega: &[f64],
    tec: &[DMatrix<f64>],
    file: &str,
) -> Result<crate::hydro::Check> {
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
    Ok(crate::hydro::Check {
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
pub(super) fn parse_kh(file: &str, text: &str) -> Result<DMatrix<f64>> {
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
pub(super) fn parse_displacement(file: &str, text: &str) -> Result<f64> {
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
