//! `Nemoh.cal`: ρ, g, the depth, the bodies and their degrees of freedom, the frequencies.

use super::*;

#[derive(Debug, Clone, PartialEq)]
pub(super) struct CalDof {
    pub(super) dof: Dof,
    /// The rotation point (x, y, z), m; unused for translations.
    pub(super) point: [f64; 3],
    pub(super) line: usize,
}

/// One body of `Nemoh.cal`: its name (the mesh file's stem) and degrees of freedom.
#[derive(Debug)]
pub(super) struct CalBody {
    pub(super) name: String,
    pub(super) dofs: Vec<CalDof>,
}

/// The most bodies a `Nemoh.cal` may list (as for WAMIT: 20 bodies of 6 modes).
const MAX_BODIES: usize = 20;

/// What is read from `Nemoh.cal`.
#[derive(Debug)]
pub(super) struct Cal {
    pub(super) rho: (f64, usize),
    pub(super) g: (f64, usize),
    /// `None` for deep water (NEMOH's depth 0).
    pub(super) depth: Option<f64>,
    pub(super) depth_line: usize,
    /// The bodies in the file's order; the results list their DOFs in this order.
    pub(super) bodies: Vec<CalBody>,
    /// Number of frequencies and the first and last as ω (rad/s), and the line.
    pub(super) freqs: (usize, f64, f64, usize),
}

/// The numbers at the start of a line, before any `!` comment or text.
pub(super) fn leading_numbers(s: &str) -> Vec<f64> {
    s.split('!')
        .next()
        .unwrap_or("")
        .split_whitespace()
        .map_while(|t| t.replace(['D', 'd'], "E").parse::<f64>().ok())
        .collect()
}

/// An angular frequency from a value in NEMOH's unit type 1 (rad/s), 2 (Hz) or 3 (s).
pub(super) fn to_omega(v: f64, unit: FreqUnit) -> f64 {
    match unit {
        FreqUnit::RadPerSecond => v,
        FreqUnit::Hertz => std::f64::consts::TAU * v,
        FreqUnit::Period => std::f64::consts::TAU / v,
    }
}

/// The unit of a frequency column or of `Nemoh.cal`'s frequency line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum FreqUnit {
    RadPerSecond,
    Hertz,
    Period,
}

/// Reads `Nemoh.cal` line by line: the positions of its lines are its format.
pub(super) struct Cursor<'a> {
    pub(super) file: &'a str,
    pub(super) lines: Vec<&'a str>,
    /// Index of the next line to read.
    pub(super) k: usize,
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

    /// Skips a `--- <what>` header line (whose text holds `what`'s first word), or errors.
    fn header(&mut self, what: &str) -> Result<()> {
        let line = self.k + 1;
        let word = what
            .split_whitespace()
            .next()
            .unwrap_or("")
            .to_ascii_lowercase();
        match self.lines.get(self.k) {
            Some(s)
                if s.trim_start().starts_with("---") && s.to_ascii_lowercase().contains(&word) =>
            {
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

pub(super) fn parse_cal(file: &str, text: &str) -> Result<Cal> {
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
    if !((1.0..=MAX_BODIES as f64).contains(&v[0]) && v[0].fract() == 0.0) {
        return Err(Error::parse(
            file,
            l,
            format!("{} bodies: expected a count from 1 to {MAX_BODIES}", v[0]),
        ));
    }
    let bodies = (1..=v[0] as usize)
        .map(|k| body(&mut cur, k))
        .collect::<Result<Vec<_>>>()?;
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
        bodies,
        freqs: (n as usize, w0.min(w1), w0.max(w1), l),
    })
}

/// Body `k`'s section: `--- Body k ---`, its mesh file, its points and panels, its degrees of
/// freedom and generalised forces (the same, at the same rotation points), and the lines of
/// additional information.
fn body(cur: &mut Cursor<'_>, k: usize) -> Result<CalBody> {
    let file = cur.file;
    cur.header(&format!("Body {k}"))?;
    let mesh = cur.lines.get(cur.k).map_or("", |l| l.trim());
    let mesh = mesh.split(['!', ' ', '\t']).next().unwrap_or("");
    // `mesh\sphere.dat` (NEMOH runs on Windows) or `mesh/sphere.dat`: the stem, `sphere`.
    let base = mesh.rsplit(['/', '\\']).next().unwrap_or(mesh);
    let name = std::path::Path::new(base)
        .file_stem()
        .map_or_else(|| format!("body{k}"), |s| s.to_string_lossy().into_owned());
    cur.k += 1;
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
    Ok(CalBody { name, dofs })
}
