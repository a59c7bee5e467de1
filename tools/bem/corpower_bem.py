#!/usr/bin/env python3
"""BEM data of wecstudy's built-in default buoy, computed with Capytaine.

Body: a CorPower-like light heaving buoy (docs/model.md section 8): a
hemispherical bottom of radius 4 m under a vertical cylinder of radius 4 m,
9 m overall, floating with its waterline 2 m up the cylinder (draft 6 m, held
down by the PTO pretension; docs/device.md says why). The wetted hemisphere and
the lowest 2 m of the cylinder wall are meshed as one body of revolution; a lid
on the inner waterplane removes the irregular frequencies. Deep water, DOFs
surge/heave/pitch (WAMIT modes 1, 3, 5), pitch about the centre of gravity.

Output: WAMIT numeric files (.1 added mass/damping, .3 excitation, .hst
hydrostatics), non-dimensional with ULEN = 1, in WAMIT's e^{+i omega t}
convention and WAMIT's row ordering, so the files are rho-independent.

Usage (see tools/bem/README.md):
    OMP_NUM_THREADS=1 python3 tools/bem/corpower_bem.py corpower   # writes src/hydro/builtin/corpower.*
    OMP_NUM_THREADS=1 python3 tools/bem/corpower_bem.py convergence
    OMP_NUM_THREADS=1 python3 tools/bem/corpower_bem.py sphere-check
"""

import argparse
import math
import os
import sys
import time

import numpy as np

import capytaine as cpt

RHO = 1025.0  # kg/m^3, sea water (the files are non-dimensional with it)
G = 9.81  # m/s^2, as WAMIT's default

# --- The default buoy (docs/model.md section 8) -------------------------------
RADIUS = 4.0  # m, hemisphere and cylinder radius ("about 8 m wide")
HEIGHT = 9.0  # m overall: hemisphere (4 m) + cylinder (5 m) ("9 m high")
# Submerged height of the cylinder: the waterline sits this far above the
# hemisphere's equator. With 2 m the wire's pretension (rho V - m) g is 4.2 m
# of heave stiffness (T0 / C33), about twice the phase-controlled heave
# amplitude, so a latch holds the buoy without slackening the wire
# (docs/device.md); 3 m of freeboard remain.
SUBMERGED_CYLINDER = 2.0  # m
MASS = 25_000.0  # kg structural mass (thesis)
# Centre of gravity from a plausible mass split (mass_model() below, README):
# 15 t of shell spread uniformly over the hemisphere, cylinder wall and top deck
# (surface centroid +1.32 m above the hemisphere's centre) and 10 t of PTO,
# rack and ballast low in the hemisphere (centroid 3.23 m below its centre):
# z_G = (15*1.32 - 10*3.23)/25 = -0.50 m from the hemisphere's centre, which is
# SUBMERGED_CYLINDER below the waterline.
Z_COG = -0.5 - SUBMERGED_CYLINDER  # m below the waterline (mass_model() gives -0.501 - 2)


def mass_model(shell_mass=15_000.0, machinery_mass=10_000.0, z_machinery=-3.23, k_machinery=1.0):
    """Mass, centre of gravity and pitch inertia of the assumed mass distribution.

    A thin shell of uniform areal density over the hemisphere (r = 4 m), the
    cylinder wall (r = 4 m, 5 m high) and the top deck, plus PTO, rack and
    ballast as a compact mass low in the hemisphere (radius of gyration
    k_machinery about its own centre). Returns (mass, z_G, I_yy about G), z_G
    from the hemisphere's centre.
    """
    r, h = RADIUS, HEIGHT - RADIUS
    sigma = shell_mass / (2 * math.pi * r * r + 2 * math.pi * r * h + math.pi * r * r)
    m_hemi = sigma * 2 * math.pi * r * r
    m_wall = sigma * 2 * math.pi * r * h
    m_deck = sigma * math.pi * r * r
    # (mass, centroid z, inertia about the part's own horizontal centroidal axis)
    parts = [
        (m_hemi, -r / 2, 5.0 / 12.0 * m_hemi * r * r),
        (m_wall, h / 2, m_wall * (r * r / 2 + h * h / 12)),
        (m_deck, h, m_deck * r * r / 4),
        (machinery_mass, z_machinery, machinery_mass * k_machinery**2),
    ]
    mass = sum(p[0] for p in parts)
    z_g = sum(p[0] * p[1] for p in parts) / mass
    i_yy = sum(p[2] + p[0] * (p[1] - z_g) ** 2 for p in parts)
    return mass, z_g, i_yy


# WAMIT mode numbers of Capytaine's rigid-body DOFs.
MODES = {"Surge": 1, "Sway": 2, "Heave": 3, "Roll": 4, "Pitch": 5, "Yaw": 6}
ROTATIONS = {"Roll", "Pitch", "Yaw"}

# Mesh resolutions: (panels along a meridian of the full sphere, panels along
# a parallel). The sphere is clipped at z = 0, so the immersed hemisphere keeps
# half of the meridian panels; the mesh is built with its axial symmetry
# (Capytaine then solves one wedge per sector, which is what makes fine meshes
# affordable). The lid (a disk at z = 0) has a quarter as many rings.
RESOLUTIONS = {
    "A": (72, 144),  # 36 x 144 = 5184 hull panels, ~0.17 m
    "B": (96, 192),  # 48 x 192 = 9216 hull panels, ~0.13 m
}


def corpower_omegas():
    """Finite frequencies (rad/s): dense where B(omega) varies, then to 7 rad/s.

    B33 peaks at 1.35 rad/s and B11 at 2.0 rad/s; at 7 rad/s B33 has decayed to
    0.3 % and B11 to 8 % of their peaks (README). 7 rad/s (wavelength 1.26 m)
    is the highest frequency mesh A still resolves (Capytaine's
    minimal_computable_wavelength: 1.12 m for A, 0.84 m for B), so the
    convergence check covers the whole range.
    """
    low = np.arange(1, 7) * 0.05  # 0.05 .. 0.30
    mid = 0.30 + np.arange(1, 89) * 0.025  # 0.325 .. 2.50
    high = 2.5 + np.arange(1, 36) * 0.1  # 2.6 .. 6.0
    top = 6.0 + np.arange(1, 5) * 0.25  # 6.25 .. 7.0
    return np.round(np.concatenate([low, mid, high, top]), 6)


def lid_disk(radius, z, resolution):
    """A disk lid at depth z with a quarter as many rings as the sphere's meridian panels."""
    return cpt.mesh_disk(
        radius=radius,
        center=(0.0, 0.0, z),
        resolution=(max(resolution[0] // 4, 2), resolution[1]),
        axial_symmetry=True,
    )


def rigid_body(hull, lid_mesh, rotation_center, mass, cog, name):
    """The floating body with surge, heave and pitch about rotation_center."""
    return cpt.FloatingBody(
        mesh=hull,
        lid_mesh=lid_mesh,
        dofs=cpt.rigid_body_dofs(only=["Surge", "Heave", "Pitch"], rotation_center=rotation_center),
        center_of_mass=cog,
        mass=mass,
        name=name,
    )


def hemisphere_body(radius, resolution, rotation_center, mass, cog, lid=True, name="hull"):
    """Immersed hemisphere (clipped sphere centred on the waterline) with a lid."""
    sphere = cpt.mesh_sphere(radius=radius, center=(0.0, 0.0, 0.0), resolution=resolution, axial_symmetry=True)
    hull = sphere.immersed_part()
    lid_mesh = None
    if lid:
        # The lid sits on the hull's first vertex ring below the waterline
        # (z = -r sin(pi / n_meridian), 0.13 m for mesh B). A lid exactly at z = 0
        # gave spurious bumps in B33 above 4.5 rad/s (twice the Haskind value at
        # 5 rad/s); this position is still above Capytaine's
        # lowest_lid_position(6 rad/s) = -0.25 m, so it removes the irregular
        # frequencies over the whole range (README).
        theta = math.pi / resolution[0]
        lid_mesh = lid_disk(radius * math.cos(theta), -radius * math.sin(theta), resolution)
    return rigid_body(hull, lid_mesh, rotation_center, mass, cog, name)


def corpower_body(resolution, rotation_center, mass, cog, lid=True, name="hull"):
    """The default hull's wetted part: the hemisphere (r = RADIUS, centre at
    z = -SUBMERGED_CYLINDER) and the cylinder wall up to the waterline, one body
    of revolution with the hemisphere's panel size, plus a lid.

    `resolution` is that of the full sphere (mesh_sphere's): the hemisphere
    keeps resolution[0] / 2 panels along its meridian, the wall as many panels
    of the same height as fit in SUBMERGED_CYLINDER, and every ring has
    resolution[1] panels.
    """
    r, h = RADIUS, SUBMERGED_CYLINDER
    n_arc = resolution[0] // 2
    dz = 0.5 * math.pi * r / n_arc
    n_wall = max(1, math.ceil(h / dz)) if h > 0 else 0
    arc = [(r * math.sin(t), 0.0, -h - r * math.cos(t)) for t in np.linspace(0.0, 0.5 * math.pi, n_arc + 1)]
    wall = [(r, 0.0, z) for z in np.linspace(-h, 0.0, n_wall + 1)[1:]]
    hull = cpt.RotationSymmetricMesh.from_profile_points(np.array(arc + wall), n=resolution[1], name=name)
    lid_mesh = None
    if lid:
        # The lid sits on the hull's first vertex ring below the waterline (a
        # lid exactly at z = 0 gave spurious bumps in B33 above 4.5 rad/s;
        # README), still above Capytaine's lowest_lid_position(6 rad/s).
        if n_wall > 0:
            z_lid, r_lid = -h / n_wall, r
        else:
            theta = math.pi / resolution[0]
            z_lid, r_lid = -r * math.sin(theta), r * math.cos(theta)
        lid_mesh = lid_disk(r_lid, z_lid, resolution)
    return rigid_body(hull, lid_mesh, rotation_center, mass, cog, name)


def solve(body, omegas, water_depth=np.inf, rho=RHO, g=G, with_limits=True):
    """Radiation at omega = 0, inf (if with_limits) and omegas; diffraction at beta = 0.

    In finite depth only omega = inf is added: Capytaine's finite-depth Green
    function cannot evaluate omega = 0 (kh < 0.1).
    """
    problems = []
    limits = [0.0, np.inf] if np.isinf(water_depth) else [np.inf]
    rad_omegas = (limits if with_limits else []) + list(omegas)
    for w in rad_omegas:
        for dof in body.dofs:
            problems.append(
                cpt.RadiationProblem(body=body, omega=w, radiating_dof=dof, water_depth=water_depth, rho=rho, g=g)
            )
    for w in omegas:
        problems.append(cpt.DiffractionProblem(body=body, omega=w, wave_direction=0.0, water_depth=water_depth, rho=rho, g=g))
    solver = cpt.BEMSolver()
    t0 = time.time()
    results = solver.solve_all(problems, progress_bar=False)
    elapsed = time.time() - t0
    ds = cpt.assemble_dataset(results, hydrostatics=False)
    return ds, elapsed


def _pair_exponent(di, dj):
    return 3 + (di in ROTATIONS) + (dj in ROTATIONS)


def _num(x):
    """A number as WAMIT writes it: 14 characters, 6 decimals, E exponent."""
    return f"{x:14.6E}"


def wamit_tables(ds, stiffness, dofs, length=1.0):
    """The lines of the .1, .3 and .hst files (WAMIT ordering, e^{+i omega t}).

    Non-dimensionalised with the rho and g the dataset was computed with.
    """
    rho = float(ds.rho)
    g = float(ds.g)
    omegas = ds.omega.values
    order = [w for w in omegas if w == 0.0] + [w for w in omegas if np.isinf(w)]
    order += sorted(w for w in omegas if 0.0 < w < np.inf)
    lines1 = []
    for w in order:
        if w == 0.0:
            per = -1.0
        elif np.isinf(w):
            per = 0.0
        else:
            per = 2.0 * math.pi / w
        for di in dofs:
            for dj in dofs:
                k = _pair_exponent(di, dj)
                a = float(ds.added_mass.sel(omega=w, influenced_dof=di, radiating_dof=dj)) / (rho * length**k)
                line = f"{_num(per)}{MODES[di]:6d}{MODES[dj]:6d}{_num(a)}"
                if 0.0 < w < np.inf:
                    b = float(ds.radiation_damping.sel(omega=w, influenced_dof=di, radiating_dof=dj)) / (
                        rho * w * length**k
                    )
                    line += _num(b)
                lines1.append(line)
    lines3 = []
    exc = ds.diffraction_force + ds.Froude_Krylov_force
    for w in order:
        if not 0.0 < w < np.inf:
            continue
        per = 2.0 * math.pi / w
        for di in dofs:
            m = 3 if di in ROTATIONS else 2
            # Capytaine: Re(F e^{-i w t}); WAMIT: Re(X e^{+i w t}) -> X = conj(F).
            f = complex(exc.sel(omega=w, influenced_dof=di, wave_direction=0.0).values)
            x = np.conj(f) / (rho * g * length**m)
            lines3.append(
                f"{_num(per)}{_num(0.0)}{MODES[di]:6d}{_num(abs(x))}{_num(math.degrees(np.angle(x)))}"
                f"{_num(x.real)}{_num(x.imag)}"
            )
    lines_hst = []
    for di in dofs:
        for dj in dofs:
            k = 2 + (di in ROTATIONS) + (dj in ROTATIONS)
            c = float(stiffness.sel(influenced_dof=di, radiating_dof=dj)) / (rho * g * length**k)
            lines_hst.append(f"{MODES[di]:6d}{MODES[dj]:6d} {_num(c)}")
    return lines1, lines3, lines_hst


def write_wamit(stem, ds, stiffness, dofs, note):
    """Write stem.1, stem.3 and stem.hst with WAMIT-like header lines."""
    base = os.path.basename(stem)
    stamp = time.strftime("%d-%b-%Y  %H:%M:%S", time.gmtime())
    lines1, lines3, lines_hst = wamit_tables(ds, stiffness, dofs)
    headers = {
        ".1": f" WAMIT Numeric Output -- Filename  {base + '.1':<26}{stamp}",
        ".3": f" WAMIT Numeric Output -- Filename  {base + '.3':<26}{stamp}",
        ".hst": f" WAMIT -- Force Output File -- {base + '.hst':<26}{stamp}",
    }
    for ext, lines in ((".1", lines1), (".3", lines3), (".hst", lines_hst)):
        with open(stem + ext, "w") as f:
            f.write(headers[ext] + "   " + note + "\n")
            f.write("\n".join(lines) + "\n")


def corpower(res_name, omegas=None, lid=True):
    """Solve the default buoy at one mesh resolution; returns (body, dataset, K, seconds)."""
    res = RESOLUTIONS[res_name]
    cog = (0.0, 0.0, Z_COG)
    body = corpower_body(res, rotation_center=cog, mass=MASS, cog=cog, lid=lid, name=f"corpower_{res_name}")
    if omegas is None:
        omegas = corpower_omegas()
    ds, secs = solve(body, omegas)
    stiffness = body.compute_hydrostatic_stiffness(rho=RHO, g=G)
    return body, ds, stiffness, secs


def key_numbers(body, ds, stiffness):
    """Volume, A33(0), A33(inf), C33, C55 and the heave natural period [2.59]."""
    a33 = ds.added_mass.sel(influenced_dof="Heave", radiating_dof="Heave")
    a0 = float(a33.sel(omega=0.0))
    ainf = float(a33.sel(omega=np.inf))
    c33 = float(stiffness.sel(influenced_dof="Heave", radiating_dof="Heave"))
    c55 = float(stiffness.sel(influenced_dof="Pitch", radiating_dof="Pitch"))
    vol = float(body.volume)
    t_n = 2.0 * math.pi * math.sqrt((MASS + ainf) / c33)  # [2.59] with A33(inf)
    exact_v = 2.0 / 3.0 * math.pi * RADIUS**3 + math.pi * RADIUS**2 * SUBMERGED_CYLINDER
    print(f"volume           {vol:10.3f} m^3 (exact hemisphere + cylinder {exact_v:.3f})")
    print(f"displaced mass   {RHO * vol:10.1f} kg; pretension (rho V - m) g = {(RHO * vol - MASS) * G / 1e6:.3f} MN")
    print(f"A33(0)           {a0:10.1f} kg  ({a0 / (RHO * vol):.3f} rho V)")
    print(f"A33(inf)         {ainf:10.1f} kg  ({ainf / (RHO * vol):.3f} rho V)")
    print(f"C33              {c33:10.4e} N/m (rho g pi r^2 = {RHO * G * math.pi * RADIUS**2:.4e})")
    # Buoyancy moment about G: rho g (V (z_B - z_G) + I_wp), I_wp = pi r^4 / 4.
    z_b = (2.0 / 3.0 * math.pi * RADIUS**3 * (-SUBMERGED_CYLINDER - 3.0 * RADIUS / 8.0)
           + math.pi * RADIUS**2 * SUBMERGED_CYLINDER * (-SUBMERGED_CYLINDER / 2.0)) / exact_v
    c55_exact = RHO * G * (exact_v * (z_b - Z_COG) + math.pi * RADIUS**4 / 4.0)
    print(f"C55 about CoG    {c55:10.4e} N m/rad (rho g (V (z_B - z_G) + pi r^4/4) = {c55_exact:.4e}, z_B = {z_b:+.3f} m)")
    print(f"heave T_n [2.59] {t_n:10.3f} s  (m = {MASS:.0f} kg + A33(inf))")
    print(f"pretension / C33 {(RHO * vol - MASS) * G / c33:10.3f} m")
    m, z_g, i_yy = mass_model()
    print(f"mass model       m = {m:.0f} kg, z_G = {z_g - SUBMERGED_CYLINDER:+.3f} m below the waterline, I55 about G = {i_yy:.4e} kg m^2 (k = {math.sqrt(i_yy / m):.2f} m)")
    # Haskind relation, deep water, axisymmetric body: B33 = omega k |F3|^2 / (2 rho g^2).
    b33 = ds.radiation_damping.sel(influenced_dof="Heave", radiating_dof="Heave")
    f3 = np.abs((ds.diffraction_force + ds.Froude_Krylov_force).sel(influenced_dof="Heave", wave_direction=0.0))
    print("omega  B33 (direct)  B33 (Haskind from |F3|)  diff")
    for w in (0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0):
        if w not in ds.omega.values:
            continue
        direct = float(b33.sel(omega=w))
        haskind = w * (w * w / G) * float(f3.sel(omega=w)) ** 2 / (2.0 * RHO * G * G)
        print(f"{w:5.2f}  {direct:12.1f}  {haskind:12.1f}  {100 * (direct - haskind) / haskind:+6.2f} %")


def convergence():
    """Solve at resolutions A and B on a few frequencies and print the relative differences."""
    check = np.array([0.3, 0.6, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0])
    out = {}
    for r in ("A", "B"):
        body, ds, k, secs = corpower(r, omegas=check)
        out[r] = ds
        print(f"resolution {r}: {body.mesh.nb_faces} hull + {body.lid_mesh.nb_faces} lid panels, {secs:.1f} s")
    a, b = out["A"], out["B"]

    def col(ds, what, i, j=None):
        if what == "F":
            f = ds.diffraction_force + ds.Froude_Krylov_force
            return np.abs(f.sel(influenced_dof=i, wave_direction=0.0).values)
        return getattr(ds, what).sel(influenced_dof=i, radiating_dof=j).values

    rows = [
        ("A33", "added_mass", "Heave", "Heave"),
        ("B33", "radiation_damping", "Heave", "Heave"),
        ("A11", "added_mass", "Surge", "Surge"),
        ("B11", "radiation_damping", "Surge", "Surge"),
        ("A55", "added_mass", "Pitch", "Pitch"),
        ("B55", "radiation_damping", "Pitch", "Pitch"),
        ("abs(F3)", "F", "Heave", None),
        ("abs(F1)", "F", "Surge", None),
        ("abs(F5)", "F", "Pitch", None),
    ]
    omegas = list(a.omega.values)
    print("| omega (rad/s) | quantity | A | B | (A-B)/B |")
    print("| --- | --- | --- | --- | --- |")
    for w in omegas:
        for name, what, i, j in rows:
            if what == "radiation_damping" and not 0.0 < w < np.inf:
                continue
            if what == "F" and not 0.0 < w < np.inf:
                continue
            ia = list(a.omega.values).index(w)
            va = col(a, what, i, j)[ia]
            vb = col(b, what, i, j)[ia]
            wl = {0.0: "0", np.inf: "inf"}.get(w, f"{w:g}")
            print(f"| {wl} | {name} | {va:.4e} | {vb:.4e} | {100 * (va - vb) / vb:+.2f} % |")


def read_wamit_1(path):
    """{(per, i, j): (a, b)} from a WAMIT .1 file."""
    table = {}
    with open(path) as f:
        next(f)
        for line in f:
            p = line.split()
            table[(round(float(p[0]), 4), int(p[1]), int(p[2]))] = tuple(float(x) for x in p[3:])
    return table


def read_wamit_3(path):
    """{(per, i): (mod, phase, re, im)} from a WAMIT .3 file at beta = 0."""
    table = {}
    with open(path) as f:
        next(f)
        for line in f:
            p = line.split()
            if float(p[1]) == 0.0:
                table[(round(float(p[0]), 4), int(p[2]))] = tuple(float(x) for x in p[3:])
    return table


def sphere_check(data_dir):
    """Same pipeline on the shared WAMIT hemisphere (r = 5 m, 50 m depth), mesh-A resolution."""
    wamit = os.path.join(data_dir, "wamit", "sphere_r5_h50", "sphere")
    if not os.path.exists(wamit + ".1"):
        print(f"SKIPPED: {wamit}.1 not found")
        return
    # WAMIT's body origin (rotation centre, CoG) is at z = -2 m (sphere.out: ZBODY = -2).
    origin = (0.0, 0.0, -2.0)
    vol = 2.0 / 3.0 * math.pi * 5.0**3
    body = hemisphere_body(5.0, RESOLUTIONS["A"], rotation_center=origin, mass=1000.0 * vol, cog=origin, name="sphere_r5")
    # Evaluate at the periods WAMIT lists nearest to a few chosen frequencies.
    w1 = read_wamit_1(wamit + ".1")
    w3 = read_wamit_3(wamit + ".3")
    pers = sorted({k[0] for k in w1 if k[0] > 0})
    chosen = [min(pers, key=lambda p: abs(p - 2 * math.pi / w)) for w in (0.2, 0.5, 0.8, 1.0, 1.2, 1.6, 2.0, 3.0)]
    omegas = [2 * math.pi / p for p in chosen]
    ds, secs = solve(body, omegas, water_depth=50.0, rho=1000.0)
    k = body.compute_hydrostatic_stiffness(rho=1000.0, g=G)
    print(f"sphere check: {body.mesh.nb_faces} hull + {body.lid_mesh.nb_faces} lid panels, {len(omegas)} omegas, {secs:.1f} s")
    tmp = "/tmp/wecstudy_sphere_check"
    write_wamit(tmp, ds, k, ["Surge", "Heave", "Pitch"], "sphere check")
    c1 = read_wamit_1(tmp + ".1")
    c3 = read_wamit_3(tmp + ".3")
    print("| T (s) | quantity | WAMIT | Capytaine (ours) | rel. diff |")
    print("| --- | --- | --- | --- | --- |")
    worst = 0.0
    for per in [-1.0, 0.0] + chosen:
        if per == -1.0:
            print("| -1 | all | | (omega = 0 not computable in finite depth) | |")
            continue
        pc = min((kk[0] for kk in c1), key=lambda p: abs(p - per))
        for name, (i, j), idx in (
            ("A11", (1, 1), 0),
            ("A33", (3, 3), 0),
            ("A55", (5, 5), 0),
            ("A15", (1, 5), 0),
            ("B11", (1, 1), 1),
            ("B33", (3, 3), 1),
            ("B15", (1, 5), 1),
        ):
            if idx == 1 and per <= 0:
                continue
            ref = w1[(per, i, j)][idx]
            ours = c1[(pc, i, j)][idx]
            rel = (ours - ref) / abs(ref)
            worst = max(worst, abs(rel)) if abs(ref) > 1e-2 * abs(w1[(per, i, i)][idx]) else worst
            print(f"| {per:g} | {name} | {ref:.4e} | {ours:.4e} | {100 * rel:+.2f} % |")
        if per > 0:
            for name, i in (("X1", 1), ("X3", 3), ("X5", 5)):
                ref = w3[(per, i)]
                ours = c3[(pc, i)]
                rel = (ours[0] - ref[0]) / ref[0]
                worst = max(worst, abs(rel))
                print(
                    f"| {per:g} | {name} (mod, phase) | {ref[0]:.4e}, {ref[1]:.1f} deg | {ours[0]:.4e}, {ours[1]:.1f} deg "
                    f"| {100 * rel:+.2f} %, {ours[1] - ref[1]:+.1f} deg |"
                )
    print(f"worst relative difference: {100 * worst:.2f} %")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=["corpower", "convergence", "sphere-check"])
    ap.add_argument("--resolution", choices=sorted(RESOLUTIONS), default="B")
    ap.add_argument("--out", default=os.path.join(root, "src", "hydro", "builtin", "corpower"), help="output stem")
    ap.add_argument("--data", default=os.path.join(root, "..", "shared", "data"), help="shared BEM data folder")
    args = ap.parse_args()
    cpt.set_logging("WARNING")
    print(f"capytaine {cpt.__version__}, numpy {np.__version__}, OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS')}")
    if args.what == "corpower":
        body, ds, k, secs = corpower(args.resolution)
        n = len(ds.omega)
        print(
            f"resolution {args.resolution}: {body.mesh.nb_faces} hull + {body.lid_mesh.nb_faces} lid panels, "
            f"{n} omegas (incl. 0 and inf), {secs:.1f} s"
        )
        os.makedirs(os.path.dirname(args.out), exist_ok=True)
        note = f"capytaine {cpt.__version__} mesh {args.resolution} rho {RHO:g} g {G:g} deep water"
        write_wamit(args.out, ds, k, ["Surge", "Heave", "Pitch"], note)
        key_numbers(body, ds, k)
        print(f"wrote {args.out}.1, .3, .hst")
    elif args.what == "convergence":
        convergence()
    else:
        sphere_check(args.data)
    return 0


if __name__ == "__main__":
    sys.exit(main())
