"""`wecstudy.simulate` is `wecstudy simulate`: the same numbers, the same messages."""

import math

import numpy as np
import pyarrow.parquet as pq
import pytest

import wecstudy

DESIGN_WAVE = """
[device]
hydro = "builtin"
mass_kg = 25000.0
[device.pto]
kind = "ideal"
damping_n_s_per_m = 2.0e5
[simulation]
duration_s = 300.0
ramp_s = 20.0
transient_s = 100.0
rtol = 1e-5
atol = 1e-6
[control]
kind = "latch_threshold"
"""


def without_wall_time(report: str) -> str:
    # The one line that differs between two runs of the same case: its wall time.
    return "\n".join(l for l in report.splitlines() if not l.startswith("numerics"))


def test_simulate_equals_the_cli_run_of_the_same_case_bit_for_bit(tmp_path, cli):
    study = tmp_path / "design.toml"
    study.write_text(DESIGN_WAVE)
    out = tmp_path / "run.parquet"
    p = cli("simulate", study, "--height", "2.26", "--period", "8", "--strategy",
            "latch_threshold", "--param", "threshold_m=0.4",
            "--param", "simulation.output_dt_s=0.05", "--out", out)
    run = wecstudy.simulate(study, sea={"height": 2.26, "period": 8.0},
                            strategy="latch_threshold",
                            params={"threshold_m": 0.4, "simulation.output_dt_s": 0.05})
    table = pq.read_table(out)
    assert list(run.series.columns) == table.column_names
    for name in table.column_names:
        cli_col = table.column(name).to_numpy()
        ours = run.series[name].to_numpy()
        # Bit for bit: the same f64 values, NaN where the CLI has NaN.
        assert cli_col.dtype == ours.dtype == np.float64, name
        assert np.array_equal(cli_col.view(np.uint64), ours.view(np.uint64)), name
    assert without_wall_time(run.report) == without_wall_time(
        p.stdout.split("time series:")[0])
    kw = float(p.stdout.split("mean power")[1].split("kW")[0])
    assert kw == round(run.summary["mean_power_mech_w"] / 1e3, 2)
    assert run.summary["latches"] > 0


def test_simulate_takes_a_dict_and_returns_polars_when_asked(tmp_path):
    import tomllib

    study = tomllib.loads(DESIGN_WAVE)
    pd_run = wecstudy.simulate(study, sea={"hs": 2.0, "te": 8.0})
    pl_run = wecstudy.simulate(study, sea={"hs": 2.0, "te": 8.0}, frame="polars")
    assert pl_run.series.columns == list(pd_run.series.columns)
    assert np.array_equal(pl_run.series["p_pto"].to_numpy(), pd_run.series["p_pto"].to_numpy())
    # SI columns: the PTO's energy (J) over the averaging window is the summary's mean
    # mechanical power (W) times the window (s).
    s, m = pd_run.series, pd_run.summary
    w = np.interp([m["window_start_s"], m["window_end_s"]], s["t"], s["w_pto"])
    window = m["window_end_s"] - m["window_start_s"]
    assert math.isclose((w[1] - w[0]) / window, m["mean_power_mech_w"], rel_tol=1e-3)
    assert math.isclose(pd_run.summary["mean_power_mech_w"], pl_run.summary["mean_power_mech_w"])


def test_a_bad_key_raises_with_the_cli_message(tmp_path, cli):
    study = tmp_path / "bad.toml"
    study.write_text(DESIGN_WAVE.replace("ramp_s", "ramp_seconds"))
    p = cli("simulate", study, "--height", "1", "--period", "8", check=False)
    assert p.returncode != 0
    cli_message = p.stderr.strip().removeprefix("error: ")
    assert "ramp_seconds" in cli_message
    with pytest.raises(wecstudy.WecstudyError) as e:
        wecstudy.simulate(study, sea={"height": 1.0, "period": 8.0})
    assert str(e.value) == cli_message
    assert e.value.file == str(study)
    assert e.value.line == DESIGN_WAVE.splitlines().index("ramp_s = 20.0") + 1


def test_a_bad_value_in_params_names_its_field(tmp_path, cli):
    study = tmp_path / "design.toml"
    study.write_text(DESIGN_WAVE)
    p = cli("simulate", study, "--height", "1", "--period", "8",
            "--param", "simulation.duration_s=-5", check=False)
    cli_message = p.stderr.strip().removeprefix("error: ")
    with pytest.raises(wecstudy.WecstudyError) as e:
        wecstudy.simulate(study, sea={"height": 1.0, "period": 8.0},
                          params={"simulation.duration_s": -5.0})
    assert str(e.value) == cli_message
    assert "simulation.duration_s" in str(e.value)


def test_the_engine_runs_with_the_gil_released(tmp_path):
    import threading
    import time

    study = tmp_path / "design.toml"
    # A long record with small steps (1.2 million of them): about a second on a fast machine.
    study.write_text(DESIGN_WAVE.replace("duration_s = 300.0",
                                         "duration_s = 600.0\nmax_step_s = 0.0005"))
    done = threading.Event()
    t = threading.Thread(target=lambda: (wecstudy.simulate(
        study, sea={"height": 2.26, "period": 8.0}), done.set()))
    t0 = time.perf_counter()
    t.start()
    ticks = 0
    while not done.is_set() and t.is_alive():
        time.sleep(0.001)
        ticks += 1
    t.join()
    elapsed = time.perf_counter() - t0
    assert done.is_set()
    # Held for the run, the GIL would stop this loop for all of it (a tick or two before the
    # run enters Rust, none during it): it ran through it. No bound on the elapsed time,
    # which depends on the machine; a run too short to show the release fails this too.
    assert ticks > 50, (elapsed, ticks)
