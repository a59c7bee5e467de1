"""Capytaine → wecstudy → MHKiT: a latching power matrix and its AEP from a BEM dataset held
in memory (the notebook of python/README.md, as a script).

    python python/examples/capytaine_to_aep.py ../shared/data/capytaine/sphere_r5_h50/sphere_hydrodynamics.nc

In a Capytaine session `ds = cpt.assemble_dataset(results)`; here the dataset Capytaine 2.3.1
wrote for the 5 m hemisphere (WEC-Sim's BEMIO example), opened into memory.
"""

import sys
import time

import xarray as xr

import wecstudy

ds = xr.open_dataset(sys.argv[1]).load()
hydro = wecstudy.Hydro.from_xarray(ds, name="sphere")
print(hydro.summary().split("Per mode")[0])

study = {
    "study": {"name": "sphere_capytaine", "output_dir": "results",
              "characteristic_width_m": 10.0, "ratio": ["phase_control", "linear_damping"]},
    "device": {"hydro": hydro, "dofs": ["heave"], "mass_kg": 261364.0,  # ρV, the summary's displaced mass
               "pto": {"kind": "ideal", "damping_n_s_per_m": 2.0e5}},
    "simulation": {"duration_s": 600.0, "ramp_s": 20.0, "transient_s": 100.0},
    "waves": {"spectrum": "jonswap", "gamma": 3.3, "seeds": [1]},
    "grid": [{"name": "iec", "kind": "irregular",
              "hs_m": [1.0, 2.0, 3.0, 4.0], "te_s": [6.0, 8.0, 10.0, 12.0]}],
    "strategy": [
        {"name": "phase_control", "kind": "latch_threshold",
         "tune": {"lower": 0.0, "upper": 1.2, "scale": "half_height", "max_evaluations": 10}},
        {"name": "linear_damping", "kind": "linear_damping",
         "tune": {"lower": 2.0e4, "upper": 5.0e6, "max_evaluations": 10}},
    ],
    "site": {"name": "northern North Sea", "model": "haver_nyhus", "grid": "iec",
             "hours_per_year": 8766.0},
}
t0 = time.perf_counter()
res = wecstudy.sweep(study, threads=2, progress=False)
print(f"{len(res.cells)} cells on {res.threads} threads in {time.perf_counter() - t0:.1f} s")

P = res.power[("iec", "phase_control")]          # Hs index × Te columns, W (P.attrs["units"])
print("phase control, kW:")
print((P / 1e3).round(1).to_string())
print("phase control / linear damping:")
print(res.ratio["iec"].round(2).to_string())

try:
    from mhkit.wave.performance import mean_annual_energy_production_matrix as aep_matrix
    who = "MHKiT"
except ImportError:  # MHKiT's formula: 8766 h × Σ L J f, f summing to one
    import numpy as np
    def aep_matrix(L, J, f):
        return 8766 * np.nansum(np.asarray(L) * np.asarray(J) * np.asarray(f))
    who = "MHKiT's formula (MHKiT not installed)"
J = res.wave_energy_flux("iec")                  # W/m, the same layout (MHKiT's JM)
covered = res.occurrence.to_numpy().sum()
print(f"the grid covers {covered:.3f} of the year; MHKiT's frequencies sum to one: occurrence / {covered:.3f}")
for strategy in ("phase_control", "linear_damping"):
    L = res.capture_width[("iec", strategy)]
    ours = res.aep.set_index("strategy").loc[strategy, "aep_wh"]
    theirs = float(aep_matrix(L, J, res.occurrence / covered))
    print(f"{strategy:15s} wecstudy {ours / 1e6:7.2f} MWh/yr in the grid's {covered:.3f} of the year; "
          f"{who}: {theirs / 1e6:7.2f} MWh/yr renormalised, × {covered:.3f} = {theirs * covered / 1e6:7.2f}")
