"""`wecstudy.Hydro`: the engine's readers, summary, checks and fit, from files and from memory."""

import numpy as np
import pytest

import wecstudy


def assert_same_hydro(a: wecstudy.Hydro, b: wecstudy.Hydro):
    assert a.dofs == b.dofs
    assert (a.rho, a.g, a.depth, a.heading_deg) == (b.rho, b.g, b.depth, b.heading_deg)
    aa, ba = a.arrays(), b.arrays()
    assert aa.keys() == ba.keys()
    for k in aa:
        # The same values bit for bit: NetCDF keeps f64 exactly.
        assert np.array_equal(aa[k], ba[k]), k
    assert a.checks()[["name", "passed", "detail"]].equals(b.checks()[["name", "passed", "detail"]])


def sphere_nc(shared_data):
    return shared_data / "capytaine" / "sphere_r5_h50" / "sphere_hydrodynamics.nc"


def test_a_capytaine_dataset_in_memory_gives_the_hydro_of_its_nc_file(shared_data):
    xr = pytest.importorskip("xarray")
    nc = sphere_nc(shared_data)
    from_file = wecstudy.Hydro.load(nc)
    with xr.open_dataset(nc) as ds:
        ds = ds.load()
    # As a Capytaine user holds it: split into re/im (the file's form) ...
    assert "complex" in ds.dims
    split = wecstudy.Hydro.from_xarray(ds)
    assert_same_hydro(split, from_file)
    # ... and with complex values, as capytaine.assemble_dataset returns it.
    complex_ds = ds.copy()
    for k, v in ds.data_vars.items():
        if "complex" in v.dims:
            complex_ds[k] = v.sel(complex="re") + 1j * v.sel(complex="im")
    complex_ds = complex_ds.drop_dims("complex", errors="ignore")
    assert any(np.iscomplexobj(v.values) for v in complex_ds.data_vars.values())
    assert_same_hydro(wecstudy.Hydro.from_xarray(complex_ds), from_file)
    # The heave damping is the physics the file holds: B33 ≥ 0 and peaked inside the band.
    b33 = from_file.arrays()["radiation_damping"][:, 2, 2]
    assert (b33 >= 0).all() and 0 < b33.argmax() < len(b33) - 1


@pytest.mark.parametrize("rel", [
    "wamit/sphere_r5_h50/sphere.out",
    "capytaine/sphere_r5_h50/sphere_hydrodynamics.nc",
    "nemoh/v2.3/sphere",
    "aqwa/sphere/sphere.AH1",
    "capytaine/cylinder_netcdf4/cylinder_hydrodynamics.nc",
])
def test_load_reads_every_format_as_wecstudy_hydro_prints_it(shared_data, cli, rel):
    src = shared_data / rel
    if not src.exists():
        # A file named here that the data do not have is this test's error, not a skip.
        candidates = sorted(p.name for p in src.parent.iterdir())
        pytest.fail(f"{src} not in the shared data (there: {candidates})")
    h = wecstudy.Hydro.load(src)
    assert h.summary() == cli("hydro", src).stdout


def test_builtin_summary_checks_and_fit_are_the_cli_s(cli):
    h = wecstudy.Hydro.load("builtin")
    assert h.summary(mass=25000.0) == cli("hydro", "builtin", "--mass", "25000").stdout
    checks = h.checks()
    assert len(checks) > 0 and checks["passed"].dtype == bool
    fit = h.fit("heave")
    assert fit.text == cli("fit", "builtin", "--dof", "heave").stdout
    assert fit.pairs.loc[0, "pair"] == "heave-heave" and fit.pairs.loc[0, "r2_b"] > 0.99


def test_a_missing_file_raises_with_the_cli_message(tmp_path, cli):
    missing = tmp_path / "nope.nc"
    p = cli("hydro", missing, check=False)
    with pytest.raises(wecstudy.WecstudyError) as e:
        wecstudy.Hydro.load(missing)
    assert str(e.value) == p.stderr.strip().removeprefix("error: ")
