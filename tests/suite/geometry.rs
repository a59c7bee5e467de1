//! Hull meshes and the panel integration (issue 24) against closed forms and against the
//! BEM codes' own hydrostatics and Froude–Krylov forces for the same meshes.

use std::f64::consts::{PI, TAU};
use std::path::Path;

use num_complex::Complex64;
use wecstudy::geometry::mesh::Mesh;
use wecstudy::geometry::mesh_io;
use wecstudy::geometry::panel::{PanelIntegrator, Pose, StillWater, linear_froude_krylov};
use wecstudy::hydro::dispersion::wave_number;

use crate::common;

const RHO: f64 = 1025.0;
const G: f64 = 9.81;

/// The built-in hull: a hemisphere r = 4 m centred at z = −2 m under a vertical cylinder
/// r = 4 m from z = −2 m to +3 m with a flat top; `n_arc` segments on the quarter circle.
fn hull_profile(n_arc: usize) -> Vec<(f64, f64)> {
    let r = 4.0;
    let mut pts = vec![(0.0, -6.0)];
    for i in 1..=n_arc {
        let phi = 0.5 * PI * i as f64 / n_arc as f64;
        pts.push((r * phi.sin(), -2.0 - r * phi.cos()));
    }
    pts.push((r, 3.0));
    pts.push((0.0, 3.0));
    pts
}

/// The hull's volume below the body-frame height `zw`, closed form: a spherical cap of
/// height h = zw + 6, π h² (3r − h)/3, then the hemisphere plus π r² (zw + 2).
fn hull_volume_below(zw: f64) -> f64 {
    let r: f64 = 4.0;
    if zw <= -6.0 {
        0.0
    } else if zw <= -2.0 {
        let h = zw + 6.0;
        PI * h * h * (3.0 * r - h) / 3.0
    } else {
        2.0 / 3.0 * PI * r.powi(3) + PI * r * r * (zw.min(3.0) + 2.0)
    }
}

#[test]
fn hull_buoyancy_in_heave_converges_to_the_closed_form_at_second_order() {
    // The panel integral of −ρgz over the hull, heaved so that the water cuts the
    // hemisphere (heave +3, +1), the cylinder (0, −2.5) or nothing (−5: submerged).
    let heaves = [3.0, 1.0, 0.0, -2.5, -5.0];
    let levels = [16, 32, 64, 128, 256];
    let water = StillWater { rho: RHO, g: G };
    let mut errs = vec![[0.0; 5]; levels.len()];
    println!("hull buoyancy: relative error of Fz/(ρ g V_exact) − 1 vs mesh (n_arc = n_theta/4)");
    println!(
        "n_theta  panels  {}",
        heaves.map(|h| format!("heave {h:+.1} m")).join("  ")
    );
    for (li, &n) in levels.iter().enumerate() {
        let mesh = Mesh::revolve(&hull_profile(n / 4), n).unwrap();
        let panels = mesh.n_panels();
        let mut p = PanelIntegrator::new(mesh, 0.0);
        for (hi, &h) in heaves.iter().enumerate() {
            let fz = p
                .loads(
                    &Pose {
                        surge: 0.0,
                        heave: h,
                        pitch: 0.0,
                    },
                    &water,
                    0.0,
                )
                .force[2];
            errs[li][hi] = fz / (RHO * G * hull_volume_below(-h)) - 1.0;
        }
        println!(
            "{n:7}  {panels:6}  {}",
            errs[li].map(|e| format!("{e:+12.3e}")).join("  ")
        );
    }
    let ratios: Vec<String> = (1..levels.len())
        .map(|l| {
            let r: Vec<String> = (0..5)
                .map(|h| format!("{:.2}", errs[l - 1][h] / errs[l][h]))
                .collect();
            format!("{} → {}: {}", levels[l - 1], levels[l], r.join(" "))
        })
        .collect();
    println!(
        "error ratios per doubling (4 = second order):\n  {}",
        ratios.join("\n  ")
    );
    for h in 0..5 {
        // The inscribed mesh is short of volume everywhere: the error is negative, and
        // falls by 4 per doubling of the resolution once in the asymptotic range.
        for l in 2..levels.len() {
            assert!(errs[l][h] < 0.0);
            let ratio = errs[l - 1][h] / errs[l][h];
            assert!(
                (3.5..4.6).contains(&ratio),
                "heave {}: ratio {ratio} at n = {}",
                heaves[h],
                levels[l]
            );
        }
        assert!(errs[levels.len() - 1][h].abs() < 3e-4);
    }
}

/// The first `key` line's numbers after `:` or `=` in WAMIT's report, for body `body` (1-based).
fn out_numbers(text: &str, key: &str, body: usize) -> Vec<f64> {
    let line = text
        .lines()
        .filter(|l| l.contains(key))
        .nth(body - 1)
        .unwrap_or_else(|| panic!("no {key} line for body {body}"));
    line.split(|c: char| c.is_whitespace() || c == ':' || c == '=' || c == ',')
        .filter_map(|t| t.parse::<f64>().ok())
        .collect()
}

/// A WAMIT body's mesh in the global frame: the GDF moved to (XBODY, YBODY, ZBODY) of the
/// report, without its interior free-surface (IRR = 1) panels.
fn wamit_hull(d: &Path, gdf: &str, body: usize) -> (Mesh, usize, String) {
    let out = std::fs::read_to_string(d.join("wamit/rm3/rm3.out")).unwrap();
    let xb = out_numbers(&out, "XBODY", body);
    let mesh = mesh_io::read(d.join("wamit/rm3").join(gdf).to_str().unwrap()).unwrap();
    let (hull, lid) = mesh
        .translated([xb[0], xb[1], xb[2]])
        .without_waterplane_panels(1e-6);
    (hull, lid, out)
}

#[test]
fn rm3_gdf_meshes_give_wamits_volumes_waterplanes_and_centres_of_buoyancy() {
    let Some(d) = common::shared_data() else {
        return;
    };
    // Body 1, the float: "Free surface panels: 1008"; body 2, the spar/plate: 216.
    for (gdf, body, lid_panels) in [("float.gdf", 1, 1008), ("spar.gdf", 2, 216)] {
        let (hull, lid, out) = wamit_hull(&d, gdf, body);
        assert_eq!(lid, lid_panels, "{gdf}");
        let h = hull.hydrostatics();
        let vol = out_numbers(&out, "Volumes (VOLX,VOLY,VOLZ)", body);
        let c33 = out_numbers(&out, "C(3,3),C(3,4),C(3,5)", body)[0]; // non-dimensional: A_wp
        let zb = out_numbers(&out, "Center of Buoyancy", body)[2];
        let zbody = out_numbers(&out, "XBODY", body)[2];
        println!(
            "{gdf}: V = {:.3} m³ (WAMIT VOLZ {:.3}), A_wp = {:.3} m² (C33/ρg {:.3}), z_b = {:.4} m (WAMIT {:.4} + ZBODY {zbody})",
            h.volume, vol[2], h.waterplane_area, c33, h.centre_of_buoyancy[2], zb
        );
        // The same panels and the same divergence-theorem integral: round-off and the
        // report's 6 printed digits only.
        assert!(
            (h.volume / vol[2] - 1.0).abs() < 1e-4,
            "{gdf}: {}",
            h.volume
        );
        assert!(
            (h.waterplane_area / c33 - 1.0).abs() < 1e-3,
            "{gdf}: {}",
            h.waterplane_area
        );
        // WAMIT reports the centre of buoyancy in the body frame. Ours is the polyhedron's
        // exact one; WAMIT's differs by 1.7e-4 m for the float (6e-5 of its 3 m draft), the
        // order of its own quadrature (its VOLX, VOLY, VOLZ differ by 1e-6 among themselves).
        assert!(
            (h.centre_of_buoyancy[2] - (zb + zbody)).abs() < 1e-3,
            "{gdf}"
        );
    }
}

/// WAMIT `.3`-layout rows `PER BETA I |X| arg Re Im` at heading 0: (PER, mode, X̄).
fn wamit_three(path: &Path) -> Vec<(f64, usize, Complex64)> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .filter_map(|l| {
            let t: Vec<f64> = l
                .split_whitespace()
                .filter_map(|x| x.parse().ok())
                .collect();
            (t.len() == 7 && t[1] == 0.0).then(|| (t[0], t[2] as usize, Complex64::new(t[5], t[6])))
        })
        .collect()
}

#[test]
fn rm3_float_linear_froude_krylov_matches_wamits_3fk_for_the_same_panels() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let (hull, _, _) = wamit_hull(&d, "float.gdf", 1);
    // Non-dimensional X̄ = X/(ρ g A), moments about the body origin (0, 0, ZBODY = −0.72);
    // deep water (rm3.out: "Water depth: infinite"), g = 9.81.
    let rows = wamit_three(&d.join("wamit/rm3/rm3.3fk"));
    let mut worst = [0.0f64; 6];
    let mut peak = [0.0f64; 6];
    let mut periods = 0;
    let mut pers: Vec<f64> = rows
        .iter()
        .map(|r| r.0)
        .filter(|p| (3.0..=30.0).contains(p))
        .collect();
    pers.dedup();
    for per in pers {
        let w = TAU / per;
        let f =
            linear_froude_krylov(&hull, w * w / G, 0.0, None, 1.0, 1.0, [0.0, 0.0, -0.72]).unwrap();
        for &(_, mode, x) in rows.iter().filter(|r| r.0 == per && r.1 <= 6) {
            worst[mode - 1] = worst[mode - 1].max((f[mode - 1] - x).norm());
            peak[mode - 1] = peak[mode - 1].max(x.norm());
        }
        periods += 1;
    }
    assert!(periods > 20, "{periods} periods");
    println!("RM3 float, panel FK vs rm3.3fk over {periods} periods (3–30 s), max |ΔX̄| / max |X̄|:");
    for (m, name) in [(0, "surge"), (2, "heave"), (4, "pitch")] {
        println!(
            "  {name}: {:.2e} (peak |X̄| {:.4})",
            worst[m] / peak[m],
            peak[m]
        );
        // WAMIT's low-order panels carry the incident pressure at one point each, ours at
        // six: the difference is the quadrature's, ~(k Δ)²/24 ≈ 2e-3 at T = 3 s for panels
        // Δ ≈ 0.5 m (measured 1.6e-3 in surge), so 5e-3.
        assert!(
            worst[m] < 5e-3 * peak[m],
            "{name}: {} of {}",
            worst[m],
            peak[m]
        );
    }
}

#[test]
fn nemoh_coer_comp_mesh_hydrostatics_and_froude_krylov_match_nemohs_files() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let run = d.join("nemoh/v2.3/coer_comp");
    // The mesher's point list holds the half y ≥ 0 (Nemoh.cal's mesh has the same counts).
    let mesh =
        mesh_io::read_nemoh(run.join("Mesh/coer_comp").to_str().unwrap(), Some(true)).unwrap();
    let h = mesh.hydrostatics();
    // Mesh/Hydrostatics.dat: Displacement 0.2681777E-01, Waterplane area 0.3360003E-01,
    // ZF = −0.181 (three decimals).
    println!(
        "coer_comp: V = {:.7e} m³ (NEMOH 2.681777e-2), A_wp = {:.7e} m² (3.360003e-2), z_b = {:.4} m (−0.181)",
        h.volume, h.waterplane_area, h.centre_of_buoyancy[2]
    );
    assert!((h.volume / 2.681777e-2 - 1.0).abs() < 1e-5);
    assert!((h.waterplane_area / 3.360003e-2 - 1.0).abs() < 1e-5);
    assert!((h.centre_of_buoyancy[2] + 0.181).abs() < 6e-4);

    let hydro =
        wecstudy::hydro::HydroData::load(run.to_str().unwrap(), &Default::default()).unwrap();
    let fk = hydro.froude_krylov.as_ref().expect("FKForce.tec is read");
    let depth = hydro.depth;
    let (mut worst, mut peak) = ([0.0f64; 6], [0.0f64; 6]);
    let mut n = 0;
    for (i, &w) in hydro.omega.iter().enumerate() {
        // Panels of ≈ 1.3 cm: up to k ≈ 10 rad/m the quadrature is resolved (k Δ ≤ 0.13).
        if w > 10.0 {
            continue;
        }
        let k = wave_number(w, hydro.g, depth);
        let f = linear_froude_krylov(&mesh, k, 0.0, depth, hydro.rho, hydro.g, [0.0, 0.0, -0.2])
            .unwrap();
        for (j, dof) in hydro.dofs.iter().enumerate() {
            let m = dof.wamit() - 1;
            worst[m] = worst[m].max((f[m] - fk[i][j]).norm());
            peak[m] = peak[m].max(fk[i][j].norm());
        }
        n += 1;
    }
    println!(
        "coer_comp, panel FK vs FKForce.tec over {n} frequencies ≤ 10 rad/s, max |ΔF| / max |F|:"
    );
    for (m, name) in [(0, "surge"), (2, "heave"), (4, "pitch")] {
        println!(
            "  {name}: {:.2e} (peak |F| {:.4e})",
            worst[m] / peak[m],
            peak[m]
        );
        // NEMOH and we integrate the same panels, it at its own Gauss points: the difference
        // is the quadratures', ≤ (k Δ)²/24 ≈ 7e-4 in force; the pitch moment about a point
        // 0.2 m down sums arms of both signs, so its relative difference is larger (1.8e-3).
        assert!(
            worst[m] < 5e-3 * peak[m],
            "{name}: {} of {}",
            worst[m],
            peak[m]
        );
    }
}

#[test]
fn capytaine_sphere_froude_krylov_matches_a_fine_revolved_hemisphere() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let path = d.join("capytaine/sphere_r5_h50/sphere_hydrodynamics.nc");
    let hydro =
        wecstudy::hydro::HydroData::load(path.to_str().unwrap(), &Default::default()).unwrap();
    let fk = hydro
        .froude_krylov
        .as_ref()
        .expect("Froude_Krylov_force is read");
    // The hemisphere r = 5 m, finely: its own discretisation error is < 1e-4.
    let n = 256;
    let mut pts = vec![(0.0, -5.0)];
    for i in 1..=n / 4 {
        let phi = 0.5 * PI * i as f64 / (n / 4) as f64;
        pts.push((5.0 * phi.sin(), -5.0 * phi.cos()));
    }
    let mesh = Mesh::revolve(&pts, n).unwrap();
    let iz = hydro.dof_index(wecstudy::hydro::Dof::Heave).unwrap();
    let ix = hydro.dof_index(wecstudy::hydro::Dof::Surge).unwrap();
    let (mut worst, mut peak) = ([0.0f64; 2], [0.0f64; 2]);
    for (i, &w) in hydro.omega.iter().enumerate().filter(|(_, w)| **w <= 3.0) {
        let k = wave_number(w, hydro.g, hydro.depth);
        let f =
            linear_froude_krylov(&mesh, k, 0.0, hydro.depth, hydro.rho, hydro.g, [0.0; 3]).unwrap();
        for (s, (m, j)) in [(0, ix), (2, iz)].into_iter().enumerate() {
            worst[s] = worst[s].max((f[m] - fk[i][j]).norm());
            peak[s] = peak[s].max(fk[i][j].norm());
        }
    }
    println!(
        "Capytaine sphere, FK of a 256×64 revolved hemisphere vs the dataset (ω ≤ 3 rad/s): surge {:.2e}, heave {:.2e} of the peak",
        worst[0] / peak[0],
        worst[1] / peak[1]
    );
    // Capytaine's own mesh of the sphere is coarser: its displaced volume, and so its
    // FK at long waves (ρ g A_wp in heave), is short by its mesh's inscribed-polygon
    // deficit, a few tenths of a percent (WAMIT's mesh of it: 261.36 m³, 0.17 % short);
    // 1 % holds that with margin, a sign or phase error (100 %) or a wrong depth profile
    // (> 10 % at 0.5 rad/s) does not.
    assert!(worst[0] < 1e-2 * peak[0] && worst[1] < 1e-2 * peak[1]);
}

#[test]
fn wamit_3fk_beside_the_numeric_files_fills_froude_krylov_at_the_same_frequencies() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let dir = common::temp_dir("wamit_3fk");
    let src = d.join("wamit/sphere_r5_h50");
    for ext in ["1", "3", "hst"] {
        std::fs::copy(
            src.join(format!("sphere.{ext}")),
            dir.join(format!("sphere.{ext}")),
        )
        .unwrap();
    }
    let opts = wecstudy::hydro::LoadOptions {
        rho: Some(1000.0),
        ..Default::default()
    };
    let stem = dir.join("sphere");
    let without = wecstudy::hydro::HydroData::load(stem.to_str().unwrap(), &opts).unwrap();
    assert!(without.froude_krylov.is_none());
    // A .3fk whose values are half the .3's: read at each frequency, dimensionalised alike.
    let three = std::fs::read_to_string(src.join("sphere.3")).unwrap();
    let half: String = three
        .lines()
        .map(|l| {
            let t: Vec<&str> = l.split_whitespace().collect();
            if t.len() != 7 {
                return format!("{l}\n");
            }
            let x = |s: &str| 0.5 * s.parse::<f64>().unwrap();
            format!(
                "{} {} {} {:e} {} {:e} {:e}\n",
                t[0],
                t[1],
                t[2],
                x(t[3]),
                t[4],
                x(t[5]),
                x(t[6])
            )
        })
        .collect();
    std::fs::write(dir.join("sphere.3fk"), half).unwrap();
    let with = wecstudy::hydro::HydroData::load(stem.to_str().unwrap(), &opts).unwrap();
    let fk = with.froude_krylov.as_ref().unwrap();
    assert_eq!(fk.len(), with.omega.len());
    for (a, b) in with.excitation.iter().zip(fk) {
        for j in 0..a.len() {
            assert!((a[j] * 0.5 - b[j]).norm() <= 1e-12 * a[j].norm().max(1e-30));
        }
    }
    // Dropping DOFs keeps the FK aligned with the excitation.
    let heave = with.select_dofs(&[wecstudy::hydro::Dof::Heave]).unwrap();
    let k = with.dof_index(wecstudy::hydro::Dof::Heave).unwrap();
    assert_eq!(heave.froude_krylov.as_ref().unwrap()[7][0], fk[7][k]);
    let _ = std::fs::remove_dir_all(&dir);
}
