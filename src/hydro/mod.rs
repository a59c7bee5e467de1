//! The hydrodynamic database of one body: A(ω), B(ω), F̂exc(ω), A∞ and C in SI
//! units (model.md section 2, thesis sections 2.3 and 2.3.4).
//!
//! ```no_run
//! use wecstudy::hydro::{HydroData, Dof};
//! # fn main() -> wecstudy::Result<()> {
//! let hydro = HydroData::builtin()?;                  // the CorPower-like default buoy
//! let k = hydro.dof_index(Dof::Heave).unwrap();
//! let a33 = hydro.added_mass_at(1.0)?[(k, k)];        // kg, at ω = 1 rad/s
//! let tn = hydro.heave_natural_period(25_000.0)?;     // s, eq. [2.59]
//! # Ok(()) }
//! ```
//!
//! Readers: [`wamit`] (the `.out` report or the numeric `.1/.3/.hst` files),
//! [`capytaine`] (NetCDF datasets), [`nemoh`] (NEMOH 2/3 run folders),
//! [`aqwa`] (`.AH1` databases) and [`bemio`] (WEC-Sim's BEMIO `.h5`). Checks run on load are in [`checks`].

pub mod aqwa;
pub mod aqwa_lis;
pub mod bemio;
pub mod body;
pub mod builtin;
pub mod capytaine;
pub mod checks;
pub mod dispersion;
pub mod hams;
pub mod nemoh;
pub mod wamit;

pub use wamit::{DEFAULT_G, DEFAULT_RHO};

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use crate::{Error, Result};

/// A rigid-body degree of freedom, numbered as WAMIT numbers them (1 surge … 6 yaw).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Dof {
    /// 1: translation along x (the wave direction), m.
    Surge = 1,
    /// 2: translation along y, m.
    Sway = 2,
    /// 3: translation along z (up), m.
    Heave = 3,
    /// 4: rotation about x, rad.
    Roll = 4,
    /// 5: rotation about y, rad.
    Pitch = 5,
    /// 6: rotation about z, rad.
    Yaw = 6,
}

impl Dof {
    /// All six, in WAMIT order.
    pub const ALL: [Dof; 6] = [
        Dof::Surge,
        Dof::Sway,
        Dof::Heave,
        Dof::Roll,
        Dof::Pitch,
        Dof::Yaw,
    ];

    /// From WAMIT's mode number 1–6.
    pub fn from_wamit(i: usize) -> Option<Dof> {
        Dof::ALL.get(i.checked_sub(1)?).copied()
    }
    /// WAMIT's mode number 1–6.
    pub fn wamit(self) -> usize {
        self as usize
    }
    /// True for roll, pitch and yaw.
    pub fn is_rotation(self) -> bool {
        matches!(self, Dof::Roll | Dof::Pitch | Dof::Yaw)
    }
    /// Lower-case name, as used in study files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Dof::Surge => "surge",
            Dof::Sway => "sway",
            Dof::Heave => "heave",
            Dof::Roll => "roll",
            Dof::Pitch => "pitch",
            Dof::Yaw => "yaw",
        }
    }
    /// Parses `surge`, `heave`, … or a WAMIT number `1`…`6`.
    pub fn parse(s: &str) -> Option<Dof> {
        let s = s.trim().to_ascii_lowercase();
        Dof::ALL
            .into_iter()
            .find(|d| d.name() == s)
            .or_else(|| s.parse::<usize>().ok().and_then(Dof::from_wamit))
    }
}

impl std::fmt::Display for Dof {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// How to read a dataset: values the files may lack, and which heading to take.
///
/// `None` means "from the file, else the default": ρ = 1025 kg/m³, g = 9.81 m/s²,
/// ULEN = 1 m, depth unknown. A value given here that contradicts one in the file
/// (g or ULEN of a WAMIT `.out`, ρ or g of a Capytaine dataset) is an error.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadOptions {
    /// Water density, kg/m³ (WAMIT files do not record it).
    pub rho: Option<f64>,
    /// Gravity, m/s².
    pub g: Option<f64>,
    /// WAMIT's length scale ULEN, m.
    pub ulen: Option<f64>,
    /// Wave heading β of the excitation to keep, degrees (default 0).
    pub heading_deg: f64,
    /// Water depth, m, where the source does not give it; `f64::INFINITY` for deep water.
    pub depth: Option<f64>,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions {
            rho: None,
            g: None,
            ulen: None,
            heading_deg: 0.0,
            depth: None,
        }
    }
}

impl LoadOptions {
    /// Errors (naming the field) on a non-positive or non-finite value.
    pub fn validate(&self) -> Result<()> {
        for (field, v) in [("rho", self.rho), ("g", self.g), ("ulen", self.ulen)] {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0)
            {
                return Err(Error::invalid(
                    field,
                    format!("{} must be a finite number > 0", crate::num(v)),
                ));
            }
        }
        if !self.heading_deg.is_finite() {
            return Err(Error::invalid(
                "heading",
                format!("{} is not a finite angle", self.heading_deg),
            ));
        }
        if let Some(d) = self.depth
            && (d.is_nan() || d <= 0.0)
        {
            return Err(Error::invalid(
                "depth",
                format!("{d} must be > 0 (or infinite)"),
            ));
        }
        Ok(())
    }
}

/// The outcome of one check run on a dataset when it is loaded (see [`checks`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// Short name, e.g. `"B diagonal non-negative"`.
    pub name: String,
    /// Whether the data passed.
    pub passed: bool,
    /// Whether a failure makes the data unusable (an error) or is only reported (a warning).
    pub fatal: bool,
    /// The numbers behind the verdict, for a person to read.
    pub detail: String,
}

/// One body's hydrodynamic coefficients, dimensional (SI), convention e^{+iωt}.
///
/// Matrices are indexed by position in [`HydroData::dofs`], not by WAMIT number:
/// use [`HydroData::dof_index`]. Units: translations in m, rotations in rad, so
/// A in kg, kg·m or kg·m², B in kg/s …, C in N/m …, F̂exc in N (or N·m) per metre
/// of wave amplitude.
#[derive(Debug, Clone)]
pub struct HydroData {
    /// A name for summaries (file stem, or the built-in's name).
    pub name: String,
    /// Where it came from (path, or `builtin:<name>`), for error messages and metadata.
    pub source: String,
    /// Water density, kg/m³.
    pub rho: f64,
    /// Gravity, m/s².
    pub g: f64,
    /// Water depth, m; `None` for infinite depth.
    pub depth: Option<f64>,
    /// The modes present, in the order the matrices use.
    pub dofs: Vec<Dof>,
    /// Wave frequencies, rad/s, strictly increasing, finite and > 0.
    pub omega: Vec<f64>,
    /// A(ωᵢ), one n×n matrix per frequency.
    pub added_mass: Vec<DMatrix<f64>>,
    /// B(ωᵢ), one n×n matrix per frequency.
    pub damping: Vec<DMatrix<f64>>,
    /// F̂exc(ωᵢ) per unit wave amplitude at [`HydroData::heading_deg`], one n-vector per frequency.
    pub excitation: Vec<DVector<Complex64>>,
    /// The Froude–Krylov part of [`HydroData::excitation`] (the incident wave's pressure on
    /// the mean wetted surface; same units, heading, frequencies and e^{+iωt} convention),
    /// where the source gives it: Capytaine's `Froude_Krylov_force`, NEMOH's `FKForce.tec`,
    /// WAMIT's `.3fk` beside the numeric files.
    pub froude_krylov: Option<Vec<DVector<Complex64>>>,
    /// The wave heading β the excitation is for, degrees (0: waves travelling along +x).
    pub heading_deg: f64,
    /// A(ω = 0) where the source gives it.
    pub added_mass_zero: Option<DMatrix<f64>>,
    /// A∞ = A(ω → ∞): from the source, or estimated (then [`HydroData::added_mass_inf_estimated`] is true).
    pub added_mass_inf: DMatrix<f64>,
    /// True when A∞ was not in the source and was estimated (see [`checks`]).
    pub added_mass_inf_estimated: bool,
    /// Hydrostatic stiffness C, n×n.
    pub hydrostatic: DMatrix<f64>,
    /// Displaced volume at equilibrium, m³, where the source gives it.
    pub displaced_volume: Option<f64>,
    /// Rigid-body mass matrix where the source gives one (Capytaine's `inertia_matrix`).
    pub mass_matrix: Option<DMatrix<f64>>,
    /// Checks run on load, passed or not.
    pub checks: Vec<Check>,
}

/// Where `w` falls on the ascending grid `xs`: the index `i` of the interval
/// [xs[i], xs[i+1]] and the weight of xs[i+1]. Errors outside [xs[0], xs[last]].
pub(crate) fn bracket(xs: &[f64], w: f64, what: &str, source: &str) -> Result<(usize, f64)> {
    let n = xs.len();
    if n == 0 || !w.is_finite() {
        return Err(Error::invalid(
            "omega",
            format!(
                "{what}: ω = {} rad/s cannot be looked up in {source}",
                crate::num(w)
            ),
        ));
    }
    let (lo, hi) = (xs[0], xs[n - 1]);
    // A relative slack of 1e-12 so that grid end points survive round-off.
    let slack = 1e-12 * hi.abs().max(1.0);
    if w < lo - slack || w > hi + slack {
        return Err(Error::invalid(
            "omega",
            format!(
                "{what}: ω = {w:.6} rad/s is outside the data of {source} ({lo:.6} … {hi:.6} rad/s)"
            ),
        ));
    }
    if n == 1 {
        return Ok((0, 0.0));
    }
    let w = w.clamp(lo, hi);
    let i = match xs.binary_search_by(|x| x.partial_cmp(&w).unwrap_or(std::cmp::Ordering::Less)) {
        Ok(i) => i.min(n - 2),
        Err(i) => i.saturating_sub(1).min(n - 2),
    };
    let t = (w - xs[i]) / (xs[i + 1] - xs[i]);
    Ok((i, t))
}

/// A value a file of dimensional data states (ρ or g of NEMOH, AQWA): the user's
/// `user`, when given, must agree with it, since the data were computed with it.
pub(crate) fn file_value(
    user: Option<f64>,
    in_file: f64,
    field: &str,
    file: &str,
    line: usize,
) -> Result<f64> {
    match user {
        Some(u) if (u - in_file).abs() > 1e-6 * in_file.abs() => Err(Error::invalid(
            field,
            format!(
                "{u} conflicts with {in_file} at {file}:{line}: the data are dimensional with the file's value"
            ),
        )),
        _ => Ok(in_file),
    }
}

/// The position of the heading `want` (degrees, modulo 360°) in a file's `headings`
/// (degrees), or an error listing those there.
pub(crate) fn find_heading(headings: &[f64], want: f64, file: &str) -> Result<usize> {
    let same = |h: f64| {
        let d = (h - want).rem_euclid(360.0);
        d.min(360.0 - d) < 1e-6
    };
    headings.iter().position(|&h| same(h)).ok_or_else(|| {
        Error::invalid(
            "heading",
            format!("{want}° is not in {file} (headings there: {headings:?}°)"),
        )
    })
}

/// Errors unless the user's depth `user` (m, infinite for deep water), when given,
/// is the file's `in_file` (`None`: deep water), stated at `file`:`line`.
pub(crate) fn check_depth(
    user: Option<f64>,
    in_file: Option<f64>,
    file: &str,
    line: usize,
) -> Result<()> {
    let Some(u) = user else { return Ok(()) };
    let same = match in_file {
        Some(f) => (u - f).abs() <= 1e-6 * f,
        None => u.is_infinite(),
    };
    if same {
        return Ok(());
    }
    Err(Error::invalid(
        "depth",
        format!(
            "{u} m conflicts with the depth at {file}:{line} ({}): the data are for that depth",
            in_file.map_or("deep water".to_string(), |f| format!("{f} m"))
        ),
    ))
}

/// The kinds of source [`HydroData::load`] reads: WAMIT and Capytaine files by
/// their extension, the others (and files under other names) by their content.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// `builtin` or `builtin:<name>`.
    Builtin,
    /// A WAMIT `.out` report.
    WamitOut,
    /// WAMIT numeric files (`.1`, `.2`, `.3`, `.hst`, or their stem).
    WamitNumeric,
    /// A Capytaine NetCDF dataset.
    Capytaine,
    /// A NEMOH run folder or its `Nemoh.cal`.
    Nemoh,
    /// An AQWA `.AH1` database.
    Aqwa,
    /// An AQWA-LINE `.LIS` listing of one structure.
    AqwaLis,
    /// A WEC-Sim BEMIO `.h5` file.
    Bemio,
}

impl Format {
    /// What `source` is; an error naming what was expected when it is none of them.
    pub fn detect(source: &str) -> Result<Format> {
        if source == "builtin" || source.starts_with("builtin:") {
            return Ok(Format::Builtin);
        }
        let path = std::path::Path::new(source);
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("out") => Ok(Format::WamitOut),
            Some("nc") => Ok(Format::Capytaine),
            Some("h5" | "hdf5") => Ok(Format::Bemio),
            Some("lis") => Ok(Format::AqwaLis),
            Some("1" | "2" | "3" | "hst") => Ok(Format::WamitNumeric),
            _ if path.is_dir() => Ok(Format::Nemoh),
            // `.exists()`, not `.is_file()`: a FIFO there is the reader's to refuse, by name.
            _ if !path.exists() && std::path::Path::new(&format!("{source}.1")).exists() => {
                Ok(Format::WamitNumeric)
            }
            _ if !path.exists() => Err(Error::file(
                source,
                "no such file (nor a WAMIT stem with a .1 beside it)",
            )),
            _ => {
                // Sniff: a NetCDF signature, an AQWA header or a Nemoh.cal.
                // Not opened unless a regular file: a FIFO's open would block.
                if !path.is_file() {
                    return Err(Error::file(
                        source,
                        "is not a regular file (a device, a FIFO or a socket): give the data file itself",
                    ));
                }
                let mut head = [0u8; 1024];
                let n = std::fs::File::open(path)
                    .and_then(|mut f| std::io::Read::read(&mut f, &mut head))
                    .map_err(|e| Error::file(source, format!("cannot read: {e}")))?;
                let text = String::from_utf8_lossy(&head[..n]);
                if head[..n].starts_with(b"\x89HDF") && bemio::looks_like_bemio(source) {
                    Ok(Format::Bemio)
                } else if head[..n].starts_with(b"CDF") || head[..n].starts_with(b"\x89HDF") {
                    Ok(Format::Capytaine)
                } else if aqwa::looks_like_ah1(&text) {
                    Ok(Format::Aqwa)
                } else if nemoh::looks_like_cal(&text) {
                    Ok(Format::Nemoh)
                } else if aqwa_lis::looks_like_lis(&text) {
                    Ok(Format::AqwaLis)
                } else {
                    Err(Error::file(
                        source,
                        "unknown kind of hydrodynamic data: expected `builtin`, a WAMIT .out, .1/.3/.hst (or their stem), a Capytaine .nc, a NEMOH run folder or Nemoh.cal (first line `--- Environment ---`), an AQWA .AH1 (a `*` header naming AQWA-LINE) or .LIS listing, or a WEC-Sim BEMIO .h5",
                    ))
                }
            }
        }
    }

    /// Whether the source states ρ (WAMIT's files do not: it is a default or the user's).
    pub fn records_rho(self) -> bool {
        !matches!(self, Format::WamitOut | Format::WamitNumeric)
    }
}

/// The highest wave frequency a dataset may hold, rad/s: deep-water waves of 200 rad/s are
/// λ = 2πg/ω² = 1.5 mm long, far into capillary waves, where the gravity-wave theory of every
/// BEM solver does not hold (the shared datasets end at 8.4 and 21 rad/s, the tank-scale COER
/// float at 80). Beyond it a frequency is a typo (1e4 for 8.4), and the grids sized by the
/// highest frequency (the radiation kernel's time step π/(4ω_max), the excitation's) would
/// not fit in memory.
pub const MAX_OMEGA: f64 = 200.0;

/// The most frequencies a dataset may hold (the shared ones have at most 800).
pub const MAX_FREQUENCIES: usize = 100_000;

/// The checks every reader's frequencies must pass, whatever the format (run by
/// [`HydroData::load`]): at least one, at most [`MAX_FREQUENCIES`], each finite, > 0 and at
/// most [`MAX_OMEGA`], strictly increasing, with one matrix of each kind per frequency.
pub fn validate_frequencies(h: &HydroData) -> Result<()> {
    let bad = |m: String| Error::invalid("omega", format!("{}: {m}", h.source));
    let n = h.omega.len();
    if n == 0 {
        return Err(bad("no frequency with data".into()));
    }
    if n > MAX_FREQUENCIES {
        return Err(bad(format!("{n} frequencies, more than {MAX_FREQUENCIES}")));
    }
    for (i, &w) in h.omega.iter().enumerate() {
        if !(w.is_finite() && w > 0.0 && w <= MAX_OMEGA) {
            return Err(bad(format!(
                "frequency {} of {n} is ω = {w:e} rad/s: not a wave frequency (must be finite, \
                 > 0 and at most {MAX_OMEGA} rad/s, λ = 1.5 mm)",
                i + 1
            )));
        }
        if i > 0 && w <= h.omega[i - 1] {
            return Err(bad(format!(
                "frequencies {i} and {} are ω = {:.6} and {w:.6} rad/s: not increasing",
                i + 1,
                h.omega[i - 1]
            )));
        }
    }
    if h.added_mass.len() != n || h.damping.len() != n || h.excitation.len() != n {
        return Err(bad(format!(
            "{n} frequencies but {} added-mass, {} damping and {} excitation values",
            h.added_mass.len(),
            h.damping.len(),
            h.excitation.len()
        )));
    }
    Ok(())
}

/// A text data file's name (its stem, for the dataset's name) and content; an error naming
/// the file when it cannot be read. Shared by the text readers.
fn read_named(path: &str) -> Result<(String, String)> {
    let text = crate::input_file::read_text(path.as_ref())?;
    let name = std::path::Path::new(path)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.to_string());
    Ok((name, text))
}

impl HydroData {
    /// Loads a dataset: `builtin` (or `builtin:<name>`), a WAMIT `.out` report, a
    /// WAMIT stem or one of its numeric files (`.1`, `.2`, `.3`, `.hst`: the
    /// `.1`, `.3` — else `.2` — and `.hst` beside it are read), a Capytaine
    /// `.nc`, a NEMOH run folder (or its `Nemoh.cal`), or an AQWA `.AH1`. Files
    /// other than WAMIT's and Capytaine's are recognised by their content, not
    /// their name. The checks of [`checks::run`] are run; a fatal failure is an error.
    pub fn load(source: &str, opts: &LoadOptions) -> Result<HydroData> {
        HydroData::load_body(source, opts, None)
    }

    /// [`HydroData::load`] of one body of a multi-body source, by name or 1-based number,
    /// the others held fixed ([`body`]); `None` as `load`. Every reader but the built-in buoy's
    /// (one body: only `1` chooses it) reads multi-body files so.
    pub fn load_body(source: &str, opts: &LoadOptions, body: Option<&str>) -> Result<HydroData> {
        opts.validate()?;
        let format = Format::detect(source)?;
        let body_read = match format {
            Format::WamitOut => Some(wamit::read_out_body(source, opts, body)?),
            Format::WamitNumeric => Some(wamit::read_numeric_body(source, opts, body)?),
            Format::Bemio => Some(bemio::read_body(source, opts, body)?),
            Format::Nemoh => Some(nemoh::read_body(source, opts, body)?),
            Format::Aqwa => Some(aqwa::read_body(source, opts, body)?),
            Format::Capytaine => Some(capytaine::read_body(source, opts, body)?),
            _ => None,
        };
        if let Some(h) = body_read {
            validate_frequencies(&h)?;
            return Ok(h);
        }
        if let Some(b) = body.map(str::trim)
            && b != "1"
        {
            return Err(Error::invalid(
                "device.body",
                format!("`{b}`: {source} is one body (give `1` or no `device.body`)"),
            ));
        }
        let h = match format {
            Format::Builtin => {
                builtin::load(source.strip_prefix("builtin:").unwrap_or(builtin::DEFAULT))
            }
            Format::WamitOut => wamit::read_out(source, opts),
            Format::WamitNumeric => wamit::read_numeric(source, opts),
            Format::Capytaine => capytaine::read(source, opts),
            Format::Nemoh => nemoh::read(source, opts),
            Format::Aqwa => aqwa::read(source, opts),
            Format::AqwaLis => aqwa_lis::read(source, opts),
            Format::Bemio => bemio::read(source, opts),
        }?;
        validate_frequencies(&h)?;
        Ok(h)
    }

    /// The embedded default buoy (see [`builtin`]).
    pub fn builtin() -> Result<HydroData> {
        builtin::load(builtin::DEFAULT)
    }

    /// Number of modes.
    pub fn n_dofs(&self) -> usize {
        self.dofs.len()
    }

    /// Position of `dof` in the matrices, if present.
    pub fn dof_index(&self, dof: Dof) -> Option<usize> {
        self.dofs.iter().position(|&d| d == dof)
    }

    /// Position of `dof`, or an error naming the dataset.
    pub fn require_dof(&self, dof: Dof) -> Result<usize> {
        self.dof_index(dof).ok_or_else(|| {
            Error::file(
                &self.source,
                format!("mode {dof} (WAMIT {}) is not in the data", dof.wamit()),
            )
        })
    }

    /// Lowest and highest frequency with data, rad/s.
    pub fn omega_range(&self) -> (f64, f64) {
        (self.omega[0], self.omega[self.omega.len() - 1])
    }

    /// A(ω), linearly interpolated between data frequencies; an error outside them.
    pub fn added_mass_at(&self, w: f64) -> Result<DMatrix<f64>> {
        let (i, t) = bracket(&self.omega, w, "added mass", &self.source)?;
        Ok(lerp_mat(&self.added_mass, i, t))
    }

    /// B(ω), linearly interpolated between data frequencies; an error outside them.
    pub fn damping_at(&self, w: f64) -> Result<DMatrix<f64>> {
        let (i, t) = bracket(&self.omega, w, "radiation damping", &self.source)?;
        Ok(lerp_mat(&self.damping, i, t))
    }

    /// F̂exc(ω) per unit amplitude: modulus and unwrapped phase interpolated
    /// linearly (so the phase of a body far from the origin does not collapse);
    /// an error outside the data.
    pub fn excitation_at(&self, w: f64) -> Result<DVector<Complex64>> {
        let (i, t) = bracket(&self.omega, w, "excitation force", &self.source)?;
        let n = self.n_dofs();
        let a = &self.excitation[i];
        let b = &self.excitation[(i + 1).min(self.excitation.len() - 1)];
        Ok(DVector::from_fn(n, |k, _| {
            let (ra, pa) = a[k].to_polar();
            let (rb, mut pb) = b[k].to_polar();
            let two_pi = std::f64::consts::TAU;
            while pb - pa > std::f64::consts::PI {
                pb -= two_pi;
            }
            while pb - pa < -std::f64::consts::PI {
                pb += two_pi;
            }
            Complex64::from_polar(ra + t * (rb - ra), pa + t * (pb - pa))
        }))
    }

    /// One element A_ij(ωₖ) over all data frequencies (positions in [`HydroData::dofs`]).
    pub fn added_mass_series(&self, i: usize, j: usize) -> Vec<f64> {
        self.added_mass.iter().map(|m| m[(i, j)]).collect()
    }

    /// One element B_ij(ωₖ) over all data frequencies.
    pub fn damping_series(&self, i: usize, j: usize) -> Vec<f64> {
        self.damping.iter().map(|m| m[(i, j)]).collect()
    }

    /// Heave natural period of the buoy alone, eq. [2.59]:
    /// T_N = 2π / ω_N, ω_N = √(C33 / (m + A∞,33)), with C33 = ρ g A_wp from the data.
    /// `mass` is the structural mass in kg; PTO inertia and stiffness are not included
    /// (add them to `mass` and C33 yourself when they matter).
    pub fn heave_natural_period(&self, mass: f64) -> Result<f64> {
        let k = self.require_dof(Dof::Heave)?;
        let c33 = self.hydrostatic[(k, k)];
        let m = mass + self.added_mass_inf[(k, k)];
        if c33 <= 0.0 || m <= 0.0 {
            return Err(Error::invalid(
                "mass",
                format!(
                    "heave natural period needs C33 > 0 and m + A∞ > 0 (C33 = {c33:.4e} N/m, m + A∞ = {m:.4e} kg)"
                ),
            ));
        }
        Ok(std::f64::consts::TAU / (c33 / m).sqrt())
    }

    /// Keeps only the listed modes (in that order), for a model that uses fewer DOFs.
    pub fn select_dofs(&self, dofs: &[Dof]) -> Result<HydroData> {
        let idx: Vec<usize> = dofs
            .iter()
            .map(|&d| self.require_dof(d))
            .collect::<Result<_>>()?;
        let n = idx.len();
        let sub = |m: &DMatrix<f64>| DMatrix::from_fn(n, n, |r, c| m[(idx[r], idx[c])]);
        Ok(HydroData {
            name: self.name.clone(),
            source: self.source.clone(),
            rho: self.rho,
            g: self.g,
            depth: self.depth,
            dofs: dofs.to_vec(),
            omega: self.omega.clone(),
            added_mass: self.added_mass.iter().map(sub).collect(),
            damping: self.damping.iter().map(sub).collect(),
            excitation: self
                .excitation
                .iter()
                .map(|v| DVector::from_fn(n, |r, _| v[idx[r]]))
                .collect(),
            froude_krylov: self.froude_krylov.as_ref().map(|fk| {
                fk.iter()
                    .map(|v| DVector::from_fn(n, |r, _| v[idx[r]]))
                    .collect()
            }),
            heading_deg: self.heading_deg,
            added_mass_zero: self.added_mass_zero.as_ref().map(sub),
            added_mass_inf: sub(&self.added_mass_inf),
            added_mass_inf_estimated: self.added_mass_inf_estimated,
            hydrostatic: sub(&self.hydrostatic),
            displaced_volume: self.displaced_volume,
            mass_matrix: self.mass_matrix.as_ref().map(sub),
            checks: self.checks.clone(),
        })
    }
}

fn lerp_mat(ms: &[DMatrix<f64>], i: usize, t: f64) -> DMatrix<f64> {
    let a = &ms[i];
    if t == 0.0 || i + 1 >= ms.len() {
        return a.clone();
    }
    a + (&ms[i + 1] - a) * t
}
