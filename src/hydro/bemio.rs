//! WEC-Sim's BEMIO `.h5` files (`hydroData/*.h5`, written by BEMIO's `writeBEMIOH5` or python
//! bemio), read by the pure-Rust `hdf5-reader` crate: one body, chosen by name or number when
//! the file holds several, the others held fixed ([`super::body`]).
//!
//! ```no_run
//! use wecstudy::hydro::{bemio, LoadOptions};
//! # fn main() -> wecstudy::Result<()> {
//! let float = bemio::read_body("rm3.h5", &LoadOptions::default(), Some("float"))?;
//! println!("ρ = {} kg/m³ from the file, {} frequencies", float.rho, float.omega.len());
//! # Ok(()) }
//! ```
//!
//! Read (HDF5 C order, as BEMIO writes MATLAB's arrays with their dimensions reversed):
//! `/simulation_parameters/{rho, g, w, water_depth, wave_dir}` (ω in rad/s, the depth a number
//! or the string `infinite`, headings in degrees) and, per body `/body<k>`,
//! `properties/{name, dof, disp_vol}` and `hydro_coeffs/`: `added_mass/all`
//! (dof × 6·bodies × ω), `added_mass/inf_freq` (dof × 6·bodies), `radiation_damping/all`,
//! `excitation/{re, im}` (dof × headings × ω), `excitation/froude-krylov/{re, im}` when
//! finite (BEMIO writes NaN where the solver gave no split) and
//! `linear_restoring_stiffness` (6 × 6).
//!
//! Conventions (WEC-Sim's bodyClass): the values are normalised, A by ρ, B by ρω, the
//! excitation by ρg and the stiffness by ρg, with the file's ρ and g; the excitation is in
//! WAMIT's e^{+iωt} convention (BEMIO negates NEMOH's phases into it), ours. So A = ρ Ā,
//! B = ρ ω B̄, X = ρ g X̄, C = ρ g C̄, and a `rho` or `g` that differs from the file's is an
//! error, as for the other formats that state them.

use std::collections::BTreeMap;

use hdf5_reader::{Datatype, Hdf5File, OpenOptions};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::{Check, Dof, HydroData, LoadOptions, checks, find_heading};
use crate::{Error, Result};

/// Whether the file at `path` is HDF5 holding BEMIO's `simulation_parameters` group.
pub fn looks_like_bemio(path: &str) -> bool {
    open(path).is_ok_and(|f| f.h5.group("/simulation_parameters").is_ok())
}

struct File {
    h5: Hdf5File,
    path: String,
}

fn open(path: &str) -> Result<File> {
    let bytes = crate::input_file::read_bytes(path.as_ref())?;
    if !bytes.starts_with(b"\x89HDF") {
        return Err(Error::file(path, "not an HDF5 file (no HDF5 signature)"));
    }
    // No declared size may ask for more than the file holds, deflate-compressed at its limit
    // of 1032:1: a small damaged file cannot make a huge allocation.
    let len = bytes.len() as u64;
    let limit = len.saturating_mul(1032).saturating_add(1 << 20);
    let options = OpenOptions {
        max_read_bytes: usize::try_from(limit).unwrap_or(usize::MAX),
        ..OpenOptions::default()
    };
    let h5 = Hdf5File::from_vec_with_options(bytes, options).map_err(|e| {
        Error::file(
            path,
            format!("not a readable HDF5 file: {e} (truncated or damaged?)"),
        )
    })?;
    let eof = h5.superblock().eof_address;
    if eof > len && eof != u64::MAX {
        return Err(Error::file(
            path,
            format!(
                "truncated: the HDF5 superblock says the file ends at byte {eof}, it has {len}"
            ),
        ));
    }
    Ok(File {
        h5,
        path: path.to_string(),
    })
}

impl File {
    fn err(&self, dataset: &str, what: impl std::fmt::Display) -> Error {
        Error::file(&self.path, format!("dataset `{dataset}`: {what}"))
    }

    /// A numeric dataset as f64 with its shape; `None` when absent.
    fn try_numbers(&self, dataset: &str) -> Result<Option<(Vec<usize>, Vec<f64>)>> {
        let Ok(ds) = self.h5.dataset(dataset) else {
            return Ok(None);
        };
        let shape: Vec<usize> = ds.shape().iter().map(|&n| n as usize).collect();
        let n = ds
            .num_elements()
            .map_err(|e| self.err(dataset, format!("unreadable ({e})")))? as usize;
        let damaged = |e: hdf5_reader::error::Error| {
            self.err(
                dataset,
                format!("unreadable ({e}): truncated or damaged file?"),
            )
        };
        macro_rules! as_f64 {
            ($t:ty) => {{
                let mut v: Vec<$t> = vec![<$t>::default(); n];
                ds.read_into(&mut v).map_err(damaged)?;
                v.into_iter().map(|x| x as f64).collect::<Vec<f64>>()
            }};
        }
        let values = match ds.dtype() {
            Datatype::FloatingPoint { size: 8, .. } => as_f64!(f64),
            Datatype::FloatingPoint { size: 4, .. } => as_f64!(f32),
            Datatype::FixedPoint {
                size: 1,
                signed: false,
                ..
            } => as_f64!(u8),
            Datatype::FixedPoint {
                size: 4,
                signed: true,
                ..
            } => as_f64!(i32),
            Datatype::FixedPoint {
                size: 8,
                signed: true,
                ..
            } => as_f64!(i64),
            Datatype::FixedPoint {
                size: 8,
                signed: false,
                ..
            } => as_f64!(u64),
            other => {
                return Err(self.err(dataset, format!("holds {other:?}, not numbers")));
            }
        };
        Ok(Some((shape, values)))
    }

    fn numbers(&self, dataset: &str) -> Result<(Vec<usize>, Vec<f64>)> {
        self.try_numbers(dataset)?.ok_or_else(|| {
            self.err(
                dataset,
                "missing: not a BEMIO hydrodynamic file, or one written without it",
            )
        })
    }

    /// A dataset of exactly `shape` (`what` names the dimensions for the message), every
    /// value finite.
    fn array(&self, dataset: &str, shape: &[usize], what: &str) -> Result<Vec<f64>> {
        let (s, v) = self.numbers(dataset)?;
        self.check_array(dataset, &s, v, shape, what)
    }

    fn check_array(
        &self,
        dataset: &str,
        s: &[usize],
        v: Vec<f64>,
        shape: &[usize],
        what: &str,
    ) -> Result<Vec<f64>> {
        // A vector may be stored as 1 × n or n × 1 (MATLAB's row and column vectors).
        let squeezed: Vec<usize> = s.iter().copied().filter(|&n| n != 1).collect();
        let want: Vec<usize> = shape.iter().copied().filter(|&n| n != 1).collect();
        if squeezed != want {
            return Err(self.err(
                dataset,
                format!("has shape {s:?}, expected {shape:?} ({what})"),
            ));
        }
        if let Some(k) = v.iter().position(|x| !x.is_finite()) {
            return Err(self.err(
                dataset,
                format!(
                    "value {} of {} is {}, not a finite number",
                    k + 1,
                    v.len(),
                    v[k]
                ),
            ));
        }
        Ok(v)
    }

    fn scalar(&self, dataset: &str) -> Result<f64> {
        Ok(self.array(dataset, &[1], "one number")?[0])
    }

    fn string(&self, dataset: &str) -> Option<String> {
        let ds = self.h5.dataset(dataset).ok()?;
        let s = ds
            .read_string()
            .or_else(|_| ds.read_strings().map(|v| v.join("")))
            .ok()?;
        Some(
            s.trim_matches(|c: char| c == '\0' || c.is_whitespace())
                .to_string(),
        )
    }
}

/// The bodies `/body1`, `/body2`, … (numbered from 1 without gaps, as BEMIO writes them).
fn body_count(f: &File) -> Result<usize> {
    let mut n = 0;
    while f.h5.group(&format!("/body{}", n + 1)).is_ok() {
        n += 1;
    }
    if n == 0 {
        return Err(Error::file(
            &f.path,
            "no group `/body1`: not a BEMIO hydrodynamic file (WEC-Sim's `hydroData/*.h5`)",
        ));
    }
    Ok(n)
}

/// Reads a BEMIO `.h5` file of one body (see the module documentation).
pub fn read(path: &str, opts: &LoadOptions) -> Result<HydroData> {
    read_body(path, opts, None)
}

/// [`read`] of one body (its `properties/name` or 1-based number) of a multi-body file, the
/// others held fixed; `None` for a single-body file.
pub fn read_body(path: &str, opts: &LoadOptions, body: Option<&str>) -> Result<HydroData> {
    let f = open(path)?;
    let count = body_count(&f)?;
    let names: Vec<String> = (1..=count)
        .map(|k| {
            f.string(&format!("/body{k}/properties/name"))
                .unwrap_or_default()
        })
        .collect();
    let named = names.iter().all(|n| !n.is_empty());
    let names = if named { names } else { Vec::new() };
    let mut max_mode = 0;
    for k in 1..=count {
        let dof = match f.try_numbers(&format!("/body{k}/properties/dof"))? {
            Some(_) => f.scalar(&format!("/body{k}/properties/dof"))?,
            None => 6.0,
        };
        if dof != 6.0 {
            return Err(f.err(
                &format!("/body{k}/properties/dof"),
                format!(
                    "{dof} degrees of freedom: generalized modes (beyond the six rigid-body modes) are not modelled; write the file without them"
                ),
            ));
        }
        max_mode += 6;
    }
    let choice = super::body::choose(body, count, &names, path, max_mode, true)?;
    let number = choice.as_ref().map_or(1, |c| c.number);
    let total = 6 * count;

    let sp = "/simulation_parameters";
    let rho_file = f.scalar(&format!("{sp}/rho"))?;
    let g_file = f.scalar(&format!("{sp}/g"))?;
    for (x, name) in [(rho_file, "rho"), (g_file, "g")] {
        if x <= 0.0 {
            return Err(f.err(&format!("{sp}/{name}"), format!("{x}: must be > 0")));
        }
    }
    let conflict = |user: Option<f64>, file: f64, field: &str| -> Result<f64> {
        match user {
            Some(u) if (u - file).abs() > 1e-6 * file.abs() => Err(Error::invalid(
                field,
                format!(
                    "{u} conflicts with {file} in {path} (`{sp}/{field}`): the data are normalised with the file's value"
                ),
            )),
            _ => Ok(file),
        }
    };
    let rho = conflict(opts.rho, rho_file, "rho")?;
    let g = conflict(opts.g, g_file, "g")?;
    if let Some(u) = opts.ulen
        && u != 1.0
    {
        return Err(Error::invalid(
            "ulen",
            format!("{u}: {path} is dimensional (BEMIO's SI values), it has no length scale"),
        ));
    }
    let depth_set = format!("{sp}/water_depth");
    let depth = match f.string(&depth_set) {
        // BEMIO writes the string `infinite` for deep water (and no number).
        Some(s) if s.eq_ignore_ascii_case("infinite") || s.eq_ignore_ascii_case("inf") => None,
        Some(s) => {
            return Err(f.err(
                &depth_set,
                format!("`{s}`: expected a depth in m or `infinite`"),
            ));
        }
        None => match f.try_numbers(&depth_set)? {
            Some(_) => {
                let d = f.scalar(&depth_set)?;
                if d <= 0.0 {
                    return Err(f.err(&depth_set, format!("{d} m: must be > 0")));
                }
                Some(d)
            }
            None => None,
        },
    };
    if let Some(u) = opts.depth {
        let same = match depth {
            Some(d) => (u - d).abs() <= 1e-6 * d,
            None => u.is_infinite(),
        };
        if !same {
            return Err(Error::invalid(
                "depth",
                format!(
                    "{u} m conflicts with {} in {path} (`{sp}/water_depth`): the data are for that depth",
                    depth.map_or("deep water".to_string(), |d| format!("{d} m"))
                ),
            ));
        }
    }

    let (ws, w) = f.numbers(&format!("{sp}/w"))?;
    let w = f.check_array(
        &format!("{sp}/w"),
        &ws,
        w.clone(),
        &[w.len()],
        "the frequencies, rad/s",
    )?;
    let nw = w.len();
    let (hs, headings) = f.numbers(&format!("{sp}/wave_dir"))?;
    let headings = f.check_array(
        &format!("{sp}/wave_dir"),
        &hs,
        headings.clone(),
        &[headings.len()],
        "the headings, °",
    )?;
    let nh = headings.len();
    let ih = find_heading(&headings, opts.heading_deg, path)?;

    // The order of ω ascending (BEMIO keeps a WAMIT run's order of periods: ω descending).
    let mut order: Vec<usize> = (0..nw).collect();
    order.sort_by(|&a, &b| w[a].total_cmp(&w[b]));

    let hc = format!("/body{number}/hydro_coeffs");
    let coupling = "dof × 6·bodies × frequencies";
    let a_all = f.array(&format!("{hc}/added_mass/all"), &[6, total, nw], coupling)?;
    let b_all = f.array(
        &format!("{hc}/radiation_damping/all"),
        &[6, total, nw],
        coupling,
    )?;
    let exc = |part: &str| -> Result<(Vec<f64>, Vec<f64>)> {
        let what = "dof × headings × frequencies";
        Ok((
            f.array(&format!("{hc}/excitation/{part}re"), &[6, nh, nw], what)?,
            f.array(&format!("{hc}/excitation/{part}im"), &[6, nh, nw], what)?,
        ))
    };
    let (ex_re, ex_im) = exc("")?;
    let off = 6 * (number - 1);
    // Element (i, j, k) of a dof × 6·bodies × ω array: this body's rows, its own columns.
    let at3 = |v: &[f64], i: usize, j: usize, k: usize| v[(i * total + off + j) * nw + k];
    let exc_at = |v: &[f64], i: usize, k: usize| v[(i * nh + ih) * nw + k];

    let mut omega = Vec::with_capacity(nw);
    let mut am = Vec::with_capacity(nw);
    let mut bm = Vec::with_capacity(nw);
    let mut ex = Vec::with_capacity(nw);
    for &k in &order {
        omega.push(w[k]);
        am.push(DMatrix::from_fn(6, 6, |i, j| rho * at3(&a_all, i, j, k)));
        bm.push(DMatrix::from_fn(6, 6, |i, j| {
            rho * w[k] * at3(&b_all, i, j, k)
        }));
        ex.push(DVector::from_fn(6, |i, _| {
            Complex64::new(exc_at(&ex_re, i, k), exc_at(&ex_im, i, k)) * (rho * g)
        }));
    }
    // Froude–Krylov part: BEMIO writes NaN where the solver gave none.
    let fk_re = f.try_numbers(&format!("{hc}/excitation/froude-krylov/re"))?;
    let froude_krylov = match fk_re {
        Some((_, v)) if v.iter().all(|x| x.is_finite()) => {
            let (re, im) = exc("froude-krylov/")?;
            Some(
                order
                    .iter()
                    .map(|&k| {
                        DVector::from_fn(6, |i, _| {
                            Complex64::new(exc_at(&re, i, k), exc_at(&im, i, k)) * (rho * g)
                        })
                    })
                    .collect(),
            )
        }
        _ => None,
    };

    let (ainf, estimated, note) = match f.try_numbers(&format!("{hc}/added_mass/inf_freq"))? {
        Some((s, v)) if v.iter().all(|x| x.is_finite()) => {
            let v = f.check_array(
                &format!("{hc}/added_mass/inf_freq"),
                &s,
                v,
                &[6, total],
                "dof × 6·bodies",
            )?;
            (
                DMatrix::from_fn(6, 6, |i, j| rho * v[i * total + off + j]),
                false,
                None,
            )
        }
        _ => {
            let (m, detail) = checks::estimate_added_mass_inf(&omega, &am)?;
            (m, true, Some(detail))
        }
    };
    let k = f.array(
        &format!("{hc}/linear_restoring_stiffness"),
        &[6, 6],
        "6 × 6",
    )?;
    let hydrostatic = DMatrix::from_fn(6, 6, |i, j| rho * g * k[i * 6 + j]);
    let volume = match f.try_numbers(&format!("/body{number}/properties/disp_vol"))? {
        Some(_) => Some(f.scalar(&format!("/body{number}/properties/disp_vol"))?),
        None => None,
    };

    let name = std::path::Path::new(path)
        .file_stem()
        .map_or_else(|| path.to_string(), |s| s.to_string_lossy().into_owned());
    let mut h = HydroData {
        name,
        source: path.to_string(),
        rho,
        g,
        depth,
        dofs: Dof::ALL.to_vec(),
        omega,
        added_mass: am,
        damping: bm,
        excitation: ex,
        froude_krylov,
        heading_deg: headings[ih],
        added_mass_zero: None,
        added_mass_inf: ainf,
        added_mass_inf_estimated: estimated,
        hydrostatic,
        displaced_volume: volume,
        mass_matrix: None,
        checks: Vec::new(),
    };
    if let Some(detail) = note {
        h.checks.push(checks::ainf_estimated_check(detail));
    }
    if let Some(c) = &choice {
        // B of every body by global mode pair, for the size of the couplings dropped.
        let mut b: BTreeMap<(usize, usize), Vec<f64>> = BTreeMap::new();
        for kb in 1..=count {
            let all = if kb == number {
                b_all.clone()
            } else {
                f.array(
                    &format!("/body{kb}/hydro_coeffs/radiation_damping/all"),
                    &[6, total, nw],
                    coupling,
                )?
            };
            for i in 0..6 {
                for j in 0..total {
                    let series = (0..nw).map(|k| all[(i * total + j) * nw + k]).collect();
                    b.insert((6 * (kb - 1) + i + 1, j + 1), series);
                }
            }
        }
        h.checks.push(Check {
            name: "one body of several".into(),
            passed: true,
            fatal: false,
            detail: super::body::dropped_detail(c, &b),
        });
    }
    h.checks.push(checks::rho_check(
        Some(format!("{rho_file} kg/m³ in {path} ({sp}/rho)")),
        rho,
        opts.rho.is_some(),
    ));
    checks::run(&mut h)?;
    Ok(h)
}
