//! Capytaine NetCDF datasets, NetCDF-3 (classic or 64-bit offset) and NetCDF-4 (HDF5, plain
//! or compressed, with variable-length string coordinates), both read by the pure-Rust
//! `netcdf-reader` crate.
//!
//! ```no_run
//! use wecstudy::hydro::{capytaine, LoadOptions};
//! # fn main() -> wecstudy::Result<()> {
//! let h = capytaine::read("sphere_hydrodynamics.nc", &LoadOptions::default())?;
//! println!("ρ = {} kg/m³ from the file, {} frequencies", h.rho, h.omega.len());
//! # Ok(()) }
//! ```
//!
//! Read: `omega`, `added_mass` and `radiation_damping` (omega × radiating_dof ×
//! influenced_dof), `excitation_force` or else `diffraction_force` +
//! `Froude_Krylov_force` (complex values split on a `complex` dimension whose
//! coordinate names `re` and `im`, wherever the dimension is), `wave_direction` (rad),
//! `hydrostatic_stiffness`, `inertia_matrix` (optional), `rho`, `g`, `water_depth`
//! (ρ and g must be finite and > 0, the depth > 0 or infinite). Capytaine's
//! convention is e^{−iωt}: its complex amplitudes are conjugated into ours
//! (e^{+iωt}). ω = 0 and ω = ∞ entries, when present, give A(0) and A∞;
//! otherwise A∞ is estimated ([`super::checks::estimate_added_mass_inf`]).
//! Frequencies whose values are all NaN (Capytaine's fill value where the solver
//! failed) are dropped and reported in the checks; a NaN among real values is an error.

use nalgebra::{DMatrix, DVector};
use netcdf_reader::{NcFile, NcFormat, NcOpenOptions, NcType};
use num_complex::Complex64;

use super::{Check, Dof, HydroData, LoadOptions, checks};
use crate::{Error, Result};

/// The name of the check noting that ρ is not in the dataset (the default is assumed).
pub const RHO_NOT_IN_SOURCE: &str = "ρ in the source";

/// A variable read as f64 with its dimension names and sizes.
struct Var {
    name: String,
    dims: Vec<(String, usize)>,
    data: Vec<f64>,
}

impl Var {
    /// The value at the given (dimension, index) coordinates; every dimension must be named.
    fn at(&self, coords: &[(&str, usize)]) -> f64 {
        let mut off = 0usize;
        for (name, size) in &self.dims {
            let i = coords
                .iter()
                .find(|(n, _)| n == name)
                .map_or(0, |&(_, i)| i);
            off = off * size + i.min(size.saturating_sub(1));
        }
        self.data.get(off).copied().unwrap_or(f64::NAN)
    }
    fn has_dims(&self, names: &[&str]) -> bool {
        self.dims.len() == names.len()
            && names.iter().all(|n| self.dims.iter().any(|(d, _)| d == n))
    }
}

/// An open dataset and the path it came from (for errors).
struct Dataset<'a> {
    nc: NcFile,
    file: &'a str,
}

impl Dataset<'_> {
    fn has(&self, name: &str) -> bool {
        self.nc.variable(name).is_ok()
    }

    fn var(&self, name: &str) -> Result<Option<Var>> {
        let Ok(v) = self.nc.variable(name) else {
            return Ok(None);
        };
        let dims: Vec<(String, usize)> = v
            .dimensions()
            .iter()
            .map(|d| {
                (
                    d.name.clone(),
                    usize::try_from(d.size).unwrap_or(usize::MAX),
                )
            })
            .collect();
        let data: Vec<f64> = self
            .nc
            .read_variable_as_f64(name)
            .map_err(|e| self.unreadable(&format!("variable `{name}`"), &e))?
            .iter()
            .copied()
            .collect();
        let expected = dims.iter().try_fold(1usize, |a, (_, n)| a.checked_mul(*n));
        if expected != Some(data.len()) {
            return Err(Error::file(
                self.file,
                format!(
                    "variable `{name}` holds {} values for dimensions {dims:?}: the file is damaged",
                    data.len()
                ),
            ));
        }
        Ok(Some(Var {
            name: name.to_string(),
            dims,
            data,
        }))
    }

    fn require(&self, name: &str) -> Result<Var> {
        self.var(name)?.ok_or_else(|| {
            Error::file(
                self.file,
                format!("no variable `{name}`: not a Capytaine hydrodynamics dataset?"),
            )
        })
    }

    /// The strings of a text coordinate: NetCDF-3 `(n, stringK)` chars or NetCDF-4 strings.
    fn strings(&self, name: &str) -> Result<Vec<String>> {
        if !self.has(name) {
            return Err(Error::file(self.file, format!("no coordinate `{name}`")));
        }
        let s = self
            .nc
            .read_variable_as_strings(name)
            .map_err(|e| self.unreadable(&format!("text coordinate `{name}`"), &e))?;
        Ok(s.iter()
            .map(|c| c.trim_end_matches('\0').trim().to_string())
            .collect())
    }

    /// A scalar (0-d) variable, checked positive (`infinite_ok`: +∞ is allowed).
    fn positive_scalar(&self, name: &str, infinite_ok: bool) -> Result<Option<f64>> {
        let Some(v) = self.var(name)? else {
            return Ok(None);
        };
        let x = v
            .data
            .first()
            .copied()
            .ok_or_else(|| Error::file(self.file, format!("`{name}` has no value")))?;
        let ok = x > 0.0 && (x.is_finite() || (infinite_ok && x == f64::INFINITY));
        if !ok {
            return Err(Error::file(
                self.file,
                format!(
                    "`{name}` = {x}: must be {}",
                    if infinite_ok {
                        "> 0 (or infinite)"
                    } else {
                        "a finite number > 0"
                    }
                ),
            ));
        }
        Ok(Some(x))
    }

    fn unreadable(&self, what: &str, e: &netcdf_reader::Error) -> Error {
        Error::file(
            self.file,
            format!("cannot read {what}: {e} (truncated or damaged file?)"),
        )
    }
}

/// Opens a NetCDF-3 or NetCDF-4 file, with errors that say what the file is not.
fn open(path: &str) -> Result<Dataset<'_>> {
    let bytes = crate::input_file::read_bytes(path.as_ref())?;
    let file_len = bytes.len() as u64;
    if !(bytes.starts_with(b"CDF") || bytes.starts_with(b"\x89HDF")) {
        return Err(Error::file(
            path,
            "not a NetCDF file (no `CDF` or HDF5 signature)",
        ));
    }
    let kind = if bytes.starts_with(b"CDF") {
        "NetCDF-3"
    } else {
        "NetCDF-4 (HDF5)"
    };
    // A variable is decoded into 8 bytes per value: no declared size may ask for more than the
    // file could hold, deflate-compressed at its limit of 1032:1 (a sparse HDF5 dimension
    // declares what it does not store), so that a small file cannot make a huge allocation.
    // The HDF5 reader holds every read to it (its dataspace may declare more than the
    // NetCDF dimensions say); the NetCDF dimensions are checked below.
    let limit = file_len.saturating_mul(1032).saturating_add(1 << 20);
    let options = NcOpenOptions {
        max_read_bytes: usize::try_from(limit).unwrap_or(usize::MAX),
        ..NcOpenOptions::default()
    };
    let nc = NcFile::from_owner(bytes, options).map_err(|e| {
        Error::file(
            path,
            format!("not a readable {kind} file: {e} (truncated or damaged?)"),
        )
    })?;
    let damaged = |e: netcdf_reader::Error| {
        Error::file(
            path,
            format!("not a readable {kind} file: {e} (truncated or damaged?)"),
        )
    };
    for v in nc.variables().map_err(damaged)?.iter() {
        let dims: Vec<u64> = v.shape();
        let bytes = dims
            .iter()
            .try_fold(8u64, |a, &n| a.checked_mul(n))
            .unwrap_or(u64::MAX);
        if bytes > limit {
            return Err(Error::file(
                path,
                format!(
                    "variable `{}` declares dimensions {dims:?} ({bytes} bytes decoded), more \
                     than this {file_len}-byte file can hold: damaged or not a Capytaine dataset",
                    v.name()
                ),
            ));
        }
    }
    // Variables are read on demand: read every one of them here, so that a file cut short is
    // refused as such even where the part lost holds a variable this reader does not use.
    let vars: Vec<(String, bool)> = nc
        .variables()
        .map_err(damaged)?
        .iter()
        .map(|v| (v.name().to_string(), *v.dtype() == NcType::Char))
        .collect();
    if matches!(
        nc.format(),
        NcFormat::Classic | NcFormat::Offset64 | NcFormat::Cdf5
    ) {
        for (name, text) in &vars {
            if *text {
                nc.read_variable_as_strings(name).map_err(damaged)?;
            } else {
                nc.read_variable_as_f64(name).map_err(damaged)?;
            }
        }
    }
    Ok(Dataset { nc, file: path })
}

/// A DOF name split into its body (`float` of Capytaine's `float__Heave` for a body of
/// several; empty for a single body's `Heave`) and its rigid-body mode, `None` for any other
/// name (a generalized mode such as `Flexion`).
fn split_dof(name: &str) -> (&str, Option<Dof>) {
    let (body, short) = name.rsplit_once("__").unwrap_or(("", name));
    (body, Dof::parse(short))
}

/// The chosen body's DOFs in our order and their positions on the file's `radiating_dof` and
/// `influenced_dof` coordinates; the choice, and every body's rigid-body modes (WAMIT numbers,
/// [`super::body::mode_number`]) with their positions, for the size of the couplings dropped.
struct DofIndex {
    dofs: Vec<Dof>,
    radiating: Vec<usize>,
    influenced: Vec<usize>,
    choice: Option<super::body::BodyChoice>,
    all: Vec<(usize, usize, usize)>,
}

fn dof_index(ds: &Dataset<'_>, body: Option<&str>) -> Result<DofIndex> {
    let file = ds.file;
    let radiating = ds.strings("radiating_dof")?;
    let influenced = ds.strings("influenced_dof")?;
    // The bodies, in the order of their first DOF in `influenced_dof`.
    let mut bodies: Vec<String> = Vec::new();
    for s in &influenced {
        let b = split_dof(s).0;
        if !bodies.iter().any(|x| x == b) {
            bodies.push(b.to_string());
        }
    }
    let named: Vec<String> = if bodies.len() > 1 {
        bodies.clone()
    } else {
        Vec::new()
    };
    let nb = bodies.len().max(1);
    let choice = super::body::choose(body, nb, &named, file, 6 * nb, true)?;
    let number = choice.as_ref().map_or(1, |c| c.number);
    let mut dofs: Vec<Dof> = Vec::new();
    let mut all = Vec::new();
    for (k, s) in influenced.iter().enumerate() {
        let (b, dof) = split_dof(s);
        let bn = bodies.iter().position(|x| x == b).map_or(1, |p| p + 1);
        let Some(dof) = dof else {
            if bn == number {
                return Err(Error::file(
                    file,
                    format!(
                        "degree of freedom `{s}` of `influenced_dof` is not a rigid-body mode (surge … yaw): a generalized mode, which is not modelled; save the dataset without it"
                    ),
                ));
            }
            continue;
        };
        let Some(r) = radiating.iter().position(|x| x == s) else {
            return Err(Error::file(
                file,
                format!("`{s}` is in `influenced_dof` but not in `radiating_dof`"),
            ));
        };
        if bn == number {
            if dofs.contains(&dof) {
                return Err(Error::file(
                    file,
                    format!("`{s}` is listed twice in `influenced_dof` {influenced:?}"),
                ));
            }
            dofs.push(dof);
        }
        all.push((super::body::mode_number(bn, dof), r, k));
    }
    all.sort_unstable();
    // The chosen body's modes in our order (all is sorted by mode number: body, then DOF).
    let lo = super::body::mode_number(number, Dof::Surge);
    let own: Vec<&(usize, usize, usize)> =
        all.iter().filter(|m| (lo..lo + 6).contains(&m.0)).collect();
    dofs.sort();
    Ok(DofIndex {
        dofs,
        radiating: own.iter().map(|m| m.1).collect(),
        influenced: own.iter().map(|m| m.2).collect(),
        choice,
        all,
    })
}

/// The excitation (or diffraction + Froude–Krylov) variables, and the positions of the real
/// and imaginary parts on their `complex` dimension.
struct ExcitationVars {
    exc: Var,
    fk: Option<Var>,
    re_im: (usize, usize),
}

fn excitation_vars(ds: &Dataset<'_>) -> Result<ExcitationVars> {
    let file = ds.file;
    let (exc, fk) = match ds.var("excitation_force")? {
        Some(e) => (e, None),
        None => {
            let d = ds.var("diffraction_force")?.ok_or_else(|| {
                Error::file(
                    file,
                    "neither `excitation_force` nor `diffraction_force` + `Froude_Krylov_force`",
                )
            })?;
            (d, Some(ds.require("Froude_Krylov_force")?))
        }
    };
    if !exc.has_dims(&["omega", "wave_direction", "influenced_dof", "complex"]) {
        return Err(Error::file(
            file,
            format!(
                "`{}` has dimensions {:?}, expected omega × wave_direction × influenced_dof × complex",
                exc.name, exc.dims
            ),
        ));
    }
    // Positions of the real and imaginary parts on the `complex` dimension.
    let re_im = if ds.has("complex") {
        let names = ds.strings("complex")?;
        let at = |p: &str| names.iter().position(|n| n == p);
        at("re").zip(at("im")).ok_or_else(|| {
            Error::file(
                file,
                format!("coordinate `complex` is {names:?}, expected [\"re\", \"im\"]"),
            )
        })?
    } else {
        (0, 1)
    };
    if exc.dims.iter().any(|(d, n)| d == "complex" && *n != 2) {
        return Err(Error::file(
            file,
            format!(
                "`{}` has dimensions {:?}: `complex` must have 2 entries (re, im)",
                exc.name, exc.dims
            ),
        ));
    }
    Ok(ExcitationVars { exc, fk, re_im })
}

/// The wave directions and the index of the requested heading among them.
fn heading_index(ds: &Dataset<'_>, opts: &LoadOptions) -> Result<(Vec<f64>, usize)> {
    let file = ds.file;
    let dirs = ds.require("wave_direction")?.data;
    let want = opts.heading_deg.to_radians();
    let di = dirs
        .iter()
        .position(|&b| {
            let d = (b - want).rem_euclid(std::f64::consts::TAU);
            d.min(std::f64::consts::TAU - d) < 1e-8
        })
        .ok_or_else(|| {
            let degs: Vec<f64> = dirs.iter().map(|b| b.to_degrees()).collect();
            Error::invalid(
                "heading",
                format!(
                    "{}° is not in {file} (wave directions there: {degs:?}°)",
                    opts.heading_deg
                ),
            )
        })?;

    Ok((dirs, di))
}

/// ρ, g and the depth: the file's, which a user value must agree with (the data are
/// dimensional); the user's depth only where the file has none.
fn constants(ds: &Dataset<'_>, opts: &LoadOptions) -> Result<(f64, f64, Option<f64>)> {
    let file = ds.file;
    let rho_f = ds.positive_scalar("rho", false)?;
    let g_f = ds.positive_scalar("g", false)?;
    let depth_f = ds.positive_scalar("water_depth", true)?;
    let agree = |user: Option<f64>, f: Option<f64>, field: &str, default: f64| -> Result<f64> {
        match (user, f) {
            (Some(u), Some(v)) if (u - v).abs() > 1e-6 * v.abs() => Err(Error::invalid(
                field,
                format!(
                    "{u} conflicts with {v} in {file}: Capytaine data are dimensional with the file's value"
                ),
            )),
            (_, Some(v)) => Ok(v),
            (Some(u), None) => Ok(u),
            (None, None) => Ok(default),
        }
    };
    let rho = agree(opts.rho, rho_f, "rho", super::wamit::DEFAULT_RHO)?;
    let g = agree(opts.g, g_f, "g", super::wamit::DEFAULT_G)?;
    let depth = match depth_f {
        Some(d) => Some(d).filter(|d| d.is_finite()),
        None => opts.depth.filter(|d| d.is_finite()),
    };

    Ok((rho, g, depth))
}

/// Reads a Capytaine NetCDF dataset (see the module docs). `opts.rho` and
/// `opts.g`, when given, must agree with the file's (the data are dimensional);
/// `opts.depth` overrides the file's depth only where the file has none.
pub fn read(path: &str, opts: &LoadOptions) -> Result<HydroData> {
    read_body(path, opts, None)
}

/// [`read`] of one body of a multi-body dataset (DOFs named `<body>__Heave`, as Capytaine
/// names a joined body's), by its name or 1-based number, the others held fixed and the
/// couplings to them dropped (said in a check, [`super::body`]); `None` for a single body.
pub fn read_body(path: &str, opts: &LoadOptions, body: Option<&str>) -> Result<HydroData> {
    opts.validate()?;
    let file = path;
    let ds = open(path)?;

    let omega = ds.require("omega")?.data;
    let DofIndex {
        dofs,
        radiating: ri,
        influenced: ii,
        choice,
        all,
    } = dof_index(&ds, body)?;
    let n = dofs.len();
    let am = ds.require("added_mass")?;
    let bm = ds.require("radiation_damping")?;
    for v in [&am, &bm] {
        if !v.has_dims(&["omega", "radiating_dof", "influenced_dof"]) {
            return Err(Error::file(
                file,
                format!(
                    "`{}` has dimensions {:?}, expected omega × radiating_dof × influenced_dof",
                    v.name, v.dims
                ),
            ));
        }
    }
    let ExcitationVars { exc, fk, re_im } = excitation_vars(&ds)?;
    let (dirs, di) = heading_index(&ds, opts)?;
    let c_var = ds.var("hydrostatic_stiffness")?.ok_or_else(|| {
        Error::file(file, "no `hydrostatic_stiffness`: compute it in Capytaine (body.compute_hydrostatics()) before saving")
    })?;
    let mass_var = ds.var("inertia_matrix")?;

    let (rho, g, depth) = constants(&ds, opts)?;
    let mat = |v: &Var, k: usize| -> DMatrix<f64> {
        // Element (i, j): force on mode i due to motion of mode j.
        DMatrix::from_fn(n, n, |i, j| {
            v.at(&[
                ("omega", k),
                ("radiating_dof", ri[j]),
                ("influenced_dof", ii[i]),
            ])
        })
    };
    let cplx = |v: &Var, k: usize, i: usize| -> Complex64 {
        let c = [
            ("omega", k),
            ("wave_direction", di),
            ("influenced_dof", ii[i]),
        ];
        let re = v.at(&[c[0], c[1], c[2], ("complex", re_im.0)]);
        let im = v.at(&[c[0], c[1], c[2], ("complex", re_im.1)]);
        Complex64::new(re, im)
    };

    let mut rows: Vec<(f64, usize)> = Vec::new();
    let mut a0 = None;
    let mut ainf = None;
    let mut dropped = Vec::new();
    for (k, &w) in omega.iter().enumerate() {
        let a = mat(&am, k);
        if w == 0.0 {
            a0 = Some(a);
            continue;
        }
        if w == f64::INFINITY {
            ainf = Some(a);
            continue;
        }
        if !w.is_finite() || w < 0.0 {
            return Err(Error::file(
                file,
                format!("omega[{k}] = {w} is not a frequency"),
            ));
        }
        let b = mat(&bm, k);
        let x: Vec<Complex64> = (0..n)
            .map(|i| {
                cplx(&exc, k, i)
                    + fk.as_ref()
                        .map_or(Complex64::new(0.0, 0.0), |f| cplx(f, k, i))
            })
            .collect();
        let nans = a.iter().chain(b.iter()).filter(|v| v.is_nan()).count()
            + x.iter().filter(|c| c.re.is_nan() || c.im.is_nan()).count();
        let total = 2 * n * n + n;
        if nans == total || (nans > 0 && a.iter().all(|v| v.is_nan())) {
            dropped.push(w);
            continue;
        }
        if nans > 0 {
            return Err(Error::file(
                file,
                format!("{nans} NaN value(s) among the coefficients at ω = {w} rad/s (omega[{k}])"),
            ));
        }
        rows.push((w, k));
    }
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    if rows.windows(2).any(|p| p[1].0 <= p[0].0) {
        return Err(Error::file(file, "repeated frequencies in `omega`"));
    }
    if rows.is_empty() {
        return Err(Error::file(file, "no frequency with data"));
    }
    let ws: Vec<f64> = rows.iter().map(|r| r.0).collect();
    let added: Vec<DMatrix<f64>> = rows.iter().map(|&(_, k)| mat(&am, k)).collect();
    let damping: Vec<DMatrix<f64>> = rows.iter().map(|&(_, k)| mat(&bm, k)).collect();
    let excitation: Vec<DVector<Complex64>> = rows
        .iter()
        .map(|&(_, k)| {
            DVector::from_fn(n, |i, _| {
                let x = cplx(&exc, k, i)
                    + fk.as_ref()
                        .map_or(Complex64::new(0.0, 0.0), |f| cplx(f, k, i));
                x.conj() // e^{−iωt} → e^{+iωt}
            })
        })
        .collect();
    // The Froude–Krylov part alone, when saved (with or without `excitation_force`).
    let fk = match fk {
        Some(f) => Some(f),
        None => ds.var("Froude_Krylov_force")?,
    };
    let froude_krylov = match fk {
        Some(f) if f.has_dims(&["omega", "wave_direction", "influenced_dof", "complex"]) => Some(
            rows.iter()
                .map(|&(_, k)| DVector::from_fn(n, |i, _| cplx(&f, k, i).conj()))
                .collect(),
        ),
        Some(f) => {
            return Err(Error::file(
                file,
                format!(
                    "`Froude_Krylov_force` has dimensions {:?}, expected omega × wave_direction × influenced_dof × complex",
                    f.dims
                ),
            ));
        }
        None => None,
    };

    let c_mat = |v: &Var| -> Result<DMatrix<f64>> {
        if v.dims.len() != 2 {
            return Err(Error::file(file, format!("`{}` is not a matrix", v.name)));
        }
        Ok(DMatrix::from_fn(n, n, |i, j| {
            v.at(&[("influenced_dof", ii[i]), ("radiating_dof", ri[j])])
        }))
    };
    let hydrostatic = c_mat(&c_var)?;
    let mass_matrix = mass_var.as_ref().map(c_mat).transpose()?;

    let mut notes: Vec<Check> = Vec::new();
    if let Some(c) = &choice {
        let na = all.len();
        let full: Vec<DMatrix<f64>> = rows
            .iter()
            .map(|&(_, k)| {
                DMatrix::from_fn(na, na, |i, j| {
                    bm.at(&[
                        ("omega", k),
                        ("radiating_dof", all[j].1),
                        ("influenced_dof", all[i].2),
                    ])
                })
            })
            .collect();
        let modes: Vec<usize> = all.iter().map(|m| m.0).collect();
        notes.push(super::body::dropped_check(c, &modes, &full));
    }
    // What the file does not state is assumed, and said (as for WAMIT's ρ).
    if !ds.has("rho") && opts.rho.is_none() {
        notes.push(Check {
            name: RHO_NOT_IN_SOURCE.into(),
            passed: false,
            fatal: false,
            detail: format!(
                "no `rho` in {file}: the default {rho} kg/m³ is assumed (give rho / --rho)"
            ),
        });
    }
    if !ds.has("water_depth") && opts.depth.is_none() {
        notes.push(Check {
            name: "water depth in the source".into(),
            passed: false,
            fatal: false,
            detail: format!(
                "no `water_depth` in {file}: deep water is assumed (give depth / --depth)"
            ),
        });
    }
    if !dropped.is_empty() {
        notes.push(Check {
            name: "frequencies with data".into(),
            passed: false,
            fatal: false,
            detail: format!(
                "{} frequency(ies) dropped, all values NaN (solver failure): ω = {:?} rad/s",
                dropped.len(),
                dropped
            ),
        });
    }
    let estimated = ainf.is_none();
    let ainf = match ainf {
        Some(m) => m,
        None => {
            let (m, detail) = checks::estimate_added_mass_inf(&ws, &added)?;
            notes.push(checks::ainf_estimated_check(detail));
            m
        }
    };
    let name = std::path::Path::new(path)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.to_string());
    let mut h = HydroData {
        name,
        source: path.to_string(),
        rho,
        g,
        depth,
        dofs,
        omega: ws,
        added_mass: added,
        damping,
        excitation,
        froude_krylov,
        heading_deg: dirs[di].to_degrees(),
        added_mass_zero: a0,
        added_mass_inf: ainf,
        added_mass_inf_estimated: estimated,
        hydrostatic,
        displaced_volume: None,
        mass_matrix,
        checks: notes,
    };
    checks::run(&mut h)?;
    Ok(h)
}
