//! The Capytaine reader: NetCDF-3 and NetCDF-4 (plain and zlib-compressed) datasets of one
//! body read to the same coefficients, and damaged or non-physical files refused with an error
//! naming the file.

use crate::common;

use std::path::{Path, PathBuf};

use wecstudy::hydro::{HydroData, LoadOptions};

fn load(p: &Path) -> wecstudy::Result<HydroData> {
    HydroData::load(&p.display().to_string(), &LoadOptions::default())
}

/// Every coefficient of `a` and `b` equal (the NetCDF-4 files were written from the NetCDF-3
/// one with its values unchanged, so nothing may differ, not even in the last bit).
fn assert_same(a: &HydroData, b: &HydroData) {
    assert_eq!((a.rho, a.g, a.depth), (b.rho, b.g, b.depth));
    assert_eq!(a.dofs, b.dofs);
    assert_eq!(a.omega, b.omega);
    assert_eq!(a.added_mass, b.added_mass);
    assert_eq!(a.damping, b.damping);
    assert_eq!(a.excitation, b.excitation);
    assert_eq!(a.heading_deg, b.heading_deg);
    assert_eq!(a.added_mass_zero, b.added_mass_zero);
    assert_eq!(a.added_mass_inf, b.added_mass_inf);
    assert_eq!(a.hydrostatic, b.hydrostatic);
    assert_eq!(a.mass_matrix, b.mass_matrix);
    let checks = |h: &HydroData| -> Vec<(String, bool, String)> {
        h.checks
            .iter()
            .map(|c| (c.name.clone(), c.passed, c.detail.clone()))
            .collect()
    };
    assert_eq!(checks(a), checks(b));
}

#[test]
fn netcdf4_and_zlib_compressed_datasets_give_the_same_hydro_data_as_netcdf3() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let nc3 = load(&d.join("capytaine/cylinder/cylinder_hydrodynamics.nc")).unwrap();
    assert_eq!(nc3.dofs.len(), 6);
    assert!(nc3.omega.len() > 500, "{}", nc3.omega.len());
    for f in [
        "cylinder_hydrodynamics.nc",
        "cylinder_hydrodynamics_zlib.nc",
    ] {
        let p = d.join("capytaine/cylinder_netcdf4").join(f);
        let head = std::fs::read(&p).unwrap();
        assert!(head.starts_with(b"\x89HDF"), "{f} is not an HDF5 file");
        let nc4 = load(&p).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert_same(&nc3, &nc4);
    }
}

/// A copy of `src` cut to `len` bytes, in `dir`.
fn truncated(dir: &Path, src: &Path, len: usize, tag: &str) -> PathBuf {
    let bytes = std::fs::read(src).unwrap();
    let p = dir.join(format!("{tag}_{len}.nc"));
    std::fs::write(&p, &bytes[..len.min(bytes.len())]).unwrap();
    p
}

#[test]
fn truncated_netcdf3_and_netcdf4_files_are_errors_naming_the_file() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let dir = common::temp_dir("capytaine-truncated");
    for (tag, src) in [
        (
            "nc3",
            d.join("capytaine/cylinder/cylinder_hydrodynamics.nc"),
        ),
        (
            "nc4",
            d.join("capytaine/cylinder_netcdf4/cylinder_hydrodynamics.nc"),
        ),
        (
            "zlib",
            d.join("capytaine/cylinder_netcdf4/cylinder_hydrodynamics_zlib.nc"),
        ),
    ] {
        let n = std::fs::metadata(&src).unwrap().len() as usize;
        for len in [2, 8, 64, 600, 4096, n / 3, n / 2, n - 4096, n - 1] {
            let p = truncated(&dir, &src, len, tag);
            let e = match load(&p) {
                Ok(_) => panic!("{tag} cut to {len} of {n} bytes was accepted"),
                Err(e) => e.to_string(),
            };
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            assert!(e.contains(&name), "{tag} {len}: {e}");
            // A sentence, not a library's debug dump.
            assert!(
                !e.contains("{ ") && !e.contains("Error(") && !e.contains("offset:"),
                "{tag} {len}: {e}"
            );
            assert!(
                e.contains("not a NetCDF") || e.contains("truncated or damaged"),
                "{tag} {len}: {e}"
            );
        }
    }
}

/// Replaces the one occurrence of the big-endian f64 `from` in `bytes` by `to`.
fn patch_f64(bytes: &mut [u8], from: f64, to: f64) {
    let (f, t) = (from.to_be_bytes(), to.to_be_bytes());
    let at: Vec<usize> = (0..bytes.len() - 8)
        .filter(|&i| bytes[i..i + 8] == f)
        .collect();
    assert_eq!(at.len(), 1, "{from} must occur exactly once to be patched");
    bytes[at[0]..at[0] + 8].copy_from_slice(&t);
}

#[test]
fn non_physical_rho_g_or_depth_in_a_netcdf_file_is_an_error_naming_the_file_and_variable() {
    let Some(d) = common::shared_data() else {
        return;
    };
    let src = d.join("capytaine/sphere_r5_h50/sphere_hydrodynamics.nc");
    let good = std::fs::read(&src).unwrap();
    assert!(load(&src).is_ok());
    let dir = common::temp_dir("capytaine-rho");
    for (var, from, to) in [
        ("rho", 1000.0, -1000.0),
        ("rho", 1000.0, f64::NAN),
        ("g", 9.81, 0.0),
        ("g", 9.81, f64::INFINITY),
        ("water_depth", 50.0, -50.0),
        ("water_depth", 50.0, f64::NAN),
    ] {
        let mut b = good.clone();
        patch_f64(&mut b, from, to);
        let p = dir.join(format!("bad_{var}.nc"));
        std::fs::write(&p, &b).unwrap();
        let e = load(&p).err().map(|e| e.to_string()).unwrap_or_else(|| {
            panic!("`{var}` = {to} was accepted");
        });
        assert!(
            e.contains(&format!("bad_{var}.nc")) && e.contains(&format!("`{var}` = {to}")),
            "{e}"
        );
    }
}
