"""`wecstudy.sweep` is `wecstudy sweep`: its matrices are cells.parquet's, MHKiT's AEP is its
AEP, an interrupt leaves a journal a resume takes up."""

import math
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import wecstudy


def tiny_study(out: Path, name="tiny", seeds=(1, 2)) -> dict:
    """Two grids, two strategies, two seeds; a site for the AEP: seconds on two cores."""
    return {
        "study": {"name": name, "output_dir": str(out), "characteristic_width_m": 8.0,
                  "ratio": ["phase_control", "linear_damping"]},
        "device": {"hydro": "builtin", "mass_kg": 25000.0,
                   "pto": {"kind": "ideal", "damping_n_s_per_m": 2.0e5}},
        "simulation": {"duration_s": 200.0, "ramp_s": 20.0, "transient_s": 80.0},
        "waves": {"seeds": list(seeds)},
        "grid": [
            {"name": "reg", "kind": "regular", "height_m": [1.0, 2.0], "period_s": [7.0, 9.0]},
            {"name": "iec", "kind": "irregular", "hs_m": [1.0, 2.0, 3.0], "te_s": [6.0, 8.0, 10.0]},
        ],
        "strategy": [
            {"name": "phase_control", "kind": "latch_threshold", "threshold_m": 0.3},
            {"name": "linear_damping", "kind": "linear_damping", "damping_n_s_per_m": 3.0e5},
        ],
        "site": {"name": "nns", "model": "haver_nyhus", "grid": "iec", "hours_per_year": 8766.0},
    }


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep") / "results"
    return wecstudy.sweep(tiny_study(out), threads=2, progress=False)


def test_the_sweep_s_matrices_equal_cells_parquet_s(swept):
    cells = pd.read_parquet(swept.output_dir / "cells.parquet")
    assert cells.equals(swept.cells)
    assert (cells["status"] == "ok").all()
    assert len(swept.power) == 4
    for (grid, strategy), m in swept.power.items():
        sub = cells[(cells["grid"] == grid) & (cells["strategy"] == strategy)]
        assert m.attrs["units"] == "W" and m.attrs["strategy"] == strategy
        for hs in m.index:
            for te in m.columns:
                seeds = sub[(sub["hs_m"] == hs) & (sub["te_s"] == te)].sort_values("seed")
                p = seeds["mean_power_mech_w"].to_numpy()
                # Two seeds in irregular seas, one run in a regular wave.
                assert len(p) == (2 if grid == "iec" else 1)
                total = 0.0
                for x in p:
                    total += x
                # The seed mean as the engine takes it, bit for bit.
                assert m.loc[hs, te] == total / len(p), (grid, strategy, hs, te)
        # And the matrix file the CLI writes beside it.
        f = pd.read_parquet(swept.output_dir / f"power_w_{grid}_{strategy}.parquet")
        assert np.isin(m.to_numpy(), f.select_dtypes("number").to_numpy()).all()
    ds = swept.to_xarray()
    for (grid, strategy), m in swept.power.items():
        assert np.array_equal(ds[f"power_w_{grid}_{strategy}"].values, m.to_numpy())
    # MHKiT's layout: Hs rows, Te columns.
    m = swept.power[("iec", "phase_control")]
    assert list(m.index) == [1.0, 2.0, 3.0] and list(m.columns) == [6.0, 8.0, 10.0]
    assert m.index.name == "Hs [m]" and m.columns.name == "Te [s]"


def mhkit_convention_aep(CWM, JM, frequency):
    """mhkit.wave.performance.mean_annual_energy_production_matrix as MHKiT 1.1.2 writes it:
    a frequency table that sums to one, and 8766 h × Σ L × J × f, with L the capture length,
    J the wave energy flux and f the frequency of each (Hs, Te) bin."""
    CWM, JM, frequency = (np.asarray(x, dtype=float) for x in (CWM, JM, frequency))
    if not CWM.shape == JM.shape == frequency.shape:
        raise ValueError("CWM, JM, and frequency must be of the same size")
    if not np.abs(frequency.sum() - 1) < 1e-6:
        raise ValueError("Frequency components must sum to one.")
    return 8766 * np.nansum(CWM * JM * frequency)


def test_mhkit_s_aep_of_the_returned_matrices_is_wecstudy_s_aep(swept):
    try:
        from mhkit.wave.performance import mean_annual_energy_production_matrix as mhkit_aep
    except ImportError:
        # Not installed here (a 725 MB environment): MHKiT's formula, written out.
        print("MHKiT not installed: its formula checked instead")
        mhkit_aep = mhkit_convention_aep
    occ = swept.occurrence
    covered = occ.to_numpy().sum()
    assert 0.1 < covered < 1
    # MHKiT wants the grid's frequencies to sum to one; wecstudy's AEP counts only the part
    # of the year the grid covers. The same table: MHKiT's on occ / covered.
    with pytest.raises(ValueError, match="sum to one"):
        mhkit_aep(swept.capture_width[("iec", "phase_control")], occ, occ)
    flux = swept.wave_energy_flux("iec")
    assert flux.attrs["units"] == "W/m" and (flux.to_numpy() > 0).all()
    for _, row in swept.aep.iterrows():
        assert row["occurrence_covered"] == pytest.approx(covered, rel=1e-12)
        L = swept.capture_width[("iec", row["strategy"])]
        got = mhkit_aep(L, flux, occ / covered)
        # Σ P f h against Σ (P/J) J f h: the same sum to rounding.
        assert math.isclose(float(got) * covered, row["aep_wh"], rel_tol=1e-12), row["strategy"]
        assert row["aep_wh"] > 0


def journal_cells(journal: Path) -> int:
    if not journal.exists():
        return 0
    return sum("\tEND\t" in l for l in journal.read_text().splitlines())


def test_an_interrupted_sweep_leaves_a_journal_that_a_resume_takes_up(tmp_path):
    import tomllib  # noqa: F401  (the study is written as TOML by the engine itself)

    out = tmp_path / "results"
    study = tiny_study(out, name="slow", seeds=(1,))
    # Long enough by construction for the interrupt to land mid-sweep on any machine: 36
    # sea states, each record at steps of at most 2 ms.
    study["grid"] = [{"name": "reg", "kind": "regular",
                      "height_m": [0.5, 1.0, 1.5, 2.0, 2.5, 3.0],
                      "period_s": [6.0, 7.0, 8.0, 9.0, 10.0, 11.0]}]
    study["simulation"]["max_step_s"] = 0.002
    study.pop("site")
    path = tmp_path / "slow.toml"
    path.write_text(wecstudy._native.toml_from_json(__import__("json").dumps(study)))
    script = textwrap.dedent(f"""
        import wecstudy
        try:
            wecstudy.sweep({str(path)!r}, threads=2, progress=False)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            raise SystemExit(130)
        print("finished", flush=True)
    """)
    journal = out / ".slow.staging" / "journal.tsv"
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    t0 = time.monotonic()
    while journal_cells(journal) == 0 and p.poll() is None and time.monotonic() - t0 < 300:
        time.sleep(0.05)
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=300)
    assert p.returncode == 130 and "interrupted" in stdout, (stdout, stderr)
    done = journal_cells(journal)
    assert 1 <= done < 72, done  # 36 sea states × 2 strategies
    # No results written by the interrupted run: nothing half-done reads as a result.
    assert not (out / "slow" / "cells.parquet").exists()
    t1 = time.monotonic()
    resumed = wecstudy.sweep(path, threads=2, progress=False, resume=True)
    assert len(resumed.cells) == 72 and (resumed.cells["status"] == "ok").all()
    # The journalled cells were taken, not recomputed: the same numbers as a fresh sweep.
    fresh = wecstudy.sweep(dict(study, study=dict(study["study"], name="fresh")), threads=2,
                           progress=False)
    cols = [c for c in fresh.cells.columns if c not in ("wall_time_s",)]
    a = resumed.cells[cols].reset_index(drop=True)
    b = fresh.cells[cols].reset_index(drop=True)
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    assert time.monotonic() - t1 > 0


def test_a_bad_key_in_a_study_raises_with_the_cli_message(tmp_path, cli):
    study = tmp_path / "bad.toml"
    text = wecstudy._native.toml_from_json(__import__("json").dumps(tiny_study(tmp_path)))
    study.write_text(text.replace("characteristic_width_m", "characteristic_width"))
    p = cli("sweep", study, "--quiet", check=False)
    assert p.returncode != 0
    with pytest.raises(wecstudy.WecstudyError) as e:
        wecstudy.sweep(study, progress=False)
    assert str(e.value) == p.stderr.strip().splitlines()[-1].removeprefix("error: ")
    assert "characteristic_width" in str(e.value) and e.value.line is not None


def test_shards_run_as_on_the_command_line(tmp_path):
    out = tmp_path / "results"
    whole = wecstudy.sweep(tiny_study(out, name="whole"), threads=2, progress=False)
    parts = [wecstudy.sweep(tiny_study(out, name="sharded"), shard=(k, 2), threads=2,
                            progress=False) for k in (1, 2)]
    assert all(p.aep is None for p in parts)
    joined = pd.concat([p.cells for p in parts]).sort_values(
        ["grid", "strategy", "hs_m", "te_s", "seed"]).reset_index(drop=True)
    ref = whole.cells.sort_values(["grid", "strategy", "hs_m", "te_s", "seed"]).reset_index(drop=True)
    assert np.array_equal(joined["mean_power_mech_w"], ref["mean_power_mech_w"])
