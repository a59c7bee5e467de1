"""wecstudy from Python: the Rust engine of the ``wecstudy`` command line, called in-process.

Nothing is reimplemented here: every number comes from the engine (``wecstudy._native``),
and this module only arranges it as numpy arrays, pandas (or polars) DataFrames and xarray
Datasets.

>>> import wecstudy
>>> h = wecstudy.Hydro.load("builtin")
>>> run = wecstudy.simulate({"simulation": {"duration_s": 200}},
...                         sea={"height": 1.0, "period": 8.0}, strategy="latch_threshold")
>>> run.summary["mean_power_mech_w"] > 0
True
"""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import pandas as pd

from . import _native
from ._native import WecstudyError

__all__ = ["Hydro", "Run", "SweepResult", "WecstudyError", "simulate", "sweep"]
__version__ = _native.__version__


def _array(entry) -> np.ndarray:
    data, shape = entry
    return np.frombuffer(data, dtype="<f8").reshape(shape)


class Hydro:
    """One body's hydrodynamic data as the engine reads it (``wecstudy hydro``).

    ``Hydro.load(path)`` reads every format the command line reads (``builtin``, WAMIT
    ``.out`` / ``.1``/``.3``/``.hst``, Capytaine ``.nc``, NEMOH, AQWA ``.AH1``, HAMS);
    ``Hydro.from_xarray(ds)`` takes a Capytaine dataset in memory.
    """

    def __init__(self, native: _native.Hydro, keep: Any = None):
        self._h = native
        # The temporary file a dataset from memory was written to (removed with this object).
        self._keep = keep

    @classmethod
    def load(cls, source: str | os.PathLike, *, rho: float | None = None, g: float | None = None,
             ulen: float | None = None, heading: float = 0.0, depth: float | None = None,
             body: str | None = None) -> "Hydro":
        """Reads ``source`` with the options of ``wecstudy hydro`` (``--rho``, ``--g``, …)."""
        return cls(_native.Hydro.load(str(source), rho, g, ulen, heading, depth, body))

    @classmethod
    def from_xarray(cls, ds, *, name: str | None = None, heading: float = 0.0,
                    rho: float | None = None, g: float | None = None) -> "Hydro":
        """A Capytaine dataset in memory (as ``capytaine.assemble_dataset`` returns it), with
        complex values or already split into real/imaginary parts (a ``complex`` dimension).

        The dataset is written as NetCDF-3 to a private temporary file and read by the same
        reader as a ``.nc`` on disk: the same values, the same checks, the same messages.
        ``source`` is that file for as long as this object lives (a study given this object as
        ``device.hydro`` reads it there).
        """
        ds = _split_complex(ds)
        tmp = tempfile.TemporaryDirectory(prefix="wecstudy-xr-")
        stem = name or ds.attrs.get("body_name") or "capytaine_dataset"
        stem = "".join(c if c.isalnum() or c in "-_" else "_" for c in str(stem))
        path = Path(tmp.name) / f"{stem}.nc"
        ds.to_netcdf(path, engine="scipy", format="NETCDF3_64BIT")
        return cls(_native.Hydro.load(str(path), rho, g, None, heading, None, None), keep=tmp)

    def summary(self, mass: float | None = None) -> str:
        """The text ``wecstudy hydro`` prints (``mass``: ``--mass``)."""
        return self._h.summary(mass)

    def checks(self) -> pd.DataFrame:
        """The checks run on loading: name, passed, fatal, detail."""
        return pd.DataFrame(self._h.checks(), columns=["name", "passed", "fatal", "detail"])

    def fit(self, dof: str | list[str] = "heave", *, order: int | None = None,
            r2: float | None = None, max_order: int = 20, couplings: bool = False,
            omega_max: float | None = None, mass: float | None = None,
            band: tuple[float, float] | None = None, tolerance: float | None = None) -> "FitReport":
        """``wecstudy fit`` on these data: the radiation state-space fit and its power check."""
        dofs = [d.strip() for d in dof.split(",")] if isinstance(dof, str) else list(dof)
        text, pairs = self._h.fit(dofs, order, r2, max_order, couplings, omega_max, mass,
                                  list(band) if band is not None else None, tolerance)
        return FitReport(text=text, pairs=pd.DataFrame(pairs))

    @property
    def name(self) -> str:
        return self._h.name

    @property
    def source(self) -> str:
        return self._h.source

    @property
    def dofs(self) -> list[str]:
        return self._h.dofs

    @property
    def rho(self) -> float:
        return self._h.rho

    @property
    def g(self) -> float:
        return self._h.g

    @property
    def depth(self) -> float | None:
        return self._h.depth

    @property
    def heading_deg(self) -> float:
        return self._h.heading_deg

    @property
    def displaced_volume(self) -> float | None:
        return self._h.displaced_volume

    def arrays(self) -> dict[str, np.ndarray]:
        """omega (rad/s), added_mass and radiation_damping (ω × i × j), excitation (ω × i,
        complex, per m of wave amplitude), hydrostatic and added_mass_inf (i × j); SI units."""
        raw = {k: _array(v) for k, v in self._h.arrays().items()}
        raw["excitation"] = raw.pop("excitation_re") + 1j * raw.pop("excitation_im")
        return raw

    def __repr__(self) -> str:
        return f"Hydro({self.name!r}, source={self.source!r}, dofs={self.dofs})"


def _split_complex(ds):
    """Capytaine's complex variables split as ``separate_complex_values`` does (a
    ``complex`` dimension with coordinates ``re``, ``im``); a split dataset is returned as is."""
    complex_vars = [k for k, v in ds.data_vars.items() if np.iscomplexobj(v.values)]
    complex_coords = [k for k, v in ds.coords.items() if np.iscomplexobj(v.values)]
    if not complex_vars and not complex_coords:
        return ds
    import xarray as xr

    ds = ds.copy()
    for k in complex_vars + complex_coords:
        v = ds[k]
        ds[k] = xr.concat([v.real, v.imag], dim="complex").assign_coords(complex=["re", "im"])
    return ds


@dataclass
class FitReport:
    """``wecstudy fit``'s report: the printed text and one row per fitted pair."""

    text: str
    pairs: pd.DataFrame

    def __str__(self) -> str:
        return self.text


def _study_source(study) -> dict:
    """The engine's arguments for a study given as a path or a dict."""
    if isinstance(study, (str, os.PathLike)):
        return {"path": os.fspath(study)}
    if isinstance(study, Mapping):
        return {"text": _native.toml_from_json(json.dumps(_plain(study))), "file": "<dict>"}
    raise TypeError(f"study: a path or a dict, got {type(study).__name__}")


def _plain(x):
    """A study dict with Hydro objects as their source path and numpy scalars as numbers."""
    if isinstance(x, Hydro):
        return x.source
    if isinstance(x, Mapping):
        return {str(k): _plain(v) for k, v in x.items() if v is not None}
    if isinstance(x, (list, tuple, np.ndarray)):
        return [_plain(v) for v in x]
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, os.PathLike):
        return os.fspath(x)
    return x


def _toml_value(v) -> str:
    """A ``--param`` value as the command line would be given it (TOML): exact for floats."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float, np.integer, np.floating)):
        return repr(float(v)) if isinstance(v, (float, np.floating)) else str(int(v))
    return str(v)


@dataclass
class Run:
    """One run (``wecstudy simulate``): the time series, its summary, the CLI's report."""

    series: Any
    summary: dict
    report: str
    finished: bool

    def __str__(self) -> str:
        return self.report


def simulate(study, *, sea: Mapping | None = None, strategy: str | None = None,
             params: Mapping[str, Any] | None = None, heading: float | None = None,
             frame: str = "pandas") -> Run:
    """One run of the study's device, as ``wecstudy simulate STUDY`` with the same flags.

    ``study``: a study file's path or a dict of its tables (``device``, ``simulation``,
    ``control``, ``sea``). ``sea``: ``{"height": H, "period": T}`` (a regular wave) or
    ``{"hs": Hs, "te": Te, "gamma": 3.3}`` (JONSWAP); default the study's ``[sea]``.
    ``params``: ``--param key=value`` (a bare key is the strategy's, a dotted path any key).
    ``frame``: ``"pandas"`` or ``"polars"`` for the series. Columns are SI (s, m, m/s, N, W, J),
    named as in the CLI's Parquet file.
    """
    src = _study_source(study)
    text, file = src.get("text"), src.get("file", src.get("path"))
    sea = dict(sea or {})
    unknown = set(sea) - {"hs", "te", "gamma", "height", "period"}
    if unknown:
        raise WecstudyError(f"invalid `sea`: unknown keys {sorted(unknown)} "
                            "(hs, te, gamma for an irregular sea; height, period for a regular wave)")
    settings = [f"{k}={_toml_value(v)}" for k, v in (params or {}).items()]
    cols, summary, report, finished = _native.simulate(
        text, file, sea.get("hs"), sea.get("te"), float(sea.get("gamma", 3.3)),
        sea.get("height"), sea.get("period"), strategy, settings, heading)
    if not finished:
        raise WecstudyError(f"the integration did not finish:\n{report}")
    data = {name: np.frombuffer(b, dtype="<f8") for name, b in cols}
    return Run(series=_frame(data, frame), summary=json.loads(summary), report=report,
               finished=finished)


def _frame(data: dict, frame: str):
    if frame == "pandas":
        return pd.DataFrame(data)
    if frame == "polars":
        import polars as pl

        return pl.DataFrame(data)
    raise ValueError(f"frame: 'pandas' or 'polars', got {frame!r}")


@dataclass
class SweepResult:
    """A sweep's results (``wecstudy sweep``), also written to ``output_dir`` as by the CLI.

    ``cells``: ``cells.parquet`` as a DataFrame. ``power``: per (grid, strategy) the power
    matrix in W as MHKiT holds one (Hs index × Te columns, ``attrs`` with the units).
    ``matrices``: all of them as one xarray Dataset (when xarray is installed). ``aep``: the
    AEP table. ``occurrence``: the site's occurrence table (fractions of the year).
    """

    output_dir: Path
    files: list
    cells: pd.DataFrame
    power: dict = field(default_factory=dict)
    capture_width: dict = field(default_factory=dict)
    ratio: dict = field(default_factory=dict)
    occurrence: pd.DataFrame | None = None
    aep: pd.DataFrame | None = None
    warnings: list = field(default_factory=list)
    threads: int = 1

    def to_xarray(self):
        """The matrices as one xarray Dataset (variables ``power_w_<grid>_<strategy>``, …)."""
        import xarray as xr

        out = {}
        for group in (self.power, self.capture_width, self.ratio):
            for key, df in group.items():
                out[df.attrs["stem"]] = _to_dataarray(df)
        if self.occurrence is not None:
            out[self.occurrence.attrs["stem"]] = _to_dataarray(self.occurrence)
        return xr.Dataset(out)

    def wave_energy_flux(self, grid: str) -> pd.DataFrame:
        """The wave energy flux J (W/m) of each sea state of ``grid``, in the layout of its
        matrices (MHKiT's ``JM``): the engine's ``wave_power_flux_w_per_m`` of cells.parquet."""
        ref = next(m for (g, _), m in self.power.items() if g == grid)
        cells = self.cells[self.cells["grid"] == grid]
        j = cells.groupby(["hs_m", "te_s"])["wave_power_flux_w_per_m"].first()
        values = np.array([[j.get((h, t), np.nan) for t in ref.columns] for h in ref.index])
        df = pd.DataFrame(values, index=ref.index.copy(), columns=ref.columns.copy())
        df.attrs.update(ref.attrs, quantity="wave_energy_flux_w_per_m", units="W/m",
                        strategy="", stem=f"wave_energy_flux_w_per_m_{grid}")
        return df

    @property
    def matrices(self):
        return self.to_xarray()


_UNITS = {"power_w": "W", "capture_width_m": "m", "ratio": "1", "occurrence": "1"}


def _matrix_frame(m: dict) -> pd.DataFrame:
    regular = m["kind"] == "regular"
    h_name, t_name = ("H", "T") if regular else ("Hs", "Te")
    values = np.array([[np.nan if v is None else v for v in row] for row in m["values"]],
                      dtype=float).reshape(len(m["heights"]), len(m["periods"]))
    df = pd.DataFrame(values, index=pd.Index(m["heights"], name=f"{h_name} [m]"),
                      columns=pd.Index(m["periods"], name=f"{t_name} [s]"))
    stem = "_".join(x for x in (m["quantity"], m["grid"], m["strategy"]) if x)
    df.attrs.update({"quantity": m["quantity"], "units": _UNITS.get(m["quantity"], ""),
                     "grid": m["grid"], "strategy": m["strategy"], "kind": m["kind"],
                     "index_units": "m", "columns_units": "s",
                     "index": h_name, "columns": t_name, "stem": stem})
    return df


def _to_dataarray(df: pd.DataFrame):
    import xarray as xr

    h, t = df.attrs["index"], df.attrs["columns"]
    g = df.attrs["grid"]
    return xr.DataArray(df.to_numpy(), dims=(f"{h}_{g}", f"{t}_{g}"),
                        coords={f"{h}_{g}": df.index.to_numpy(), f"{t}_{g}": df.columns.to_numpy()},
                        attrs={k: v for k, v in df.attrs.items() if isinstance(v, str)})


def sweep(study, *, threads: int | None = None, progress: bool = True, resume: bool = False,
          shard: str | tuple[int, int] | None = None) -> SweepResult:
    """``wecstudy sweep STUDY [--threads N] [--resume] [--shard K/N]``.

    ``study``: a study file's path or a dict of its tables. Writes the results folder
    (``study.output_dir/study.name``) as the command line does, and returns its tables. The
    engine runs with the GIL released; Ctrl-C raises KeyboardInterrupt once the sea states
    already running have finished, leaving their cells in the journal: run again with
    ``resume=True`` to keep them. A shard returns its cells only (``wecstudy merge`` joins).
    """
    src = _study_source(study)
    if isinstance(shard, tuple):
        shard = f"{shard[0]}/{shard[1]}"
    out = _native.sweep(src.get("path"), src.get("text"), src.get("file", "<dict>"),
                        threads, shard, resume, progress)
    files = [Path(f) for f in out["files"]]
    cells_path = next(f for f in files if f.name == "cells.parquet")
    res = SweepResult(output_dir=Path(out["output_dir"]), files=files,
                      cells=pd.read_parquet(cells_path), warnings=out["warnings"],
                      threads=out["threads"])
    if "power" in out:
        res.power = {(m["grid"], m["strategy"]): _matrix_frame(m) for m in out["power"]}
        res.capture_width = {(m["grid"], m["strategy"]): _matrix_frame(m)
                             for m in out["capture_width"]}
        res.ratio = {m["grid"]: _matrix_frame(m) for m in out["ratio"]}
        if out["occurrence"] is not None:
            res.occurrence = _matrix_frame(out["occurrence"])
        res.aep = pd.DataFrame(out["aep"])
        if not res.aep.empty:
            res.aep["aep_mwh"] = res.aep["aep_wh"] / 1e6
    return res
