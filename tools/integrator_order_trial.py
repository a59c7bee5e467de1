#!/usr/bin/env python3
"""Would a higher-order pair need fewer right-hand-side evaluations than Dormand–Prince 4(5)
for the same error on wecstudy's heave model? (issue 17; a tool, not a test.)

The model of `tools/scipy_baseline.py` (built-in buoy, heave, linear damper 2e5 N·s/m,
JONSWAP Hs 2 m Te 8 s, 600 s). The excitation is on a 0.0233 s cubic Hermite grid
(value and derivative exact at the nodes), C¹ as wecstudy's `WaveExcitation` grid. scipy's
RK45 and DOP853 run at rtol 1e-4…1e-7 (atol = rtol/10). Each prints its RHS evaluations and
its worst heave-velocity error on [100, 600] s against DOP853 at 1e-12.

Usage: python3 tools/integrator_order_trial.py [path/to/wecstudy]
"""
import math
import sys
from pathlib import Path
sys.path.insert(0, str(Path(__file__).resolve().parent))
import numpy as np
import scipy_baseline as sb
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicHermiteSpline

exe = sys.argv[1] if len(sys.argv) > 1 else str(sb.ROOT / 'target/release/wecstudy')
poles = sb.fitted_poles(exe)
w, a, b, a_inf, c33, x = sb.heave_data()
A, bb, cc = sb.radiation(poles, w, a, b, a_inf)
T = 600.0
dw = 2 * math.pi / 1200
wc = np.arange(dw, w[-1], dw)
amp = np.sqrt(2 * sb.jonswap_te(wc, 2.0, 8.0, 3.3) * dw)
ph = np.random.default_rng(1).uniform(0, 2 * math.pi, wc.size)
xc = np.interp(wc, w, x.real) + 1j * np.interp(wc, w, x.imag)
dt = 0.0233
tg = np.arange(0.0, T + dt, dt)
E = np.exp(1j * (ph[None, :] - wc[None, :] * tg[:, None]))
fg = (E * (amp * xc)[None, :]).real.sum(1)
dfg = (E * (-1j * wc * amp * xc)[None, :]).real.sum(1)
ramp = np.where(tg < 20, 0.5 * (1 - np.cos(np.pi * tg / 20)), 1.0)
dramp = np.where(tg < 20, 0.5 * np.pi / 20 * np.sin(np.pi * tg / 20), 0.0)
spl = CubicHermiteSpline(tg, fg * ramp, dfg * ramp + fg * dramp)  # C1, as wecstudy's grid
m_tot = sb.MASS + a_inf
kd = 0.5 * sb.RHO * sb.CD * sb.AREA
def rhs(t, y):
    q, v, z = y[0], y[1], y[2:]
    f = spl(t) - c33 * q - cc @ z - kd * abs(v) * v - sb.B_PTO * v
    return np.concatenate(([v, f / m_tot], A @ z + bb * v))
y0 = np.zeros(2 + len(bb))
ts = np.linspace(100, T, 5001)
ref = solve_ivp(rhs, (0, T), y0, method='DOP853', rtol=1e-12, atol=1e-12, t_eval=ts)
for rtol in [1e-4, 1e-5, 1e-6, 1e-7]:
    for meth in ['RK45', 'DOP853']:
        s = solve_ivp(rhs, (0, T), y0, method=meth, rtol=rtol, atol=rtol / 10, t_eval=ts)
        err = np.max(np.abs(s.y[1] - ref.y[1])) / np.max(np.abs(ref.y[1]))
        print(f"rtol {rtol:.0e} {meth:7s} nfev {s.nfev:6d}  max |Δv|/max|v| {err:.2e}")
