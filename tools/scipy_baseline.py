#!/usr/bin/env python3
"""A plain scipy `solve_ivp` (RK45) run of the heave model `wecstudy` integrates, as a speed
baseline for `wecstudy simulate` (issue 17): not a test, and not used by the program.

The model is the built-in buoy in heave with a linear PTO damper (no latching, so no events):

    (m + A∞) q̈ = F_exc(t) − C33 q − c·z − ½ ρ C_D S |q̇| q̇ − B_pto q̇,   ż = A z + b q̇

- hydrodynamics from `src/hydro/builtin/corpower.{1,3,hst}` (WAMIT numeric files, ULEN = 1:
  A = ρ Ā, B = ρ ω B̄, X = ρ g X̄, C = ρ g C̄);
- the radiation model K̂(s) = Σ rₖ/(s − pₖ) on the poles `wecstudy fit builtin` prints (the
  residues by least squares on B + iω(A − A∞), in real modal form);
- a JONSWAP (γ 3.3) sea of Hs 2 m, Te 8 s, components every 2π/1200 rad/s with random phases,
  its excitation precomputed on a 0.05 s grid and interpolated linearly (np.interp) in the RHS;
- rtol 1e-4, atol 1e-5, 1200 s, a 20 s cosine ramp; m = 25 t, C_D = 0.2, S = 50.27 m² (π·4²),
  B_pto = 2e5 N·s/m, as the study defaults of `wecstudy simulate`.

Usage (from the repository root, after `cargo build --release`):

    python3 tools/scipy_baseline.py [path/to/wecstudy]

It prints the scipy wall time (best of 3), right-hand-side evaluations and mean PTO power, then
runs `wecstudy simulate` on the same case (same tolerances, a record of its own realisation) and
prints its integration wall time (best of 5 processes, as `simulate` reports it to 0.1 ms), the
cost per step and per right-hand-side evaluation of both, and the ratio.
"""
import math
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

RHO, G = 1025.0, 9.81
MASS, CD, AREA, B_PTO = 25000.0, 0.2, math.pi * 16.0, 2.0e5
HS, TE, GAMMA, T_END, RAMP = 2.0, 8.0, 3.3, 1200.0, 20.0
RTOL, ATOL = 1e-4, 1e-5
ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "src/hydro/builtin/corpower"


def heave_data():
    """ω, A(ω), B(ω), A∞, C33 and X3(ω) of the built-in buoy in heave (dimensional)."""
    a, b, a_inf = {}, {}, None
    for line in open(str(DATA) + ".1").read().splitlines()[1:]:
        f = line.split()
        if int(f[1]) == 3 and int(f[2]) == 3:
            per = float(f[0])
            if per == 0.0:
                a_inf = RHO * float(f[3])
            elif per > 0.0:
                w = 2 * math.pi / per
                a[w] = RHO * float(f[3])
                b[w] = RHO * w * float(f[4])
    x = {}
    for line in open(str(DATA) + ".3").read().splitlines()[1:]:
        f = line.split()
        if int(f[2]) == 3 and float(f[1]) == 0.0:
            x[2 * math.pi / float(f[0])] = RHO * G * complex(float(f[5]), float(f[6]))
    c33 = next(
        RHO * G * float(f[2])
        for f in (l.split() for l in open(str(DATA) + ".hst").read().splitlines()[1:])
        if f[0] == "3" and f[1] == "3"
    )
    w = np.array(sorted(a))
    return w, np.array([a[k] for k in w]), np.array([b[k] for k in w]), a_inf, c33, np.array([x[k] for k in w])


def fitted_poles(exe):
    """The heave poles `wecstudy fit builtin` chooses (both of each conjugate pair)."""
    report = subprocess.run([exe, "fit", "builtin"], capture_output=True, text=True, check=True).stdout
    line = next(l for l in report.splitlines() if "poles" in l).split(":", 1)[1]
    poles = []
    for m in re.finditer(r"(-?[0-9.]+)(?: ± ([0-9.]+)i)?", line):
        re_, im = float(m.group(1)), float(m.group(2) or 0.0)
        poles += [complex(re_, im)] if im == 0 else [complex(re_, im), complex(re_, -im)]
    return poles


def radiation(poles, w, a, b, a_inf):
    """Real modal state space (A, b, c) with the residues fitted by least squares."""
    s = 1j * w
    cols, blocks = [], []
    for p in poles:
        if abs(p.imag) < 1e-12:
            cols.append(1 / (s - p.real))
            blocks.append(("real", p.real))
        elif p.imag > 0:
            u, v = 1 / (s - p), 1 / (s - p.conjugate())
            cols += [u + v, 1j * u - 1j * v]
            blocks.append(("pair", p))
    m = np.column_stack(cols)
    k = b + 1j * w * (a - a_inf)
    rows = np.vstack([m.real / np.ptp(b), m.imag / np.ptp(k.imag)])
    rhs = np.concatenate([k.real / np.ptp(b), k.imag / np.ptp(k.imag)])
    coef = np.linalg.lstsq(rows, rhs, rcond=None)[0]
    n = len(coef)
    A, bb, cc = np.zeros((n, n)), np.zeros(n), np.zeros(n)
    i = j = 0
    for kind, p in blocks:
        if kind == "real":
            A[i, i], bb[i], cc[i] = p, 1.0, coef[j]
            i += 1
            j += 1
        else:
            A[i, i] = A[i + 1, i + 1] = p.real
            A[i, i + 1], A[i + 1, i] = p.imag, -p.imag
            bb[i], cc[i], cc[i + 1] = 2.0, coef[j], coef[j + 1]
            i += 2
            j += 2
    return A, bb, cc


def jonswap_te(w, hs, te, gamma):
    """DNV-RP-C205 JONSWAP scaled to Hs, with Tp from Te by the numerical Te/Tp of γ."""
    def shape(w, tp):
        wp = 2 * math.pi / tp
        sig = np.where(w <= wp, 0.07, 0.09)
        return w ** -5 * np.exp(-1.25 * (wp / w) ** 4) * gamma ** np.exp(-0.5 * ((w - wp) / (sig * wp)) ** 2)
    wf = np.linspace(0.01, 20.0, 200000)
    sf = shape(wf, 1.0)
    te_over_tp = 2 * math.pi * np.trapezoid(sf / wf, wf) / np.trapezoid(sf, wf)
    tp = te / te_over_tp
    s = shape(w, tp)
    sf = shape(wf, tp)
    return s * hs ** 2 / 16 / np.trapezoid(sf, wf)


def main():
    exe = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "target/release/wecstudy")
    poles = fitted_poles(exe)
    w, a, b, a_inf, c33, x = heave_data()
    A, bb, cc = radiation(poles, w, a, b, a_inf)
    dw = 2 * math.pi / T_END
    wc = np.arange(dw, w[-1], dw)
    amp = np.sqrt(2 * jonswap_te(wc, HS, TE, GAMMA) * dw)
    phase = np.random.default_rng(1).uniform(0, 2 * math.pi, wc.size)
    xc = np.interp(wc, w, x.real) + 1j * np.interp(wc, w, x.imag)
    tg = np.arange(0.0, T_END + 0.05, 0.05)
    fg = np.array([np.sum((amp * xc * np.exp(1j * (phase - wc * t))).real) for t in tg])
    fg *= np.where(tg < RAMP, 0.5 * (1 - np.cos(np.pi * tg / RAMP)), 1.0)
    m_tot = MASS + a_inf
    kd = 0.5 * RHO * CD * AREA
    nfev = [0]

    def rhs(t, y):
        nfev[0] += 1
        q, v, z = y[0], y[1], y[2:]
        f = np.interp(t, tg, fg) - c33 * q - cc @ z - kd * abs(v) * v - B_PTO * v
        return np.concatenate(([v, f / m_tot], A @ z + bb * v))

    y0 = np.zeros(2 + len(bb))
    # Best of 3, as wecstudy's figure below is a best of 5: both the least disturbed run.
    wall = math.inf
    for _ in range(3):
        nfev[0] = 0
        t0 = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, T_END), y0, method="RK45", rtol=RTOL, atol=ATOL, dense_output=False)
        wall = min(wall, time.perf_counter() - t0)
    v = sol.y[1]
    keep = sol.t >= 100.0
    p = np.trapezoid(B_PTO * v[keep] ** 2, sol.t[keep]) / (sol.t[keep][-1] - sol.t[keep][0])
    print(f"scipy RK45: {wall * 1e3:.1f} ms (best of 3), {nfev[0]} RHS evaluations ({wall / nfev[0] * 1e6:.1f} µs each), "
          f"{len(sol.t) - 1} steps, mean PTO power {p / 1e3:.1f} kW (radiation {len(bb)} states)")
    with tempfile.TemporaryDirectory() as d:
        study = Path(d) / "case.toml"
        study.write_text(
            '[device]\nhydro = "builtin"\ndofs = ["heave"]\nmass_kg = 25000.0\n'
            '[device.pto]\nkind = "ideal"\ndamping_n_s_per_m = 2.0e5\n'
            f"[simulation]\nduration_s = {T_END}\nramp_s = {RAMP}\ntransient_s = 100.0\n"
            f"rtol = {RTOL}\natol = {ATOL}\n"
        )
        best = math.inf
        for _ in range(5):
            out = subprocess.run([exe, "simulate", str(study), "--hs", str(HS), "--te", str(TE),
                                  "--strategy", "linear_damping", "--param", "damping_n_s_per_m=2e5"],
                                 capture_output=True, text=True, check=True).stdout
            num = next(l for l in out.splitlines() if l.startswith("numerics"))
            best = min(best, float(re.search(r"wall ([0-9.]+) ms", num).group(1)))
        power = next(l for l in out.splitlines() if l.startswith("mean power"))
    steps, rejected = (int(x) for x in re.search(r"(\d+) steps \((\d+) rejected\)", num).groups())
    tried = steps + rejected
    print(f"wecstudy:   {best:.2f} ms integration (best of 5); {num.split('numerics', 1)[1].strip()}")
    print(f"            {power}")
    # DOPRI5 with FSAL: six new right-hand sides per step tried (plus one per start/event).
    print(f"per step:   scipy {wall / (len(sol.t) - 1) * 1e9:.0f} ns, wecstudy {best * 1e-3 / tried * 1e9:.0f} ns; "
          f"per RHS evaluation (integrator included): scipy {wall / nfev[0] * 1e9:.0f} ns, "
          f"wecstudy {best * 1e-3 / (6 * tried) * 1e9:.0f} ns")
    print(f"ratio scipy / wecstudy: {wall * 1e3 / best:.0f}x")


if __name__ == "__main__":
    main()
