//! `wecstudy._native`: the Python binding of the wecstudy engine (issue 29), a thin layer over
//! the functions the command line calls — [`wecstudy::cli::hydro::summary`],
//! [`wecstudy::cli::fit::fit_report`], [`wecstudy::cli::simulate::prepare`] and
//! [`wecstudy::simulation::case::Case::run`], [`wecstudy::cli::sweep::prepare`] and
//! [`wecstudy::cli::sweep::sweep_until`] — so that a run from Python is the command line's run.
//! The Python package `wecstudy` (python/wecstudy/) wraps these in DataFrames.
//!
//! The engine runs with the GIL released, on a thread of its own while the caller's thread
//! polls Python's signal handlers every 100 ms: Ctrl-C (KeyboardInterrupt) stops a sweep from
//! starting new sea states; the journal keeps the cells finished for a resume.
//!
//! Arrays cross as little-endian f64 bytes (`numpy.frombuffer`), so that every value arrives
//! bit for bit as the engine computed it.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::Duration;

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};

use wecstudy::cli;
use wecstudy::hydro::{HydroData, LoadOptions};
use wecstudy::study::Study;
use wecstudy::study::grid::Shard;
use wecstudy::study::matrix::{Matrices, Matrix};

create_exception!(
    _native,
    WecstudyError,
    PyException,
    "An error of the wecstudy engine: the command line's message (file:line, field), with \
     `file`, `line` and `field` attributes where the error names them."
);

/// The Python exception of an engine error: the CLI's text (`{e:#}`, as `main` prints it),
/// and the file, line or field of a [`wecstudy::Error`] as attributes.
fn to_py(py: Python<'_>, e: anyhow::Error) -> PyErr {
    let err = WecstudyError::new_err(format!("{e:#}"));
    let (file, line, field) = match e.downcast_ref::<wecstudy::Error>() {
        Some(wecstudy::Error::Parse { file, line, .. }) => (Some(file.clone()), Some(*line), None),
        Some(wecstudy::Error::File { file, .. }) => (Some(file.clone()), None, None),
        Some(wecstudy::Error::Invalid { field, .. }) => (None, None, Some(field.clone())),
        _ => (None, None, None),
    };
    let v = err.value(py);
    // Setting plain attributes on a fresh exception instance does not fail.
    let _ = v.setattr("file", file);
    let _ = v.setattr("line", line);
    let _ = v.setattr("field", field);
    err
}

/// Runs `job` on a thread of its own with the GIL released, polling Python's signal handlers
/// every 100 ms; on KeyboardInterrupt (or any handler's exception) sets `stop`, waits for the
/// job to return and raises that exception.
fn run_interruptible<T: Send>(
    py: Python<'_>,
    stop: &AtomicBool,
    job: impl FnOnce() -> anyhow::Result<T> + Send,
) -> PyResult<T> {
    std::thread::scope(|s| {
        let (tx, rx) = mpsc::channel();
        // A Mutex makes the receiver shareable with the GIL-free closure (`detach` needs Sync).
        let rx = std::sync::Mutex::new(rx);
        s.spawn(move || {
            let _ = tx.send(job());
        });
        let mut interrupt: Option<PyErr> = None;
        loop {
            let wait = || {
                rx.lock()
                    .map_err(|_| mpsc::RecvTimeoutError::Disconnected)
                    .and_then(|r| r.recv_timeout(Duration::from_millis(100)))
            };
            match py.detach(wait) {
                Ok(result) => {
                    return match interrupt {
                        Some(e) => Err(e),
                        None => result.map_err(|e| to_py(py, e)),
                    };
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if interrupt.is_none()
                        && let Err(e) = py.check_signals()
                    {
                        stop.store(true, Ordering::Relaxed);
                        interrupt = Some(e);
                    }
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    return Err(WecstudyError::new_err(
                        "the engine's thread ended without a result (a panic: please report it)",
                    ));
                }
            }
        }
    })
}

/// Little-endian f64 bytes of `v`.
fn f64_bytes<'py>(py: Python<'py>, v: impl IntoIterator<Item = f64>) -> Bound<'py, PyBytes> {
    let b: Vec<u8> = v.into_iter().flat_map(f64::to_le_bytes).collect();
    PyBytes::new(py, &b)
}

/// A study file's TOML from the JSON of a Python dict (the binding's `study` given as a dict).
#[pyfunction]
fn toml_from_json(json: &str) -> PyResult<String> {
    let v: toml::Value = serde_json::from_str(json).map_err(|e| {
        WecstudyError::new_err(format!(
            "the study dict cannot be a TOML study file: {e} (None has no TOML form: leave the key out)"
        ))
    })?;
    toml::to_string(&v).map_err(|e| WecstudyError::new_err(format!("the study dict as TOML: {e}")))
}

/// One body's hydrodynamic data as the engine read it.
#[pyclass(name = "Hydro", module = "wecstudy._native", frozen)]
struct PyHydro {
    h: HydroData,
}

#[pymethods]
impl PyHydro {
    /// Reads `source` as `wecstudy hydro SOURCE` does (every format the CLI reads).
    #[staticmethod]
    #[pyo3(signature = (source, rho=None, g=None, ulen=None, heading=0.0, depth=None, body=None))]
    #[allow(clippy::too_many_arguments)]
    fn load(
        py: Python<'_>,
        source: &str,
        rho: Option<f64>,
        g: Option<f64>,
        ulen: Option<f64>,
        heading: f64,
        depth: Option<f64>,
        body: Option<&str>,
    ) -> PyResult<PyHydro> {
        let opts = LoadOptions {
            rho,
            g,
            ulen,
            heading_deg: heading,
            depth,
        };
        py.detach(|| HydroData::load_body(source, &opts, body))
            .map(|h| PyHydro { h })
            .map_err(|e| to_py(py, e.into()))
    }

    /// The text `wecstudy hydro` prints.
    #[pyo3(signature = (mass=None))]
    fn summary(&self, py: Python<'_>, mass: Option<f64>) -> PyResult<String> {
        if let Some(m) = mass
            && !(m.is_finite() && m > 0.0)
        {
            return Err(to_py(
                py,
                anyhow::anyhow!("invalid `--mass`: {m} must be a finite mass > 0 kg"),
            ));
        }
        cli::hydro::summary(&self.h, mass, cli::hydro::rho_defaulted(&self.h))
            .map_err(|e| to_py(py, e))
    }

    /// The checks run on loading: (name, passed, fatal, detail).
    fn checks(&self) -> Vec<(String, bool, bool, String)> {
        self.h
            .checks
            .iter()
            .map(|c| (c.name.clone(), c.passed, c.fatal, c.detail.clone()))
            .collect()
    }

    /// `wecstudy fit` on these data: (the printed report, the fit's pairs as dicts).
    #[pyo3(signature = (dof, order=None, r2=None, max_order=20, couplings=false, omega_max=None, mass=None, band=None, tolerance=None))]
    #[allow(clippy::too_many_arguments)]
    fn fit<'py>(
        &self,
        py: Python<'py>,
        dof: Vec<String>,
        order: Option<usize>,
        r2: Option<f64>,
        max_order: usize,
        couplings: bool,
        omega_max: Option<f64>,
        mass: Option<f64>,
        band: Option<Vec<f64>>,
        tolerance: Option<f64>,
    ) -> PyResult<(String, Bound<'py, PyList>)> {
        let args = cli::fit::Args {
            source: self.h.source.clone(),
            dof,
            order,
            r2: r2.unwrap_or(wecstudy::radiation::fit::DEFAULT_R2_TARGET),
            max_order,
            couplings,
            out: None,
            omega_max,
            mass,
            band,
            tolerance: tolerance
                .unwrap_or(wecstudy::simulation::fit_check::DEFAULT_POWER_TOLERANCE),
            load: cli::fit::LoadArgs {
                rho: None,
                g: None,
                ulen: None,
                heading: self.h.heading_deg,
                depth: None,
                body: None,
            },
        };
        let h = &self.h;
        let (rf, text) = py
            .detach(|| cli::fit::fit_report(h, &args))
            .map_err(|e| to_py(py, e))?;
        let pairs = PyList::empty(py);
        for p in &rf.pairs {
            let d = PyDict::new(py);
            d.set_item("pair", format!("{}-{}", rf.dofs[p.i], rf.dofs[p.j]))?;
            d.set_item("order", p.order)?;
            d.set_item("r2_a", p.r2_a)?;
            d.set_item("r2_b", p.r2_b)?;
            d.set_item("r2_k", p.r2_k)?;
            d.set_item("passivity_certified", p.passivity_certified)?;
            d.set_item("passivity_margin", p.passivity_margin)?;
            pairs.append(d)?;
        }
        Ok((text, pairs))
    }

    /// Name of the body.
    #[getter]
    fn name(&self) -> String {
        self.h.name.clone()
    }
    /// Where the data came from.
    #[getter]
    fn source(&self) -> String {
        self.h.source.clone()
    }
    /// The modes, by name.
    #[getter]
    fn dofs(&self) -> Vec<String> {
        self.h.dofs.iter().map(|d| d.name().to_string()).collect()
    }
    /// ρ, kg/m³.
    #[getter]
    fn rho(&self) -> f64 {
        self.h.rho
    }
    /// g, m/s².
    #[getter]
    fn g(&self) -> f64 {
        self.h.g
    }
    /// Water depth, m (None: deep water).
    #[getter]
    fn depth(&self) -> Option<f64> {
        self.h.depth
    }
    /// The excitation's wave heading, degrees.
    #[getter]
    fn heading_deg(&self) -> f64 {
        self.h.heading_deg
    }
    /// Displaced volume, m³, where the source gives it.
    #[getter]
    fn displaced_volume(&self) -> Option<f64> {
        self.h.displaced_volume
    }
    /// The arrays as f64 bytes: name → (bytes, shape). A(ω) and B(ω) are ω × i × j, F̂exc(ω)
    /// ω × i as `excitation_re` / `excitation_im`, C and A∞ are i × j.
    fn arrays<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let h = &self.h;
        let n = h.n_dofs();
        let nw = h.omega.len();
        let d = PyDict::new(py);
        let mats = |ms: &[nalgebra::DMatrix<f64>]| {
            // Row-major i × j for numpy's C order.
            ms.iter()
                .flat_map(|m| (0..n).flat_map(move |i| (0..n).map(move |j| m[(i, j)])))
                .collect::<Vec<f64>>()
        };
        d.set_item("omega", (f64_bytes(py, h.omega.iter().copied()), vec![nw]))?;
        d.set_item(
            "added_mass",
            (f64_bytes(py, mats(&h.added_mass)), vec![nw, n, n]),
        )?;
        d.set_item(
            "radiation_damping",
            (f64_bytes(py, mats(&h.damping)), vec![nw, n, n]),
        )?;
        d.set_item(
            "excitation_re",
            (
                f64_bytes(py, h.excitation.iter().flat_map(|x| x.iter().map(|c| c.re))),
                vec![nw, n],
            ),
        )?;
        d.set_item(
            "excitation_im",
            (
                f64_bytes(py, h.excitation.iter().flat_map(|x| x.iter().map(|c| c.im))),
                vec![nw, n],
            ),
        )?;
        d.set_item(
            "hydrostatic",
            (
                f64_bytes(py, mats(std::slice::from_ref(&h.hydrostatic))),
                vec![n, n],
            ),
        )?;
        d.set_item(
            "added_mass_inf",
            (
                f64_bytes(py, mats(std::slice::from_ref(&h.added_mass_inf))),
                vec![n, n],
            ),
        )?;
        Ok(d)
    }
}

/// `wecstudy simulate`: the study's text `text` (named `file` in errors and the base of a
/// relative `device.hydro`), the sea and the settings as the command line's flags. Returns
/// (the series' columns as (name, f64 bytes), the summary as JSON, the CLI's printed report,
/// whether the run finished).
#[pyfunction]
#[pyo3(signature = (text, file, hs=None, te=None, gamma=3.3, height=None, period=None, strategy=None, params=Vec::new(), heading=None))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    text: Option<String>,
    file: &str,
    hs: Option<f64>,
    te: Option<f64>,
    gamma: f64,
    height: Option<f64>,
    period: Option<f64>,
    strategy: Option<String>,
    params: Vec<String>,
    heading: Option<f64>,
) -> PyResult<(Bound<'py, PyList>, String, String, bool)> {
    let args = cli::simulate::Args {
        study: PathBuf::from(file),
        hs,
        te,
        gamma,
        height,
        period,
        strategy,
        params,
        out: None,
        heading,
    };
    let stop = AtomicBool::new(false);
    let (report, resp) = run_interruptible(py, &stop, || {
        // A path is read as `wecstudy simulate` reads it (the same message when it cannot be).
        let text = match text {
            Some(t) => t,
            None => std::fs::read_to_string(file)
                .map_err(|e| anyhow::anyhow!("{file}: cannot read: {e}"))?,
        };
        let (case, sea) = cli::simulate::prepare(&args, &text)?;
        let (model, resp) = case.run(&sea)?;
        let report = cli::simulate::report(&model, &sea, &case.strategy, &case.simulation, &resp);
        Ok((report, resp))
    })?;
    let finished = resp.outcome.status.is_success();
    let cols = PyList::empty(py);
    if let Some(series) = &resp.series {
        for (name, v) in &series.columns {
            cols.append((name.as_str(), f64_bytes(py, v.iter().copied())))?;
        }
    }
    let summary = serde_json::to_string(&resp.summary)
        .map_err(|e| WecstudyError::new_err(format!("the run's summary as JSON: {e}")))?;
    Ok((cols, summary, report, finished))
}

/// A matrix as a dict: quantity, grid, kind, strategy, heights, periods, values (rows of
/// floats, NaN where the matrix has no value).
fn matrix_dict<'py>(py: Python<'py>, m: &Matrix) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("quantity", &m.quantity)?;
    d.set_item("grid", &m.grid)?;
    d.set_item("kind", format!("{:?}", m.kind).to_lowercase())?;
    d.set_item("strategy", &m.strategy)?;
    d.set_item("heights", &m.heights)?;
    d.set_item("periods", &m.periods)?;
    let values: Vec<Vec<Option<f64>>> = m.values.clone();
    d.set_item("values", values)?;
    Ok(d)
}

/// `wecstudy sweep`: the study from `path`, else from `text` (named `file`). Writes the
/// study's results folder as the command line does and returns a dict: `output_dir`,
/// `files`, `warnings`, `threads`, and (for the whole grid) `power`, `capture_width`,
/// `ratio`, `occurrence` (matrix dicts) and `aep` (dicts).
#[pyfunction]
#[pyo3(signature = (path=None, text=None, file="<dict>", threads=None, shard=None, resume=false, progress=true))]
#[allow(clippy::too_many_arguments)]
fn sweep<'py>(
    py: Python<'py>,
    path: Option<PathBuf>,
    text: Option<&str>,
    file: &str,
    threads: Option<usize>,
    shard: Option<&str>,
    resume: bool,
    progress: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let shard = match shard {
        None => Shard::ALL,
        Some(s) => {
            Shard::parse(s).map_err(|e| to_py(py, anyhow::anyhow!("invalid `shard`: {e}")))?
        }
    };
    let study = py
        .detach(|| match (&path, text) {
            (Some(p), _) => Study::load(p),
            (None, Some(t)) => Study::parse(t, file),
            (None, None) => Err(wecstudy::Error::invalid("study", "give a path or a dict")),
        })
        .map_err(|e| to_py(py, e.into()))?;
    let stop = AtomicBool::new(false);
    let (records, files, warnings, n_threads) = run_interruptible(py, &stop, || {
        let evaluator = cli::sweep::prepare(&study, shard)?;
        let warnings = evaluator.model().warnings();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(cli::sweep::worker_threads(threads))
            .build()?;
        let n_threads = pool.current_num_threads();
        let (records, files) = pool.install(|| {
            cli::sweep::sweep_until(&study, &evaluator, shard, resume, progress, &stop)
        })?;
        Ok((records, files, warnings, n_threads))
    })?;
    let d = PyDict::new(py);
    d.set_item("output_dir", study.output_dir.display().to_string())?;
    d.set_item(
        "files",
        files
            .iter()
            .map(|f| f.display().to_string())
            .collect::<Vec<_>>(),
    )?;
    d.set_item("warnings", warnings)?;
    d.set_item("threads", n_threads)?;
    d.set_item("cells", records.len())?;
    if shard == Shard::ALL {
        let m = Matrices::build(&study, &records);
        let list = |ms: &[Matrix]| -> PyResult<Bound<'py, PyList>> {
            let l = PyList::empty(py);
            for x in ms {
                l.append(matrix_dict(py, x)?)?;
            }
            Ok(l)
        };
        d.set_item("power", list(&m.power)?)?;
        d.set_item("capture_width", list(&m.capture_width)?)?;
        d.set_item("ratio", list(&m.ratio)?)?;
        match &m.occurrence {
            Some(o) => d.set_item("occurrence", matrix_dict(py, o)?)?,
            None => d.set_item("occurrence", py.None())?,
        }
        let aep = PyList::empty(py);
        for a in &m.aep {
            let x = PyDict::new(py);
            x.set_item("strategy", &a.strategy)?;
            x.set_item("aep_wh", a.aep_wh)?;
            x.set_item("occurrence_covered", a.occurrence_covered)?;
            x.set_item("occurrence_missing", a.occurrence_missing)?;
            x.set_item("hours_per_year", a.hours_per_year)?;
            aep.append(x)?;
        }
        d.set_item("aep", aep)?;
    }
    Ok(d)
}

/// The module `wecstudy._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("WecstudyError", m.py().get_type::<WecstudyError>())?;
    m.add_class::<PyHydro>()?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(toml_from_json, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
